"""The search for what the paper ran: every combination of the unknowns it left open, scored by
its four MSEs against the printed ones.

The unknowns: the member of the reconstruction set (the data set,
:mod:`tricept_nb.studies.members`), trainlm's damping scaling (the MATLAB release,
:class:`~tricept_nb.nets.mlp.LMRegressor`), newrb's numerics
(:data:`~tricept_nb.studies.experiments.RBF_VARIANTS`), the rows each network's MSE is over
(:data:`~tricept_nb.studies.members.ROWS`: the 85 % training rows, the test rows, all rows, what
the toolbox itself records, and for the MLP its best validation MSE) and the seed (dividerand's
draw and the MLP's initial weights). A configuration gives four MSEs — the MLP on normalized and
real data, the RBF on normalized data at 20 neurons and on real data at 14 — and its score is
their ratios to the printed ones (ours/printed); the worst ``|log₂ ratio|`` says how far it is
from all four at once (1 is a factor 2).

The grid is exhaustive and small: every run is in :func:`~tricept_nb.studies.members.read_runs`
(the MSE over each set of rows of one fitted model costs only a prediction), so the search reads
a table. Two ways to treat the seed (:func:`search_grid`):

- ``"shared"``: one seed for all four experiments;
- ``"per run"``: each experiment its own seed, as four separate runs of the paper could have had.
  This picks the best of the seeds for each MSE, so it finds a closer configuration by selection
  alone: with enough seeds any value inside the spread of our runs is hit.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..validation import ParameterTypeError, check_choice, check_count, check_dataframe, check_real
from .members import (
    QUANTITIES,
    ROWS,
    SCALINGS,
    check_members,
    check_runs,
    member_dataset,
    rbf_on_all_rows,
    run_member,
)

__all__ = ["SEED_MODES", "CONFIG", "ratio_table", "search_grid", "best_configurations", "within_factor", "frontier",
           "search_finding", "recompute_configuration"]

#: How the seed enters a configuration (see the module's text).
SEED_MODES = ("shared", "per run")

#: The unknowns of a configuration, the columns of :func:`search_grid` that name it.
CONFIG = ("member", "scaling", "variant", "MLP rows", "RBF rows", "seed")

_Q = tuple(QUANTITIES)
_LOG = [f"|log2| {q}" for q in _Q]


def ratio_table(runs: pd.DataFrame) -> pd.DataFrame:
    """Every run's MSE against the printed one: one row per member, printed MSE (``quantity``),
    ``option`` (trainlm scaling or newrb variant), seed and set of rows, with ``MSE``, ``ratio``
    (ours/printed) and ``|log2|``."""
    runs = check_runs(runs)
    out = []
    for quantity, (net, data, neurons, printed) in QUANTITIES.items():
        sub = runs[(runs["network"] == net) & (runs["data"] == data)]
        if net == "RBF":
            sub = sub[sub["neurons"] == neurons]
        for rows in ROWS[net]:
            mse = sub[f"{rows} MSE"].to_numpy(dtype=float)
            out.append(pd.DataFrame({"member": sub["member"].to_numpy(), "quantity": quantity,
                                     "option": sub["option"].to_numpy(), "seed": sub["seed"].to_numpy(),
                                     "rows": rows, "MSE": mse, "ratio": mse / printed,
                                     "|log2|": np.abs(np.log2(mse / printed))}))
    return pd.concat(out, ignore_index=True)


def _wide(ratios: pd.DataFrame, network: str) -> pd.DataFrame:
    # One row per (member, option, rows, seed) of one network, a ratio column per printed MSE.
    qs = [q for q in _Q if QUANTITIES[q][0] == network]
    sub = ratios[ratios["quantity"].isin(qs)]
    wide = sub.pivot_table(index=["member", "option", "rows", "seed"], columns="quantity", values="ratio",
                           aggfunc="first")
    wide = wide[qs].reset_index()
    wide.columns.name = None
    return wide


def search_grid(runs: pd.DataFrame, *, seeds: str = "shared") -> pd.DataFrame:
    """Every configuration of the unknowns and its four ratios (ours/printed).

    Parameters
    ----------
    runs : DataFrame
        As :func:`~tricept_nb.studies.members.member_runs` returns (all members searched).
    seeds : {"shared", "per run"}
        One seed for the four experiments, or each its own (the best of the seeds for each MSE;
        the four seeds are given in ``seed``, in the order of :data:`~tricept_nb.studies.members.QUANTITIES`).

    Returns
    -------
    DataFrame
        Columns ``member, scaling, variant, MLP rows, RBF rows, seed``, one ratio column per printed MSE, their
        ``|log2|`` columns, ``worst |log2|`` and ``worst ratio`` (the ratio farthest from 1); sorted
        best first (by the worst, then by the sum of the ``|log2|``).
    """
    ratios = ratio_table(runs)
    seeds = check_choice(seeds, "seeds", SEED_MODES)
    mlp = _wide(ratios, "MLP").rename(columns={"option": "scaling", "rows": "MLP rows"})
    rbf = _wide(ratios, "RBF").rename(columns={"option": "variant", "rows": "RBF rows"})
    if seeds == "shared":
        grid = mlp.merge(rbf, on=["member", "seed"])
        grid["seed"] = grid["seed"].astype(int).astype(str)
    else:
        parts = []
        for frame, key, rows_key in ((mlp, "scaling", "MLP rows"), (rbf, "variant", "RBF rows")):
            qs = [q for q in _Q if q in frame.columns]
            best = []
            for (member, option, rows), grp in frame.groupby(["member", key, rows_key], sort=False):
                row = {"member": member, key: option, rows_key: rows}
                for q in qs:
                    k = int(np.argmin(np.abs(np.log2(grp[q].to_numpy()))))
                    row[q] = float(grp[q].iloc[k])
                    row[f"seed {q}"] = int(grp["seed"].iloc[k])
                best.append(row)
            parts.append(pd.DataFrame(best))
        grid = parts[0].merge(parts[1], on="member")
        grid["seed"] = [" / ".join(str(r[f"seed {q}"]) for q in _Q) for _, r in grid.iterrows()]
        grid = grid.drop(columns=[f"seed {q}" for q in _Q])
    logs = np.abs(np.log2(grid[list(_Q)].to_numpy(dtype=float)))
    for k, name in enumerate(_LOG):
        grid[name] = logs[:, k]
    grid["worst |log2|"] = logs.max(axis=1)
    grid["worst ratio"] = grid[list(_Q)].to_numpy()[np.arange(len(grid)), logs.argmax(axis=1)]
    grid = grid.assign(_sum=logs.sum(axis=1)).sort_values(["worst |log2|", "_sum"], kind="stable").drop(columns="_sum")
    return grid[[*CONFIG, *_Q, *_LOG, "worst |log2|", "worst ratio"]].reset_index(drop=True)


def _check_grid(grid) -> pd.DataFrame:
    return check_dataframe(grid, "grid", (*CONFIG, *_Q, *_LOG, "worst |log2|"), max_rows=10**7)


def best_configurations(grid: pd.DataFrame, k: int = 10) -> pd.DataFrame:
    """The ``k`` configurations of ``grid`` (:func:`search_grid`) closest to all four printed MSEs."""
    grid = _check_grid(grid)
    k = check_count(k, "k", maximum=10**6)
    order = np.lexsort((grid[_LOG].sum(axis=1).to_numpy(), grid["worst |log2|"].to_numpy()))
    return grid.iloc[order[:k]].reset_index(drop=True)


def within_factor(grid: pd.DataFrame, factor: float = 2.0) -> pd.DataFrame:
    """The configurations of ``grid`` whose four MSEs all lie within ``factor`` of the printed ones."""
    grid = _check_grid(grid)
    factor = check_real(factor, "factor", minimum=1.0, exclusive_minimum=True)
    return grid[grid["worst |log2|"] <= np.log2(factor)].reset_index(drop=True)


def frontier(grid: pd.DataFrame) -> pd.DataFrame:
    """The Pareto frontier of ``grid``: the configurations no other one is at least as close to
    on all four printed MSEs and closer to on one (in ``|log2 ratio|``), best first."""
    grid = _check_grid(grid)
    logs = grid[_LOG].to_numpy(dtype=float)
    # In order of the sum: a configuration can only be dominated by one before it, so each is
    # compared with the frontier found so far.
    front: list[int] = []
    for i in np.lexsort((np.arange(len(logs)), logs.sum(axis=1))):
        if front:
            f = logs[front]
            if np.any(np.all(f <= logs[i], axis=1) & np.any(f < logs[i], axis=1)):
                continue
        front.append(int(i))
    keep = np.zeros(len(grid), dtype=bool)
    keep[front] = True
    return best_configurations(grid[keep], k=int(keep.sum()))


def _ratio_text(row: pd.Series) -> str:
    return ", ".join(f"{q} {row[q]:.2g}" for q in _Q)


def search_finding(grid: pd.DataFrame, factor: float = 2.0) -> str:
    """The search's outcome in words: how many configurations were searched, whether any gives
    all four printed MSEs within ``factor``, and the closest with its four ratios."""
    grid = _check_grid(grid)
    factor = check_real(factor, "factor", minimum=1.0, exclusive_minimum=True)
    hits = within_factor(grid, factor)
    best = best_configurations(grid, 1).iloc[0]
    where = (f"member {best['member']}, trainlm scaling {best['scaling']!r}, newrb {best['variant']!r}, "
             f"MLP MSE over the {best['MLP rows']!r} rows, RBF over the {best['RBF rows']!r} rows, "
             f"seed {best['seed']}")
    text = f"Of {len(grid):,} configurations, "
    if len(hits):
        text += (f"{len(hits)} give all four printed MSEs within a factor {factor:g}. The closest ({where}) gives "
                 f"the ratios ours/printed {_ratio_text(best)}.")
    else:
        text += (f"none gives all four printed MSEs within a factor {factor:g}. The closest ({where}) is off by a "
                 f"factor {2 ** best['worst |log2|']:.3g} at worst; its ratios ours/printed: {_ratio_text(best)}.")
    return text


def recompute_configuration(members: pd.DataFrame, config) -> dict:
    """The four ratios (ours/printed) of one configuration, recomputed from scratch: the member's
    data set rebuilt and the four networks trained again.

    Parameters
    ----------
    members : DataFrame
        As :func:`~tricept_nb.studies.members.read_members` returns.
    config : Series or dict
        The columns of :data:`CONFIG`; ``seed`` an int, or four ints joined by ``" / "``, as
        :func:`search_grid` gives them.
    """
    members = check_members(members)
    if not hasattr(config, "__getitem__") or isinstance(config, str):
        raise ParameterTypeError(f"config={config!r:.80} must be a row of search_grid (Series or dict)")
    missing = [k for k in CONFIG if k not in config]
    if missing:
        raise ValueError(f"config lacks {missing}")
    check_choice(config["scaling"], "scaling", SCALINGS)
    rows = {net: check_choice(config[f"{net} rows"], f"{net} rows", ROWS[net]) for net in ("MLP", "RBF")}
    seeds = [int(s) for s in str(config["seed"]).split(" / ")]
    if len(seeds) == 1:
        seeds = seeds * len(_Q)
    if len(seeds) != len(_Q) or min(seeds) < 0:
        raise ValueError(f"seed={config['seed']!r} must be one seed >= 0 or {len(_Q)} joined by ' / '")
    df = member_dataset(members, config["member"])
    out = {}
    for (quantity, (net, data, neurons, printed)), seed in zip(QUANTITIES.items(), seeds, strict=True):
        option = config["scaling"] if net == "MLP" else config["variant"]
        if net == "RBF" and rows[net] == "fit":
            mse = rbf_on_all_rows(df, normalized=data == "normalized", option=option)[neurons]
        else:
            runs = run_member(df, net, normalized=data == "normalized", seed=seed, option=option)
            mse = next(r for r in runs if r["neurons"] == (neurons or 0))[f"{rows[net]} MSE"]
        out[quantity] = float(mse / printed)
    return out
