"""What a surrogate would need: learning curves over the workspace box (chapter 12).

The paper's networks learn a trajectory and are scored on test rows of the same trajectory.
A controller needs the largest error anywhere in the workspace. Here each network is trained
on poses drawn uniformly from the box (chapter 8: a trajectory is not a training set) and
scored by its largest leg error [mm] over evaluation poses of the whole box — random poses
plus the 27 points of a 3×3×3 grid over it (corners, edge and face centres), where
extrapolation errors peak. The MLP (LM, :class:`~tricept_nb.nets.mlp.LMRegressor`) is swept over
hidden neurons and training samples; the RBF (newrb, :class:`~tricept_nb.nets.rbf.NewRBRegressor`)
over neurons — one greedy growth gives every smaller network on the way — and samples. Every
point is an independent task of :func:`tricept_nb.studies.sweeps.run_sweep`.
"""

from __future__ import annotations

import time

import numpy as np
import pandas as pd

from ..nets.mlp import LMRegressor
from ..nets.rbf import NewRBRegressor, radbas_design
from ..paper.printed import WORKSPACE
from ..paper.trajectory import minmax_scaler
from ..paper.workspace import random_workspace_poses
from ..robot.geometry import TriceptGeometry, check_preset
from ..robot.kinematics import inverse_kinematics
from ..text import word_list
from ..validation import check_count, check_dataframe, check_int_sequence, check_real, check_real_sequence, check_seed
from .sweeps import run_sweep

__all__ = ["THRESHOLDS_MM", "evaluation_poses", "box_training_set", "mlp_point", "rbf_curve",
           "learning_curves", "smallest_reaching", "reference_rows", "learning_verdict",
           "learning_speed_verdict", "reach_phrase", "RBF_MARGIN", "RBF_TREND"]

#: Machine-tool accuracies [mm] the chapter asks for: 10 µm and 1 µm.
THRESHOLDS_MM = (0.01, 0.001)

_COLUMNS = ("network", "size", "samples", "max |error| [mm]", "fit [s]", "predict [µs/pose]")


def evaluation_poses(n_random: int = 20000, seed: int = 0) -> np.ndarray:
    """``n_random`` uniform poses of the workspace box and the 27 points of a 3×3×3 grid.

    Returns
    -------
    ndarray, shape (n_random + 27, 3)
        θ, ψ [rad], c [mm].
    """
    n_random = check_count(n_random, "n_random")
    seed = check_seed(seed)
    axes = [np.linspace(*WORKSPACE[k], 3) for k in ("theta", "psi", "c")]
    grid = np.array(np.meshgrid(*axes, indexing="ij")).reshape(3, -1).T
    return np.vstack([random_workspace_poses(n_random, seed + 500), grid])


def box_training_set(geometry: TriceptGeometry, n_samples: int, seed: int = 0):
    """``n_samples`` uniform poses of the box, their exact legs, and [0, 1] scalers of both.

    Returns
    -------
    x : ndarray, shape (n_samples, 3)
        Poses, θ, ψ [rad], c [mm].
    y : ndarray, shape (n_samples, 3)
        Leg lengths q1..q3 [mm].
    x_scaler, y_scaler : MinMaxScaler
        Fitted on ``x`` and ``y``.
    """
    n_samples = check_count(n_samples, "n_samples", minimum=10)
    x = random_workspace_poses(n_samples, check_seed(seed) + 3000)
    y = inverse_kinematics(x, geometry)
    return x, y, minmax_scaler(x), minmax_scaler(y)


def _max_error(model, sx, sy, poses: np.ndarray, exact: np.ndarray) -> tuple[float, float]:
    start = time.perf_counter()
    pred = sy.inverse_transform(model.predict(sx.transform(poses)))
    per_pose = (time.perf_counter() - start) / len(poses) * 1e6
    return float(np.max(np.abs(pred - exact))), per_pose


def _rbf_predict_time(xs: np.ndarray, centres: np.ndarray, spread: float) -> float:
    # A k-neuron network's work: its radbas design matrix and the output layer's product.
    coef = np.ones((len(centres), 3))
    start = time.perf_counter()
    radbas_design(xs, centres, spread) @ coef
    return (time.perf_counter() - start) / len(xs) * 1e6


