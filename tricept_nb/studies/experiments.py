"""The paper's Section 4 experiments: each network on normalized and on real data, per seed.

"Normalized" maps every input and target column to [0, 1] with ``MinMaxScaler`` fitted on the
whole data set, as the paper's Table 2; "real" feeds θ, ψ [rad], c [mm] and q [mm] as they
are. Each seed draws the dividerand split (70/15/15) and, for the MLP, the initial weights.
The MLP trains on the 85 % train + validation rows (its ``max_fail`` rule holds out the
validation share); the RBF on the same 85 %; the 15 % test rows are never seen in training.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from ..nets.mlp import LM_PARAMS, LMRegressor
from ..nets.rbf import NEWRB_PARAMS, NewRBRegressor
from ..paper.data import INPUT_COLUMNS, TARGET_COLUMNS, dividerand
from ..paper.printed import MLP, RBF
from ..paper.trajectory import minmax_scaler
from ..paper.verdicts import BAND, band_side, claim_verdict, judge, side_phrase
from ..validation import (
    ParameterTypeError,
    check_array,
    check_bool,
    check_count,
    check_dataframe,
    check_int_sequence,
    check_numbers,
    check_real,
    check_real_sequence,
    check_seed,
)

__all__ = ["Split", "make_split", "RunResult", "run_mlp", "run_rbf", "run_seeds", "seed_summary",
           "RBF_VARIANTS", "rbf_variant_runs", "rbf_curves", "rbf_range_table", "rbf_plateau", "performance_curves",
           "input_repeats", "rbf_range_verdicts",
           "comparison_table", "error_fractions", "fractions_table", "fraction_holds", "scaling_table", "SECTION_4_4_CLAIMS"]


@dataclass(frozen=True)
class Split:
    """Training and test arrays in the network's units, and the target scale to mm."""

    x_train: np.ndarray
    y_train: np.ndarray
    x_test: np.ndarray
    y_test: np.ndarray
    mm_per_unit: np.ndarray  # per target: 1 for real data, the range for normalized data
    x_scaler: object = None  # the fitted MinMaxScalers of normalized data
    y_scaler: object = None


def make_split(df: pd.DataFrame, *, normalized: bool, seed: int) -> Split:
    """Split ``df`` with dividerand(seed) and scale it to [0, 1] if ``normalized``."""
    df = check_dataframe(df, "df", (*INPUT_COLUMNS, *TARGET_COLUMNS))
    normalized = check_bool(normalized, "normalized")
    seed = check_seed(seed)
    x = df[list(INPUT_COLUMNS)].to_numpy()
    y = df[list(TARGET_COLUMNS)].to_numpy()
    labels = dividerand(len(df), seed)
    sx = sy = None
    if normalized:
        sx, sy = minmax_scaler(x), minmax_scaler(y)
        x, y = sx.transform(x), sy.transform(y)
        mm = sy.data_range_
    else:
        mm = np.ones(y.shape[1])
    train, test = labels != "test", labels == "test"
    return Split(x[train], y[train], x[test], y[test], np.asarray(mm, dtype=float), sx, sy)


@dataclass
class RunResult:
    """One trained network and its errors.

    ``train_mse`` and ``test_mse`` are in the network's units (normalized² or mm²), as the
    paper reports them; ``max_abs_error_mm`` is on the test rows, converted to mm.
    """

    network: str
    data: str
    seed: int
    train_mse: float
    test_mse: float
    max_abs_error_mm: float
    model: object = field(repr=False)
    test_errors: np.ndarray = field(repr=False)


def _result(network, data, seed, model, split: Split, train_mse: float) -> RunResult:
    errors = split.y_test - model.predict(split.x_test)  # target − output, as Figure 7
    return RunResult(
        network, data, seed, float(train_mse), float(np.mean(errors**2)),
        float(np.max(np.abs(errors * split.mm_per_unit))), model, errors,
    )


