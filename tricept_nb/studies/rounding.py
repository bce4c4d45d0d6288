"""What rounding decides in ``newrb``: the training MSE over seeds × row orders, as a distribution.

On the paper's data the training rows repeat heavily (the trajectory dwells), and every row is
a candidate centre of :class:`~tricept_nb.nets.rbf.NewRBRegressor`. A repeat of a chosen centre
deflates to rounding noise, whose score is normalized by its own tiny length, so whether it is
picked — and with it the MSE at a given neuron count — is decided by the last bits of sums
whose order the order of the rows sets, and of the radbas values, which numpy computes
differently on different CPUs. One fit is one draw. This module draws many: for each seed's
dividerand split (:func:`~tricept_nb.studies.experiments.make_split`), draw 0 is the training
rows as given and draws 1…n are seeded permutations of them: the same data, the same
algorithm, other roundings.

The rule that turns a distribution into a verdict (:func:`paper_side`): the paper's value lies
*inside* if it is between the 5 % and 95 % quantiles of the runs, *below* or *above* if it is
beyond them; the same rule applied to each half of the draws must give the same side, else the
value lies *at the edge*. A verdict therefore changes only if the paper's value moves across a
band whose position the draws themselves pin down, not when one run moves.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..nets.rbf import NEWRB_PARAMS, NewRBRegressor, radbas_design, solve_output_layer
from ..paper.data import INPUT_COLUMNS, TARGET_COLUMNS
from ..paper.printed import RBF
from ..paper.verdicts import BAND, DIFFERS, REPRODUCED, band_side, band_verdict
from ..pipeline.threads import one_blas_thread
from ..validation import (
    check_choice,
    check_count,
    check_dataframe,
    check_int_sequence,
    check_real,
    check_real_sequence,
    check_seed,
)
from .experiments import FLAT_SHARE, RBF_VARIANTS, make_split
from .sweeps import check_n_jobs, run_sweep

__all__ = ["N_DRAWS", "N_JOBS", "QUANTILES", "row_order", "rounding_draw", "rounding_study", "distribution_table",
           "paper_side", "side_verdict", "seed_spread", "repeat_pick_summary", "plateau_distribution", "plateau_flags",
           "distribution_sentence", "distribution_verdicts", "plateau_holds", "plateau_sentence",
           "repeat_pick_sentence", "draws_phrase", "PAPER_AT"]

#: Row orders per seed besides the rows as given: 5 seeds × 21 orders is 105 runs per variant
#: and kind of data (0.13-0.3 s a run of the three fitted selections, by the machine).
N_DRAWS = 20
#: Workers of the study as the chapters and the report run it (the results do not depend on it).
#: One: the study runs in the calling process. Chapter 4 with two workers ends sooner on an idle
#: two-core machine (36-41 s against 49-53 s) but takes 57-65 core-seconds against 49-53, its
#: workers' start-up included. Under ``make test`` the unit tests and the next chapters take the
#: other core.
N_JOBS = 1
#: The band a printed value must lie in to count as inside the distribution.
QUANTILES = BAND
#: The neuron counts at which the paper prints an MSE (20 normalized, 14 real) and its maximum.
PAPER_AT = (RBF["neurons_at_mse_real"], RBF["max_neurons"])
_PAPER_MSE = {"normalized": RBF["mse_normalized"], "real": RBF["mse_real"]}

# The selections fitted; the minimum-norm variants pick the same centres as the variant they
# are paired with (the solver does not enter the selection) and only re-solve the output layer.
_FITTED = ("toolbox", "distinct inputs", "stable selection")
_RESOLVED = {"toolbox": "minimum-norm solver", "distinct inputs": "distinct, minimum-norm"}


def row_order(n_rows: int, seed: int, draw: int) -> np.ndarray:
    """The order of the training rows in draw ``draw`` of seed ``seed``: the rows as given for
    draw 0, else a permutation drawn from ``SeedSequence([seed, draw])``.

    Returns
    -------
    ndarray of int, shape (n_rows,)
    """
    n_rows = check_count(n_rows, "n_rows")
    seed, draw = check_seed(seed), check_seed(draw, "draw")
    if draw == 0:
        return np.arange(n_rows)
    return np.random.default_rng(np.random.SeedSequence([seed, draw])).permutation(n_rows)


def _staged_test_mse(a_test: np.ndarray, y_test: np.ndarray, coef: np.ndarray, intercept: np.ndarray) -> float:
    return float(np.mean((y_test - (a_test @ coef + intercept)) ** 2))


def rounding_draw(df: pd.DataFrame, normalized: bool, seed: int, draw: int, *, neurons: int = RBF["max_neurons"],
                  spread: float, at=PAPER_AT) -> dict:
    """One seed's split, one row order, every variant of
    :data:`~tricept_nb.studies.experiments.RBF_VARIANTS` grown to ``neurons``.

    Parameters
    ----------
    df : DataFrame, shape (n_samples, 6)
    normalized : bool
    seed : int
        The dividerand split.
    draw : int
        The row order (:func:`row_order`); 0 is the rows as given.
    neurons : int
        ``max_neurons`` of every fit.
    spread : float
    at : sequence of int
        Neuron counts at which to record the MSE (a run that stopped early keeps its last).

    Returns
    -------
    dict
        ``runs``: one dict per variant and count of ``at`` (``train MSE``, ``test MSE`` of the
        network at that count, ``repeat picks`` so far); ``picks``: one dict per pick of the
        fitted selections (its winning ``score`` and whether it ``repeat``\\ s a centre).
    """
    split = make_split(df, normalized=normalized, seed=seed)
    neurons = check_count(neurons, "neurons", maximum=NEWRB_PARAMS["max_neurons"][1])
    spread = check_real(spread, "spread", minimum=0.0, exclusive_minimum=True)
    at = check_int_sequence(at, "at", minimum=1)
    order = row_order(len(split.x_train), seed, draw)
    x, y = split.x_train[order], split.y_train[order]
    key = {"data": "normalized" if normalized else "real", "seed": seed, "draw": int(draw)}
    runs, picks = [], []
    with one_blas_thread():
        for variant in _FITTED:
            # Only the counts of ``at`` are read: the output layer is solved there alone (the
            # same networks, to the bit).
            m = NewRBRegressor(spread=spread, max_neurons=neurons, solve_at=at, **RBF_VARIANTS[variant]).fit(x, y)
            chosen = [tuple(c) for c in m.centres_]
            repeats = [k + 1 - len(set(chosen[: k + 1])) for k in range(m.n_iter_)]
            for k, score in enumerate(m.score_curve_):
                picks.append({**key, "variant": variant, "pick": k + 1, "score": float(score),
                              "repeat": chosen[k] in chosen[:k]})
            a_test = radbas_design(split.x_test, m.centres_, spread)
            staged = list(m.staged_predict(split.x_test))
            resolved = _RESOLVED.get(variant)
            a_train = radbas_design(x, m.centres_, spread) if resolved else None
            for n in at:
                k = min(n, m.n_iter_)
                runs.append({**key, "variant": variant, "neurons": n, "train MSE": float(m.loss_curve_[k - 1]),
                             "test MSE": float(np.mean((split.y_test - staged[k - 1]) ** 2)),
                             "repeat picks": repeats[k - 1]})
                if resolved:
                    # NewRBRegressor(solver="lstsq") picks the same centres; its output layer after
                    # k neurons is this solve (tests/test_rounding.py checks it bit for bit).
                    design = np.ascontiguousarray(a_train[:, :k])
                    coef, intercept, _ = solve_output_layer(design, y, "lstsq")
                    runs.append({**key, "variant": resolved, "neurons": n,
                                 "train MSE": float(np.mean((y - (design @ coef + intercept)) ** 2)),
                                 "test MSE": _staged_test_mse(a_test[:, :k], split.y_test, coef, intercept),
                                 "repeat picks": repeats[k - 1]})
    return {"runs": runs, "picks": picks}


def rounding_study(df: pd.DataFrame, seeds, n_draws: int = N_DRAWS, *, neurons: int = RBF["max_neurons"],
                   spread=(RBF["spread_normalized"], RBF["spread_real"]), at=PAPER_AT,
                   n_jobs: int | None = N_JOBS) -> dict:
    """:func:`rounding_draw` for every seed, draw 0…``n_draws`` and kind of data, as independent
    tasks of ``tricept_nb.studies.sweeps.run_sweep`` (the same bits for any ``n_jobs``).

    Parameters
    ----------
    df : DataFrame, shape (n_samples, 6)
    seeds : sequence of int
    n_draws : int
        Row orders per seed besides the rows as given.
    neurons : int
    spread : (float, float)
        Spread on normalized and on real data.
    at : sequence of int
    n_jobs : int or None

    Returns
    -------
    dict
        ``runs`` (DataFrame: data, seed, draw, variant, neurons, train MSE, test MSE, repeat
        picks), ``picks`` (DataFrame: data, seed, draw, variant, pick, score, repeat),
        ``seeds``, ``n_draws``.
    """
    df = check_dataframe(df, "df", (*INPUT_COLUMNS, *TARGET_COLUMNS))
    seeds = check_int_sequence(seeds, "seeds", minimum=0)
    n_draws = check_count(n_draws, "n_draws", minimum=0, maximum=10_000)
    spread = check_real_sequence(spread, "spread", length=2, minimum=0.0, exclusive_minimum=True)
    n_jobs = check_n_jobs(n_jobs)
    tasks = [dict(df=df, normalized=normalized, seed=s, draw=d, neurons=neurons,
                  spread=spread[0] if normalized else spread[1], at=tuple(at))
             for normalized in (True, False) for s in seeds for d in range(n_draws + 1)]
    parts = run_sweep(rounding_draw, tasks, n_jobs=n_jobs)
    runs = pd.DataFrame([r for p in parts for r in p["runs"]])
    picks = pd.DataFrame([r for p in parts for r in p["picks"]])
    return {"runs": runs, "picks": picks, "seeds": list(seeds), "n_draws": n_draws}


def _variant_order(variants) -> list[str]:
    names = list(RBF_VARIANTS)
    return sorted(variants, key=lambda v: names.index(v) if v in names else len(names))


def paper_side(paper: float, values, quantiles=QUANTILES) -> str:
    """Where ``paper`` lies against ``values``: :func:`~tricept_nb.paper.verdicts.band_side`
    (``"inside"``, ``"below"``, ``"above"`` the band of the two quantiles, or ``"at the edge"``).

    Parameters
    ----------
    paper : float
    values : array-like, shape (n_runs,)
        At least 4 runs.
    quantiles : (float, float)
    """
    return band_side(paper, values, quantiles)


def side_verdict(side: str, lo: float, hi: float) -> str:
    """The verdict on a printed value from :func:`paper_side` and the band ``[lo, hi]`` it was
    held against: :func:`~tricept_nb.paper.verdicts.band_verdict`, the report's one rule."""
    return band_verdict(side, lo, hi)