def mlp_point(geometry_preset: str, hidden: int, n_samples: int, seed: int = 0, epochs: int = 200,
              n_eval: int = 20000) -> dict:
    """One MLP of the learning curve: 3-``hidden``-3, LM for ``epochs`` on box data.

    Returns
    -------
    dict
        ``network``, ``size`` (hidden neurons), ``samples``, ``max |error| [mm]`` over
        :func:`evaluation_poses`, ``fit [s]`` and ``predict [µs/pose]`` (a batch of ``n_eval``).
    """
    geometry = check_preset(geometry_preset)
    hidden = check_count(hidden, "hidden", maximum=500)
    epochs = check_count(epochs, "epochs", maximum=10000)
    x, y, sx, sy = box_training_set(geometry, n_samples, seed)
    poses = evaluation_poses(n_eval, seed)
    model = LMRegressor(hidden_layer_size=hidden, max_epochs=epochs, random_state=seed)
    start = time.perf_counter()
    model.fit(sx.transform(x), sy.transform(y))
    fit_s = time.perf_counter() - start
    err, per_pose = _max_error(model, sx, sy, poses, inverse_kinematics(poses, geometry))
    return dict(zip(_COLUMNS, ("MLP", hidden, len(x), err, fit_s, per_pose), strict=True))


def rbf_curve(geometry_preset: str, n_samples: int, neurons=(10, 25, 50, 100, 200, 400), seed: int = 0,
              spread: float = 1.0, n_eval: int = 20000) -> list[dict]:
    """The RBF networks of one newrb growth to ``max(neurons)`` on box data, at each count.

    newrb is greedy, so the network after ``k`` neurons of a longer growth is the network a
    growth stopped at ``k`` returns; its fit time is taken as the share k/K of the growth's
    K neurons (each neuron costs about the same); its predict time is that of its radbas
    design matrix and output product on the evaluation poses. A growth that reaches its goal
    before a count ends the curve there.

    Returns
    -------
    list of dict
        One per count in ``neurons`` (below ``n_samples``), with the keys of :func:`mlp_point`.
    """
    geometry = check_preset(geometry_preset)
    neurons = check_int_sequence(neurons, "neurons", minimum=1, maximum=10000)
    spread = check_real(spread, "spread", minimum=0.0, exclusive_minimum=True)
    x, y, sx, sy = box_training_set(geometry, n_samples, seed)
    counts = sorted(k for k in set(neurons) if k <= len(x))
    if not counts:
        raise ValueError(f"neurons={neurons!r}: none is at most n_samples={len(x)}")
    poses = evaluation_poses(n_eval, seed)
    exact = inverse_kinematics(poses, geometry)
    model = NewRBRegressor(spread=spread, max_neurons=counts[-1], solve_at=counts)
    start = time.perf_counter()
    model.fit(sx.transform(x), sy.transform(y))
    fit_s = time.perf_counter() - start
    grown = len(model.loss_curve_)
    xs = sx.transform(poses)
    rows = []
    for k, pred in enumerate(model.staged_predict(xs), start=1):
        if k not in counts:
            continue
        err = float(np.max(np.abs(sy.inverse_transform(pred) - exact)))
        rows.append(dict(zip(_COLUMNS, ("RBF", k, len(x), err, fit_s * k / grown,
                                        _rbf_predict_time(xs, model.centres_[:k], spread)), strict=True)))
    return rows


