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

from ..paper.printed import WORKSPACE
from ..paper.workspace import random_workspace_poses
from ..robot.geometry import PRESETS, TriceptGeometry, check_geometry, check_passive_leg, check_preset
from ..robot.kinematics import check_poses, inverse_kinematics, jacobian
from ..validation import check_array, check_count, check_dataframe, check_real, check_real_sequence, check_seed
from .speed import trained_pair

__all__ = ["CHARACTERISTIC_LENGTH", "homogeneous_jacobian", "condition_numbers", "condition_slices",
           "conditioning_summary", "surrogate_pose_errors", "error_bins", "error_correlations",
           "conditioning_study", "WELL_CONDITIONED", "ILL_CONDITIONED", "conditioning_finding",
           "conditioning_verdict"]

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
        :class:`~tricept_nb.nets.scaled.ScaledModel`).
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
    geometry = check_preset(geometry_preset)
    n_box = check_count(n_box, "n_box", minimum=10)
    # Checked before the networks are trained (condition_slices checks it again): a bad n_grid
    # is refused at once, not after a minute of training.
    n_grid = check_count(n_grid, "n_grid", minimum=2, maximum=400)
    seed = check_seed(seed)
    mlp, rbf = trained_pair(geometry, seed)
    poses = random_workspace_poses(n_box, seed + 11)
    per_pose = surrogate_pose_errors(poses, geometry, {"MLP": mlp, "RBF": rbf})
    return {"slices": condition_slices(geometry, n_grid=n_grid), "per_pose": per_pose,
            "bins": error_bins(per_pose), "correlations": error_correlations(per_pose)}


#: Where κ counts as well and as ill conditioned, in the verdicts of chapter 11.
WELL_CONDITIONED = 10.0
ILL_CONDITIONED = 100.0
_COUNT = {2: "Two", 3: "Three", 4: "Four", 5: "Five"}


def _name(geometry: str) -> str:
    return {"machine_size": "the **machine-size** platform", "paper_fit": "the **reconstructed `paper_fit`**",
            "extremes_fit": "the **extremes-only fit of chapter 2**"}.get(geometry, f"`{geometry}`")


def _kind(row) -> str:
    """``"singular"``, ``"well"``, ``"ill"`` or ``"mixed"``: one row of :func:`conditioning_summary`."""
    if row["det J changes sign"] in (True, "yes"):
        return "singular"
    if row["κ max"] < WELL_CONDITIONED:
        return "well"
    if row["κ min"] > ILL_CONDITIONED:
        return "ill"
    return "mixed"


def conditioning_finding(summary: pd.DataFrame, levels: dict, presets=PRESETS) -> str:
    """Chapter 11's reading of κ over the box, each clause chosen by the numbers it states.

    Parameters
    ----------
    summary : DataFrame
        :func:`conditioning_summary`, the presets first, then chapter 2's other machine-like
        reconstructions.
    levels : dict of str to float or None
        Per row of ``summary``, the stroke c [mm] of the level-platform singularity inside the
        workspace (``singularity_report(...)["c_level"]``), or None.
    presets : sequence of str
        The rows that are presets; the others are described together.
    """
    rows = {r["geometry"]: r for r in summary.to_dict("records")}
    mine = [g for g in rows if g in presets]
    others = [g for g in rows if g not in presets]
    kinds = {g: _kind(rows[g]) for g in rows}
    text = []
    if len(mine) > 1 and len({kinds[g] for g in mine}) == len(mine):
        text.append(f"{_COUNT.get(len(mine), len(mine))} different machines.")
    for g in mine:
        r, kind = rows[g], kinds[g]
        if kind == "well":
            text.append(f"{_name(g).capitalize()} is well conditioned everywhere (median $\\kappa$ = "
                        f"{r['κ median']:.2f}, at most {r['κ max']:.2f}).")
        elif kind == "ill":
            text.append(f"{_name(g).capitalize()} is uniformly ill-conditioned (median {r['κ median']:.0f}, at "
                        f"least {r['κ min']:.0f}) without being singular: its legs hardly feel a tilt, so leg lengths "
                        "determine the stroke but barely the angles.")
        elif kind == "singular":
            where = (f": for a level platform it lies at $a c + b d = 0$, c = {levels[g]:.1f} mm, and tilting bends "
                     "it across the slices" if levels.get(g) is not None else ", away from the level platform")
            text.append(f"{_name(g).capitalize()} is cut by a singular surface{where}, where $\\kappa$ reaches "
                        f"{r['κ max']:.3g}.")
        else:
            text.append(f"{_name(g).capitalize()} ranges from $\\kappa$ = {r['κ min']:.3g} to {r['κ max']:.3g} "
                        f"(median {r['κ median']:.3g}) without a singular surface in the box.")
    cut = [g for g in others if kinds[g] == "singular"]
    if cut:
        ref = [levels[g] for g in mine if kinds[g] == "singular" and levels.get(g) is not None]
        higher = ref and all(levels.get(g) is not None and levels[g] > max(ref) for g in cut)
        text.append(f"Chapter 2's other machine-like solution{'s are' if len(cut) > 1 else ' is'} cut the same way"
                    + (", higher in the stroke." if higher else "."))
    return " ".join(text)


