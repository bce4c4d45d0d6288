"""How the networks' error depends on the robot's dimensions (chapter 7).

Geometries are interpolated from the reconstructed ``paper_fit`` (a 0.4 mm platform) to the
``machine_size`` preset: the platform side ``a`` geometrically (it spans almost three decades),
``b`` and ``d`` linearly in the same parameter. Each geometry gets the paper's data set
(trajectory of chapter 2) and both networks are retrained on it, on normalized and real data.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..nets.scaled import ScaledModel
from ..paper.data import INPUT_COLUMNS, TARGET_COLUMNS, make_dataset
from ..paper.trajectory import paper_trajectory
from ..paper.workspace import random_workspace_poses
from ..robot.geometry import TriceptGeometry, check_geometry
from ..robot.kinematics import check_poses, inverse_kinematics
from ..validation import check_bool, check_choice, check_count, check_dataframe, check_int_sequence, check_seed
from .experiments import make_split, run_mlp, run_rbf
from .sweeps import run_sweep

__all__ = ["interpolated_geometries", "angle_dependence", "geometry_task", "geometry_sweep", "geometry_findings"]


def interpolated_geometries(n_points: int = 7) -> list[TriceptGeometry]:
    """``n_points`` geometries from ``paper_fit`` (first) to ``machine_size`` (last)."""
    n_points = check_count(n_points, "n_points", minimum=2, maximum=1000)
    g0, g1 = TriceptGeometry.paper_fit(), TriceptGeometry.machine_size()
    out = []
    for t in np.linspace(0.0, 1.0, n_points):
        out.append(TriceptGeometry(
            a=float(g0.a * (g1.a / g0.a) ** t), b=float(g0.b + t * (g1.b - g0.b)), d=float(g0.d + t * (g1.d - g0.d))))
    return out


def angle_dependence(geometry: TriceptGeometry) -> float:
    """Largest change of any leg along the trajectory when θ and ψ are set to zero [mm]:
    how much of the targets the angles explain."""
    geometry = check_geometry(geometry)
    x = paper_trajectory().poses
    level = x.copy()
    level[:, :2] = 0.0
    return float(np.max(np.abs(inverse_kinematics(x, geometry) - inverse_kinematics(level, geometry))))


def _change(orders: float) -> str:
    return f"{'grows' if orders > 0 else 'falls'} by {abs(orders):.1f} orders of magnitude"


def geometry_findings(sweep: pd.DataFrame) -> str:
    """Chapter 7's findings over :func:`geometry_sweep`, from its first (reconstructed) to its
    last (machine-size) row, each sentence chosen by the numbers it states."""
    from ..paper.printed import MLP, RBF
    from ..text import as_printed, word_list

    first, last = sweep.iloc[0], sweep.iloc[-1]

    def orders(col):
        return float(np.log10(last[col] / first[col]))

    grows = last["angle effect [mm]"] > first["angle effect [mm]"]
    mlp_real, rbf_real = orders("MLP real"), orders("RBF real")
    close = (sweep["MLP real"] <= 10 * MLP["mse_real"]).to_numpy()
    near = sweep["a [mm]"][close]
    # Only the smallest platforms: the rows within the factor are the first ones of the sweep.
    smallest = 0 < close.sum() < len(close) and not close[close.sum():].any()
    rbf_box = sweep["RBF box max |error| [mm]"]
    rbf_hits = int((sweep["RBF real"] <= RBF["mse_real"]).sum())
    text = [f"**Findings.** From the reconstructed to a machine-size platform the angle effect "
            f"{'grows' if grows else 'falls'} from {first['angle effect [mm]']:.2g} to {last['angle effect [mm]']:.3g} mm, "
            f"and the networks' real-data test MSE {_change(mlp_real)} for the MLP and "
            f"{'grows' if rbf_real > 0 else 'falls'} by {abs(rbf_real):.1f} for the RBF network."]
    if grows and mlp_real > 0 and rbf_real > 0:
        text.append("The bigger the platform, the more the legs depend on the tilt, and the harder the target.")
    text.append(f"The MLP's normalized MSE {_change(orders('MLP normalized'))}, and its worst error over the workspace "
                f"goes from {first['MLP box max |error| [mm]']:.2g} mm to {last['MLP box max |error| [mm]']:.3g} mm.")
    text.append(f"The RBF network on normalized data misses the workspace box by {rbf_box.min():.3g}–{rbf_box.max():.3g} mm "
                "over these geometries" + (": it interpolates the trajectory's star-shaped strokes and nothing between "
                                           "them." if rbf_box.min() > 1.0 else "."))
    text.append(f"An MLP real-data MSE within a factor of ten of the paper's ({as_printed(MLP['mse_real'])} mm²) arises "
                + (f"only for a ≤ {near.max():.2g} mm" if smallest
                   else "only for a = " + word_list([f"{a:.2g}" for a in near]) + " mm" if 0 < len(near) < len(sweep)
                   else "for every one of these platforms" if len(near) else "for none of these platforms")
                + "; the RBF network's real-data MSE "
                + (f"reaches the paper's {as_printed(RBF['mse_real'])} mm² on {rbf_hits} of them" if rbf_hits
                   else f"does not reach the paper's {as_printed(RBF['mse_real'])} mm² on any of them")
                + " with this trajectory.")
    if smallest:
        text.append("The paper's accuracy is a property of a robot whose legs barely depend on its orientation.")
    return " ".join(text)


def geometry_task(geometry: TriceptGeometry, network: str, normalized: bool, seed: int,
                  box: np.ndarray | None = None, df: pd.DataFrame | None = None) -> dict:
    """One cell of the geometry sweep: a network trained on one geometry's data set.

    Parameters
    ----------
    geometry : TriceptGeometry
    network : {"MLP", "RBF"}
    normalized : bool
        Train on [0, 1]-normalized data (``True``) or on real units.
    seed : int
        The dividerand split and, for the MLP, the initial weights.
    box : ndarray, shape (n_box, 3), optional
        Poses θ, ψ [rad], c [mm] over which to measure the largest error (normalized only).
    df : DataFrame, optional
        ``make_dataset(geometry)``, when the caller built it already (a sweep builds each
        geometry's data set once, not once per task).

    Returns
    -------
    dict
        ``test_mse`` in the network's units; ``box_max_mm``, the largest |error| [mm] over
        ``box`` (``None`` without a box).
    """
    geometry = check_geometry(geometry)
    network = check_choice(network, "network", ("MLP", "RBF"))
    normalized = check_bool(normalized, "normalized")
    seed = check_seed(seed)
    if box is not None:
        if not normalized:
            raise ValueError("box is measured on normalized-data networks only: normalized=False")
        box = check_poses(box, "box")
    df = make_dataset(geometry) if df is None else check_dataframe(df, "df", (*INPUT_COLUMNS, *TARGET_COLUMNS))
    result = (run_mlp if network == "MLP" else run_rbf)(df, normalized=normalized, seed=seed)
    out = {"test_mse": result.test_mse, "box_max_mm": None}
    if box is not None:
        split = make_split(df, normalized=True, seed=seed)
        pred = ScaledModel(result.model, split.x_scaler, split.y_scaler).predict(box)
        out["box_max_mm"] = float(np.max(np.abs(pred - inverse_kinematics(box, geometry))))
    return out


def geometry_sweep(n_points: int = 7, seeds=(0, 1, 2), n_box: int = 5000, *,
                   n_jobs: int | None = 1, backend: str | None = None) -> pd.DataFrame:
    """Test MSE (median over ``seeds``) of both networks on both kinds of data, per geometry
    of :func:`interpolated_geometries`, and the largest error [mm] of the first seed's
    normalized-data networks over ``n_box`` random poses of the workspace box (chapter 7).

    Each geometry, network, kind of data and seed is one :func:`geometry_task`, run through
    :func:`~tricept_nb.studies.sweeps.run_sweep`: serially in this process (``n_jobs=1``, the
    default), on the cores of one machine or on a cluster (``n_jobs``, ``backend`` as
    ``run_sweep``), value for value the same frame.

    Returns
    -------
    DataFrame, shape (n_points, 10)
    """
    n_points = check_count(n_points, "n_points", minimum=2, maximum=1000)
    seeds = check_int_sequence(seeds, "seeds", minimum=0, max_length=1000)
    n_box = check_count(n_box, "n_box")
    box = random_workspace_poses(n_box, 7)
    geometries = interpolated_geometries(n_points)
    keys, tasks = [], []
    for gi, g in enumerate(geometries):
        df = make_dataset(g)
        for normalized in (True, False):
            for net in ("MLP", "RBF"):
                for k, s in enumerate(seeds):
                    keys.append((gi, net, normalized, k))
                    tasks.append(dict(geometry=g, network=net, normalized=normalized, seed=s,
                                      box=box if normalized and k == 0 else None, df=df))
    cells = dict(zip(keys, run_sweep(geometry_task, tasks, n_jobs=n_jobs, backend=backend), strict=True))
    rows = []
    for gi, g in enumerate(geometries):
        row = {"a [mm]": g.a, "b [mm]": g.b, "d [mm]": g.d, "angle effect [mm]": angle_dependence(g)}
        for normalized in (True, False):
            kind = "normalized" if normalized else "real"
            for net in ("MLP", "RBF"):
                mses = [cells[(gi, net, normalized, k)]["test_mse"] for k in range(len(seeds))]
                row[f"{net} {kind}"] = float(np.median(mses))
                if normalized:
                    row[f"{net} box max |error| [mm]"] = cells[(gi, net, normalized, 0)]["box_max_mm"]
        rows.append(row)
    return pd.DataFrame(rows)