def distribution_table(runs: pd.DataFrame, column: str = "train MSE", quantiles=QUANTILES) -> pd.DataFrame:
    """Per data kind, neuron count and variant: the distribution of ``column`` over seeds ×
    draws (min, the two quantiles, median, max), the runs below and above the paper's printed
    value, the side it lies on (:func:`paper_side`), its verdict, and the repeat picks (median
    and most) at that count."""
    runs = check_dataframe(runs, "runs", ("data", "seed", "draw", "variant", "neurons", column, "repeat picks"),
                           max_rows=10_000_000)
    lo, hi = check_real_sequence(quantiles, "quantiles", length=2, minimum=0.0, maximum=1.0)
    rows = []
    for data in ("normalized", "real"):
        for n in sorted(runs.neurons.unique()):
            sub = runs[(runs.data == data) & (runs.neurons == n)]
            for variant in _variant_order(sub.variant.unique()):
                grp = sub[sub.variant == variant].sort_values(["seed", "draw"])
                v = grp[column].to_numpy()
                paper = _PAPER_MSE[data]
                side = paper_side(paper, v, (lo, hi))
                rows.append({"data": data, "neurons": int(n), "variant": variant, "runs": len(v), "paper MSE": paper,
                             "min": float(v.min()), f"{lo:.0%}": float(np.quantile(v, lo)),
                             "median": float(np.median(v)), f"{hi:.0%}": float(np.quantile(v, hi)),
                             "max": float(v.max()), "runs below paper": int(np.sum(v < paper)),
                             "runs above paper": int(np.sum(v > paper)), "paper lies": side,
                             "verdict": side_verdict(side, float(np.quantile(v, lo)), float(np.quantile(v, hi))),
                             "repeat picks (median)": float(np.median(grp["repeat picks"])),
                             "repeat picks (max)": int(grp["repeat picks"].max())})
    return pd.DataFrame(rows)