def run_mlp(df: pd.DataFrame, *, normalized: bool, seed: int, epochs: int = MLP["epochs"],
            hidden: int = MLP["hidden_neurons"], jacobian_scaling: str = "mean") -> RunResult:
    """Train the paper's 3-5-3 LM network; ``train_mse`` is at the kept (best-validation) epoch.

    ``jacobian_scaling`` picks the MATLAB generation (see :class:`~tricept_nb.nets.mlp.LMRegressor`).
    """
    split = make_split(df, normalized=normalized, seed=seed)
    epochs = check_count(epochs, "epochs", minimum=0, maximum=LM_PARAMS["max_epochs"][1])
    hidden = check_count(hidden, "hidden", maximum=LM_PARAMS["hidden_layer_size"][1])
    model = LMRegressor(hidden_layer_size=hidden, max_epochs=epochs, random_state=seed,
                        jacobian_scaling=jacobian_scaling)
    model.fit(split.x_train, split.y_train)
    train = float(np.mean((model.predict(split.x_train) - split.y_train) ** 2))
    return _result("MLP", "normalized" if normalized else "real", seed, model, split, train)


def run_rbf(df: pd.DataFrame, *, normalized: bool, seed: int, spread: float | None = None,
            neurons: int = RBF["max_neurons"], variant: str = "toolbox") -> RunResult:
    """Grow the paper's RBF network (spread 2 normalized, 200 real unless given).

    ``variant`` names one of :data:`RBF_VARIANTS`: the toolbox algorithm (the default of
    :class:`~tricept_nb.nets.rbf.NewRBRegressor`) or a rounding choice another implementation
    could have made.
    """
    if variant not in RBF_VARIANTS:
        raise ValueError(f"variant={variant!r} must be one of {tuple(RBF_VARIANTS)}")
    split = make_split(df, normalized=normalized, seed=seed)
    if spread is None:
        spread = RBF["spread_normalized"] if normalized else RBF["spread_real"]
    spread = check_real(spread, "spread", minimum=0.0, exclusive_minimum=True)
    neurons = check_count(neurons, "neurons", maximum=NEWRB_PARAMS["max_neurons"][1])
    model = NewRBRegressor(spread=spread, max_neurons=neurons, **RBF_VARIANTS[variant])
    model.fit(split.x_train, split.y_train)
    return _result("RBF", "normalized" if normalized else "real", seed, model, split,
                   model.loss_curve_[-1])


#: The newrb variants compared in chapter 4: the toolbox algorithm and the numerical choices
#: a different implementation could have made (NewRBRegressor's options).
RBF_VARIANTS = {
    "toolbox": {},
    "distinct inputs": {"candidates": "distinct"},
    "stable selection": {"selection": "stable"},
    "minimum-norm solver": {"solver": "lstsq"},
    "distinct, minimum-norm": {"candidates": "distinct", "solver": "lstsq"},
}


def rbf_variant_runs(df: pd.DataFrame, seeds, *, neurons: int = RBF["max_neurons"],
                     spread: tuple[float, float] = (RBF["spread_normalized"], RBF["spread_real"])
                     ) -> list[RunResult]:
    """:func:`run_rbf` for every variant of :data:`RBF_VARIANTS`, seed and kind of data;
    ``RunResult.network`` carries the variant (``"RBF, stable selection"``)."""
    check_real_sequence(spread, "spread", length=2, minimum=0.0, exclusive_minimum=True)
    out = []
    for variant in RBF_VARIANTS:
        for r in run_seeds(df, "RBF", seeds, neurons=neurons, spread=spread, variant=variant):
            r.network = f"RBF, {variant}"
            out.append(r)
    return out