def learning_curves(geometry_preset: str, hidden=(5, 10, 20), mlp_samples=(500, 2000),
                    neurons=(10, 25, 50, 100, 200, 400), rbf_samples=(250, 500), seed: int = 0, epochs: int = 200,
                    spread: float = 1.0, n_eval: int = 20000, n_jobs: int | None = 1,
                    backend: str | None = None) -> pd.DataFrame:
    """Every point of both learning curves on one preset, as tasks of :func:`~tricept_nb.studies.sweeps.run_sweep`.

    Parameters
    ----------
    geometry_preset : str
        One of :data:`~tricept_nb.robot.geometry.PRESETS`.
    hidden : sequence of int
        Hidden neurons of the MLPs.
    mlp_samples, rbf_samples : sequence of int
        Training poses drawn from the box.
    neurons : sequence of int
        RBF neuron counts (one growth per sample count).
    seed : int
        Training poses, MLP initial weights and validation split, evaluation poses.
    epochs : int
        LM epochs at most (``max_fail`` may stop earlier).
    spread : float
        newrb spread, on [0, 1]-normalized poses.
    n_eval : int
        Random evaluation poses (plus the 27 grid points).
    n_jobs : int or None
        Workers; errors are identical whatever the number, times are not.
    backend : str or None
        joblib backend of :func:`~tricept_nb.studies.sweeps.run_sweep` (``"dask"`` for a cluster).

    Returns
    -------
    DataFrame
        One row per network: ``network``, ``size``, ``samples``, ``max |error| [mm]``,
        ``fit [s]``, ``predict [µs/pose]``.
    """
    check_preset(geometry_preset)
    hidden = check_int_sequence(hidden, "hidden", minimum=1, maximum=500)
    mlp_samples = check_int_sequence(mlp_samples, "mlp_samples", minimum=10, maximum=10**6)
    rbf_samples = check_int_sequence(rbf_samples, "rbf_samples", minimum=10, maximum=10**5)
    common = dict(geometry_preset=geometry_preset, seed=check_seed(seed), n_eval=check_count(n_eval, "n_eval"))
    mlp_tasks = [dict(common, hidden=h, n_samples=n, epochs=epochs) for n in mlp_samples for h in hidden]
    rbf_tasks = [dict(common, n_samples=n, neurons=neurons, spread=spread) for n in rbf_samples]
    mlp_rows = run_sweep(mlp_point, mlp_tasks, n_jobs=n_jobs, backend=backend)
    rbf_rows = run_sweep(rbf_curve, rbf_tasks, n_jobs=n_jobs, backend=backend)
    return pd.DataFrame([*mlp_rows, *(r for rows in rbf_rows for r in rows)], columns=list(_COLUMNS))


def smallest_reaching(table: pd.DataFrame, thresholds=THRESHOLDS_MM) -> pd.DataFrame:
    """Per network kind and threshold, the smallest network of ``table`` whose largest error is
    at most the threshold (fewest neurons, then fewest samples), or a row saying none does.

    Returns
    -------
    DataFrame
        ``threshold [mm]``, the columns of :func:`learning_curves`, and ``reached`` (bool);
        where none is reached, the best network of that kind instead.
    """
    table = check_dataframe(table, "table", _COLUMNS)
    thresholds = check_real_sequence(thresholds, "thresholds", minimum=0.0, exclusive_minimum=True)
    rows = []
    for net in table["network"].unique():
        sub = table[table["network"] == net]
        for t in thresholds:
            hit = sub[sub["max |error| [mm]"] <= t].sort_values(["size", "samples"], kind="stable")
            best = hit.iloc[0] if len(hit) else sub.loc[sub["max |error| [mm]"].idxmin()]
            rows.append({"threshold [mm]": t, **best.to_dict(), "reached": bool(len(hit))})
    return pd.DataFrame(rows)