def seed_spread(runs: pd.DataFrame, column: str = "train MSE") -> pd.DataFrame:
    """How much of the spread is rounding and how much the split, per data kind, neuron count
    and variant: the decades (log10 max/min) over the row orders of one seed (median and most
    over the seeds; ``within seed ratio (max)`` as a ratio), and the decades between the seeds'
    medians."""
    runs = check_dataframe(runs, "runs", ("data", "seed", "draw", "variant", "neurons", column), max_rows=10_000_000)
    rows = []
    for (data, n, variant), grp in runs.groupby(["data", "neurons", "variant"], sort=False):
        per_seed = grp.groupby("seed")[column]
        within = np.log10(per_seed.max() / per_seed.min())
        medians = per_seed.median()
        rows.append({"data": data, "neurons": int(n), "variant": variant,
                     "within seed, decades (median)": float(within.median()),
                     "within seed ratio (max)": float(10 ** within.max()),
                     "between seeds, decades": float(np.log10(medians.max() / medians.min()))})
    out = pd.DataFrame(rows)
    rank = {v: i for i, v in enumerate(_variant_order(out.variant.unique()))}
    return out.sort_values(["data", "neurons", "variant"], key=lambda c: c.map(rank) if c.name == "variant" else c,
                           ignore_index=True)