def rbf_curves(runs: list[RunResult]) -> pd.DataFrame:
    """Training MSE after each neuron, one row per (variant, data, seed, neuron), with the
    number of repeat picks so far."""
    runs = check_results(runs, "runs")
    rows = []
    for r in runs:
        m = r.model
        centres = [tuple(c) for c in m.centres_]
        for k, mse in enumerate(m.loss_curve_):
            rows.append({"variant": r.network.removeprefix("RBF, "), "data": r.data, "seed": r.seed,
                         "neurons": k + 1, "train MSE": mse,
                         "repeat picks": k + 1 - len(set(centres[: k + 1]))})
    return pd.DataFrame(rows)


def rbf_range_table(curves: pd.DataFrame, at=(RBF["neurons_at_mse_real"], RBF["max_neurons"])) -> pd.DataFrame:
    """The training MSE at ``at`` neurons: its range over seeds per data kind and variant, one
    row each, beside the paper's value (a network that stopped early keeps its last MSE)."""
    curves = check_dataframe(curves, "curves", ("variant", "data", "seed", "neurons", "train MSE", "repeat picks"))
    at = check_int_sequence(at, "at", minimum=1)
    printed = {"normalized": RBF["mse_normalized"], "real": RBF["mse_real"]}
    rows = []
    for data in ("normalized", "real"):
        sub = curves[curves.data == data]
        for n in at:
            last = sub[sub.neurons <= n].sort_values("neurons").groupby(["variant", "seed"], sort=False).last()
            for variant, grp in sorted(last.groupby(level="variant", sort=False),
                                       key=lambda item: list(RBF_VARIANTS).index(item[0])):
                rows.append({"data": data, "neurons": n, "variant": variant, "paper MSE": printed[data],
                             "min": float(grp["train MSE"].min()), "max": float(grp["train MSE"].max()),
                             "repeat picks (max)": int(grp["repeat picks"].max())})
    return pd.DataFrame(rows)


def rbf_range_verdicts(table: pd.DataFrame) -> pd.DataFrame:
    """Per data kind and neuron count: the range over all variants and seeds, whether the
    paper's MSE lies inside it (and on which side otherwise), and which variants reach it
    (their best seed at or below it)."""
    table = check_dataframe(table, "table", ("data", "neurons", "variant", "paper MSE", "min", "max"))
    rows = []
    for (data, n), grp in table.groupby(["data", "neurons"], sort=False):
        paper = float(grp["paper MSE"].iloc[0])
        lo, hi = float(grp["min"].min()), float(grp["max"].max())
        rows.append({"data": data, "neurons": int(n), "paper MSE": paper, "min": lo, "max": hi,
                     "paper inside": bool(lo <= paper <= hi),
                     "paper lies": "inside" if lo <= paper <= hi else ("below" if paper < lo else "above"),
                     "reached by": ", ".join(grp.loc[grp["min"] <= paper, "variant"]) or "none"})
    return pd.DataFrame(rows)


#: A run counts as flat between two neuron counts when its MSE falls by less than this share.
FLAT_SHARE = 0.1


def rbf_plateau(curves: pd.DataFrame, after: int = RBF["neurons_at_mse_real"],
                until: int = RBF["max_neurons"]) -> pd.DataFrame:
    """Whether adding neurons ``after`` → ``until`` changes the training MSE (the paper: "no
    change" after 14 on real data), per data kind and variant: the ratio MSE(until)/MSE(after)
    over the seeds (``median``, ``min``, ``max``; 1 is no change), the seeds on which the MSE
    falls by less than ``FLAT_SHARE`` of it (``flat seeds``), the seeds, and the repeat picks
    made between the two counts (most over the seeds). A run that stopped early keeps its
    last MSE."""
    curves = check_dataframe(curves, "curves", ("variant", "data", "seed", "neurons", "train MSE", "repeat picks"))
    after = check_count(after, "after")
    until = check_count(until, "until")
    if not until > after:
        raise ValueError(f"until={until} must be greater than after={after}")
    rows = []
    # Data kinds sorted, variants in RBF_VARIANTS' order (any other after them, as they come).
    variants = sorted(curves["variant"].unique(), key=lambda v: list(RBF_VARIANTS).index(v)
                      if v in RBF_VARIANTS else len(RBF_VARIANTS))
    groups = curves.groupby(["data", "variant"])
    for data, variant in sorted(groups.groups, key=lambda dv: (dv[0], variants.index(dv[1]))):
        grp = groups.get_group((data, variant))
        ratios, picks = [], []
        for _, run in grp.groupby("seed"):
            run = run.sort_values("neurons")
            at = [run[run.neurons <= n].iloc[-1] for n in (after, until)]
            ratios.append(float(at[1]["train MSE"] / at[0]["train MSE"]))
            picks.append(int(at[1]["repeat picks"] - at[0]["repeat picks"]))
        ratios = np.array(ratios)
        rows.append({"data": data, "variant": variant, "median": float(np.median(ratios)),
                     "min": float(ratios.min()), "max": float(ratios.max()),
                     "flat seeds": int(np.sum(ratios > 1 - FLAT_SHARE)), "seeds": len(ratios),
                     "repeat picks between (max)": max(picks)})
    return pd.DataFrame(rows)