def reference_rows(geometry_preset: str, baselines: pd.DataFrame, seed: int = 0, n_eval: int = 20000,
                   repeat: int = 5) -> pd.DataFrame:
    """The closed form and the most accurate model of chapter 8 (trained on the box), in the
    columns of :func:`learning_curves`.

    Parameters
    ----------
    geometry_preset : str
    baselines : DataFrame
        :func:`tricept_nb.studies.baselines.compare_baselines` of the preset with ``training="box"``.
    seed, n_eval : int
        The evaluation poses of :func:`evaluation_poses`.
    repeat : int
        Timing runs of the closed form (the best is kept).

    Returns
    -------
    DataFrame, shape (2, 6)
        The closed form (its largest difference from :func:`~tricept_nb.inverse_kinematics`,
        its batch time per pose, no fit) and the baseline (its largest error over chapter 8's
        box, its fit time, its predict time per test row).
    """
    from ..paper.data import dividerand
    from ..paper.printed import N_SAMPLES
    from ..pipeline.timing import best_time
    from .speed import closed_form_batch

    geometry = check_preset(geometry_preset)
    baselines = check_dataframe(baselines, "baselines", ("model", "max |error| box [mm]", "fit [s]"))
    predict = [c for c in baselines.columns if c.startswith("predict ")]
    if len(predict) != 1:
        raise ValueError("baselines has no single 'predict <n> [s]' column (compare_baselines' table)")
    n_test = int(predict[0].split()[1])
    repeat = check_count(repeat, "repeat", maximum=1000)
    poses = evaluation_poses(n_eval, seed)
    t, q = best_time(lambda: closed_form_batch(poses, geometry.a, geometry.b, geometry.d), repeat)
    best = baselines.loc[baselines["max |error| box [mm]"].idxmin()]
    n_fit = int(np.sum(dividerand(N_SAMPLES, check_seed(seed)) != "test"))
    return pd.DataFrame([
        ("closed form (10)-(12)", 0, 0, float(np.max(np.abs(q - inverse_kinematics(poses, geometry)))), 0.0,
         t / len(poses) * 1e6),
        (f"{best['model']} (chapter 8)", np.nan, n_fit, float(best["max |error| box [mm]"]), float(best["fit [s]"]),
         float(best[predict[0]]) / n_test * 1e6),
    ], columns=list(_COLUMNS))


#: How the verdict names a preset: where it stands first in a sentence, and in a list.
_GEOMETRY_LONG = {"machine_size": "the machine-size platform",
                  "paper_fit": "the reconstructed `paper_fit`, whose legs barely depend on the tilts,"}
_GEOMETRY_SHORT = {"machine_size": "the machine-size platform"}
_NETWORK = {"MLP": ("the MLP", "hidden neurons"), "RBF": ("the RBF network", "neurons")}


def _short(geometry: str) -> str:
    return _GEOMETRY_SHORT.get(geometry, f"`{geometry}`")


def _micrometres(threshold: float) -> str:
    return f"{threshold * 1000:g} µm"


def _first_rise(sub: pd.DataFrame, along: str, within: str, factor: float = 1.0):
    """The first step along ``along`` (within each value of ``within``) where the error grows
    more than ``factor`` times, as ``(within value, from, to, error from, error to)``; None where
    it never does."""
    for key, group in sub.groupby(within, sort=True):
        group = group.sort_values(along, kind="stable")
        errors, steps = group["max |error| [mm]"].to_numpy(), group[along].to_numpy()
        for k in range(1, len(errors)):
            if errors[k] > factor * errors[k - 1]:
                return key, steps[k - 1], steps[k], errors[k - 1], errors[k]
    return None


#: newrb's results on the same data move by up to this factor with the machine's rounding: the
#: largest single move measured in this chapter's sweep was 4.85 (paper_fit, 200 neurons from 500
#: poses, 7.8 µm on an AVX-512 machine, 37.6 µm as an AVX2 one computes), the best network of a
#: sweep moved by up to 2.1. An RBF result is said to be on one side of a threshold only beyond
#: this factor; within it, the sentence says that rounding decides.
RBF_MARGIN = 5.0
#: Two newrb results can each move by RBF_MARGIN, so one is said to be larger than the other (a
#: rise with neurons, a gain from samples) only beyond its square.
RBF_TREND = RBF_MARGIN**2


def _rbf_side(error: float, threshold: float) -> str:
    # "yes", "no" or "line": where an RBF error lies from a threshold, beyond rounding's reach.
    if error <= threshold / RBF_MARGIN:
        return "yes"
    return "no" if error > threshold * RBF_MARGIN else "line"


