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
from .printed import TABLE1, TABLE2, TABLE_COLUMNS, TABLE_ROWS, THETA_RANGE, WORKSPACE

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
    "printed_medians",
    "median_bound",
    "TABLE1_CELLS",
    "table1_residuals",
    "median_bound_finding",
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


def _grid_extremes(geometry: TriceptGeometry, x: np.ndarray, equations: str, passive_leg: str) -> np.ndarray:
    # The four extremes over the scan ``x`` alone, without polishing: one vectorized call.
    q = leg_lengths(x, geometry, equations=equations, passive_leg=passive_leg)
    with np.errstate(invalid="ignore"):
        return np.array([np.nanmin(q[:, 0]), np.nanmax(q[:, 0]), np.nanmin(q[:, 1]), np.nanmax(q[:, 1])])


#: Starts of :func:`fit_geometry` whose coarse solutions lie within this many mm (every
#: dimension) of one another are polished once: they are one solution.
_MERGE_MM = 0.5


def fit_geometry(*, equations: str = "derived", passive_leg: str = "fixed", starts=None,
                 grid: int = 21, tolerance: float = 0.1, coarse: bool = True) -> list[GeometryFit]:
    """Solve for (a, b, d) so the box extremes match Table 1, from many starts.

    Parameters
    ----------
    starts : array-like, shape (n_starts, 3), optional
        Initial (a, b, d) [mm]; by default :data:`START_GRID` (36 starts).
    tolerance : float
        Only solutions whose largest residual is below ``tolerance`` mm are returned.
    coarse : bool, default True
        Solve first from every start against the extremes of the ``grid``² × {c_min, c_max}
        scan alone (one vectorized evaluation, no polishing), merge the coarse solutions, and
        polish one start per merged solution against the polished extremes
        (:func:`leg_length_extremes`). ``False`` polishes from every start, as the first
        release did (about 30 times slower); the tests check both give the same solutions.

    Solutions closer than 0.5 mm in every dimension are merged; best first.
    """
    from scipy.optimize import least_squares

    _check_options(equations, passive_leg)
    grid = check_count(grid, "grid", minimum=2, maximum=1000)
    tolerance = check_real(tolerance, "tolerance", minimum=0.0, exclusive_minimum=True)
    if not isinstance(coarse, bool):
        raise ParameterTypeError(f"coarse={coarse!r} must be True or False")
    target = printed_extremes()
    starts = START_GRID if starts is None else check_array(starts, "starts", ncols=3, allow_single=True,
                                                           max_rows=10_000)
    scan = _box_grid(grid)

    def geometry_of(p):
        return TriceptGeometry(abs(p[0]) + 1e-9, abs(p[1]) + 1e-9, p[2])

    def polished(p):
        ext = leg_length_extremes(geometry_of(p), equations=equations, passive_leg=passive_leg, grid=grid)
        return np.nan_to_num(ext - target, nan=1e4)

    def scanned(p):
        return np.nan_to_num(_grid_extremes(geometry_of(p), scan, equations, passive_leg) - target, nan=1e4)

    def solve(residual, p0):
        sol = least_squares(residual, p0, x_scale=np.array([50.0, 50.0, 50.0]), xtol=1e-12, ftol=1e-12)
        return np.array([abs(sol.x[0]), abs(sol.x[1]), sol.x[2]]), sol.fun

    if coarse:
        groups: list[list] = []  # [coarse solution, number of starts]
        for p0 in starts:
            p, _ = solve(scanned, p0)
            for entry in groups:
                if np.all(np.abs(entry[0] - p) < _MERGE_MM):
                    entry[1] += 1
                    break
            else:
                groups.append([p, 1])
        found = [(*solve(polished, p), n) for p, n in groups]
    else:
        found = [(*solve(polished, p0), 1) for p0 in starts]
    merged: list[list] = []
    for p, res, n in sorted(found, key=lambda item: np.max(np.abs(item[1]))):
        for entry in merged:
            if np.all(np.abs(entry[0] - p) < _MERGE_MM):
                entry[2] += n
                break
        else:
            merged.append([p, res, n])
    return [
        GeometryFit(TriceptGeometry(*np.maximum(np.round(p, 4), [1e-4, 1e-4, -np.inf])),
                    np.asarray(res), n)
        for p, res, n in merged
        if np.max(np.abs(res)) <= tolerance
    ]


def printed_medians() -> np.ndarray:
    """Table 1's medians of q1, q2, q3 [mm]."""
    return np.array([TABLE1[f"q{i}"]["median"] for i in (1, 2, 3)])


