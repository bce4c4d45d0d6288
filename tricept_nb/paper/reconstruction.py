"""Reconstructing the robot's dimensions (a, b, d) from Table 1's leg-length extremes.

The paper prints no dimensions, only (Table 1) the smallest and largest leg lengths over the
workspace box θ, ψ ∈ ±0.5027 rad, c ∈ [426, 634] mm. Three unknowns, four printed extremes:
:func:`fit_geometry` solves for (a, b, d) from many starts, with the derived Eqs. (10)–(12)
or with the printed ones, and reports every distinct solution with its residuals.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np

from ..robot.geometry import TriceptGeometry, check_geometry, check_passive_leg
from ..robot.kinematics import check_poses, inverse_kinematics, jacobian
from ..validation import ParameterTypeError, check_array, check_count, check_real
from .printed import TABLE1, WORKSPACE

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "EXTREME_NAMES",
    "printed_extremes",
    "leg_lengths",
    "leg_length_extremes",
    "GeometryFit",
    "START_GRID",
    "fit_geometry",
    "singularity_report",
    "candidates_table",
]

#: The two forms of Eqs. (10)–(12) :func:`leg_lengths` evaluates.
EQUATIONS = ("derived", "printed")

#: The four printed extremes, in this order. q3 equals q2 by the mirror symmetry ψ → −ψ.
EXTREME_NAMES = ("q1 min", "q1 max", "q2 min", "q2 max")


def printed_extremes() -> np.ndarray:
    """Table 1's q1 and q2 extremes [mm]; q2's max read as 664.9422 (printed "6649422")."""
    return np.array(
        [TABLE1["q1"]["min"], TABLE1["q1"]["max"], TABLE1["q2"]["min"], TABLE1["q3"]["max"]]
    )


@lru_cache(maxsize=1)
def _printed_function():
    import sympy as sp

    from ..robot import symbolic as sym

    return sp.lambdify((sym.theta, sym.psi, sym.c, sym.a, sym.b, sym.d),
                       sym.printed_leg_lengths_squared(), "numpy")


def leg_lengths(poses, geometry: TriceptGeometry, *, equations: str = "derived",
                passive_leg: str = "fixed") -> np.ndarray:
    """Leg lengths from the derived kinematics or from Eqs. (10)–(12) exactly as printed.

    Parameters
    ----------
    poses : array-like, shape (n_samples, 3)
    geometry : TriceptGeometry
    equations : {"derived", "printed"}
        ``"printed"`` evaluates the paper's (10)–(12) as printed (always the fixed-leg model);
        a negative printed q² gives NaN.
    """
    _check_options(equations, passive_leg)
    geometry = check_geometry(geometry)
    if equations == "derived":
        return inverse_kinematics(poses, geometry, passive_leg=passive_leg)
    x = check_poses(poses)
    q_sq = np.column_stack(np.broadcast_arrays(*_printed_function()(
        x[:, 0], x[:, 1], x[:, 2], geometry.a, geometry.b, geometry.d)))
    with np.errstate(invalid="ignore"):
        return np.sqrt(np.where(q_sq >= 0, q_sq, np.nan))


def _check_options(equations, passive_leg) -> None:
    if not isinstance(equations, str) or equations not in EQUATIONS:
        raise ValueError(f"equations={equations!r} must be 'derived' or 'printed'")
    check_passive_leg(passive_leg)


def _box_grid(n: int) -> np.ndarray:
    th = np.linspace(*WORKSPACE["theta"], n)
    ps = np.linspace(*WORKSPACE["psi"], n)
    cc = np.array(WORKSPACE["c"])
    return np.array(np.meshgrid(th, ps, cc, indexing="ij")).reshape(3, -1).T


def leg_length_extremes(geometry: TriceptGeometry, *, equations: str = "derived",
                        passive_leg: str = "fixed", grid: int = 31) -> np.ndarray:
    """Min and max of q1 and q2 over the workspace box: ``[q1 min, q1 max, q2 min, q2 max]``.

    A ``grid``² × {c_min, c_max} scan, each extreme then polished by L-BFGS-B inside the box
    (c is free there too).
    """
    from scipy.optimize import minimize

    _check_options(equations, passive_leg)
    geometry = check_geometry(geometry)
    x = _box_grid(check_count(grid, "grid", minimum=2, maximum=1000))
    q = leg_lengths(x, geometry, equations=equations, passive_leg=passive_leg)
    bounds = [WORKSPACE["theta"], WORKSPACE["psi"], WORKSPACE["c"]]
    out = []
    for leg in (0, 1):
        for sign in (1.0, -1.0):
            start = x[np.nanargmin(sign * q[:, leg])]

            def f(p, leg=leg, sign=sign):
                x1 = p[np.newaxis]
                value = sign * leg_lengths(x1, geometry, equations=equations,
                                           passive_leg=passive_leg)[0, leg]
                if equations != "derived":
                    return value
                return value, sign * jacobian(x1, geometry, passive_leg=passive_leg)[0, leg]

            res = minimize(f, start, method="L-BFGS-B", bounds=bounds, jac=equations == "derived",
                           options={"ftol": 1e-15, "gtol": 1e-12})
            first = f(start)
            first = first[0] if isinstance(first, tuple) else first
            out.append(sign * min(res.fun, first))
    return np.array(out)


@dataclass(frozen=True)
class GeometryFit:
    """One solution of the extremes fit.

    Attributes
    ----------
    geometry : TriceptGeometry
    residuals : ndarray, shape (4,)
        Fitted minus printed extremes [mm], in :data:`EXTREME_NAMES` order.
    n_starts : int
        How many of the starts converged to this solution.
    """

    geometry: TriceptGeometry
    residuals: np.ndarray
    n_starts: int

    def __post_init__(self) -> None:
        check_geometry(self.geometry)
        res = check_array(self.residuals, "residuals", ndim=1)
        if res.shape != (len(EXTREME_NAMES),):
            raise ValueError(f"residuals must have shape ({len(EXTREME_NAMES)},), got {res.shape}")
        object.__setattr__(self, "residuals", res)
        object.__setattr__(self, "n_starts", check_count(self.n_starts, "n_starts"))

    @property
    def max_residual(self) -> float:
        """Largest absolute residual [mm]."""
        return float(np.max(np.abs(self.residuals)))


#: Default starts of :func:`fit_geometry`: a grid over plausible dimensions [mm].
START_GRID = np.array(np.meshgrid([25.0, 75.0, 150.0, 300.0], [300.0, 500.0, 700.0],
                                  [-100.0, 0.0, 100.0], indexing="ij")).reshape(3, -1).T


def fit_geometry(*, equations: str = "derived", passive_leg: str = "fixed", starts=None,
                 grid: int = 21, tolerance: float = 0.1) -> list[GeometryFit]:
    """Solve for (a, b, d) so the box extremes match Table 1, from many starts.

    Parameters
    ----------
    starts : array-like, shape (n_starts, 3), optional
        Initial (a, b, d) [mm]; by default :data:`START_GRID` (36 starts).
    tolerance : float
        Only solutions whose largest residual is below ``tolerance`` mm are returned.

    Solutions closer than 0.5 mm in every dimension are merged; best first.
    """
    from scipy.optimize import least_squares

    _check_options(equations, passive_leg)
    grid = check_count(grid, "grid", minimum=2, maximum=1000)
    tolerance = check_real(tolerance, "tolerance", minimum=0.0, exclusive_minimum=True)
    target = printed_extremes()
    starts = START_GRID if starts is None else check_array(starts, "starts", ncols=3, allow_single=True,
                                                           max_rows=10_000)
    found: list[tuple[np.ndarray, np.ndarray]] = []

    def residual(p):
        g = TriceptGeometry(abs(p[0]) + 1e-9, abs(p[1]) + 1e-9, p[2])
        ext = leg_length_extremes(g, equations=equations, passive_leg=passive_leg, grid=grid)
        return np.nan_to_num(ext - target, nan=1e4)

    for p0 in starts:
        sol = least_squares(residual, p0, x_scale=np.array([50.0, 50.0, 50.0]), xtol=1e-12, ftol=1e-12)
        p = np.array([abs(sol.x[0]), abs(sol.x[1]), sol.x[2]])
        found.append((p, sol.fun))
    merged: list[list] = []
    for p, res in sorted(found, key=lambda item: np.max(np.abs(item[1]))):
        for entry in merged:
            if np.all(np.abs(entry[0] - p) < 0.5):
                entry[2] += 1
                break
        else:
            merged.append([p, res, 1])
    return [
        GeometryFit(TriceptGeometry(*np.maximum(np.round(p, 4), [1e-4, 1e-4, -np.inf])),
                    np.asarray(res), n)
        for p, res, n in merged
        if np.max(np.abs(res)) <= tolerance
    ]


def singularity_report(geometry: TriceptGeometry, *, passive_leg: str = "fixed", grid: int = 41) -> dict:
    """Where det J(θ, ψ, c) vanishes inside the workspace box.

    Returns
    -------
    dict
        ``"det_min"``, ``"det_max"`` over a ``grid``³ scan; ``"crosses_zero"``: whether the
        determinant changes sign inside the box (a singularity surface crosses the workspace);
        ``"c_level"``: for a level platform (θ = ψ = 0), the c where det J = 0, if any, from
        the derived condition ``a c + b d = 0`` of the tilt terms (fixed-leg model).
    """
    check_passive_leg(passive_leg)
    geometry = check_geometry(geometry)
    grid = check_count(grid, "grid", minimum=2, maximum=200)  # grid³ poses
    th = np.linspace(*WORKSPACE["theta"], grid)
    cc = np.linspace(*WORKSPACE["c"], grid)
    x = np.array(np.meshgrid(th, th, cc, indexing="ij")).reshape(3, -1).T
    det = np.linalg.det(jacobian(x, geometry, passive_leg=passive_leg))
    c_level = -geometry.b * geometry.d / geometry.a if passive_leg == "fixed" else None
    inside = c_level is not None and WORKSPACE["c"][0] <= c_level <= WORKSPACE["c"][1]
    return {
        "det_min": float(det.min()),
        "det_max": float(det.max()),
        "crosses_zero": bool(det.min() < 0 < det.max()),
        "c_level": c_level if inside else None,
    }


def candidates_table(fits: list[GeometryFit], poses, *, equations: str = "derived",
                     passive_leg: str = "fixed") -> "pd.DataFrame":
    """One row per fitted geometry: dimensions, extreme residuals, singularity, and how its leg
    statistics along ``poses`` compare with Table 1's means, medians and variance.

    The variance is compared with 2686.8 mm², Table 1's "2.6868" read in thousands.
    """
    import pandas as pd

    if not isinstance(fits, (list, tuple)) or not fits or not all(isinstance(f, GeometryFit) for f in fits):
        raise ParameterTypeError(f"fits={fits!r:.80} must be a non-empty list of GeometryFit")
    _check_options(equations, passive_leg)
    poses = check_poses(poses)
    rows = []
    for fit in fits:
        g = fit.geometry
        q = leg_lengths(poses, g, equations=equations, passive_leg=passive_leg)
        sing = singularity_report(g, passive_leg=passive_leg)
        rows.append({
            "a [mm]": g.a, "b [mm]": g.b, "d [mm]": g.d,
            **{f"Δ {name} [mm]": r for name, r in zip(EXTREME_NAMES, fit.residuals, strict=True)},
            "max |Δ extreme| [mm]": fit.max_residual,
            "starts": fit.n_starts,
            "singularity in box": sing["crosses_zero"],
            "min |det J|": min(abs(sing["det_min"]), abs(sing["det_max"])) if not sing["crosses_zero"] else 0.0,
            "Δ mean q1 [mm]": q[:, 0].mean() - TABLE1["q1"]["mean"],
            "Δ median q1 [mm]": np.median(q[:, 0]) - TABLE1["q1"]["median"],
            "Δ var q1 [mm²]": q[:, 0].var(ddof=1) - 1e3 * TABLE1["q1"]["variance"],
        })
    return pd.DataFrame(rows)