def reach_phrase(table: pd.DataFrame, threshold: float) -> str:
    """What of a :func:`learning_curves` table reaches ``threshold`` [mm], for the report: the
    smallest MLP that does, the RBF only beyond :data:`RBF_MARGIN` (or "at the line" within it),
    else the best network of the sweep."""
    table = check_dataframe(table, "table", _COLUMNS[:4])
    threshold = check_real(threshold, "threshold", minimum=0.0, exclusive_minimum=True)
    parts = []
    mlp = table[(table["network"] == "MLP") & (table["max |error| [mm]"] <= threshold)]
    if len(mlp):
        r = mlp.sort_values(["size", "samples"], kind="stable").iloc[0]
        parts.append(f"MLP {int(r['size'])} on {int(r['samples'])} poses ({r['max |error| [mm]'] * 1000:.2g} µm)")
    rbf = table[table["network"] == "RBF"]
    if len(rbf):
        best = rbf.loc[rbf["max |error| [mm]"].idxmin()]
        side = _rbf_side(float(best["max |error| [mm]"]), threshold)
        if side == "yes":
            r = rbf[rbf["max |error| [mm]"] <= threshold / RBF_MARGIN].sort_values(["size", "samples"], kind="stable").iloc[0]
            parts.append(f"RBF {int(r['size'])} on {int(r['samples'])} poses ({r['max |error| [mm]'] * 1000:.2g} µm)")
        elif side == "line":
            parts.append(f"RBF at the line (its best {best['max |error| [mm]'] * 1000:.2g} µm, {int(best['size'])} on "
                         f"{int(best['samples'])} poses; within a factor {RBF_MARGIN:g}, rounding decides the side)")
    if parts:
        return ", ".join(parts)
    best = table.loc[table["max |error| [mm]"].idxmin()]
    return (f"none of the sizes tried (best {best['network']} {int(best['size'])}, "
            f"{best['max |error| [mm]'] * 1000:.2g} µm)")


def _reach_sentence(geometry: str, best: pd.DataFrame, threshold: float, table: pd.DataFrame) -> str:
    at = best[best["threshold [mm]"] == threshold]
    where = _GEOMETRY_LONG.get(geometry, f"`{geometry}`")
    clauses = []
    for r in at.to_dict("records"):
        name, unit = _NETWORK.get(r["network"], (r["network"], "units"))
        if r["network"] != "RBF":
            clauses.append((0, f"{name} reaches {_micrometres(threshold)} with {int(r['size'])} {unit} from "
                               f"{int(r['samples'])} poses") if r["reached"] else (2, f"{name} does not"))
            continue
        sub = table[table["network"] == "RBF"]
        e_best = sub.loc[sub["max |error| [mm]"].idxmin()]
        side = _rbf_side(float(e_best["max |error| [mm]"]), threshold)
        if side == "yes":
            hit = sub[sub["max |error| [mm]"] <= threshold / RBF_MARGIN].sort_values(["size", "samples"], kind="stable")
            h = hit.iloc[0]
            clauses.append((0, f"{name} reaches {_micrometres(threshold)}, with a margin beyond rounding's reach, "
                               f"with {int(h['size'])} {unit} from {int(h['samples'])} poses"))
        elif side == "no":
            clauses.append((2, f"{name} does not"))
        else:
            clauses.append((1, f"{name} comes to the {_micrometres(threshold)} line (its best, "
                               f"{e_best['max |error| [mm]']:.3g} mm with {int(e_best['size'])} {unit} from "
                               f"{int(e_best['samples'])} poses, is within a factor {RBF_MARGIN:g} of it, where the "
                               "machine's rounding decides which side newrb lands on: {ref}`chapter 4 <rbf-verdict>`)"))
    if all(rank == 2 for rank, _ in clauses):
        return f"On {where} nothing in the sweep reaches {_micrometres(threshold)}."
    return f"On {where} " + word_list([c for _, c in sorted(clauses, key=lambda c: c[0])]) + "."