def _min_over_angles(geometry, c: float, leg: int, equations: str, passive_leg: str, grid: int) -> float:
    # min over θ, ψ in the box of q_leg(θ, ψ, c): the scan's smallest, polished by L-BFGS-B
    # (a scan alone would overstate the minimum, and so the bound).
    from scipy.optimize import minimize

    th = np.linspace(*WORKSPACE["theta"], grid)
    ps = np.linspace(*WORKSPACE["psi"], grid)
    x = np.array(np.meshgrid(th, ps, [c], indexing="ij")).reshape(3, -1).T
    q = leg_lengths(x, geometry, equations=equations, passive_leg=passive_leg)[:, leg]
    start = x[np.nanargmin(q), :2]

    def f(p):
        x1 = np.array([[p[0], p[1], c]])
        value = leg_lengths(x1, geometry, equations=equations, passive_leg=passive_leg)[0, leg]
        if equations != "derived":
            return value
        return value, jacobian(x1, geometry, passive_leg=passive_leg)[0, leg, :2]

    res = minimize(f, start, method="L-BFGS-B", bounds=[WORKSPACE["theta"], WORKSPACE["psi"]],
                   jac=equations == "derived", options={"ftol": 1e-15, "gtol": 1e-12})
    return float(min(res.fun, np.nanmin(q)))


def median_bound(geometry: TriceptGeometry, *, c_median: float = TABLE1["c"]["median"], c_precision: float = 5e-5,
                 equations: str = "derived", passive_leg: str = "fixed", grid: int = 41,
                 offsets: int = 27) -> "pd.DataFrame":
    r"""The smallest leg-length medians any trajectory in the workspace box can have, given the
    median of c.

    If every leg grows with c over the box (``∂q_i/∂c > 0``), a median of c equal to ``c₀``
    bounds the median of each leg from below, for *any* trajectory of an even number ``n`` of
    samples in the box. With ``c₍ₖ₎ = c₀ − δ`` and ``c₍ₖ₊₁₎ = c₀ + δ`` the middle order
    statistics (``k = n/2``), ``k + 1`` rows have ``c ≥ c₀ − δ`` and ``k`` rows ``c ≥ c₀ + δ``,
    so

    .. math::
        \operatorname{median} q_i \ge \min_{0 \le δ \le δ_{max}}
        \tfrac12\left[m_i(c_0 - δ) + m_i(c_0 + δ)\right],\qquad
        m_i(c) = \min_{θ, ψ \in \text{box}} q_i(θ, ψ, c).

    (With ``δ = 0``, the bound is ``m_i(c₀)``: at least ``k + 1`` rows at ``c ≥ c₀``.) The
    printed ``c₀`` is taken ``c_precision`` lower, the half unit of its column's last digit.

    Parameters
    ----------
    geometry : TriceptGeometry
    c_median : float
        The median of c [mm]; Table 1's 530 by default.
    grid : int
        θ, ψ scan per c (then polished) and the ``grid``³ scan of ``∂q/∂c`` over the box.
    offsets : int
        Values of δ scanned in [0, δ_max], δ_max = the distance of ``c₀`` to the nearer box end.

    Returns
    -------
    DataFrame
        One row per leg: ``min dq/dc`` over the box, ``bound [mm]`` (NaN where the legs do not
        grow with c everywhere, so no bound is proven), ``at δ [mm]``, ``printed median [mm]``,
        ``printed − bound [mm]`` and ``reachable`` (the printed median at or above the bound).
    """
    import pandas as pd

    _check_options(equations, passive_leg)
    geometry = check_geometry(geometry)
    lo_c, hi_c = WORKSPACE["c"]
    c_median = check_real(c_median, "c_median", minimum=lo_c, maximum=hi_c)
    c_precision = check_real(c_precision, "c_precision", minimum=0.0, maximum=1.0)
    grid = check_count(grid, "grid", minimum=3, maximum=200)
    offsets = check_count(offsets, "offsets", minimum=1, maximum=1000)
    c0 = c_median - c_precision
    th = np.linspace(*WORKSPACE["theta"], grid)
    box = np.array(np.meshgrid(th, th, np.linspace(lo_c, hi_c, grid), indexing="ij")).reshape(3, -1).T
    if equations == "derived":
        dq_dc = jacobian(box, geometry, passive_leg=passive_leg)[:, :, 2]
    else:
        h = 1e-4
        dq_dc = (leg_lengths(box + [0, 0, h], geometry, equations=equations, passive_leg=passive_leg)
                 - leg_lengths(box - [0, 0, h], geometry, equations=equations, passive_leg=passive_leg)) / (2 * h)
    deltas = np.linspace(0.0, max(min(c0 - lo_c, hi_c - c0), 0.0), offsets)
    rows = []
    for leg in range(3):
        slope = float(np.nanmin(dq_dc[:, leg]))
        if slope > 0:
            pairs = [0.5 * (_min_over_angles(geometry, c0 - dl, leg, equations, passive_leg, grid)
                            + _min_over_angles(geometry, c0 + dl, leg, equations, passive_leg, grid))
                     for dl in deltas]
            k = int(np.argmin(pairs))
            bound, at = float(pairs[k]), float(deltas[k])
        else:
            bound = at = float("nan")
        printed = float(printed_medians()[leg])
        rows.append({"leg": f"q{leg + 1}", "min dq/dc": slope, "bound [mm]": bound, "at δ [mm]": at,
                     "printed median [mm]": printed, "printed − bound [mm]": printed - bound,
                     "reachable": bool(not printed < bound)})
    return pd.DataFrame(rows)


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