def repeat_pick_summary(picks: pd.DataFrame, variant: str = "toolbox") -> pd.DataFrame:
    """How often ``variant`` picks a repeat of a chosen input, per data kind, over seeds ×
    draws: the runs, the runs with a repeat pick among the first 14 and 20, the repeat picks
    per run (median, most), and the winning score of repeat picks beside that of the genuine
    picks of the same runs from their first repeat pick on (median of each; the score is
    Σ_s e_sj², at most 3)."""
    picks = check_dataframe(picks, "picks", ("data", "seed", "draw", "variant", "pick", "score", "repeat"),
                            max_rows=10_000_000)
    rows = []
    for data in ("normalized", "real"):
        sub = picks[(picks.data == data) & (picks.variant == variant)]
        if sub.empty:
            continue
        per_run = sub.groupby(["seed", "draw"])
        reps = per_run["repeat"].sum()
        # Each run's picks from its first repeat pick on: the steps at which repeats compete.
        first = sub.pick.where(sub.repeat).groupby([sub.seed, sub.draw]).transform("min")
        later = sub[sub.pick >= first]
        row = {"data": data, "runs": int(per_run.ngroups)}
        for n in PAPER_AT:
            row[f"runs with a repeat by {n}"] = int((sub[sub.pick <= n].groupby(["seed", "draw"])["repeat"].sum() > 0)
                                                    .sum())
        row.update({"repeat picks per run (median)": float(reps.median()), "repeat picks per run (max)": int(reps.max()),
                    "score of repeat picks (median)": float(later[later.repeat].score.median())
                    if len(later) else float("nan"),
                    "score of genuine picks (median)": float(later[~later.repeat].score.median())
                    if len(later) else float("nan")})
        rows.append(row)
    return pd.DataFrame(rows)


