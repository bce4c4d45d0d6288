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

__all__ = ["interpolated_geometries", "angle_dependence", "geometry_sweep"]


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
