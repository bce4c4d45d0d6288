"""The speed claim where a controller would run it: compiled code (numba), chapter 13.

Chapter 6 times the closed form and the networks in Python, where the interpreter's overhead
per call dwarfs a few dozen flops. Here the same three computations are compiled with numba
(``@njit``, one thread, no fast-math: the same IEEE operations as numpy) and timed in one
process, for one pose and for a batch:

- the derived closed form (10)–(12), as :func:`tricept_nb.studies.speed.closed_form_single`;
- the paper's MLP with its scalings folded into the weights, as
  :func:`tricept_nb.nets.scaled.mlp_single` (the folded weights are taken from it, so the two stay
  one computation);
- the paper's RBF network, as :func:`tricept_nb.nets.scaled.rbf_single`.

Each compiled function is checked against the estimator's ``predict`` before it is timed.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from numba import njit

from ..nets.scaled import RBF_FOLDED, ScaledModel, free_variables, mlp_single, rbf_rounding_bound, rbf_single
from ..paper.workspace import random_workspace_poses
from ..pipeline.timing import best_time
from ..robot.geometry import TriceptGeometry, check_geometry, check_preset
from ..robot.kinematics import inverse_kinematics
from ..text import word_list
from ..validation import check_count, check_seed
from .speed import trained_pair

__all__ = ["compiled_closed_form", "compiled_mlp", "compiled_rbf", "compiled_speed_table", "compiled_speed_report",
           "compiled_beside_python", "compiled_verdict"]

_S3 = math.sqrt(3.0)


@njit(cache=True)
def _closed_form_one(theta, psi, c, a, b, d, out):
    ct, st, cp, sp = math.cos(theta), math.sin(theta), math.cos(psi), math.sin(psi)
    common = a * a / 3 + b * b / 3 + c * c + d * d + 2 * d * c * ct * cp
    out[0] = math.sqrt(common - (2 * a * b / 3) * ct - (2 * a / _S3) * c * st - (2 * b * d / _S3) * st * cp)
    sym = common - a * b * (ct / 6 + cp / 2) + (a / _S3) * c * st + (b * d / _S3) * st * cp
    anti = (a * b / (2 * _S3)) * sp * st + a * c * sp * ct + b * d * sp
    out[1] = math.sqrt(sym + anti)
    out[2] = math.sqrt(sym - anti)


@njit(cache=True)
def _closed_form_many(poses, a, b, d, out):
    for n in range(poses.shape[0]):
        _closed_form_one(poses[n, 0], poses[n, 1], poses[n, 2], a, b, d, out[n])


@njit(cache=True)
def _mlp_one(pose, w1, b1, w2, b2, hidden, out):
    for j in range(w1.shape[0]):
        z = b1[j]
        for i in range(3):
            z += w1[j, i] * pose[i]
        hidden[j] = math.tanh(z)
    for k in range(3):
        y = b2[k]
        for j in range(w1.shape[0]):
            y += w2[k, j] * hidden[j]
        out[k] = y


@njit(cache=True)
def _mlp_many(poses, w1, b1, w2, b2, out):
    hidden = np.empty(w1.shape[0])
    for n in range(poses.shape[0]):
        _mlp_one(poses[n], w1, b1, w2, b2, hidden, out[n])


@njit(cache=True)
def _rbf_one(pose, centres, weight, coef, bias, out):
    for k in range(3):
        out[k] = bias[k]
    for j in range(centres.shape[0]):
        r2 = 0.0
        for i in range(3):
            diff = centres[j, i] - pose[i]
            r2 += diff * diff * weight[i]
        act = math.exp(-r2)
        for k in range(3):
            out[k] += act * coef[j, k]


@njit(cache=True)
def _rbf_many(poses, centres, weight, coef, bias, out):
    for n in range(poses.shape[0]):
        _rbf_one(poses[n], centres, weight, coef, bias, out[n])


def _as_batch(poses) -> np.ndarray:
    from ..robot.kinematics import check_poses

    return np.ascontiguousarray(check_poses(poses), dtype=float)


@njit(cache=True)
def _closed_form_pose(pose, a, b, d, out):
    _closed_form_one(pose[0], pose[1], pose[2], a, b, d, out)


@njit(cache=True)
def _mlp_pose(pose, w1, b1, w2, b2, out):
    _mlp_one(pose, w1, b1, w2, b2, np.empty(w1.shape[0]), out)


def _kernels(kind: str, subject) -> tuple:
    """(one-pose kernel, batch kernel, their extra arguments) of a geometry or a network."""
    if kind == "closed form":
        g = check_geometry(subject, "geometry")
        return _closed_form_pose, _closed_form_many, (g.a, g.b, g.d)
    if kind == "MLP":
        return _mlp_pose, _mlp_many, free_variables(mlp_single(subject), ("w1", "b1", "w2", "b2"))
    return _rbf_one, _rbf_many, free_variables(rbf_single(subject), RBF_FOLDED)


def _batch_function(kind: str, subject):
    _, many, args = _kernels(kind, subject)

    def evaluate(poses):
        poses = _as_batch(poses)
        out = np.empty_like(poses)
        many(poses, *args, out)
        return out

    return evaluate


def compiled_closed_form(geometry: TriceptGeometry):
    """The closed form (10)–(12) compiled, as a function of poses.

    Parameters
    ----------
    geometry : TriceptGeometry

    Returns
    -------
    callable
        ``f(poses) -> q``: poses, shape (n, 3), θ, ψ [rad], c [mm] → leg lengths (n, 3) [mm].
    """
    return _batch_function("closed form", geometry)


def compiled_mlp(scaled: ScaledModel):
    """The paper's MLP (an :class:`~tricept_nb.nets.mlp.LMRegressor` in a ScaledModel) compiled:
    ``f(poses) -> q`` [mm], shapes (n, 3) → (n, 3)."""
    return _batch_function("MLP", scaled)


def compiled_rbf(scaled: ScaledModel):
    """The paper's RBF network (a :class:`~tricept_nb.nets.rbf.NewRBRegressor` in a ScaledModel)
    compiled: ``f(poses) -> q`` [mm], shapes (n, 3) → (n, 3)."""
    return _batch_function("RBF", scaled)


def compiled_speed_table(geometry: TriceptGeometry, mlp: ScaledModel, rbf: ScaledModel, *, n_batch: int = 10**6,
                         n_single: int = 2000, repeat: int = 3, seed: int = 0) -> pd.DataFrame:
    """Time per pose of the compiled closed form and networks, with their largest error [mm]
    over the same ``n_batch`` random poses of the box.

    Parameters
    ----------
    geometry : TriceptGeometry
    mlp, rbf : ScaledModel
        The trained networks (:func:`tricept_nb.studies.speed.trained_pair`).
    n_batch : int
        Poses of the batch, and of the error measurement.
    n_single : int
        Poses timed one call at a time.
    repeat : int
        Timing runs; the best is kept.
    seed : int
        The random poses.

    Returns
    -------
    DataFrame
        One row per method: ``one call [µs]`` (the one-pose kernel called from Python, as a
        Python controller would), ``in a compiled loop [ns/pose]`` (the batch kernel: what
        compiled controller code pays per pose), ``<n_batch> poses [s]``, the ratios to the
        compiled closed form, and ``max |error| [mm]`` against the exact leg lengths.
    """
    geometry = check_geometry(geometry)
    n_batch = check_count(n_batch, "n_batch")
    n_single = check_count(n_single, "n_single", maximum=n_batch)
    repeat = check_count(repeat, "repeat", maximum=1000)
    poses = np.ascontiguousarray(random_workspace_poses(n_batch, check_seed(seed)))
    exact = inverse_kinematics(poses, geometry)
    methods = {"closed form (10)-(12)": ("closed form", geometry, exact),
               "MLP 3-5-3": ("MLP", mlp, mlp.predict(poses[:100])),
               "RBF 20 neurons": ("RBF", rbf, rbf.predict(poses[:100]))}
    rows = []
    for name, (kind, subject, reference) in methods.items():
        one, many, args = _kernels(kind, subject)
        pred = np.empty_like(poses)
        out = np.empty(3)
        one(poses[0], *args, out)
        many(poses, *args, pred)  # compiles (or loads) both kernels before timing
        n_ref = len(reference[:100])
        # How far two summation orders of the same network may differ (speed.rbf_rounding_bound).
        atol = 1e-6 + (rbf_rounding_bound(args, poses[:n_ref]) if kind == "RBF" else 0.0)
        if not (np.allclose(out, pred[0], rtol=1e-12, atol=1e-9)
                and np.all(np.abs(pred[:n_ref] - reference[:100]) <= atol + 1e-9 * np.abs(reference[:100]))):
            raise RuntimeError(f"the compiled {name} disagrees with its Python form")
        t_batch, _ = best_time(lambda many=many, args=args, pred=pred: many(poses, *args, pred), repeat)
        t_single, _ = best_time(lambda one=one, args=args, out=out: [one(p, *args, out) for p in poses[:n_single]],
                                repeat)
        rows.append({"method": name, "one call [µs]": t_single / n_single * 1e6,
                     "in a compiled loop [ns/pose]": t_batch / n_batch * 1e9,
                     f"{n_batch:.0e} poses [s]": t_batch, "max |error| [mm]": float(np.max(np.abs(pred - exact)))})
    table = pd.DataFrame(rows)
    table.insert(2, "vs closed form (one)", table["one call [µs]"] / table["one call [µs]"].iloc[0])
    table.insert(4, "vs closed form (loop)",
                 table["in a compiled loop [ns/pose]"] / table["in a compiled loop [ns/pose]"].iloc[0])
    return table


def compiled_speed_report(geometry_preset: str, n_batch: int = 10**6, seed: int = 0) -> pd.DataFrame:
    """:func:`compiled_speed_table` for a preset, with the networks of
    :func:`tricept_nb.studies.speed.trained_pair` (chapter 6's)."""
    geometry = check_preset(geometry_preset)
    n_batch = check_count(n_batch, "n_batch")
    seed = check_seed(seed)
    mlp, rbf = trained_pair(geometry, seed)
    return compiled_speed_table(geometry, mlp, rbf, n_batch=n_batch, seed=seed)


_CLOSED = "closed form (10)-(12)"
#: What each network computes per pose, beside its ratio in the verdict.
_COST = {"MLP 3-5-3": ("MLP", "five `tanh`"), "RBF 20 neurons": ("RBF", "twenty `exp`")}


def compiled_beside_python(tables: dict, python: dict, n_batch: int) -> pd.DataFrame:
    """Per geometry and method, the compiled times of :func:`compiled_speed_report` beside the
    Python times of :func:`tricept_nb.studies.speed.speed_report`, per pose [µs], with the ratios to
    the closed form in the same setting."""
    n_batch = check_count(n_batch, "n_batch")
    rows = []
    for g, compiled in tables.items():
        c, p = compiled.set_index("method"), python[g].set_index("method")
        batch = [col for col in p.columns if col.endswith("poses [s]")][0]
        for m in c.index:
            rows.append({"geometry": g, "method": m,
                         "compiled, one call [µs]": c.loc[m, "one call [µs]"],
                         "compiled, in a loop [µs/pose]": c.loc[m, "in a compiled loop [ns/pose]"] / 1000,
                         "loop vs closed form": c.loc[m, "vs closed form (loop)"],
                         "Python, one pose [µs]": p.loc[m, "one pose [µs]"],
                         "numpy batch [µs/pose]": p.loc[m, batch] / n_batch * 1e6,
                         "batch vs closed form": p.loc[m, "vs closed form (batch)"]})
    return pd.DataFrame(rows)


def compiled_verdict(table: pd.DataFrame, errors: pd.DataFrame, *, reference: str = "machine_size") -> str:
    """Chapter 13's verdict, each sentence chosen by the times and errors it states.

    Parameters
    ----------
    table : DataFrame
        :func:`compiled_beside_python`.
    errors : DataFrame
        Largest error [mm] over the box, one row per method, one column per geometry.
    reference : str
        The geometry the verdict states first (the first of ``table`` where it has none).

    Returns
    -------
    str
        Markdown: whether the speed claim holds compiled (some network faster than the closed
        form in the compiled loop), the costs, whether one call is dominated by the call, and
        what the networks' accuracy buys.
    """
    geometries = list(dict.fromkeys(table["geometry"]))
    g0 = reference if reference in geometries else geometries[0]
    at = {g: table[table["geometry"] == g].set_index("method") for g in geometries}
    nets = [m for m in at[g0].index if m != _CLOSED]
    faster = sorted({m for g in geometries for m in nets if at[g].loc[m, "loop vs closed form"] < 1})
    where = "the machine-size platform" if g0 == "machine_size" else f"`{g0}`"
    closed = at[g0].loc[_CLOSED]
    speedup = closed["numpy batch [µs/pose]"] / closed["compiled, in a loop [µs/pose]"]
    text = [f"**Verdict: in compiled code the speed claim {'holds' if faster else 'does not hold'}.**"]
    text.append(f"Compiled, the closed form costs about {1000 * closed['compiled, in a loop [µs/pose]']:.0f} ns per "
                f"pose in a loop on {where} — " + (f"{speedup:.1f} times less than" if speedup > 1 else
                                                    f"{1 / speedup:.1f} times more than") + " vectorized numpy — and "
                + word_list([(f"the {_COST[m][0]} ({_COST[m][1]}) " if m in _COST else f"{m} ")
                             + f"{at[g0].loc[m, 'loop vs closed form']:.1f} times as much" for m in nets])
                + "".join(f" (on `{g}`: " + word_list([f"{at[g].loc[m, 'loop vs closed form']:.1f}" for m in nets]) + ")"
                          for g in geometries if g != g0) + ".")
    one = table["compiled, one call [µs]"]
    text.append(f"One pose per call from Python costs {one.min():.2f}–{one.max():.2f} µs "
                + ("whichever is computed: the call, not the arithmetic." if one.max() < 2 * one.min()
                   else "depending on what is computed: the arithmetic shows through the call."))
    exact = float(errors.loc[_CLOSED, g0]) <= 1e-9
    misses = "the networks miss by up to " + word_list(
        [f"{errors.loc[m, g0]:.3g} mm ({_COST.get(m, (m,))[0]})" for m in nets])
    closed_words = ("where the closed form is exact" if exact
                    else f"where the closed form errs by {errors.loc[_CLOSED, g0]:.1e} mm")
    if not faster:
        text.append(f"And the networks buy nothing for their cost: on {where} {misses}, {closed_words}.")
        text.append("Where a controller would use it, the closed form is both faster and right."
                    if exact else "Where a controller would use it, the closed form is the faster.")
    else:
        text.append(f"What {word_list(faster)} {'gains' if len(faster) == 1 else 'gain'} in time "
                    f"{'it pays' if len(faster) == 1 else 'they pay'} in accuracy: "
                    f"on {where} {misses}, {closed_words}.")
        text.append(f"Where a controller would use it, {word_list(faster)} "
                    f"{'is' if len(faster) == 1 else 'are'} faster than the closed form"
                    + (", which alone is right." if exact else "."))
    return " ".join(text)
