"""Forward kinematics: the Newton solver against network surrogates trained on q → pose.

The Tricept's forward kinematics has no closed form. This module measures the Newton solver of
:func:`tricept_nb.robot.kinematics.forward_kinematics` (accuracy, iterations, time, assembly modes,
behaviour near singularities) and surrogates that learn q → (θ, ψ, c), alone and as Newton's
starting guess.
"""

from __future__ import annotations

import time

import numpy as np
import pandas as pd

from ..nets.mlp import LMRegressor
from ..nets.rbf import NewRBRegressor
from ..paper.printed import N_SAMPLES
from ..paper.trajectory import minmax_scaler
from ..paper.workspace import random_workspace_poses
from ..pipeline.threads import one_blas_thread
from ..robot.geometry import TriceptGeometry, check_geometry, check_preset
from ..robot.kinematics import check_poses, forward_kinematics, inverse_kinematics, jacobian
from ..validation import ParameterTypeError, check_count, check_seed

__all__ = ["pose_errors", "newton_summary", "singularity_bins", "Surrogate", "train_surrogates",
           "surrogate_table", "fk_study", "MACHINING_ACCURACY_MM", "fk_findings"]


def pose_errors(found: np.ndarray, truth: np.ndarray) -> np.ndarray:
    """Largest pose error per sample: max(|Δθ|, |Δψ|) [rad] and |Δc| [mm], shape (n, 2)."""
    found, truth = check_poses(found, "found"), check_poses(truth, "truth")
    if found.shape != truth.shape:
        raise ValueError(f"found has {len(found)} rows but truth has {len(truth)}")
    d = np.abs(found - truth)
    return np.column_stack([d[:, :2].max(axis=1), d[:, 2]])


def _timed(func):
    start = time.perf_counter()
    out = func()
    return time.perf_counter() - start, out


def newton_summary(geometry: TriceptGeometry, poses: np.ndarray, *, initial=None, n_single: int = 200) -> dict:
    """Newton from the default start (or ``initial``) on the leg lengths of ``poses``."""
    geometry = check_geometry(geometry)
    poses = check_poses(poses)
    n_single = check_count(n_single, "n_single")
    if initial is not None:
        initial = check_poses(initial, "initial")
        if len(initial) != len(poses):
            raise ValueError(f"initial has {len(initial)} rows but poses has {len(poses)}")
    q = inverse_kinematics(poses, geometry)
    with one_blas_thread():
        t_batch, res = _timed(lambda: forward_kinematics(q, geometry, initial=initial))
        single_init = None if initial is None else np.asarray(initial)[:n_single]
        t_single, _ = _timed(lambda: [
            forward_kinematics(q[i:i + 1], geometry,
                               initial=None if single_init is None else single_init[i])
            for i in range(min(n_single, len(q)))])
    err = pose_errors(res.poses, poses)
    same = (err[:, 0] < 1e-6) & (err[:, 1] < 1e-4)
    return {
        "converged": float(res.converged.mean()),
        "same pose": float(np.mean(same & res.converged)),
        "other assembly mode": float(np.mean(~same & res.converged)),
        "median iterations": float(np.median(res.n_iter)),
        "max iterations": int(res.n_iter.max()),
        "max angle error, same pose [rad]": float(err[same, 0].max()) if same.any() else np.nan,
        "max c error, same pose [mm]": float(err[same, 1].max()) if same.any() else np.nan,
        "batch [s]": t_batch, "n": len(q),
        "one pose [µs]": t_single / min(n_single, len(q)) * 1e6,
    }


def singularity_bins(geometry: TriceptGeometry, poses: np.ndarray, n_bins: int = 5) -> pd.DataFrame:
    """Newton's outcome against the conditioning |det J| at the true pose, in quantile bins."""
    geometry = check_geometry(geometry)
    poses = check_poses(poses)
    n_bins = check_count(n_bins, "n_bins", maximum=max(1, len(poses)))
    q = inverse_kinematics(poses, geometry)
    res = forward_kinematics(q, geometry)
    det = np.abs(np.linalg.det(jacobian(poses, geometry)))
    err = pose_errors(res.poses, poses)
    edges = np.quantile(det, np.linspace(0, 1, n_bins + 1))
    rows = []
    for lo, hi in zip(edges[:-1], edges[1:], strict=True):
        sel = (det >= lo) & (det <= hi)
        rows.append({
            "|det J| from": lo, "to": hi, "samples": int(sel.sum()),
            "converged": float(res.converged[sel].mean()),
            "other pose": float(np.mean(err[sel, 0] > 1e-6)),
            "median iterations": float(np.median(res.n_iter[sel])),
        })
    return pd.DataFrame(rows)