def _table1_cells() -> list[tuple[str, str, float, float, str]]:
    # (row, statistic, value, precision, how it is read): every cell of Table 1, misprints read
    # as trajectory.printed_table_flags reads them; the precision is half a unit of the last
    # printed digit (of the column's other cells where a cell prints none, as "0" and "530").
    span = THETA_RANGE[1] - THETA_RANGE[0]
    cells = []
    for row in TABLE_ROWS:
        for stat in TABLE_COLUMNS:
            value, read = TABLE1[row][stat], "as printed"
            if row in ("theta", "psi") and stat == "variance":
                value, read = TABLE2[row]["variance"] * span**2, "Table 2's variance × range² (Table 1 prints 0)"
            elif row == "q2" and stat == "max":
                value, read = 664.9422, "read 664.9422 (printed 6649422)"
            elif row in ("q1", "q2") and stat == "variance":
                value, read = value * 1e3, f"read in thousands (printed {value})"
            elif row == "q3" and stat == "variance":
                value, read = 2686.7, "read 2686.7 (printed 26.86.7)"
            if row in ("theta", "psi") and stat == "variance":
                precision = 5e-5 * span**2
            elif stat == "variance":
                precision = 0.05
            elif (row, stat) == ("q3", "mean"):
                precision = 5e-4  # printed 562.321
            else:
                precision = 5e-5
            cells.append((row, stat, float(value), float(precision), read))
    return cells


#: Every cell of Table 1 as the reconstruction fits it: ``(row, statistic, value, precision,
#: reading)``; the precision is half a unit of the last printed digit.
TABLE1_CELLS = tuple(_table1_cells())


def table1_residuals(poses, geometry: TriceptGeometry, *, passive_leg: str = "fixed") -> "pd.DataFrame":
    """Every cell of Table 1 regenerated from ``poses`` and ``geometry``, minus the printed value
    (as :data:`TABLE1_CELLS` reads it), also in units of its printed precision.

    Returns
    -------
    DataFrame
        Columns ``row, statistic, printed, ours, residual, precision, in precisions, reading``.
    """
    import pandas as pd

    from .trajectory import statistics_table

    poses = check_poses(poses)
    geometry = check_geometry(geometry)
    q = inverse_kinematics(poses, geometry, passive_leg=passive_leg)
    table = statistics_table(np.hstack([poses, q]))
    rows = []
    for row, stat, value, precision, read in TABLE1_CELLS:
        ours = float(table.loc[row, stat])
        rows.append({"row": row, "statistic": stat, "printed": value, "ours": ours, "residual": ours - value,
                     "precision": precision, "in precisions": (ours - value) / precision, "reading": read})
    return pd.DataFrame(rows)


def median_bound_finding(bounds: dict) -> str:
    """What :func:`median_bound` says for each geometry: the sentence chosen by the numbers.

    Parameters
    ----------
    bounds : dict of str to DataFrame
        Per geometry label, its :func:`median_bound` table.
    """
    if not isinstance(bounds, dict) or not bounds:
        raise ValueError(f"bounds={bounds!r:.80} must be a non-empty dict of median_bound tables")
    ruled_out, open_ = [], []
    for label, t in bounds.items():
        if t["bound [mm]"].isna().any():
            open_.append(f"{label} (a leg does not grow with c everywhere: no bound)")
        elif t["reachable"].all():
            open_.append(f"{label} (bounds {t['bound [mm]'].min():.4f}–{t['bound [mm]'].max():.4f} mm, below the "
                         "printed medians)")
        else:
            gap = -t["printed − bound [mm]"].max()
            ruled_out.append(f"{label} (bounds {t['bound [mm]'].min():.4f}–{t['bound [mm]'].max():.4f} mm; the "
                             f"printed medians lie {gap:.2f}–{-t['printed − bound [mm]'].min():.2f} mm below)")
    text = []
    if ruled_out:
        text.append("With c's median at 530 mm, **no trajectory in the box** reaches Table 1's leg medians under "
                    + "; ".join(ruled_out) + ": for these geometries the printed c median and the printed q "
                    "medians contradict each other.")
    if open_:
        text.append("The bound does not rule them out under " + "; ".join(open_) + ".")
    return " ".join(text)