def performance_curves(df: pd.DataFrame, results: list[RunResult], data: str) -> dict:
    """Training and test MSE after each epoch (MLP) or neuron (RBF), one row per seed.

    Returns a dict: ``step`` (epochs from 0, or neurons from 1), ``train`` and ``test``
    (n_seeds × n_steps, NaN past a run's end), ``validation`` and ``kept`` of the first seed
    (an MLP's validation curve and kept epoch; empty and None for the RBF), ``seeds``.
    """
    df = check_dataframe(df, "df", (*INPUT_COLUMNS, *TARGET_COLUMNS))
    results = check_results(results)
    if not isinstance(data, str) or data not in ("normalized", "real"):
        raise ValueError(f"data={data!r} must be 'normalized' or 'real'")
    runs = [r for r in results if r.data == data]
    if not runs:
        raise ValueError(f"data={data!r}: no run of that kind among the results")
    length = max(len(r.model.loss_curve_) for r in runs)
    train = np.full((len(runs), length), np.nan)
    test = np.full((len(runs), length), np.nan)
    for i, r in enumerate(runs):
        split = make_split(df, normalized=data == "normalized", seed=r.seed)
        train[i, : len(r.model.loss_curve_)] = r.model.loss_curve_
        for k, pred in enumerate(r.model.staged_predict(split.x_test)):
            test[i, k] = np.mean((pred - split.y_test) ** 2)
    m = runs[0].model
    is_mlp = hasattr(m, "validation_curve_")
    return {"step": np.arange(length) + (0 if is_mlp else 1), "train": train, "test": test,
            "validation": m.validation_curve_ if is_mlp else np.empty(0),
            "kept": m.best_epoch_ if is_mlp else None, "seeds": [r.seed for r in runs],
            "unit": "mm²" if data == "real" else "normalized²", "kind": "epoch" if is_mlp else "neurons"}


def input_repeats(x: np.ndarray) -> dict:
    """How often the rows of ``x`` repeat: ``rows``, ``distinct``, ``largest`` (the most
    repeated input's count), ``repeated_inputs`` (inputs seen more than once) and the rows they
    hold (``rows_in_repeats``)."""
    _, counts = np.unique(check_array(x, "x"), axis=0, return_counts=True)
    return {"rows": int(counts.sum()), "distinct": int(counts.size), "largest": int(counts.max()),
            "repeated_inputs": int(np.sum(counts > 1)), "rows_in_repeats": int(counts[counts > 1].sum())}


def seed_summary(results: list[RunResult]) -> pd.DataFrame:
    """Median and range over seeds of train MSE, test MSE and max error, per network and data."""
    results = check_results(results)
    df = pd.DataFrame([{k: getattr(r, k) for k in
                        ("network", "data", "seed", "train_mse", "test_mse", "max_abs_error_mm")}
                       for r in results])
    agg = df.groupby(["network", "data"], sort=False)[["train_mse", "test_mse", "max_abs_error_mm"]]
    return agg.agg(["median", "min", "max"])