class Surrogate:
    """A network that maps leg lengths [mm] to poses, trained on [0, 1]-normalized data."""

    def __init__(self, name, model, q_scaler, pose_scaler):
        self.name, self.model, self.q_scaler, self.pose_scaler = name, model, q_scaler, pose_scaler

    def predict(self, q) -> np.ndarray:
        """Poses (n, 3) for leg lengths (n, 3)."""
        return self.pose_scaler.inverse_transform(self.model.predict(self.q_scaler.transform(q)))


def train_surrogates(geometry: TriceptGeometry, *, n_train: int = N_SAMPLES, seed: int = 0,
                     hidden: int = 20, neurons: int = 100) -> list[Surrogate]:
    """An LM MLP (``hidden`` neurons, 500 epochs) and a newrb RBF (``neurons``, spread 0.5)
    trained on q → pose over ``n_train`` random poses of the workspace box (not the
    trajectory: chapter 8 shows a trajectory does not cover the workspace)."""
    geometry = check_geometry(geometry)
    n_train = check_count(n_train, "n_train", minimum=10)
    seed = check_seed(seed)
    check_count(hidden, "hidden", maximum=10**4)
    check_count(neurons, "neurons", maximum=n_train)
    poses = random_workspace_poses(n_train, seed + 2000)
    q = inverse_kinematics(poses, geometry)
    sq, sp = minmax_scaler(q), minmax_scaler(poses)
    x, y = sq.transform(q), sp.transform(poses)
    mlp = LMRegressor(hidden_layer_size=hidden, max_epochs=500, random_state=seed).fit(x, y)
    rbf = NewRBRegressor(spread=0.5, max_neurons=neurons, solve_at=(neurons,)).fit(x, y)
    return [Surrogate(f"MLP 3-{hidden}-3 (LM)", mlp, sq, sp), Surrogate(f"RBF {neurons} neurons", rbf, sq, sp)]


def surrogate_table(geometry: TriceptGeometry, poses: np.ndarray, surrogates: list[Surrogate]) -> pd.DataFrame:
    """Each surrogate alone, and Newton started from it, against Newton's default start."""
    geometry = check_geometry(geometry)
    poses = check_poses(poses)
    if not isinstance(surrogates, (list, tuple)) or not all(isinstance(s, Surrogate) for s in surrogates):
        raise ParameterTypeError(f"surrogates={surrogates!r:.80} must be a list of Surrogate")
    q = inverse_kinematics(poses, geometry)
    rows = [{"method": "Newton, default start", **newton_summary(geometry, poses)}]
    for s in surrogates:
        t, guess = _timed(lambda s=s: s.predict(q))
        err = pose_errors(guess, poses)
        rows.append({"method": f"{s.name} alone", "converged": np.nan, "same pose": np.nan,
                     "max angle error, same pose [rad]": float(err[:, 0].max()),
                     "max c error, same pose [mm]": float(err[:, 1].max()),
                     "batch [s]": t, "n": len(q)})
        guess = np.column_stack([np.clip(guess[:, :2], -1.5, 1.5), np.maximum(guess[:, 2], 1.0)])
        summary = newton_summary(geometry, poses, initial=guess)
        summary["batch [s]"] += t
        rows.append({"method": f"Newton from {s.name}", **summary})
    return pd.DataFrame(rows)


def fk_study(geometry_preset: str, n_test: int = 2000, seed: int = 0) -> dict:
    """Everything chapter 9 shows for one preset: Newton, singularity bins, surrogates."""
    geometry = check_preset(geometry_preset)
    n_test = check_count(n_test, "n_test", minimum=5)
    seed = check_seed(seed)
    poses = random_workspace_poses(n_test, seed)
    return {
        "surrogates": surrogate_table(geometry, poses, train_surrogates(geometry, seed=seed)),
        "singularity": singularity_bins(geometry, poses),
    }