def _mlp_sentence(sub: pd.DataFrame, epochs: int) -> str:
    best = sub.loc[sub["max |error| [mm]"].idxmin()]
    where = f"{int(best['size'])} hidden neurons and {int(best['samples'])} poses"
    if _first_rise(sub, "size", "samples") is None and _first_rise(sub, "samples", "size") is None:
        return f"The MLP improves steadily with hidden neurons and samples, to {best['max |error| [mm]']:.3g} mm with {where}."
    return (f"The best MLP misses by {best['max |error| [mm]']:.3g} mm ({where}), and more hidden neurons or "
            f"samples do not help steadily within {epochs} LM epochs: the training, not the size, limits it.")


def _rbf_sentence(sub: pd.DataFrame) -> str:
    # Only what rounding cannot turn round: a fall, a rise or a gain from samples beyond RBF_MARGIN.
    best = sub.loc[sub["max |error| [mm]"].idxmin()]
    first = sub.sort_values(["size", "samples"], kind="stable").iloc[0]
    e_best, e_first = float(best["max |error| [mm]"]), float(first["max |error| [mm]"])
    to = f"{e_best:.3g} mm at {int(best['size'])} ({int(best['samples'])} poses)"
    if e_best < e_first / RBF_TREND:
        text = f"The RBF network's largest error falls with its neurons, from {e_first:.3g} mm at {int(first['size'])} to {to}"
    else:
        text = (f"The RBF network's largest error does not fall beyond rounding with its neurons ({e_first:.3g} mm at "
                f"{int(first['size'])}, at best {to})")
    rise = _first_rise(sub, "size", "samples", factor=RBF_TREND)
    if rise is not None:
        n, lo, hi, e_lo, e_hi = rise
        text += (f", but not steadily: from {int(lo)} to {int(hi)} neurons ({int(n)} poses) its error rises from "
                 f"{e_lo:.3g} to {e_hi:.3g} mm")
    groups = list(sub.groupby("samples", sort=True))
    if len(groups) > 1:
        common = max(set.intersection(*(set(g["size"]) for _, g in groups)))
        errors = [float(g.loc[g["size"] == common, "max |error| [mm]"].iloc[0]) for _, g in groups]
        steps = list(zip(errors, errors[1:], strict=False))
        if all(b < a / RBF_TREND for a, b in steps):
            words = ", and more samples lower it"
        elif any(b > a * RBF_TREND for a, b in steps):
            words = "; more samples do not help steadily"
        else:
            words = f"; whether more samples lower it, rounding decides (less than a factor {RBF_TREND:g} apart)"
        text += words + (f" (with {int(common)} neurons: "
                         + word_list([f"{e:.3g} mm from {int(n)} poses" for e, (n, _) in zip(errors, groups, strict=True)])
                         + ")")
    return (text + f". (One newrb result moves by up to a factor of about {RBF_MARGIN:g} with the machine's rounding, "
            f"so two of them are read as a trend only beyond a factor {RBF_TREND:g}.)")


def _checked(curves: dict, references: dict, thresholds):
    if not curves or set(curves) != set(references):
        raise ValueError("curves and references must name the same, non-empty set of presets")
    coarse, fine = check_real_sequence(thresholds, "thresholds", minimum=0.0, exclusive_minimum=True)
    for g in curves:
        check_dataframe(curves[g], f"curves[{g!r}]", _COLUMNS)
        check_dataframe(references[g], f"references[{g!r}]", _COLUMNS)
    return {g: smallest_reaching(t, (coarse, fine)) for g, t in curves.items()}, coarse, fine


