"""The set of reconstructions, and the paper's network verdicts over it.

A *member* is a geometry (a, b, d) with the sample counts of the stroke family
(:func:`tricept_nb.paper.trajectory.stroke_trajectory`), fitted to Table 1 by
:func:`tricept_nb.studies.joint.fit_member` from several starts per geometry solution of the
extremes (:func:`fit_members`). Its cells are sorted into three kinds (:func:`member_cells`):

- *not fitted*: a cell :func:`~tricept_nb.paper.trajectory.printed_table_flags` flags as a misprint;
- *unreachable*: a leg median below that member's own
  :func:`~tricept_nb.paper.reconstruction.median_bound` — no trajectory in the box reaches it, so
  it is reported with its bound, not held against the member;
- *reachable*: every other fitted cell.

The *set* (:func:`reconstruction_set`) is the members whose reachable cells all lie within a
stated tolerance, in printed precisions (half a unit of the cell's last printed digit).

Every member's data set (:func:`member_dataset`) is then run through the paper's four experiments
(:func:`member_runs`: the MLP under both trainlm scalings, newrb in every variant of
:data:`~tricept_nb.studies.experiments.RBF_VARIANTS`, normalized and real data, per seed), each
run's MSE kept over the training, the test and all rows. The fits and the runs take a few
minutes, too long for a chapter, so they are computed once and committed as CSV files under
``data/`` (:func:`write_members`); regenerate them with::

    python -m tricept_nb.studies.members

The verdicts over the set (:func:`member_verdicts`, :func:`verdict_frequencies`) apply the report's
one band rule (:func:`~tricept_nb.paper.verdicts.judge`) to each member's runs and say how often
each verdict holds and whether it depends on the reconstruction.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from ..nets.mlp import LMRegressor
from ..nets.rbf import NewRBRegressor
from ..paper.data import INPUT_COLUMNS, TARGET_COLUMNS, make_dataset
from ..paper.printed import MLP, RBF
from ..paper.reconstruction import median_bound, printed_medians
from ..paper.trajectory import chapters_stroke_counts, minmax_scaler, stroke_trajectory
from ..paper.verdicts import BAND, band_side, judge, side_phrase
from ..pipeline.paths import ROOT
from ..robot.geometry import TriceptGeometry
from ..validation import (
    ParameterTypeError,
    check_bool,
    check_choice,
    check_count,
    check_dataframe,
    check_int_sequence,
    check_path,
    check_real,
)
from . import joint
from .experiments import FLAT_SHARE, RBF_VARIANTS, SECTION_4_4_CLAIMS, make_split
from .rounding import plateau_flags

__all__ = [
    "STARTS",
    "SEEDS",
    "TOLERANCE",
    "MEDIAN_TARGET_MM",
    "SCALINGS",
    "ROWS",
    "QUANTITIES",
    "MEMBERS_CSV",
    "RUNS_CSV",
    "CHAPTERS_MEMBER",
    "fit_members",
    "read_members",
    "check_members",
    "member_geometry",
    "member_dataset",
    "member_cells",
    "reconstruction_set",
    "judged_members",
    "unreachable_cells",
    "set_finding",
    "run_member",
    "rbf_on_all_rows",
    "member_runs",
    "write_members",
    "read_runs",
    "check_runs",
    "quantity_values",
    "member_verdicts",
    "verdict_frequencies",
    "verdict_sentences",
    "PLATEAU_CLAIM",
    "share_verdicts",
    "share_frequencies",
]

#: Starts per geometry solution of the extremes (start 0 at the chapters' counts).
STARTS = 3
#: The seeds of every member's runs: each draws dividerand's split and the MLP's weights.
SEEDS = (0, 1, 2, 3, 4)
#: The set's tolerance, in printed precisions, on every reachable cell. No member comes near
#: the printed precision (none comes within 1000 of it); this tolerance is stated, not fitted:
#: 20 000 precisions is 1 mm on a leg median or c's mean.
TOLERANCE = 20_000.0
#: How close a member must bring the leg medians to count as matching them (unless a bound rules
#: them out) [mm].
MEDIAN_TARGET_MM = 0.05
#: trainlm's two damping scalings (:class:`~tricept_nb.nets.mlp.LMRegressor`).
SCALINGS = ("mean", "sum")
#: The rows an MSE can be over, per network. ``"train"``: the 85 % the networks are given (the
#: project's training MSE); ``"test"``: the 15 % test rows; ``"all"``: every row, of the same fitted
#: model; ``"fit"``: the MSE the toolbox itself records — trainlm's on the rows it trains on (70 %,
#: the 85 % less its validation share) at the kept epoch, newrb's on every row, fitted to every row
#: (newrb takes the whole data, it divides nothing); ``"validation"`` (the MLP only): trainlm's
#: best validation MSE, the number MATLAB's ``plotperform`` puts in its title.
ROWS = {"MLP": ("train", "test", "all", "fit", "validation"), "RBF": ("train", "test", "all", "fit")}
#: The four MSEs the paper prints: (network, data, neurons or None, printed value).
QUANTITIES = {
    "MLP, normalized": ("MLP", "normalized", None, MLP["mse_normalized"]),
    "MLP, real": ("MLP", "real", None, MLP["mse_real"]),
    f"RBF, normalized, {RBF['max_neurons']} neurons": ("RBF", "normalized", RBF["max_neurons"], RBF["mse_normalized"]),
    f"RBF, real, {RBF['neurons_at_mse_real']} neurons": ("RBF", "real", RBF["neurons_at_mse_real"], RBF["mse_real"]),
}
#: Where :func:`write_members` writes the members and their runs (committed with the repository).
MEMBERS_CSV = ROOT / "data" / "members.csv"
RUNS_CSV = ROOT / "data" / "member_runs.csv"

_MEMBER_COLUMNS = ("member", "solution", "start", "a", "b", "d", "loss", "counts")
_RUN_COLUMNS = ("member", "network", "data", "option", "seed", "neurons", "train MSE", "test MSE", "all MSE",
                "fit MSE", "validation MSE")
_THRESHOLDS = sorted({c[2] for c in SECTION_4_4_CLAIMS})


def _share_column(threshold: float) -> str:
    return f"share < {threshold:g}"


#: The label of the chapters' own reconstruction among the members.
CHAPTERS_MEMBER = "chapters' data set"


def fit_members(*, starts: int = STARTS, candidates: int = 8, max_steps: int = 20, passive_leg: str = "fixed",
                chapters: bool = True, progress: bool = False) -> pd.DataFrame:
    """The members: :func:`~tricept_nb.studies.joint.joint_study` from every geometry solution,
    ``starts`` starts each, with each member's own median bound; and, with ``chapters``, the
    chapters' own reconstruction (the ``paper_fit`` geometry and
    :func:`~tricept_nb.paper.trajectory.chapters_stroke_counts`, not fitted: ``loss`` NaN) as
    :data:`CHAPTERS_MEMBER`.

    Returns
    -------
    DataFrame
        One row a member: ``member`` (its label, ``"<solution> #<start>"``), ``solution``,
        ``start``, ``a``, ``b``, ``d`` [mm], ``loss`` (the joint fit's objective), ``counts`` (the
        sample counts, space-separated) and ``bound q1`` … ``bound q3`` [mm] (NaN where no bound is
        proven).
    """
    starts = check_count(starts, "starts", maximum=100)
    chapters = check_bool(chapters, "chapters")
    progress = check_bool(progress, "progress")
    study = joint.joint_study(seeds=starts, candidates=candidates, max_steps=max_steps, passive_leg=passive_leg,
                              progress=progress)
    def row(member, solution, start, g, loss, counts):
        bound = median_bound(g, passive_leg=passive_leg).set_index("leg")["bound [mm]"]
        return {"member": member, "solution": solution, "start": int(start), "a": float(g.a), "b": float(g.b),
                "d": float(g.d), "loss": float(loss), "counts": " ".join(str(int(c)) for c in counts),
                **{f"bound {leg}": float(bound[leg]) for leg in ("q1", "q2", "q3")}}

    rows = [row(f"{r.solution} #{r.seed}", r.solution, r.seed, TriceptGeometry(r.a, r.b, r.d), r.loss, r.counts)
            for r in study["members"].itertuples(index=False)]
    if chapters:
        rows.append(row(CHAPTERS_MEMBER, "chapters", 0, TriceptGeometry.paper_fit(), float("nan"),
                        chapters_stroke_counts()))
    return pd.DataFrame(rows)


def read_members(path=None) -> pd.DataFrame:
    """The members as :func:`fit_members` returns them, from ``path`` (default :data:`MEMBERS_CSV`)."""
    path = MEMBERS_CSV if path is None else check_path(path)
    if not path.is_file():
        raise ValueError(f"path={str(path)!r} is not a file; write it with python -m tricept_nb.studies.members")
    members = pd.read_csv(path, dtype={"counts": str})
    return check_members(members)


def check_members(members) -> pd.DataFrame:
    """``members`` if it is a DataFrame of members (:func:`fit_members`), with unique labels."""
    members = check_dataframe(members, "members", (*_MEMBER_COLUMNS, "bound q1", "bound q2", "bound q3"))
    duplicated = members["member"][members["member"].duplicated()].tolist()
    if duplicated:
        raise ValueError(f"members holds the label {duplicated[0]!r} twice")
    return members


def _member_row(members: pd.DataFrame, member: str) -> pd.Series:
    if not isinstance(member, str):
        raise ParameterTypeError(f"member={member!r} must be a member's label (str)")
    hit = members[members["member"] == member]
    if hit.empty:
        raise ValueError(f"member={member!r} is not among the members {members['member'].tolist()}")
    return hit.iloc[0]


def _counts(text: str) -> np.ndarray:
    return np.array([int(c) for c in str(text).split()], dtype=int)


def member_geometry(members: pd.DataFrame, member: str) -> TriceptGeometry:
    """The geometry of ``member`` (a label of ``members``)."""
    row = _member_row(check_members(members), member)
    return TriceptGeometry(float(row["a"]), float(row["b"]), float(row["d"]))


def member_dataset(members: pd.DataFrame, member: str, *, passive_leg: str = "fixed") -> pd.DataFrame:
    """The data set of ``member``: its stroke trajectory and leg lengths
    (:func:`~tricept_nb.paper.data.make_dataset`)."""
    row = _member_row(check_members(members), member)
    poses = stroke_trajectory(_counts(row["counts"])).poses
    return make_dataset(member_geometry(members, member), poses=poses, passive_leg=passive_leg)


def member_cells(members: pd.DataFrame, *, passive_leg: str = "fixed") -> pd.DataFrame:
    """Every Table 1 cell of every member against the printed one, in printed precisions, with
    its kind: ``"reachable"``, ``"unreachable"`` (a leg median below the member's median bound:
    ``bound [mm]`` gives it) or ``"not fitted"`` (a flagged misprint).

    Returns
    -------
    DataFrame
        Columns ``member, row, statistic, printed, ours, residual, precision, in precisions,
        kind, bound [mm]``.
    """
    members = check_members(members)
    medians = dict(zip(("q1", "q2", "q3"), printed_medians(), strict=True))
    out = []
    for _, m in members.iterrows():
        g = TriceptGeometry(float(m["a"]), float(m["b"]), float(m["d"]))
        res = joint.member_residuals(_counts(m["counts"]), g, passive_leg=passive_leg)
        bound = np.full(len(res), np.nan)
        kind = np.where(res["fitted"], "reachable", "not fitted").astype(object)
        for i, (row, stat) in enumerate(zip(res["row"], res["statistic"], strict=True)):
            if stat == "median" and row in medians:
                bound[i] = float(m[f"bound {row}"])
                if res["fitted"].iloc[i] and np.isfinite(bound[i]) and medians[row] < bound[i]:
                    kind[i] = "unreachable"
        res = res.drop(columns=["fitted", "reading"]).assign(kind=kind, **{"bound [mm]": bound})
        res.insert(0, "member", m["member"])
        out.append(res)
    return pd.concat(out, ignore_index=True)


def reconstruction_set(cells: pd.DataFrame, tolerance: float = TOLERANCE) -> pd.DataFrame:
    """Per member: the worst |residual| over its reachable cells, in printed precisions and in
    the cell's units, the cell it is on, how many cells are reachable and unreachable, and
    whether the member is in the set (worst at most ``tolerance`` precisions).

    Parameters
    ----------
    cells : DataFrame
        As :func:`member_cells` returns.
    tolerance : float
        In printed precisions, > 0.
    """
    cells = check_dataframe(cells, "cells", ("member", "row", "statistic", "residual", "in precisions", "kind"))
    tolerance = check_real(tolerance, "tolerance", minimum=0.0, exclusive_minimum=True)
    rows = []
    for member, grp in cells.groupby("member", sort=False):
        reach = grp[grp["kind"] == "reachable"]
        if reach.empty:
            raise ValueError(f"member {member!r} has no reachable cell")
        k = reach["in precisions"].abs().to_numpy().argmax()
        worst = reach.iloc[k]
        rows.append({"member": member, "worst |z|": float(abs(worst["in precisions"])),
                     "worst cell": f"{worst['row']} {worst['statistic']}", "worst residual": float(worst["residual"]),
                     "reachable": len(reach), "unreachable": int(np.sum(grp["kind"] == "unreachable")),
                     "in set": bool(abs(worst["in precisions"]) <= tolerance)})
    return pd.DataFrame(rows)


def judged_members(summary: pd.DataFrame) -> list[str]:
    """The members the verdicts are taken over: those in the set (:func:`reconstruction_set`),
    or every member when the set is empty."""
    summary = check_dataframe(summary, "summary", ("member", "in set"))
    return summary.loc[summary["in set"], "member"].tolist() or summary["member"].tolist()


def unreachable_cells(cells: pd.DataFrame) -> pd.DataFrame:
    """The cells proven unreachable, one row each: member, cell, printed value, the member's
    median bound and by how much the printed value lies below it [mm]."""
    cells = check_dataframe(cells, "cells", ("member", "row", "statistic", "printed", "kind", "bound [mm]"))
    sub = cells[cells["kind"] == "unreachable"]
    return pd.DataFrame({"member": sub["member"], "cell": sub["row"] + " " + sub["statistic"],
                         "printed": sub["printed"], "bound [mm]": sub["bound [mm]"],
                         "below the bound [mm]": sub["bound [mm]"] - sub["printed"]}).reset_index(drop=True)


def set_finding(summary: pd.DataFrame, tolerance: float = TOLERANCE) -> str:
    """The set in words, chosen by the numbers: how many members fit within ``tolerance`` on
    their reachable cells, the best member's worst cell, and the cells proven unreachable.

    Parameters
    ----------
    summary : DataFrame
        As :func:`reconstruction_set` returns.
    """
    summary = check_dataframe(summary, "summary", ("member", "worst |z|", "worst cell", "in set", "unreachable"))
    tolerance = check_real(tolerance, "tolerance", minimum=0.0, exclusive_minimum=True)
    n_in = int(summary["in set"].sum())
    best = summary.loc[summary["worst |z|"].idxmin()]
    proven = summary[summary["unreachable"] > 0]
    text = (f"{n_in if n_in else 'No'} of {len(summary)} members bring every cell they can reach within "
            f"{tolerance:,.0f} printed precisions. The closest, {best['member']}, misses by {best['worst |z|']:,.0f} "
            f"precisions at worst ({best['worst cell']}).")
    if len(proven):
        text += (f" For {len(proven)} members ({', '.join(proven['member'])}) the leg medians are proven out of "
                 "reach by the median bound and are not held against them.")
    return text


def _mse(y_true: np.ndarray, y_pred: np.ndarray) -> float:
    return float(np.mean((y_true - y_pred) ** 2))


def run_member(df: pd.DataFrame, network: str, *, normalized: bool, seed: int, option: str) -> list[dict]:
    """One of the paper's experiments on ``df``: its MSE over the training, test and all rows,
    and the shares of test errors below Section 4.4's levels.

    Parameters
    ----------
    df : DataFrame
        A member's data set (:func:`member_dataset`).
    network : {"MLP", "RBF"}
    normalized : bool
    seed : int
        dividerand's split and the MLP's initial weights
        (:func:`~tricept_nb.studies.experiments.make_split`).
    option : str
        For the MLP a trainlm scaling of :data:`SCALINGS`, for the RBF a variant of
        :data:`~tricept_nb.studies.experiments.RBF_VARIANTS`.

    Returns
    -------
    list of dict
        One row of :func:`member_runs` (without ``member``): one for the MLP (``neurons`` 0), one per
        printed neuron count (14 and 20) for the RBF. The RBF's ``fit MSE`` is NaN here: it comes
        from newrb fitted to every row (:func:`rbf_on_all_rows`), which no seed changes.
    """
    network = check_choice(network, "network", ("MLP", "RBF"))
    option = check_choice(option, "option", SCALINGS if network == "MLP" else tuple(RBF_VARIANTS))
    split = make_split(df, normalized=normalized, seed=seed)
    y_all = np.vstack([split.y_train, split.y_test])
    data = "normalized" if normalized else "real"
    nan = float("nan")
    if network == "MLP":
        model = LMRegressor(hidden_layer_size=MLP["hidden_neurons"], max_epochs=MLP["epochs"], random_state=seed,
                            jacobian_scaling=option).fit(split.x_train, split.y_train)
        kept = model.best_epoch_
        # The toolbox's own record at the kept epoch: the training MSE and the validation MSE.
        fit_mse = float(model.loss_curve_[kept])
        validation_mse = float(model.validation_curve_[kept]) if len(model.validation_curve_) else nan
        staged = {0: (model.predict(split.x_train), model.predict(split.x_test))}
    else:
        spread = RBF["spread_normalized"] if normalized else RBF["spread_real"]
        counts = (RBF["neurons_at_mse_real"], RBF["max_neurons"])
        model = NewRBRegressor(spread=spread, max_neurons=RBF["max_neurons"], solve_at=counts, **RBF_VARIANTS[option])
        model.fit(split.x_train, split.y_train)
        train_path = list(model.staged_predict(split.x_train))
        test_path = list(model.staged_predict(split.x_test))
        staged = {n: (train_path[min(n, len(train_path)) - 1], test_path[min(n, len(test_path)) - 1]) for n in counts}
        fit_mse = validation_mse = nan  # the RBF's record is newrb on every row (rbf_on_all_rows)
    rows = []
    for neurons, (p_train, p_test) in staged.items():
        errors = np.abs(split.y_test - p_test)
        rows.append({"network": network, "data": data, "option": option, "seed": int(seed), "neurons": neurons,
                     "train MSE": _mse(split.y_train, p_train), "test MSE": _mse(split.y_test, p_test),
                     "all MSE": _mse(y_all, np.vstack([p_train, p_test])),
                     "fit MSE": fit_mse, "validation MSE": validation_mse,
                     **{_share_column(t): float(np.mean(errors < t)) for t in _THRESHOLDS}})
    return rows


def rbf_on_all_rows(df: pd.DataFrame, *, normalized: bool, option: str) -> dict[int, float]:
    """newrb fitted to every row of ``df``, in the data set's order (as ``newrb(P, T, …)`` takes
    the whole data): its training MSE at the printed neuron counts, ``{14: …, 20: …}``.

    Normalized data are mapped to [0, 1] over the whole data set, as
    :func:`~tricept_nb.studies.experiments.make_split` maps them.
    """
    df = check_dataframe(df, "df", (*INPUT_COLUMNS, *TARGET_COLUMNS))
    normalized = check_bool(normalized, "normalized")
    option = check_choice(option, "option", tuple(RBF_VARIANTS))
    x = df[list(INPUT_COLUMNS)].to_numpy()
    y = df[list(TARGET_COLUMNS)].to_numpy()
    if normalized:
        x, y = minmax_scaler(x).transform(x), minmax_scaler(y).transform(y)
    spread = RBF["spread_normalized"] if normalized else RBF["spread_real"]
    counts = (RBF["neurons_at_mse_real"], RBF["max_neurons"])
    model = NewRBRegressor(spread=spread, max_neurons=RBF["max_neurons"], solve_at=counts,
                           **RBF_VARIANTS[option]).fit(x, y)
    curve = model.loss_curve_
    return {n: float(curve[min(n, len(curve)) - 1]) for n in counts}


def member_runs(members: pd.DataFrame, seeds=SEEDS, *, progress: bool = False) -> pd.DataFrame:
    """:func:`run_member` for every member, network, option, kind of data and seed.

    Returns
    -------
    DataFrame
        One row a run (and, for the RBF, a printed neuron count): ``member, network, data,
        option, seed, neurons`` (0 for the MLP), the MSE over each set of rows of :data:`ROWS`
        (``train MSE`` … ``validation MSE``, normalized² or mm²; NaN where a network has no such
        rows) and ``share < t`` of the test errors for each level t of Section 4.4.
    """
    from threadpoolctl import threadpool_limits

    members = check_members(members)
    seeds = check_int_sequence(seeds, "seeds", minimum=0)
    progress = check_bool(progress, "progress")
    jobs = [(m, net, option, normalized, seed) for m in members["member"]
            for net, options in (("MLP", SCALINGS), ("RBF", tuple(RBF_VARIANTS))) for option in options
            for normalized in (True, False) for seed in seeds]
    iterator = jobs
    if progress:
        from tqdm.auto import tqdm

        iterator = tqdm(jobs, desc="member runs", leave=False)
    data_sets: dict = {}
    on_all: dict = {}
    rows = []
    with threadpool_limits(1):
        for m, net, option, normalized, seed in iterator:
            if m not in data_sets:
                data_sets[m] = member_dataset(members, m)
            if net == "RBF" and (m, option, normalized) not in on_all:
                on_all[m, option, normalized] = rbf_on_all_rows(data_sets[m], normalized=normalized, option=option)
            for r in run_member(data_sets[m], net, normalized=normalized, seed=seed, option=option):
                if net == "RBF":
                    r["fit MSE"] = on_all[m, option, normalized][r["neurons"]]
                rows.append({"member": m, **r})
    return pd.DataFrame(rows)


def write_members(members_path=None, runs_path=None, *, starts: int = STARTS, seeds=SEEDS,
                  refit: bool = True, progress: bool = True) -> tuple[Path, Path]:
    """Fit the members and run the experiments on each; write both as CSV (full precision).

    The command that regenerates the committed files: ``python -m tricept_nb.studies.members``
    (``--runs-only`` keeps the members of ``members_path`` and reruns only the networks:
    ``refit=False``).
    """
    members_path = MEMBERS_CSV if members_path is None else check_path(members_path, "members_path")
    runs_path = RUNS_CSV if runs_path is None else check_path(runs_path, "runs_path")
    refit = check_bool(refit, "refit")
    members = fit_members(starts=starts, progress=progress) if refit else read_members(members_path)
    runs = member_runs(members, seeds, progress=progress)
    for path, frame in ((members_path, members), (runs_path, runs)):
        path.parent.mkdir(parents=True, exist_ok=True)
        frame.to_csv(path, index=False, float_format="%.17g")
    return members_path, runs_path


def read_runs(path=None) -> pd.DataFrame:
    """The runs as :func:`member_runs` returns them, from ``path`` (default ``RUNS_CSV``)."""
    path = RUNS_CSV if path is None else check_path(path)
    if not path.is_file():
        raise ValueError(f"path={str(path)!r} is not a file; write it with python -m tricept_nb.studies.members")
    return check_runs(pd.read_csv(path))


def check_runs(runs) -> pd.DataFrame:
    """``runs`` if it is a DataFrame of runs (:func:`member_runs`)."""
    return check_dataframe(runs, "runs", _RUN_COLUMNS, max_rows=10**7)


def _check_rows(rows, network: str = "RBF") -> str:
    return check_choice(rows, "rows", ROWS[network])


def quantity_values(runs: pd.DataFrame, member: str, quantity: str, *, rows: str = "train") -> np.ndarray:
    """The runs of ``member`` that one printed MSE (``quantity``, a key of :data:`QUANTITIES`) is
    held against: the MLP over both trainlm scalings × seeds, the RBF as the toolbox runs it
    over seeds, its MSE over ``rows``."""
    runs = check_runs(runs)
    if not isinstance(member, str):
        raise ParameterTypeError(f"member={member!r} must be a member's label (str)")
    quantity = check_choice(quantity, "quantity", tuple(QUANTITIES))
    net, data, neurons, _ = QUANTITIES[quantity]
    rows = _check_rows(rows, net)
    sub = runs[(runs["member"] == member) & (runs["network"] == net) & (runs["data"] == data)]
    sub = sub[sub["neurons"] == neurons] if net == "RBF" else sub
    sub = sub[sub["option"] == "toolbox"] if net == "RBF" else sub
    if rows == "fit" and net == "RBF":
        sub = sub.drop_duplicates("option")  # newrb on every row: one fit, whatever the seed
    if sub.empty:
        raise ValueError(f"member={member!r} has no runs of {quantity!r}")
    return sub.sort_values(["option", "seed"])[f"{rows} MSE"].to_numpy(dtype=float)


def member_verdicts(runs: pd.DataFrame, members, *, rows: str = "train") -> pd.DataFrame:
    """Per member and printed MSE: the band of its runs (:func:`quantity_values`), the side the
    paper's value lies on and the verdict of the report's rule
    (:func:`~tricept_nb.paper.verdicts.judge`).

    Parameters
    ----------
    runs : DataFrame
        As :func:`member_runs` returns.
    members : sequence of str
        The members' labels (the set).
    rows : {"train", "test", "all"}
        The rows of the MSE (the report holds the training MSE against the paper's).
    """
    runs = check_runs(runs)
    members = _check_labels(members)
    rows = _check_rows(rows)
    out = []
    for member in members:
        for quantity, (_, _, _, printed) in QUANTITIES.items():
            values = quantity_values(runs, member, quantity, rows=rows)
            lo, hi = (float(q) for q in np.quantile(values, BAND))
            out.append({"member": member, "quantity": quantity, "paper": printed, "median": float(np.median(values)),
                        "5 %": lo, "95 %": hi, "runs": len(values), "runs above paper": int(np.sum(values > printed)),
                        "paper lies": side_phrase(band_side(printed, values)),
                        "verdict": judge({"kind": "band", "printed": printed, "runs": values})})
    return pd.DataFrame(out)


def _check_labels(members) -> list[str]:
    if isinstance(members, str) or not hasattr(members, "__iter__"):
        raise ParameterTypeError(f"members={members!r:.80} must be a sequence of member labels")
    members = list(members)
    if not members or not all(isinstance(m, str) for m in members):
        raise ValueError(f"members={members!r:.80} must be a non-empty sequence of member labels (str)")
    return members


def verdict_frequencies(verdicts: pd.DataFrame) -> pd.DataFrame:
    """How often each verdict holds over the members: per printed MSE, the members on each side
    of their band, per verdict word, the runs above the paper's value over members × seeds, and
    whether the verdict depends on the reconstruction (differs between members)."""
    verdicts = check_dataframe(verdicts, "verdicts", ("member", "quantity", "paper lies", "verdict", "runs",
                                                      "runs above paper"))
    out = []
    for quantity, grp in verdicts.groupby("quantity", sort=False):
        sides = grp["paper lies"].value_counts()
        words = grp["verdict"].value_counts()
        out.append({"quantity": quantity, "members": len(grp),
                    **{f"paper {s}": int(sides.get(s, 0)) for s in ("below", "inside or at the edge of", "above")},
                    "verdicts": "; ".join(f"{w} in {n}" for w, n in words.items()),
                    "runs above paper": int(grp["runs above paper"].sum()), "runs": int(grp["runs"].sum()),
                    "depends on the reconstruction": bool(grp["verdict"].nunique() > 1)})
    return pd.DataFrame(out)


def verdict_sentences(frequencies: pd.DataFrame) -> list[str]:
    """One sentence per printed MSE from :func:`verdict_frequencies`: where the paper's value
    lies, in how many of the members, and whether that depends on the reconstruction."""
    frequencies = check_dataframe(frequencies, "frequencies", ("quantity", "members", "paper below",
                                                              "paper inside or at the edge of", "paper above",
                                                              "runs above paper", "runs",
                                                              "depends on the reconstruction"))
    out = []
    for r in frequencies.to_dict("records"):
        n = r["members"]
        sides = [f"{side} the band in " + (f"all {n}" if r[f"paper {side}"] == n else f"{r[f'paper {side}']} of {n}")
                 + " members" for side in ("below", "inside or at the edge of", "above") if r[f"paper {side}"]]
        depends = "depends on the reconstruction" if r["depends on the reconstruction"] else "is the same for every member"
        out.append(f"{r['quantity']}: the paper's value lies {' and '.join(sides)}; the verdict {depends} "
                   f"({r['runs above paper']} of {r['runs']} runs lie above it).")
    return out


#: Section 4.3's plateau as a claim of :func:`share_verdicts`.
PLATEAU_CLAIM = (f"no change after {RBF['neurons_at_mse_real']} neurons (Section 4.3): MSE({RBF['max_neurons']}) "
                 f"within {FLAT_SHARE:.0%} of MSE({RBF['neurons_at_mse_real']})")


def share_verdicts(runs: pd.DataFrame, members) -> pd.DataFrame:
    """Per member and Section 4.4 claim: in how many runs it holds (the MLP over both scalings ×
    seeds, the RBF as the toolbox runs it at 20 neurons), and the verdict by the report's rule
    (a share of runs, :func:`~tricept_nb.paper.verdicts.judge`); and Section 4.3's plateau
    (:data:`PLATEAU_CLAIM`: the training MSE of the toolbox runs on real data at 20 neurons less
    than ``experiments.FLAT_SHARE`` below its value at 14, by
    :func:`~tricept_nb.studies.rounding.plateau_flags`, the rule chapter 4 counts a flat run by)."""
    runs = check_runs(runs)
    members = _check_labels(members)
    out = []
    for member in members:
        for net, data, threshold, claim, holds in SECTION_4_4_CLAIMS:
            sub = runs[(runs["member"] == member) & (runs["network"] == net) & (runs["data"] == data)]
            if net == "RBF":
                sub = sub[(sub["option"] == "toolbox") & (sub["neurons"] == RBF["max_neurons"])]
            if sub.empty:
                raise ValueError(f"member={member!r} has no runs of {net} on {data} data")
            flags = [bool(holds(float(s))) for s in sub[_share_column(threshold)]]
            out.append({"member": member, "network": net, "data": data, "claim": claim, "holds in": int(sum(flags)),
                        "runs": len(flags), "verdict": judge({"kind": "share", "holds": flags})})
        sub = runs[(runs["member"] == member) & (runs["network"] == "RBF")]
        flags = plateau_flags(sub.rename(columns={"option": "variant"}).assign(draw=0), "real", "toolbox")
        out.append({"member": member, "network": "RBF", "data": "real", "claim": PLATEAU_CLAIM,
                    "holds in": int(sum(flags)), "runs": len(flags), "verdict": judge({"kind": "share", "holds": flags})})
    return pd.DataFrame(out)


def share_frequencies(shares: pd.DataFrame) -> pd.DataFrame:
    """Per Section 4.4 claim: in how many members each verdict holds, and whether it depends on
    the reconstruction."""
    shares = check_dataframe(shares, "shares", ("member", "network", "data", "claim", "holds in", "runs", "verdict"))
    out = []
    for (net, data, claim), grp in shares.groupby(["network", "data", "claim"], sort=False):
        words = grp["verdict"].value_counts()
        out.append({"network": net, "data": data, "claim": claim, "members": len(grp),
                    "verdicts": "; ".join(f"{w} in {n}" for w, n in words.items()),
                    "runs holding": f"{int(grp['holds in'].sum())} of {int(grp['runs'].sum())}",
                    "depends on the reconstruction": bool(grp["verdict"].nunique() > 1)})
    return pd.DataFrame(out)


if __name__ == "__main__":
    import sys

    for written in write_members(refit="--runs-only" not in sys.argv[1:]):
        print(written.relative_to(ROOT))