#: Machining accuracy [mm]: a pose answer that misses by more is no answer.
MACHINING_ACCURACY_MM = 0.01


def _newton(study: dict, method: str = "Newton, default start"):
    s = study["surrogates"]
    return s[s["method"] == method].iloc[0]


def _typical_det(study: dict) -> float:
    return float(np.median(study["singularity"][["|det J| from", "to"]].to_numpy()))


def fk_findings(studies: dict) -> str:
    """Chapter 9's findings over :func:`fk_study` per preset (``machine_size``,
    ``extremes_fit``, ``paper_fit``, whichever are given), each sentence chosen by the shares,
    iterations and errors it states, and the conclusion they allow."""
    lines = ["**Findings.**", ""]
    guess_helps = None
    if "machine_size" in studies:
        s = studies["machine_size"]
        n, table = _newton(s), s["surrogates"]
        alone = table[table["method"].str.endswith(" alone")]
        started = table[table["method"].str.startswith("Newton from")]
        angle, c = alone["max angle error, same pose [rad]"].max(), alone["max c error, same pose [mm]"].max()
        rounding = n["max angle error, same pose [rad]"] <= 1e-9 and n["max c error, same pose [mm]"] <= 1e-9
        guess_helps = started["median iterations"].min() < n["median iterations"]
        lines.append(
            f"- *Machine-size platform*: Newton converges on {100 * n['converged']:.0f} % of the samples in at most "
            f"{n['max iterations']:.0f} iterations (median {n['median iterations']:.0f})"
            + (", to rounding," if rounding else ",") + f" with {100 * n['other assembly mode']:.0f} % in another "
            f"assembly mode. The surrogates alone err by up to {angle:.1e} rad and {c:.2f} mm"
            + (" — useless as an answer at machining accuracy —" if c > MACHINING_ACCURACY_MM else "")
            + (f" but as a starting guess they take Newton's median from {n['median iterations']:.0f} to "
               f"{started['median iterations'].min():.0f} iterations." if guess_helps else
               f"; as a starting guess they do not lower Newton's median of {n['median iterations']:.0f} iterations."))
    if "extremes_fit" in studies:
        s = studies["extremes_fit"]
        n, table = _newton(s), s["surrogates"]
        alone = table[table["method"].str.endswith(" alone")]
        other = float(n["other assembly mode"])
        bins = s["singularity"]["other pose"].to_numpy()
        if other > 0:
            nearer = bins[0] > bins[-1]
            lines.append(
                f"- *The extremes-only fit*: a singularity crosses the workspace and {100 * other:.0f} % of the samples "
                "converge to another pose with identical leg lengths"
                + ("; the closer the true pose is to the singularity (small |det J|), the more often" if nearer else "")
                + ". A surrogate cannot fix this: where q → pose is two-valued it averages the branches (angle errors "
                f"up to {alone['max angle error, same pose [rad]'].max():.2f} rad). What decides the branch in "
                "practice is continuity — start from the previous pose (`initial=`), as a controller does.")
        else:
            lines.append(f"- *The extremes-only fit*: Newton converges on {100 * n['converged']:.0f} % of the samples, "
                         "none of them to another assembly mode.")
    if "paper_fit" in studies and "machine_size" in studies:
        ratio = _typical_det(studies["machine_size"]) / _typical_det(studies["paper_fit"])
        lines.append(
            f"- *The reconstructed paper geometry*: Newton converges on "
            f"{100 * _newton(studies['paper_fit'])['converged']:.0f} % of the samples, "
            + (f"but its typical |det J| is {ratio:.1e} times smaller than the machine-size platform's: a small error "
               "in a leg moves the tilt that much more." if ratio > 1 else
               f"and its typical |det J| is {1 / ratio:.2g} times the machine-size platform's.")
            + (" The machine the paper's numbers describe could not hold its orientation." if ratio > 100 else ""))
    if guess_helps is not None:
        lines += ["", "A surrogate earns its place only as Newton's starting guess on a well-conditioned machine; as a "
                  "replacement for the kinematics it is slower to build, less accurate and blind to assembly modes."
                  if guess_helps else "A surrogate does not earn its place here: as Newton's starting guess it saves "
                  "no iterations, and as a replacement for the kinematics it is less accurate and blind to assembly modes."]
    return "\n".join(lines)