def plateau_distribution(runs: pd.DataFrame, after: int = RBF["neurons_at_mse_real"],
                         until: int = RBF["max_neurons"], quantiles=QUANTILES) -> pd.DataFrame:
    """The paper's plateau ("no change" from ``after`` to ``until`` neurons) over seeds × draws,
    per data kind and variant: the ratio MSE(until)/MSE(after) (the two quantiles, median), the
    runs on which it falls by less than ``FLAT_SHARE`` (``flat runs``) of ``runs``."""
    runs = check_dataframe(runs, "runs", ("data", "seed", "draw", "variant", "neurons", "train MSE"),
                           max_rows=10_000_000)
    lo, hi = check_real_sequence(quantiles, "quantiles", length=2, minimum=0.0, maximum=1.0)
    wide = runs.pivot_table(index=["data", "variant", "seed", "draw"], columns="neurons", values="train MSE",
                            aggfunc="first")
    if after not in wide.columns or until not in wide.columns:
        raise ValueError(f"runs must hold the MSE at after={after} and until={until} neurons")
    ratio = (wide[until] / wide[after]).rename("ratio").reset_index()
    rows = []
    for data in ("normalized", "real"):
        sub = ratio[ratio.data == data]
        for variant in _variant_order(sub.variant.unique()):
            r = sub[sub.variant == variant].ratio.to_numpy()
            rows.append({"data": data, "variant": variant, f"{lo:.0%}": float(np.quantile(r, lo)),
                         "median": float(np.median(r)), f"{hi:.0%}": float(np.quantile(r, hi)),
                         "flat runs": int(np.sum(_is_flat(r))), "runs": len(r)})
    return pd.DataFrame(rows)


def _is_flat(ratio: np.ndarray) -> np.ndarray:
    # The plateau's one rule: MSE(until) less than FLAT_SHARE below MSE(after).
    return ratio > 1 - FLAT_SHARE


def plateau_flags(runs: pd.DataFrame, data: str = "real", variant: str = "toolbox",
                  after: int = RBF["neurons_at_mse_real"], until: int = RBF["max_neurons"]) -> list[bool]:
    """Per run of ``variant`` on ``data`` (seeds × draws, in that order): whether it is flat from
    ``after`` to ``until`` neurons, as :func:`plateau_distribution` counts its ``flat runs``."""
    runs = check_dataframe(runs, "runs", ("data", "seed", "draw", "variant", "neurons", "train MSE"),
                           max_rows=10_000_000)
    check_choice(data, "data", ("normalized", "real"))
    check_choice(variant, "variant", tuple(runs.variant.unique()))
    sub = runs[(runs.data == data) & (runs.variant == variant)]
    wide = sub.pivot_table(index=["seed", "draw"], columns="neurons", values="train MSE", aggfunc="first")
    if after not in wide.columns or until not in wide.columns:
        raise ValueError(f"runs must hold the MSE at after={after} and until={until} neurons")
    return [bool(x) for x in _is_flat((wide[until] / wide[after]).to_numpy())]


def _runs_phrase(row) -> str:
    n = row["runs"]
    below, above = row["runs below paper"], row["runs above paper"]
    if above == n:
        return f"every one of the {n} runs lies above it"
    if below == n:
        return f"every one of the {n} runs lies below it"
    return f"{above} of the {n} runs lie above it and {below} below"


def distribution_sentence(row, *, draws: str = "") -> str:
    """One row of :func:`distribution_table` as a whole sentence with its verdict.

    Parameters
    ----------
    row : mapping or Series
        A row of :func:`distribution_table`.
    draws : str
        What the runs are ("5 seeds × 21 row orders"), put after the count of runs.
    """
    lo_key, hi_key = (k for k in row.keys() if str(k).endswith("%"))
    side = row["paper lies"]
    where = {"inside": "inside the band", "at the edge": "at the edge of the band",
             "below": "below the band", "above": "above the band"}[side]
    what = f" ({draws})" if draws else ""
    return (f"{str(row['data']).capitalize()} data, {row['neurons']} neurons, {row['variant']}: median "
            f"{row['median']:.2g}, {lo_key}–{hi_key} band {row[lo_key]:.2g} – {row[hi_key]:.2g}, all runs "
            f"{row['min']:.2g} – {row['max']:.2g}{what}; the paper's {row['paper MSE']:g} lies {where}: "
            f"{_runs_phrase(row)}. Verdict: **{side_verdict(side, row[lo_key], row[hi_key])}**.")


def plateau_holds(row, share: float = BAND[0]) -> bool:
    """Whether the paper's plateau is reproduced on a row of :func:`plateau_distribution`: flat
    in at least ``share`` of the runs (the report's one rule: one run of ours could have shown
    it, :data:`~tricept_nb.paper.verdicts.RULE`)."""
    share = check_real(share, "share", minimum=0.0, maximum=1.0)
    return bool(int(row["flat runs"]) >= share * int(row["runs"]))