def comparison_table(results: list[RunResult]) -> pd.DataFrame:
    """The paper's MSE beside ours (median over seeds, with range) and the ratio ours/paper."""
    results = check_results(results)
    printed = {("MLP", "normalized"): MLP["mse_normalized"], ("MLP", "real"): MLP["mse_real"],
               ("RBF", "normalized"): RBF["mse_normalized"], ("RBF", "real"): RBF["mse_real"]}
    summary = seed_summary(results)
    rows = []
    for (net, data), row in summary.iterrows():
        paper = printed[(net, data)]
        rows.append({
            "network": net, "data": data, "paper MSE": paper,
            "train MSE (median)": row[("train_mse", "median")],
            "train MSE range": f"{row[('train_mse', 'min')]:.3g} – {row[('train_mse', 'max')]:.3g}",
            "test MSE (median)": row[("test_mse", "median")],
            "test MSE range": f"{row[('test_mse', 'min')]:.3g} – {row[('test_mse', 'max')]:.3g}",
            "max |error| mm (median)": row[("max_abs_error_mm", "median")],
            "test / paper": row[("test_mse", "median")] / paper,
        })
    return pd.DataFrame(rows)


def scaling_table(by_scaling: dict) -> pd.DataFrame:
    """The MLP's training MSE against the paper's, per trainlm damping scaling and kind of data:
    its median and 5–95 % band over the seeds, the side of the band the paper's value lies on,
    the verdict by the report's one rule (:func:`~tricept_nb.paper.verdicts.judge`), and the
    test MSE's median beside it.

    Parameters
    ----------
    by_scaling : dict of str to list of RunResult
        The MLP runs of :func:`run_seeds` per scaling name (at least 4 seeds each).
    """
    if not isinstance(by_scaling, dict) or not by_scaling:
        raise ParameterTypeError("by_scaling must be a non-empty dict of scaling name to the runs of run_seeds")
    printed = {"normalized": MLP["mse_normalized"], "real": MLP["mse_real"]}
    rows = []
    for name, results in by_scaling.items():
        results = check_results(results, f"by_scaling[{name!r}]")
        for data in ("normalized", "real"):
            train = [float(r.train_mse) for r in results if r.network == "MLP" and r.data == data]
            if not train:
                continue
            test = [float(r.test_mse) for r in results if r.network == "MLP" and r.data == data]
            lo, hi = (float(q) for q in np.quantile(train, BAND))
            paper = printed[data]
            rows.append({"jacobian_scaling": name, "data": data, "paper MSE": paper,
                         "train MSE (median)": float(np.median(train)), "train 5 %": lo, "train 95 %": hi,
                         "paper lies": side_phrase(band_side(paper, train)), "verdict": judge(
                             {"kind": "band", "printed": paper, "runs": train}),
                         "test MSE (median)": float(np.median(test)), "seeds": len(train)})
    return pd.DataFrame(rows)


def error_fractions(errors: np.ndarray, thresholds=(1e-5, 1e-4, 1e-2)) -> dict[str, float]:
    """Share of |target − output| below each threshold (Section 4.4), over all outputs."""
    e = np.abs(check_numbers(errors, "errors")).ravel()
    if not e.size:
        raise ValueError("errors is empty: no share of nothing")
    thresholds = check_real_sequence(thresholds, "thresholds", minimum=0.0, exclusive_minimum=True)
    return {f"< {t:g}": float(np.mean(e < t)) for t in thresholds}