def _correlation_words(rho: float) -> str:
    size = abs(rho)
    if size <= 0.1:
        return "uncorrelated with $\\kappa$"
    degree = "slightly " if size < 0.3 else ""
    return f"{degree}{'anti' if rho < 0 else ''}correlated with $\\kappa$"


def conditioning_verdict(summary: pd.DataFrame, correlations: pd.DataFrame, per_pose: dict,
                         network: str = "MLP") -> str:
    """Chapter 11's verdict: whether the leg errors and the pose errors of ``network`` follow
    the conditioning, per geometry, each clause chosen by the correlations and errors it states.

    Parameters
    ----------
    summary : DataFrame
        :func:`conditioning_summary` (its rows for the geometries of ``correlations``).
    correlations : DataFrame
        One row per geometry: ``geometry``, Spearman's ρ of each error with κ (the keys of
        :func:`error_correlations`) and ``κ with largest tilt``.
    per_pose : dict of str to DataFrame
        Per geometry, :func:`conditioning_study`'s ``per_pose`` (the errors in mm).
    network : str
        ``"MLP"`` or ``"RBF"``.
    """
    leg, pose = f"{network} |δq| [mm]", f"{network} pose error [mm]"
    kinds = {r["geometry"]: _kind(r) for r in summary.to_dict("records")}
    rows = correlations.set_index("geometry")
    order = sorted(rows.index, key=lambda g: ("singular", "well", "ill", "mixed").index(kinds[g]))
    untracked = any(rows.loc[g, leg] <= 0.1 for g in order)
    text = ["**Verdict.** The leg errors the paper reports "
            + ("do not track the conditioning by themselves:" if untracked
               else "grow with the conditioning on every geometry here:")]
    amplified = False
    for g in order:
        rho_leg, rho_pose = float(rows.loc[g, leg]), float(rows.loc[g, pose])
        max_leg, max_pose = float(per_pose[g][leg].max()), float(per_pose[g][pose].max())
        amplified |= max_pose > 10 * max_leg
        r = summary.set_index("geometry").loc[g]
        if kinds[g] == "singular":
            text.append(f"On {_name(g).replace('**', '')} the {network}'s leg error is {_correlation_words(rho_leg)} "
                        f"(ρ = {rho_leg:+.2f}), the pose error it causes {_correlation_words(rho_pose)} "
                        f"(ρ = {rho_pose:+.2f}), and that pose error reaches {max_pose:.3g} mm near the singular "
                        f"surface, from leg errors of at most {max_leg:.2g} mm"
                        + (": amplified without bound (to first order; so far from the pose, the linearization "
                           "only says that the platform goes somewhere else entirely)." if max_pose > 10 * max_leg
                           else "."))
        elif kinds[g] == "well":
            tilt = float(rows.loc[g, "κ with largest tilt"])
            words = (f"On {_name(g).replace('**', '')} the {network}'s leg error is {_correlation_words(rho_leg)} "
                     f"(ρ = {rho_leg:+.2f}) and its pose error {_correlation_words(rho_pose)} (ρ = {rho_pose:+.2f}), "
                     f"but there $\\kappa$ stays below {WELL_CONDITIONED:g}")
            if tilt > 0.3 and rho_leg > 0.1:
                words += (" and grows with the tilt, which is also where the trajectory the networks were trained "
                          "on is sparse ({doc}`chapter 8 <08_baselines>`): the correlation is the extrapolation's, "
                          "not the conditioning's.")
            else:
                words += ": the conditioning cannot amplify the leg error much."
            text.append(words)
        elif kinds[g] == "ill":
            legs = "sub-millimetre" if max_leg < 1 else f"up to {max_leg:.2g} mm"
            text.append(f"On {_name(g).replace('**', '')}, every pose is ill-conditioned ($\\kappa \\ge$ "
                        f"{r['κ min']:.0f}), so any leg error is magnified in the pose: its {network}, {legs} in the "
                        f"legs, misplaces the platform by up to {max_pose:.3g} mm in this measure.")
        else:
            text.append(f"On {_name(g).replace('**', '')} the {network}'s leg error is {_correlation_words(rho_leg)} "
                        f"(ρ = {rho_leg:+.2f}), its pose error {_correlation_words(rho_pose)} (ρ = {rho_pose:+.2f}), "
                        f"up to {max_pose:.3g} mm.")
    text[1] = text[1][0].lower() + text[1][1:]
    text.append("A surrogate's accuracy has to be stated where it is used — in the pose — and there the "
                "conditioning of the mechanism, not the network, sets the bound." if amplified else
                "A surrogate's accuracy has to be stated where it is used — in the pose.")
    return " ".join(text)
