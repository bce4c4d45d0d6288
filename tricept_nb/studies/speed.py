"""The paper's speed claim tested: closed-form inverse kinematics against the trained networks.

A controller needs one pose at a time; an offline planner many at once. Both are timed in the
same process, each method in its fastest fair form: the closed form in plain ``math`` for one
pose and vectorized numpy for many; the networks as their raw matrix products with the
[0, 1] scaling folded in, and through their scikit-learn ``predict``.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from ..nets.scaled import (
    RBF_FOLDED,
    ScaledModel,
    check_scaled,
    free_variables,
    mlp_single,
    rbf_rounding_bound,
    rbf_single,
)
from ..paper.workspace import random_workspace_poses
from ..pipeline.timing import best_time
from ..robot.geometry import TriceptGeometry, check_geometry, check_preset
from ..robot.kinematics import ANGLE_LIMIT, check_poses, inverse_kinematics
from ..validation import check_count, check_real, check_seed

__all__ = ["closed_form_single", "closed_form_batch", "trained_pair", "speed_report", "speed_table", "speed_verdict"]

_S3 = math.sqrt(3.0)


def closed_form_single(theta: float, psi: float, c: float, a: float, b: float, d: float):
    """Leg lengths of one pose from the derived Eqs. (10)–(12), in plain ``math`` [mm].

    The controller's implementation: no arrays, 3 square roots. This public form checks its
    arguments (finite reals, ``|θ|, |ψ| < π/2``, ``c, a, b > 0``); :func:`speed_table` times the
    same formula without the checks, as a controller would run it.
    """
    theta = check_real(theta, "theta", minimum=-ANGLE_LIMIT, maximum=ANGLE_LIMIT, exclusive_minimum=True,
                       exclusive_maximum=True)
    psi = check_real(psi, "psi", minimum=-ANGLE_LIMIT, maximum=ANGLE_LIMIT, exclusive_minimum=True,
                     exclusive_maximum=True)
    c = check_real(c, "c", minimum=0.0, exclusive_minimum=True)
    a, b, d = _dimensions(a, b, d)
    return _closed_form_single(theta, psi, c, a, b, d)


def _dimensions(a, b, d) -> tuple[float, float, float]:
    return (check_real(a, "a", minimum=0.0, exclusive_minimum=True),
            check_real(b, "b", minimum=0.0, exclusive_minimum=True), check_real(d, "d"))


def _closed_form_single(theta, psi, c, a, b, d):
    ct, st, cp, sp = math.cos(theta), math.sin(theta), math.cos(psi), math.sin(psi)
    common = a * a / 3 + b * b / 3 + c * c + d * d + 2 * c * d * ct * cp
    q1 = common - 2 * a * b * ct / 3 - 2 * a * c * st / _S3 - 2 * b * d * st * cp / _S3
    ab = -a * b * (ct / 6 + cp / 2)
    ab_s = a * b * sp * st / (2 * _S3)
    ac = a * c * st / _S3
    ac_s = a * c * sp * ct
    bd = b * d * st * cp / _S3
    bd_s = b * d * sp
    q2 = common + ab + ab_s + ac + ac_s + bd + bd_s
    q3 = common + ab - ab_s + ac - ac_s + bd - bd_s
    return math.sqrt(q1), math.sqrt(q2), math.sqrt(q3)


def closed_form_batch(poses: np.ndarray, a: float, b: float, d: float) -> np.ndarray:
    """The derived Eqs. (10)–(12) vectorized over poses (n, 3) → leg lengths (n, 3) [mm].

    Checks its arguments as :func:`tricept_nb.check_poses` does; :func:`speed_table` times the
    formula without the checks.
    """
    return _closed_form_batch(check_poses(poses), *_dimensions(a, b, d))


def _closed_form_batch(poses: np.ndarray, a: float, b: float, d: float) -> np.ndarray:
    theta, psi, c = poses[:, 0], poses[:, 1], poses[:, 2]
    ct, st, cp, sp = np.cos(theta), np.sin(theta), np.cos(psi), np.sin(psi)
    common = a * a / 3 + b * b / 3 + c * c + d * d + 2 * d * c * ct * cp
    out = np.empty_like(poses)
    out[:, 0] = common - (2 * a * b / 3) * ct - (2 * a / _S3) * c * st - (2 * b * d / _S3) * st * cp
    sym = common - a * b * (ct / 6 + cp / 2) + (a / _S3) * c * st + (b * d / _S3) * st * cp
    anti = (a * b / (2 * _S3)) * sp * st + a * c * sp * ct + b * d * sp
    out[:, 1] = sym + anti
    out[:, 2] = sym - anti
    return np.sqrt(out, out=out)


def speed_table(geometry: TriceptGeometry, mlp: ScaledModel, rbf: ScaledModel, *, n_batch: int = 10**6,
                n_single: int = 2000, repeat: int = 3, seed: int = 0) -> pd.DataFrame:
    """Time per pose (one at a time) and for ``n_batch`` poses at once, with the max error [mm]
    of each method over the same random poses of the workspace box.

    Returns
    -------
    DataFrame
        One row per method: ``one pose [µs]``, ``batch [s]``, both ratios to the closed form, and
        ``max |error| [mm]`` against the exact leg lengths.
    """
    geometry = check_geometry(geometry)
    from ..nets.mlp import LMRegressor
    from ..nets.rbf import NewRBRegressor

    check_scaled(mlp, "mlp", LMRegressor)
    check_scaled(rbf, "rbf", NewRBRegressor)
    n_batch = check_count(n_batch, "n_batch")
    n_single = check_count(n_single, "n_single", maximum=n_batch)
    repeat = check_count(repeat, "repeat", maximum=1000)
    poses = random_workspace_poses(n_batch, seed)
    exact = inverse_kinematics(poses, geometry)
    singles = poses[:n_single]
    g = (geometry.a, geometry.b, geometry.d)

    def per_pose(func) -> float:
        t, _ = best_time(lambda: [func(p) for p in singles], repeat)
        return t / n_single * 1e6

    mlp_fast, rbf_fast = mlp_single(mlp), rbf_single(rbf)
    rows = {
        "closed form (10)-(12)": (
            per_pose(lambda p: _closed_form_single(p[0], p[1], p[2], *g)),
            best_time(lambda: _closed_form_batch(poses, *g), repeat),
        ),
        "inverse_kinematics (checked, general)": (
            per_pose(lambda p: inverse_kinematics(p, geometry)),
            best_time(lambda: inverse_kinematics(poses, geometry), repeat),
        ),
        "MLP 3-5-3": (per_pose(mlp_fast), best_time(lambda: mlp.predict(poses), repeat)),
        "RBF 20 neurons": (per_pose(rbf_fast), best_time(lambda: rbf.predict(poses), repeat)),
    }
    p0 = singles[0]
    assert np.allclose(mlp_fast(p0), mlp.predict(p0[np.newaxis])[0], rtol=1e-9, atol=1e-9)
    assert np.all(np.abs(rbf_fast(p0) - rbf.predict(p0[np.newaxis])[0])
                  <= 1e-9 + 1e-9 * np.abs(rbf_fast(p0)) + rbf_rounding_bound(free_variables(rbf_fast, RBF_FOLDED), p0)[0])
    base_single, (base_batch, _) = rows["closed form (10)-(12)"]
    out = []
    for name, (single, (batch, pred)) in rows.items():
        out.append({
            "method": name, "one pose [µs]": single, "vs closed form (one)": single / base_single,
            f"{n_batch:.0e} poses [s]": batch, "vs closed form (batch)": batch / base_batch,
            "max |error| [mm]": float(np.max(np.abs(pred - exact))),
        })
    return pd.DataFrame(out)


def trained_pair(geometry: TriceptGeometry, seed: int = 0) -> tuple[ScaledModel, ScaledModel]:
    """The paper's MLP and RBF trained on normalized data (chapters 3–4, split ``seed``),
    wrapped to take poses and return mm."""
    from ..paper.data import make_dataset
    from .experiments import make_split, run_mlp, run_rbf

    geometry = check_geometry(geometry)
    seed = check_seed(seed)
    df = make_dataset(geometry)
    split = make_split(df, normalized=True, seed=seed)
    return (ScaledModel(run_mlp(df, normalized=True, seed=seed).model, split.x_scaler, split.y_scaler),
            ScaledModel(run_rbf(df, normalized=True, seed=seed).model, split.x_scaler, split.y_scaler))


def speed_report(geometry_preset: str, n_batch: int = 10**6, seed: int = 0) -> pd.DataFrame:
    """:func:`speed_table` for a preset, with the networks of :func:`trained_pair`."""
    geometry = check_preset(geometry_preset)
    n_batch = check_count(n_batch, "n_batch")
    seed = check_seed(seed)
    mlp, rbf = trained_pair(geometry, seed)
    # One-pose timings use the first 2000 poses of the batch, or all of a smaller one.
    return speed_table(geometry, mlp, rbf, n_batch=n_batch, n_single=min(2000, n_batch), seed=seed)


def speed_verdict(table: pd.DataFrame) -> str:
    """Chapter 6's verdict on the paper's speed claim, each sentence chosen by the times and
    errors of :func:`speed_report` it states.

    The claim holds if a network is faster than the closed form (10)–(12), one pose at a time
    or in a batch; the closed form is called exact where it errs by at most 1e-9 mm.
    """
    from ..paper.verdicts import claim_verdict
    from ..text import word_list

    closed_name, general_name = "closed form (10)-(12)", "inverse_kinematics (checked, general)"
    t = table.set_index("method")
    nets = [m for m in t.index if m not in (closed_name, general_name)]
    if closed_name not in t.index or not nets:
        raise ValueError("table must hold the closed form and at least one network (speed_report's rows)")
    faster_one = [m for m in nets if t.loc[m, "vs closed form (one)"] < 1]
    faster_batch = [m for m in nets if t.loc[m, "vs closed form (batch)"] < 1]
    holds = bool(faster_one or faster_batch)
    bare = t.drop(index=general_name, errors="ignore")["one pose [µs]"]
    exact = float(t.loc[closed_name, "max |error| [mm]"]) <= 1e-9
    text = [f"**Verdict: {claim_verdict(holds)}.** The speed claim {'holds' if holds else 'does not hold'}. "
            "The closed form (10)–(12), correctly derived, costs four trigonometric functions, three square roots "
            "and a few dozen multiplications; the 3-5-3 network costs five `tanh` and about fifty multiply–adds, "
            "and the RBF network twenty `exp` and a few multiply–adds for each of them."]
    one = (f"For one pose the closed form and the networks take {bare.min():.1f} – {bare.max():.1f} µs in Python "
           f"(the table), within a factor of {bare.max() / bare.min():.2f} of each other")
    one += (f", and {word_list(faster_one)} {'is' if len(faster_one) == 1 else 'are'} the faster" if faster_one
            else ", the closed form the fastest")
    one += (", and the closed form is exact while the networks err by the amounts in the second table — which "
            "over the whole workspace, away from the trajectory they were trained on, is far larger than on the "
            "test rows of chapters 3–5." if exact else
            f"; the closed form errs by {t.loc[closed_name, 'max |error| [mm]']:.2e} mm, the networks by the "
            "amounts in the second table.")
    text.append(one)
    text.append("For $10^6$ poses the vectorized closed form is " + (
        "faster than every network's `predict`" if not faster_batch else
        f"slower than the `predict` of {word_list(faster_batch)}") + " (the last column of the first table).")
    if general_name in t.index:
        slower = t.loc[general_name, "vs closed form (batch)"] > 1
        general_exact = float(t.loc[general_name, "max |error| [mm]"]) <= 1e-9
        text.append("The general `inverse_kinematics` (input checks, joint positions, norms) is "
                    + ("slower than" if slower else "as fast as or faster than") + " the bare formula"
                    + (" but still exact." if general_exact and slower else " and exact." if general_exact
                       else f", and differs from it by up to {t.loc[general_name, 'max |error| [mm]']:.2e} mm."))
    text.append("A network can only pay off where the kinematics has no closed form: the forward direction "
                "(chapter 9)." if not holds else "What a network gains in time it loses in accuracy, which the "
                "closed form does not.")
    return " ".join(text)