def run_seeds(df: pd.DataFrame, network: str, seeds, **kwargs) -> list[RunResult]:
    """``run_mlp`` or ``run_rbf`` for every seed, on normalized and on real data."""
    if not isinstance(network, str) or network not in ("MLP", "RBF"):
        raise ValueError(f"network={network!r} must be 'MLP' or 'RBF'")
    df = check_dataframe(df, "df", (*INPUT_COLUMNS, *TARGET_COLUMNS))
    seeds = check_int_sequence(seeds, "seeds", minimum=0)
    spread = kwargs.get("spread")
    if isinstance(spread, (tuple, list)):
        check_real_sequence(spread, "spread", length=2, minimum=0.0, exclusive_minimum=True)
    run = run_mlp if network == "MLP" else run_rbf
    return [run(df, normalized=normalized, seed=int(seed), **_per_data(kwargs, normalized))
            for normalized in (True, False) for seed in seeds]


def _per_data(kwargs: dict, normalized: bool) -> dict:
    # A (normalized, real) pair given for spread applies per data kind.
    out = dict(kwargs)
    spread = out.get("spread")
    if isinstance(spread, (tuple, list)):
        out["spread"] = spread[0] if normalized else spread[1]
    return out


#: Section 4.4's claims as (network, data, threshold, claim, share test): "most" means over
#: half, "very few above" under 5 %, "more than 90 %" as printed.
SECTION_4_4_CLAIMS = (
    ("MLP", "normalized", 1e-5, "most errors below 1e-5", lambda f: f > 0.5),
    ("MLP", "normalized", 1e-4, "very few errors above 1e-4", lambda f: f > 0.95),
    ("MLP", "real", 1e-2, "most errors below 1e-2 (very few above)", lambda f: f > 0.95),
    ("RBF", "normalized", 1e-4, "more than 90 % of errors below 1e-4", lambda f: f > 0.9),
    ("RBF", "real", 1e-2, "more than 90 % of errors below 1e-2", lambda f: f > 0.9),
)


def fraction_holds(results: list[RunResult], network: str, data: str, claim: str) -> list[bool]:
    """Per run of ``network`` on ``data``: whether Section 4.4's ``claim`` (a claim text of
    :data:`SECTION_4_4_CLAIMS`) holds for that run's test errors."""
    results = check_results(results)
    match = [c for c in SECTION_4_4_CLAIMS if c[:2] == (network, data) and c[3] == claim]
    if not match:
        raise ValueError(f"no Section 4.4 claim {claim!r} for {network} on {data} data; the claims are "
                         f"{[c[3] for c in SECTION_4_4_CLAIMS]}")
    _, _, threshold, _, holds = match[0]
    return [bool(holds(float(np.mean(np.abs(r.test_errors) < threshold)))) for r in results
            if r.network == network and r.data == data]


def fractions_table(results: list[RunResult]) -> pd.DataFrame:
    """Each Section 4.4 claim beside our share of test errors below its threshold (median and
    range over seeds) and the verdict."""
    results = check_results(results)
    rows = []
    for net, data, threshold, claim, holds in SECTION_4_4_CLAIMS:
        shares = [float(np.mean(np.abs(r.test_errors) < threshold)) for r in results
                  if r.network == net and r.data == data]
        if not shares:
            continue
        med = float(np.median(shares))
        rows.append({"network": net, "data": data, "paper": claim,
                     f"share below threshold (median of {len(shares)})": med,
                     "range": f"{min(shares):.3f} – {max(shares):.3f}",
                     "verdict": claim_verdict(bool(holds(med)))})
    return pd.DataFrame(rows)


_RESULT_FIELDS = ("network", "data", "seed", "train_mse", "test_mse", "model", "test_errors")


def check_results(value, name: str = "results") -> list:
    """A non-empty list of run results (:class:`RunResult`: objects
    with ``network``, ``data``, ``seed``, the MSEs, ``model`` and ``test_errors``)."""
    if not isinstance(value, (list, tuple)) or not value:
        raise ParameterTypeError(f"{name}={value!r:.80} must be a non-empty list of RunResult")
    for i, r in enumerate(value):
        missing = [f for f in _RESULT_FIELDS if not hasattr(r, f)]
        if missing:
            raise ParameterTypeError(f"{name}[{i}]={r!r:.60} is not a RunResult (no {missing[0]})")
    return list(value)