def plateau_sentence(row, *, after: int = RBF["neurons_at_mse_real"], until: int = RBF["max_neurons"],
                     share: float = BAND[0]) -> str:
    """One row of :func:`plateau_distribution` as a whole sentence. For the toolbox (what the
    paper ran) it ends with the verdict on the paper's "no change": reproduced when the MSE stays
    flat in at least ``share`` of the runs (:func:`plateau_holds`); another variant's sentence
    gives its count only (near the threshold, which side a count falls on is the machine's draw)."""
    lo_key, hi_key = (k for k in row.keys() if str(k).endswith("%"))
    flat, n = int(row["flat runs"]), int(row["runs"])
    text = (f"{str(row['data']).capitalize()} data, {row['variant']}: MSE({until})/MSE({after}) has median "
            f"{row['median']:.2g} ({lo_key}–{hi_key}: {row[lo_key]:.2g} – {row[hi_key]:.2g}); it stays flat (falls by "
            f"less than {FLAT_SHARE:.0%}) in {flat} of {n} runs")
    if row["variant"] != "toolbox":
        return text + "."
    holds = plateau_holds(row, share)
    return (text + (f", at least {share:.0%} of them: one run could have shown the paper's plateau" if holds else
                    f", fewer than {share:.0%} of them: one run would hardly show the paper's plateau")
            + f". Verdict on \"no change\": **{REPRODUCED if holds else DIFFERS}**.")


def draws_phrase(study: dict) -> str:
    """What one distribution's runs are: ``"5 seeds × 21 row orders"``."""
    if not isinstance(study, dict) or not {"seeds", "n_draws"} <= set(study):
        raise TypeError("study must be the dict rounding_study returns")
    n = len(study["seeds"])
    return f"{n} seed{'s' * (n != 1)} × {study['n_draws'] + 1} row orders"


def distribution_verdicts(table: pd.DataFrame, *, variant: str = "toolbox", draws: str = "") -> str:
    """A Markdown list, one item per data kind and neuron count of :func:`distribution_table`:
    the sentence of ``variant`` (:func:`distribution_sentence`), then which other variants'
    bands hold the paper's value."""
    table = check_dataframe(table, "table", ("data", "neurons", "variant", "paper lies", "runs above paper",
                                             "runs below paper", "runs"))
    items = []
    for (_, _), grp in table.groupby(["data", "neurons"], sort=False):
        own = grp[grp.variant == variant]
        if own.empty:
            raise ValueError(f"variant={variant!r} is not in the table")
        others = grp[grp.variant != variant]
        holding = others.loc[others["paper lies"].isin(("inside", "at the edge")), "variant"].tolist()
        other = f"the other {len(others)} variants" if len(others) != 1 else "the other variant"
        tail = (f" Of {other}, the band of {', '.join(holding)} holds it." if holding else
                f" No other variant's band holds it either (of all {int(grp['runs'].sum())} runs, "
                f"{int(grp['runs below paper'].sum())} lie below it).")
        items.append(f"- {distribution_sentence(own.iloc[0], draws=draws)}{tail}")
    return "\n".join(items) + "\n"


def repeat_pick_sentence(row, *, variant: str = "toolbox") -> str:
    """One row of :func:`repeat_pick_summary` as a sentence: how often repeats are picked,
    and the scores they win with beside those of genuine picks."""
    n = int(row["runs"])
    by14, by20 = (int(row[f"runs with a repeat by {k}"]) for k in PAPER_AT)
    rep, gen = float(row["score of repeat picks (median)"]), float(row["score of genuine picks (median)"])
    compare = ("higher than" if rep > gen else "lower than") if rep != gen else "equal to"
    return (f"{str(row['data']).capitalize()} data, {variant}: a repeat of a chosen input is picked among the first "
            f"{PAPER_AT[0]} neurons in {by14} of {n} runs and among the first {PAPER_AT[1]} in {by20}, "
            f"{row['repeat picks per run (median)']:g} per run (median; at most {int(row['repeat picks per run (max)'])}). "
            f"A repeat pick wins with a median score of {rep:.2g}, {compare} the {gen:.2g} of the genuine picks "
            "made in the same runs from their first repeat on.")