def learning_verdict(curves: dict, references: dict, epochs: int, thresholds=THRESHOLDS_MM) -> str:
    """Chapter 12's verdict on accuracy, every sentence chosen by the results it states.

    Parameters
    ----------
    curves : dict of str to DataFrame
        Per geometry preset, :func:`learning_curves`.
    references : dict of str to DataFrame
        Per preset, :func:`reference_rows`: the closed form, then chapter 8's best model.
    epochs : int
        The LM epochs the MLPs were trained for.
    thresholds : (float, float)
        The coarse and the fine accuracy [mm] (10 µm and 1 µm).

    Returns
    -------
    str
        Markdown: per preset, whether and with what each network reaches the coarse threshold,
        how the errors move with size and samples, chapter 8's best model beside them; then
        what reaches the fine threshold. No timing: :func:`learning_speed_verdict` has those.
    """
    bests, coarse, fine = _checked(curves, references, thresholds)
    epochs = check_count(epochs, "epochs")
    paragraphs, fine_hits = [], []
    for g, table in curves.items():
        best, base = bests[g], references[g].iloc[1]
        words = [_reach_sentence(g, best, coarse, table)]
        if (table["network"] == "MLP").any():
            words.append(_mlp_sentence(table[table["network"] == "MLP"], epochs))
        if (table["network"] == "RBF").any():
            words.append(_rbf_sentence(table[table["network"] == "RBF"]))
        name = base["network"].removesuffix(" (chapter 8)")
        words.append(f"Chapter 8's most accurate model trained on the box ({name}) misses by "
                     f"{base['max |error| [mm]']:.3g} mm, " + ("within" if base["max |error| [mm]"] <= coarse
                                                              else "more than") + f" {_micrometres(coarse)}.")
        paragraphs.append(" ".join(words))
        for r in best[(best["threshold [mm]"] == fine) & best["reached"]].to_dict("records"):
            if r["network"] == "RBF" and _rbf_side(float(r["max |error| [mm]"]), fine) != "yes":
                continue
            net, unit = _NETWORK.get(r["network"], (r["network"], "units"))
            fine_hits.append(f"{net} with {int(r['size'])} {unit} on {_short(g)}")
        if base["max |error| [mm]"] <= fine:
            fine_hits.append(f"chapter 8's {name} on {_short(g)}")
    paragraphs.append(f"Within {_micrometres(fine)}: {word_list(fine_hits)}, besides the closed form." if fine_hits
                      else f"Nothing but the closed form comes within {_micrometres(fine)}.")
    return "**Verdict.** " + "\n\n".join(paragraphs)


def learning_speed_verdict(curves: dict, references: dict, thresholds=THRESHOLDS_MM) -> str:
    """Chapter 12's closing sentences: the closed form's error, whether it is the fastest per
    pose among the networks :func:`smallest_reaching` picks and chapter 8's best model, and
    what that leaves a network.

    Parameters are those of :func:`learning_verdict` (no epochs). The times are the machine's:
    the sentences that compare them are chosen by them.
    """
    bests, coarse, _ = _checked(curves, references, thresholds)
    ratios, slower = [], []
    unreached = False
    for g, best in bests.items():
        refs = references[g]
        unreached |= not best.loc[best["threshold [mm]"] == coarse, "reached"].any()
        others = pd.concat([best.drop_duplicates(["network", "size", "samples"]), refs.iloc[[1]]])
        fastest = others.loc[others["predict [µs/pose]"].idxmin()]
        ratio = float(fastest["predict [µs/pose]"] / refs.iloc[0]["predict [µs/pose]"])
        (ratios if ratio > 1 else slower).append((g, ratio, fastest))
    worst = max(float(r.iloc[0]["max |error| [mm]"]) for r in references.values())
    text = "The closed form needs no training and " + (
        f"agrees with the general inverse kinematics to rounding ({worst:.1e} mm)" if worst <= 1e-9
        else f"differs from the general inverse kinematics by up to {worst:.1e} mm")
    if not slower:
        return (text + "; it is the fastest per pose on " + ("every geometry" if len(ratios) > 1 else _short(ratios[0][0]))
                + ", and the next fastest takes " + word_list([f"{r:.1f} times as long on {_short(g)}" for g, r, _ in ratios])
                + ". " + ("A network that a machine tool could use instead of the inverse kinematics would have to be "
                          "larger and trained longer than any here — and would still lose to ten lines of trigonometry."
                          if unreached else "Where a network of the sweep reaches machine-tool accuracy, it still "
                          "loses per pose to ten lines of trigonometry."))
    return (text + "; per pose it is not the fastest on " + word_list(
        [f"{_short(g)} ({f['network']} takes {r:.2f} times as long)" for g, r, f in slower])
        + ". Where a network is faster per pose than the closed form, it still has to be trained, and it errs "
          "where the closed form does not.")
