"""How the networks' error depends on the robot's dimensions (chapter 7).

Geometries are interpolated from the reconstructed ``paper_fit`` (a 0.4 mm platform) to the
``machine_size`` preset: the platform side ``a`` geometrically (it spans almost three decades),
``b`` and ``d`` linearly in the same parameter. Each geometry gets the paper's data set
(trajectory of chapter 2) and both networks are retrained on it, on normalized and real data.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .data import make_dataset
from .experiments import make_split, run_mlp, run_rbf
from .geometry import TriceptGeometry
from .kinematics import inverse_kinematics
from .speed import ScaledModel, random_workspace_poses
from .trajectory import paper_trajectory
from .validation import check_count, check_geometry, check_int_sequence

__all__ = ["interpolated_geometries", "angle_dependence", "geometry_sweep", "geometry_findings"]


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


def geometry_sweep(n_points: int = 7, seeds=(0, 1, 2), n_box: int = 5000) -> pd.DataFrame:
    """Test MSE (median over ``seeds``) of both networks on both kinds of data, per geometry,
    and the largest error [mm] of the first seed's normalized-data networks over ``n_box``
    random poses of the workspace box."""
    n_points = check_count(n_points, "n_points", minimum=2, maximum=1000)
    seeds = check_int_sequence(seeds, "seeds", minimum=0, max_length=1000)
    n_box = check_count(n_box, "n_box")
    box = random_workspace_poses(n_box, 7)
    rows = []
    for g in interpolated_geometries(n_points):
        df = make_dataset(g)
        exact = inverse_kinematics(box, g)
        row = {"a [mm]": g.a, "b [mm]": g.b, "d [mm]": g.d, "angle effect [mm]": angle_dependence(g)}
        for normalized in (True, False):
            kind = "normalized" if normalized else "real"
            for net, run in (("MLP", run_mlp), ("RBF", run_rbf)):
                results = [run(df, normalized=normalized, seed=s) for s in seeds]
                row[f"{net} {kind}"] = float(np.median([r.test_mse for r in results]))
                if normalized:
                    split = make_split(df, normalized=True, seed=seeds[0])
                    pred = ScaledModel(results[0].model, split.x_scaler, split.y_scaler).predict(box)
                    row[f"{net} box max |error| [mm]"] = float(np.max(np.abs(pred - exact)))
        rows.append(row)
    return pd.DataFrame(rows)


def _change(orders: float) -> str:
    return f"{'grows' if orders > 0 else 'falls'} by {abs(orders):.1f} orders of magnitude"


def geometry_findings(sweep: pd.DataFrame) -> str:
    """Chapter 7's findings over :func:`geometry_sweep`, from its first (reconstructed) to its
    last (machine-size) row, each sentence chosen by the numbers it states."""
    from .book import as_printed, word_list
    from .paper import MLP, RBF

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
