"""Where the Tricept is badly conditioned, and what that does to a surrogate's errors (chapter 11).

The inverse-kinematics Jacobian ``J = ∂q/∂(θ, ψ, c)`` mixes units: its tilt columns are in
mm/rad, its stroke column in mm/mm, so its condition number depends on how a radian is weighed
against a millimetre. Here a tilt is weighed by the displacement it causes at a distance ``L``
(:data:`CHARACTERISTIC_LENGTH`, the middle of the paper's c stroke): the homogeneous Jacobian

.. math::
    J_h = J \\,\\mathrm{diag}(1/L,\\ 1/L,\\ 1)

maps (L δθ, L δψ, δc) [mm] to δq [mm], and its condition number κ = σ_max/σ_min is unitless.
κ = 1 is an isotropic mechanism; κ → ∞ at a singularity, where det J = 0. A leg-length error
δq (a surrogate's, or a sensor's) moves the pose by ``J⁻¹ δq`` to first order: up to
``‖δq‖/σ_min`` in these units, which is where conditioning meets the networks of the paper.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy.stats import spearmanr

from .geometry import PRESETS, TriceptGeometry, check_passive_leg
from .kinematics import check_poses, inverse_kinematics, jacobian
from .paper import WORKSPACE
from .speed import random_workspace_poses, trained_pair
from .validation import (
    check_array,
    check_choice,
    check_count,
    check_dataframe,
    check_geometry,
    check_real,
    check_real_sequence,
    check_seed,
)

__all__ = ["CHARACTERISTIC_LENGTH", "homogeneous_jacobian", "condition_numbers", "condition_slices",
           "conditioning_summary", "surrogate_pose_errors", "error_bins", "error_correlations",
           "conditioning_study"]

#: L [mm]: a tilt δθ counts as the displacement L·δθ; the middle of the c stroke of Table 1,
#: the distance of the platform from the base.
CHARACTERISTIC_LENGTH = float(np.mean(WORKSPACE["c"]))


def _length(length) -> float:
    return check_real(length, "length", minimum=0.0, exclusive_minimum=True)


def homogeneous_jacobian(poses, geometry: TriceptGeometry, *, length: float = CHARACTERISTIC_LENGTH,
                         passive_leg: str = "fixed") -> np.ndarray:
    """The Jacobian of the inverse kinematics in one unit, mm per mm.

    .. math::
        J_h = \\frac{∂q}{∂(Lθ,\\ Lψ,\\ c)} = J\\,\\mathrm{diag}(1/L,\\ 1/L,\\ 1)

    Parameters
    ----------
    poses : array-like, shape (n_samples, 3)
        θ, ψ [rad], c [mm].
    geometry : TriceptGeometry
    length : float, default :data:`CHARACTERISTIC_LENGTH`
        L [mm], the lever at which a tilt is weighed.
    passive_leg : {"fixed", "rotating"}

    Returns
    -------
    ndarray, shape (n_samples, 3, 3)
        ``J_h[n, i, k]``, unitless.
    """
    length = _length(length)
    check_passive_leg(passive_leg)
    j = jacobian(poses, geometry, passive_leg=passive_leg)
    j[:, :, :2] /= length
    return j


def condition_numbers(poses, geometry: TriceptGeometry, *, length: float = CHARACTERISTIC_LENGTH,
                      passive_leg: str = "fixed") -> np.ndarray:
    """κ = σ_max/σ_min of :func:`homogeneous_jacobian` per pose.

    Returns
    -------
    ndarray, shape (n_samples,)
        Condition numbers ≥ 1; ``inf`` where J is exactly singular.
    """
    s = np.linalg.svd(homogeneous_jacobian(poses, geometry, length=length, passive_leg=passive_leg),
                      compute_uv=False)
    with np.errstate(divide="ignore"):
        return s[:, 0] / s[:, -1]


def condition_slices(geometry: TriceptGeometry, c_values=None, n_grid: int = 61, *,
                     length: float = CHARACTERISTIC_LENGTH) -> dict:
    """κ and det J over θ–ψ grids of the workspace box, one slice per stroke ``c``.

    Parameters
    ----------
    geometry : TriceptGeometry
    c_values : sequence of float, optional
        Strokes c [mm] of the slices; five evenly spaced over the box by default.
    n_grid : int, default 61
        Grid points per tilt axis.
    length : float
        L [mm] of :func:`homogeneous_jacobian`.

    Returns
    -------
    dict
        ``theta``, ``psi`` (n_grid,) [rad]; ``c`` (n_c,) [mm]; ``kappa`` and ``det``
        (n_c, n_grid, n_grid), indexed [c, θ, ψ]; det J in mm²/rad² (unscaled J); ``length``.
    """
    geometry = check_geometry(geometry)
    if c_values is None:
        c_values = np.linspace(*WORKSPACE["c"], 5)
    c_values = np.asarray(check_real_sequence(list(np.asarray(c_values, dtype=object).ravel())
                                              if isinstance(c_values, np.ndarray) else c_values,
                                              "c_values", minimum=0.0, exclusive_minimum=True), dtype=float)
    n_grid = check_count(n_grid, "n_grid", minimum=2, maximum=400)
    length = _length(length)
    theta = np.linspace(*WORKSPACE["theta"], n_grid)
    psi = np.linspace(*WORKSPACE["psi"], n_grid)
    grid = np.array(np.meshgrid(c_values, theta, psi, indexing="ij"))  # (3, n_c, n, n)
    poses = grid[[1, 2, 0]].reshape(3, -1).T
    shape = (len(c_values), n_grid, n_grid)
    j = jacobian(poses, geometry)
    return {"theta": theta, "psi": psi, "c": c_values, "length": length,
            "kappa": condition_numbers(poses, geometry, length=length).reshape(shape),
            "det": np.linalg.det(j).reshape(shape)}


def conditioning_summary(poses, geometries: dict, *, length: float = CHARACTERISTIC_LENGTH) -> pd.DataFrame:
    """Percentiles of κ over ``poses`` per geometry, and whether det J changes sign among them.

    Parameters
    ----------
    poses : array-like, shape (n_samples, 3)
    geometries : dict of str to TriceptGeometry
    length : float

    Returns
    -------
    DataFrame
        One row per geometry: ``κ min``, ``κ median``, ``κ 99 %``, ``κ max``, ``share κ > 100``,
        ``det J changes sign``.
    """
    poses = check_poses(poses)
    if not isinstance(geometries, dict) or not geometries:
        raise ValueError(f"geometries={geometries!r:.80} must be a non-empty dict of name to TriceptGeometry")
    rows = []
    for name, g in geometries.items():
        g = check_geometry(g, f"geometries[{name!r}]")
        kappa = condition_numbers(poses, g, length=length)
        det = np.linalg.det(jacobian(poses, g))
        rows.append({"geometry": name, "κ min": float(kappa.min()), "κ median": float(np.median(kappa)),
                     "κ 99 %": float(np.percentile(kappa, 99)), "κ max": float(kappa.max()),
                     "share κ > 100": float(np.mean(kappa > 100)),
                     "det J changes sign": bool(det.min() < 0 < det.max())})
    return pd.DataFrame(rows)


def surrogate_pose_errors(poses, geometry: TriceptGeometry, models: dict, *,
                          length: float = CHARACTERISTIC_LENGTH) -> pd.DataFrame:
    """Per pose: κ, each model's largest leg error, and the pose error that leg error causes.

    A controller that commands a surrogate's legs q̂ instead of the exact q reaches, to first
    order, the pose x + J⁻¹(q̂ − q). Its size in the units of :func:`homogeneous_jacobian`
    (tilts weighed at ``length``) is the ``pose`` column.

    Parameters
    ----------
    poses : array-like, shape (n_samples, 3)
    geometry : TriceptGeometry
    models : dict of str to estimator
        Each with ``predict(poses) -> q`` [mm], shape (n_samples, 3) (e.g.
        :class:`~tricept_nb.speed.ScaledModel`).
    length : float

    Returns
    -------
    DataFrame, shape (n_samples, 1 + 2 n_models)
        ``κ``, then per model ``<name> |δq| [mm]`` (largest leg error) and
        ``<name> pose error [mm]`` (Euclidean norm of (L δθ, L δψ, δc)).
    """
    geometry = check_geometry(geometry)
    poses = check_poses(poses)
    if not isinstance(models, dict) or not models or not all(hasattr(m, "predict") for m in models.values()):
        raise ValueError(f"models={models!r:.80} must be a non-empty dict of name to a model with predict")
    jh = homogeneous_jacobian(poses, geometry, length=length)
    exact = inverse_kinematics(poses, geometry)
    out = {"κ": condition_numbers(poses, geometry, length=length)}
    for name, model in models.items():
        dq = check_array(model.predict(poses), f"models[{name!r}].predict(poses)", ncols=3) - exact
        out[f"{name} |δq| [mm]"] = np.max(np.abs(dq), axis=1)
        out[f"{name} pose error [mm]"] = np.linalg.norm(np.linalg.solve(jh, dq[:, :, np.newaxis])[:, :, 0], axis=1)
    return pd.DataFrame(out)


def _error_columns(per_pose: pd.DataFrame) -> list[str]:
    per_pose = check_dataframe(per_pose, "per_pose", ("κ",))
    cols = [c for c in per_pose.columns if c.endswith("[mm]")]
    if not cols:
        raise ValueError("per_pose has no error column (a name ending in '[mm]')")
    return cols


def error_bins(per_pose: pd.DataFrame, n_bins: int = 5) -> pd.DataFrame:
    """Median and largest of every error column of :func:`surrogate_pose_errors` in quantile
    bins of κ.

    Returns
    -------
    DataFrame, shape (n_bins, 3 + 2 n_error_columns)
        ``κ from``, ``κ to``, ``poses``, then ``median <column>`` and ``max <column>``.
    """
    cols = _error_columns(per_pose)
    n_bins = check_count(n_bins, "n_bins", maximum=max(1, len(per_pose)))
    kappa = per_pose["κ"].to_numpy()
    edges = np.quantile(kappa, np.linspace(0, 1, n_bins + 1))
    which = np.clip(np.searchsorted(edges, kappa, side="right") - 1, 0, n_bins - 1)
    rows = []
    for k in range(n_bins):
        sel = per_pose[which == k]
        row = {"κ from": float(edges[k]), "κ to": float(edges[k + 1]), "poses": len(sel)}
        for c in cols:
            row[f"median {c}"] = float(sel[c].median()) if len(sel) else np.nan
            row[f"max {c}"] = float(sel[c].max()) if len(sel) else np.nan
        rows.append(row)
    return pd.DataFrame(rows)


def error_correlations(per_pose: pd.DataFrame) -> dict[str, float]:
    """Spearman's rank correlation of each error column with κ: +1 when the errors grow
    monotonically with κ, 0 when they ignore it."""
    cols = _error_columns(per_pose)
    kappa = per_pose["κ"].to_numpy()
    return {c: float(spearmanr(kappa, per_pose[c].to_numpy()).statistic) for c in cols}


def conditioning_study(geometry_preset: str, n_box: int = 20000, n_grid: int = 61, seed: int = 0) -> dict:
    """Everything chapter 11 shows for one preset.

    Returns
    -------
    dict
        ``slices`` (:func:`condition_slices`), ``per_pose`` (:func:`surrogate_pose_errors` of
        the paper's MLP and RBF, trained on normalized trajectory data with split ``seed``, over
        ``n_box`` random poses of the box), ``bins`` (:func:`error_bins`) and ``correlations``.
    """
    geometry = TriceptGeometry.preset(check_choice(geometry_preset, "geometry_preset", PRESETS))
    n_box = check_count(n_box, "n_box", minimum=10)
    seed = check_seed(seed)
    mlp, rbf = trained_pair(geometry, seed)
    poses = random_workspace_poses(n_box, seed + 11)
    per_pose = surrogate_pose_errors(poses, geometry, {"MLP": mlp, "RBF": rbf})
    return {"slices": condition_slices(geometry, n_grid=n_grid), "per_pose": per_pose,
            "bins": error_bins(per_pose), "correlations": error_correlations(per_pose)}
