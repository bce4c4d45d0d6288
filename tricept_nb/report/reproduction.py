"""The reproduction report: every claim and printed number of the paper's Sections 2–4, one row
each, with what this companion measured and a verdict.

Every value comes from the same (cached) computations the chapters run, called with the same
arguments, so the report is regenerated with them and never typed by hand.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from ..nets.mlp import LMRegressor
from ..nets.rbf import NewRBRegressor
from ..paper import trajectory
from ..paper.data import INPUT_COLUMNS, TARGET_COLUMNS, make_dataset
from ..paper.printed import GOAL_ERROR, MLP, N_SAMPLES, RBF, TABLE1, TABLE2, TABLE_COLUMNS, TABLE_ROWS
from ..paper.reconstruction import fit_geometry
from ..paper.verdicts import (
    BAND,
    DIFFERS,
    MATCHED,
    NOT_TESTABLE,
    REPRODUCED,
    RULE,
    USED,
    VERDICTS,
    WRONG,
    band_side,
    check_verdict,
    judge,
    side_phrase,
)
from ..pipeline.cache import cached
from ..pipeline.provenance import read_manifest
from ..pipeline.timing import best_time
from ..robot import symbolic
from ..robot.geometry import TriceptGeometry
from ..studies import experiments as ex
from ..studies import members, rounding
from ..studies.forward import MACHINING_ACCURACY_MM
from ..studies.learning import reach_phrase
from ..text import as_printed
from ..validation import check_dataframe

__all__ = ["chapter_results", "reproduction_table", "timing_table", "figure_manifest_markdown", "to_markdown",
           "BADGES", "badge", "section_of", "verdict_counts", "summary_markdown", "equation_rows", "table_rows",
           "network_ranges", "toolbox_repeats", "rbf_rows", "beyond_rows", "report_rows", "headline_table",
           "reconstruction_frequencies",
           "rule_markdown", "HEADLINE", "FITTED_CELLS", "MSE_USED", "SUMMARY_GROUPS", "BREAKPOINT_EPOCHS"]

SEEDS = [0, 1, 2, 3, 4]


def chapter_results() -> dict:
    """The chapters' results, from the cache when the chapters ran first."""
    df = make_dataset(TriceptGeometry.paper_fit(), N_SAMPLES)
    from ..studies.speed import speed_report

    spreads = (RBF["spread_normalized"], RBF["spread_real"])
    return {
        "df": df,
        "mlp": cached(ex.run_seeds, df, "MLP", SEEDS, epochs=222, hidden=5),
        "mlp_sum": cached(ex.run_seeds, df, "MLP", SEEDS, epochs=222, hidden=5, jacobian_scaling="sum"),
        "rbf": cached(ex.run_seeds, df, "RBF", SEEDS, neurons=20, spread=spreads),
        # Chapter 4's call, argument for argument (the cache key): newrb over seeds × row orders.
        "rounding": cached(rounding.rounding_study, df, SEEDS, rounding.N_DRAWS, neurons=20, spread=spreads,
                           n_jobs=rounding.N_JOBS),
        "fits": cached(fit_geometry, equations="derived", passive_leg="fixed"),
        "printed_fits": cached(fit_geometry, equations="printed", passive_leg="fixed"),
        "speed": cached(speed_report, "paper_fit", n_batch=1000000, seed=0),
        # Chapter 10's reconstruction set (its call, for the cache) and the member runs on file.
        "member_cells": cached(members.member_cells, members.read_members()),
        "member_runs": members.read_runs(),
        **_beyond_results(),
    }


#: The beyond-the-paper studies as chapters 11–13 run them by default (the same calls, so the
#: report reads their cache).
BEYOND_GEOMETRIES = ("paper_fit", "machine_size")


def _beyond_results() -> dict:
    from ..studies import compiled, conditioning, learning

    return {
        "conditioning": {g: cached(conditioning.conditioning_study, g, 20000, 61, 0) for g in BEYOND_GEOMETRIES},
        "learning": {g: cached(learning.learning_curves, g, [5, 10, 20], [500, 2000], [10, 25, 50, 100, 200, 400],
                               [250, 500], 0, 200, 1.0, 20000, 1) for g in ("machine_size", "paper_fit")},
        "compiled": cached(compiled.compiled_speed_report, "paper_fit", n_batch=1000000, seed=0),
    }


def _g(x) -> str:
    # The paper's value as the paper prints it ("470.2868", "6649422", "1.6e-9").
    return as_printed(x) if isinstance(x, (int, float, np.integer, np.floating)) else str(x)


def _judged(rows: list[dict]) -> list[dict]:
    # Every row's verdict, by the one rule from its evidence.
    for row in rows:
        row["verdict"] = judge(row["evidence"])
    return rows


def equation_rows() -> list[dict]:
    """The report's rows for the paper's equations: one per derived equation, errata marked *cannot be right as printed*."""
    errata = symbolic.errata()
    closure = symbolic.leg_length_from_loop_closure()["check"] == 0
    rows = []

    def by(eq):
        return [e for e in errata if e.equation == eq]

    for eq, text in (("(1)", "loop closure of leg i"), ("(8)", "joint positions A")):
        found = by(eq)
        rows.append({"item": f"Eq. {eq}", "paper": text, "companion": "; ".join(
            f"{e.term}: {e.explanation}" for e in found) or "as printed",
            "evidence": {"kind": "erratum"} if found else {"kind": "claim", "holds": True}})
    rows.insert(1, {"item": "Eq. (2)", "paper": "leg length from (1) dotted with n_li",
                    "companion": "follows from (1) corrected (l_i n_li); l_i² = v_iᵀv_i checked symbolically"
                    if closure else "does not follow", "evidence": {"kind": "claim", "holds": bool(closure)}})
    defs = {"(3)": "tansig, used by LMRegressor(activation='tansig')",
            "(4)": "logsig, LMRegressor(activation='logsig')",
            "(5)": "RBF output; NewRBRegressor adds the bias newrb has",
            "(6)": "Gaussian; newrb's radbas is (6) with β = (0.8326/spread)²",
            "(7)": "holds for any β > 0"}
    for eq, text in defs.items():
        rows.append({"item": f"Eq. {eq}", "paper": "definition", "companion": text, "evidence": {"kind": "definition"}})
    rows.append({"item": "Eq. (9)", "paper": "base joints B",
                 "companion": "as printed; b is the side length, not the radius (see text errata)",
                 "evidence": {"kind": "claim", "holds": True}})
    for eq in ("(10)", "(11)", "(12)"):
        found = by(eq)
        rows.append({"item": f"Eq. {eq}", "paper": f"q{int(eq[1:-1]) - 9}²",
                     "companion": "; ".join(f"{e.term}: printed {e.printed}, derived {e.derived}" for e in found)
                     or "equals |A_i − B_i|²",
                     "evidence": {"kind": "erratum"} if found else {"kind": "claim", "holds": True}})
    rows.sort(key=lambda r: int(r["item"][5:-1]))
    for e in errata:
        if e.equation.startswith("text") or "Figure" in e.equation:
            rows.append({"item": e.equation, "paper": e.printed, "companion": f"{e.derived}: {e.explanation}",
                         "evidence": {"kind": "erratum"}})
    return _judged(rows)


#: The cells of Table 1 the reconstruction was fitted to (chapter 2): the extremes of the legs
#: (the geometry), the input ranges (the trajectory's strokes), the inputs' means and variances
#: (the trajectory's durations). Table 2's extremes are 0 and 1 by min–max scaling.
FITTED_CELLS = {
    **{("1", row, stat): "the geometry was fitted to the legs' extremes"
       for row in ("q1", "q2", "q3") for stat in ("min", "max")},
    **{("1", row, stat): "the trajectory's strokes span the printed input ranges"
       for row in ("theta", "psi", "c") for stat in ("min", "max")},
    **{("1", row, stat): "the trajectory's durations were fitted to it"
       for row in ("theta", "psi", "c") for stat in ("mean", "variance")},
    **{("2", row, stat): "0 and 1 by min–max scaling" for row in TABLE_ROWS for stat in ("min", "max")},
}


def table_rows(df: pd.DataFrame) -> list[dict]:
    """The report's rows for Tables 1 and 2: each printed cell beside ours from ``df`` (the data set),
    with its evidence: a misprint (:func:`~tricept_nb.paper.trajectory.printed_table_flags`), a
    cell the reconstruction was fitted to (:data:`FITTED_CELLS`), or a prediction held to the
    printed precision."""
    values = df[list(INPUT_COLUMNS + TARGET_COLUMNS)].to_numpy()
    ours = {"1": trajectory.statistics_table(values), "2": trajectory.normalized_statistics_table(values)}
    printed = {"1": TABLE1, "2": TABLE2}
    flags = trajectory.printed_table_flags()
    flagged = {(r.table, r.row, r.statistic): r.reason for r in flags.itertuples()}
    rows = []
    for table in ("1", "2"):
        for row in TABLE_ROWS:
            for stat in TABLE_COLUMNS:
                p = printed[table][row][stat]
                o = float(ours[table].loc[row, stat])
                key = (table, row, stat)
                if key in flagged:
                    evidence, note = {"kind": "erratum"}, flagged[key]
                elif key in FITTED_CELLS:
                    evidence, note = {"kind": "fitted"}, f"difference {o - float(p):+.4g}; {FITTED_CELLS[key]}"
                else:
                    tol = {"min": 0.05, "max": 0.05, "mean": 0.05, "median": 0.5}.get(stat, 0.01 * abs(float(p)))
                    if table == "2":
                        tol = 0.002
                    evidence = {"kind": "value", "printed": float(p), "ours": o, "tolerance": float(tol)}
                    note = f"difference {o - float(p):+.4g} (tolerance {tol:.2g})" + (
                        "" if judge(evidence) == REPRODUCED else "; depends on the unknown trajectory")
                rows.append({"item": f"Table {table}, {row} {stat}", "paper": _g(p), "companion": f"{o:.6g}; {note}",
                             "evidence": evidence})
    return _judged(rows)


def _kink(curve: np.ndarray, start: int) -> int:
    # Epoch of the largest change of slope of log10(MSE), from `start` on.
    slope = np.diff(np.log10(np.maximum(curve, 1e-300)))
    return int(np.argmax(np.abs(np.diff(slope[start:]))) + start + 1)


#: Which MSE the report holds against the paper's, for both networks (:func:`rule_markdown` says why).
MSE_USED = "training MSE"


def _mlp_runs(res: dict, data: str) -> list:
    return [r for runs in (res["mlp"], res["mlp_sum"]) for r in runs if r.data == data]


def network_ranges(res: dict) -> list[dict]:
    """The networks' MSE against the paper's, one dict per network and kind of data: the
    training MSE (:data:`MSE_USED`) over our runs — the MLP over seeds and both trainlm
    scalings, the RBF at the paper's neuron counts over seeds × row orders as the toolbox runs it
    (rounding decides it) — with ``lo`` and ``hi`` the band's quantiles
    (:data:`~tricept_nb.paper.verdicts.BAND`), ``side`` where the paper's value lies against it
    (:func:`~tricept_nb.paper.verdicts.band_side`), ``values`` the runs, and for the RBF the
    newrb variants whose band holds the paper's value."""
    out = []
    for data, key in (("normalized", "mse_normalized"), ("real", "mse_real")):
        values = [float(r.train_mse) for r in _mlp_runs(res, data)]
        lo, hi = (float(q) for q in np.quantile(values, BAND))
        paper = MLP[key]
        out.append({"network": "MLP", "data": data, "neurons": None, "paper": paper, "lo": lo, "hi": hi,
                    "median": float(np.median(values)), "side": band_side(paper, values), "values": values,
                    "runs": len(values), "above": int(np.sum(np.asarray(values) > paper)),
                    "reached by": [], "variants": 2})
    out += _rbf_distribution(res["rounding"])
    return out


def _rbf_distribution(study: dict) -> list[dict]:
    # The RBF rows of network_ranges, from a rounding study.
    table = rounding.distribution_table(study["runs"])
    runs = study["runs"]
    lo_key, hi_key = (f"{q:.0%}" for q in rounding.QUANTILES)
    out = []
    for data, n in (("normalized", RBF["max_neurons"]), ("real", RBF["neurons_at_mse_real"])):
        grp = table[(table.data == data) & (table.neurons == n)]
        tb = grp[grp.variant == "toolbox"].iloc[0]
        reached = grp.loc[grp["verdict"] == REPRODUCED, "variant"].tolist()
        values = runs[(runs.data == data) & (runs.neurons == n) & (runs.variant == "toolbox")].sort_values(
            ["seed", "draw"])["train MSE"].astype(float).tolist()
        out.append({"network": "RBF", "data": data, "neurons": n, "paper": float(tb["paper MSE"]),
                    "lo": float(tb[lo_key]), "hi": float(tb[hi_key]), "median": float(tb["median"]),
                    "side": tb["paper lies"], "runs": int(tb["runs"]), "above": int(tb["runs above paper"]),
                    "below": int(tb["runs below paper"]), "reached by": reached, "variants": len(grp),
                    "draws": rounding.draws_phrase(study), "values": values})
    return out


def toolbox_repeats(res: dict) -> tuple[int, int]:
    """Fewest and most repeat picks of newrb as the toolbox runs it, in 20 neurons, over seeds ×
    row orders and both kinds of data."""
    runs = res["rounding"]["runs"]
    picks = runs.loc[(runs.variant == "toolbox") & (runs.neurons == RBF["max_neurons"]), "repeat picks"]
    return int(picks.min()), int(picks.max())


def _band_text(r: dict) -> str:
    return f"5–95 % of {r['runs']} runs {r['lo']:.2g} – {r['hi']:.2g}"


def rbf_rows(study: dict) -> list[dict]:
    """The report's RBF MSE rows and the plateau row, each stating its frequency over seeds ×
    row orders, with their evidence (a band, a share of runs)."""
    rows = []
    for r in _rbf_distribution(study):
        others = [v for v in r["reached by"] if v != "toolbox"]
        reached = (f"; of the other newrb variants, the band of {', '.join(others)} reproduces it" if others
                   else f"; no band of the {r['variants']} newrb variants reproduces it")
        rows.append({"item": f"RBF MSE, {r['data']} data, {r['neurons']} neurons", "paper": _g(r["paper"]),
                     "companion": f"{MSE_USED} as the toolbox runs it, {r['runs']} runs ({r['draws']}): median "
                                  f"{r['median']:.2g}, 5–95 % {r['lo']:.2g} – {r['hi']:.2g}; the paper's value lies "
                                  f"{side_phrase(r['side'])} that band, below {r['above']} of the {r['runs']} runs" + reached
                                  + " (chapter 4, What rounding decides)",
                     # The toolbox is what the paper ran; the other variants qualify the verdict.
                     "evidence": {"kind": "band", "printed": r["paper"], "runs": r["values"]},
                     "short": f"{_band_text(r)} ({r['draws']})"})
    runs = study["runs"]
    n_after, n_until = RBF["neurons_at_mse_real"], RBF["max_neurons"]
    plateau = rounding.plateau_distribution(runs)
    real = plateau[plateau.data == "real"].set_index("variant")
    tb, st = real.loc["toolbox"], real.loc["stable selection"]
    flat = rounding.plateau_flags(runs)
    rows.append({"item": "RBF plateau, Section 4.3", "paper": f"no change after {n_after} neurons (real data)",
                 "companion": f"MSE({n_until})/MSE({n_after}) as the toolbox runs it, {tb['runs']} runs "
                              f"({rounding.draws_phrase(study)}): median {tb['median']:.2g}, 5–95 % "
                              f"{tb['5%']:.2g} – {tb['95%']:.2g}; flat (less than {ex.FLAT_SHARE:.0%} lower) in "
                              f"{tb['flat runs']} of them; with the stable selection median {st['median']:.2g}, flat "
                              f"in {st['flat runs']} (chapter 4, What rounding decides)",
                 "evidence": {"kind": "share", "holds": flat},
                 "short": f"flat in {int(tb['flat runs'])} of {int(tb['runs'])} runs ({rounding.draws_phrase(study)})"})
    return _judged(rows)


#: How close to the printed epoch a run's breakpoint must fall to show the paper's.
BREAKPOINT_EPOCHS = 2


def reconstruction_frequencies(res: dict) -> dict[str, dict]:
    """Per printed MSE (a key of :data:`~tricept_nb.studies.members.QUANTITIES`): its verdicts over
    the reconstruction set of chapter 10 (:func:`~tricept_nb.studies.members.verdict_frequencies`
    over the members within :data:`~tricept_nb.studies.members.TOLERANCE`), as a dict."""
    summary = members.reconstruction_set(res["member_cells"], members.TOLERANCE)
    freq = members.verdict_frequencies(members.member_verdicts(res["member_runs"], members.judged_members(summary)))
    return {r["quantity"]: r for r in freq.to_dict("records")}


def _over_members(freq: dict[str, dict], quantity: str) -> tuple[str, str]:
    # The companion's and the headline's words on one printed MSE over the reconstruction set.
    r = freq[quantity]
    n = r["members"]
    sides = ", ".join(f"{side.removesuffix(' of')} in {r[f'paper {side}']}"
                      for side in ("below", "inside or at the edge of", "above") if r[f"paper {side}"])
    depends = "depends on the reconstruction" if r["depends on the reconstruction"] else \
        "does not depend on the reconstruction"
    long = (f"; over the {n} reconstructions that fit Table 1 (chapter 10, What the paper ran) the paper's value "
            f"lies {sides} of their bands ({r['verdicts']}): the verdict {depends}")
    return long, f"; {depends} ({n} reconstructions: {r['verdicts']})"


def _network_rows(res: dict) -> list[dict]:
    rows = []
    freq = reconstruction_frequencies(res)
    for r in network_ranges(res):
        if r["network"] != "MLP":
            continue
        long, short = _over_members(freq, f"MLP, {r['data']}")
        companion = (f"{MSE_USED} over {len(SEEDS)} seeds and both trainlm scalings: median {r['median']:.2g}, "
                     f"{_band_text(r)}; the paper's value lies {side_phrase(r['side'])} that band (chapter 3, Which trainlm)"
                     + long)
        rows.append({"item": f"MLP MSE, {r['data']} data", "paper": _g(r["paper"]), "companion": companion,
                     "evidence": {"kind": "band", "printed": r["paper"], "runs": r["values"]},
                     "short": f"{_band_text(r)} ({len(SEEDS)} seeds × 2 trainlm scalings)" + short})
    rbf = rbf_rows(res["rounding"])
    # The printed RBF MSEs by the item rbf_rows gives their rows.
    printed = {f"RBF MSE, {data} data, {neurons} neurons": q
               for q, (net, data, neurons, _) in members.QUANTITIES.items() if net == "RBF"}
    for row in rbf[:-1]:
        if row["item"] in printed:
            long, short = _over_members(freq, printed[row["item"]])
            row["companion"] += long
            row["short"] += short
    rows += rbf[:-1]
    normalized = [r for r in res["mlp"] if r.data == "normalized"]
    falls = [(m.loss_curve_[0] / m.loss_curve_[10], m.loss_curve_[10] / m.loss_curve_[-1])
             for m in (r.model for r in normalized)]
    rows.append({"item": "MLP curve, Section 4.2", "paper": "rapid fall over the first 10 epochs, then mild slope",
                 "companion": "MSE falls " + ", ".join(f"{a:.3g}×" for a, _ in falls) + " in 10 epochs and "
                              + ", ".join(f"{b:.3g}×" for _, b in falls) + " in the remaining epochs, per seed",
                 "evidence": {"kind": "share", "holds": [bool(a > b) for a, b in falls]}})
    printed_epoch = MLP["breakpoint_epoch_normalized"]
    kinks = [_kink(r.model.loss_curve_, 20) for r in normalized]
    near = [abs(k - printed_epoch) <= BREAKPOINT_EPOCHS for k in kinks]
    rows.append({"item": "MLP breakpoint, Section 4.2", "paper": f"a breakpoint at epoch {printed_epoch}",
                 "companion": "largest change of slope of log MSE after epoch 20, per seed: epochs "
                              + ", ".join(str(k) for k in kinks)
                              + f"; within {BREAKPOINT_EPOCHS} epochs of the paper's in {sum(near)} of {len(near)}; "
                              "each where μ drops by a decade",
                 "evidence": {"kind": "share", "holds": near},
                 "short": f"epochs {', '.join(str(k) for k in kinks)} over {len(kinks)} seeds"})
    rows.append(rbf[-1])
    for r in ex.fractions_table(res["mlp"] + res["rbf"]).itertuples(index=False):
        per_run = ex.fraction_holds(res["mlp"] + res["rbf"], r.network, r.data, r.paper)
        rows.append({"item": f"Section 4.4, {r.network} {r.data}, {r.paper}", "paper": r.paper,
                     "companion": f"share of test errors below the level: median {r[3]:.3f} (range {r.range}); the "
                                  f"claim holds in {sum(per_run)} of {len(per_run)} runs",
                     "evidence": {"kind": "share", "holds": per_run},
                     "short": f"share below: median {r[3]:.3f} ({r.range}); holds in {sum(per_run)} of {len(per_run)} runs"})
    speed = res["speed"]
    errors = {m: e for m, e in zip(speed["method"], speed["max |error| [mm]"], strict=True) if "MLP" in m or "RBF" in m}
    rows.append({"item": "'proper accuracy' (Abstract, Section 5)", "paper": f"goal error {GOAL_ERROR:g}",
                 "companion": "max |error| over the workspace box: " + ", ".join(
                     f"{m} {e:.3g} mm" for m, e in errors.items()) + f": off the training trajectory, against a "
                     f"machining accuracy of {MACHINING_ACCURACY_MM * 1000:g} µm",
                 "evidence": {"kind": "claim", "holds": bool(max(errors.values()) <= MACHINING_ACCURACY_MM)},
                 "short": "max |error| over the box: " + ", ".join(f"{m.split()[0]} {e:.2g} mm" for m, e in errors.items())})
    rows.append({"item": "goal error, Section 4", "paper": "errors below 1e-3 are 'ideal'",
                 "companion": "1e-3 is compared with MSEs in normalized units and in mm²; 1e-3 mm² is an RMS "
                              "error of 32 µm, 1e-3 normalized² one of 6 mm: one level for two units",
                 "evidence": {"kind": "erratum"}})
    rows += beyond_rows(res)
    return _judged(rows)


def beyond_rows(res: dict) -> list[dict]:
    """Chapters 11–12: what a surrogate would need, and where the workspace is ill-conditioned."""
    rows = []
    if "learning" in res:
        parts, paper_sized = [], []
        for g, curves in res["learning"].items():
            for target in (0.01, 0.001):
                # newrb's results are read against a threshold only beyond rounding's reach.
                parts.append(f"{g}, {target * 1000:g} µm: {reach_phrase(curves, target)}")
            mlp5 = curves[(curves["network"] == "MLP") & (curves["size"] == MLP["hidden_neurons"])]
            paper_sized.append(bool(len(mlp5)) and float(mlp5["max |error| [mm]"].min()) <= MACHINING_ACCURACY_MM)
        rows.append({"item": "'proper accuracy', what it would take (chapter 12)",
                     "paper": "the networks replace the kinematics with proper accuracy",
                     "companion": "trained on poses of the whole box, the smallest network reaching a maximum error "
                                  "over the box of: " + "; ".join(parts),
                     "evidence": {"kind": "claim", "holds": all(paper_sized)}})
    if "conditioning" in res:
        parts = []
        for g, study in res["conditioning"].items():
            k = study["per_pose"]["κ"]
            rho = study["correlations"]["MLP pose error [mm]"]
            parts.append(f"{g}: κ {k.min():.3g} – {k.max():.3g}, rank correlation of the MLP's pose error with κ "
                         f"{rho:+.2f}")
        rows.append({"item": "Section 4: the workspace's conditioning (chapter 11)", "paper": "not discussed",
                     "companion": "condition number of the inverse-kinematics Jacobian over the box: "
                                  + "; ".join(parts),
                     "evidence": {"kind": "untestable"}})
    return _judged(rows)


def _figure_rows(res: dict) -> list[dict]:
    fits = res["fits"]
    best = min(f.max_residual for f in fits)
    a = TriceptGeometry.paper_fit().a
    return _judged([
        {"item": "Figure 1", "paper": "Tricept whose passive leg turns with the platform",
         "companion": "redrawn in both models; (8) models a passive leg kept vertical",
         "evidence": {"kind": "claim", "holds": False}},
        {"item": "Figures 2, 3", "paper": "generic network schemes", "companion":
         "drawn from the trained networks, weights as line widths and colours (chapters 3, 4)",
         "evidence": {"kind": "untestable"}},
        {"item": "Figure 4", "paper": "distribution of θ, ψ, C", "companion":
         "regenerated from the reconstructed trajectory; the paper's path is not described",
         "evidence": {"kind": "untestable"}},
        {"item": "Figures 5a, 5b, 6a, 6b", "paper": "MSE curves", "companion":
         "regenerated with test curves and the spread over seeds (chapters 3–4); levels as in the MSE rows",
         "evidence": {"kind": "untestable"}},
        {"item": "Figure 7", "paper": "four error histograms, 7(a)–(b) captioned RBF", "companion":
         "regenerated; the caption cannot be right: 7(a)–(b) must be the MLP (four simulations, two networks)",
         "evidence": {"kind": "erratum"}},
        {"item": "Section 4: dimensions", "paper": "not stated", "companion":
         f"fitted to Table 1's extremes: best residual {best:.2g} mm (extremes alone: several solutions); only a "
         f"{a:.2g} mm platform also matches the means", "evidence": {"kind": "untestable"},
         "short": f"not printed; only a {a:.2g} mm moving platform fits Table 1"},
        {"item": "Section 4: 4818 samples", "paper": str(N_SAMPLES), "companion": f"{len(res['df'])} samples",
         "evidence": {"kind": "value", "printed": float(N_SAMPLES), "ours": float(len(res["df"])), "tolerance": 0.0}},
        {"item": "Section 4.1: settings", "paper": f"MLP {MLP['hidden_neurons']} neurons, {MLP['epochs']} epochs; RBF "
         f"≤ {RBF['max_neurons']} neurons, spread {RBF['spread_normalized']:g} / {RBF['spread_real']:g}",
         "companion": "used as printed", "evidence": {"kind": "definition"}},
    ])


def _check_results(results) -> dict:
    # What chapter_results returns: a dict holding at least these entries.
    need = ("df", "mlp", "rbf", "fits", "printed_fits", "speed")
    if not isinstance(results, dict) or any(k not in results for k in need):
        raise TypeError(f"results must be None or the dict chapter_results() returns (keys {need}), "
                        f"not {type(results).__name__}")
    return results


def report_rows(results: dict | None = None, *, timing: bool = True) -> list[dict]:
    """Every row of the report — the equations, figures, numbers and claims, Tables 1–2 cell by
    cell and (with ``timing``) the speed claims — each a dict with ``item``, ``paper``,
    ``companion``, its ``evidence`` and the ``verdict`` :func:`~tricept_nb.paper.verdicts.judge`
    gives that evidence; headline rows also have a ``short`` account of ours."""
    res = chapter_results() if results is None else _check_results(results)
    rows = equation_rows() + _figure_rows(res) + _network_rows(res) + table_rows(res["df"])
    if timing:
        rows += _timing_rows(res)
    return _judged(rows)


def reproduction_table(results: dict | None = None, *, timing: bool = False) -> pd.DataFrame:
    """One row per equation, table cell, figure and number of Sections 2–4, with the verdict
    (:func:`report_rows`; ``timing`` adds the speed claims)."""
    return pd.DataFrame(report_rows(results, timing=timing), columns=["item", "paper", "companion", "verdict"])


def timing_table(results: dict | None = None) -> pd.DataFrame:
    """The claims about speed, with this machine's timings (volatile, unlike the other rows)."""
    res = chapter_results() if results is None else _check_results(results)
    return pd.DataFrame(_timing_rows(res), columns=["item", "paper", "companion", "verdict"])


def _timed(rows: list[dict]) -> list[dict]:
    # The speed rows carry this machine's timings: marked, so that a page can set them apart.
    for row in rows:
        row["timing"] = True
    return rows


def _timing_rows(res: dict) -> list[dict]:
    speed = res["speed"]
    one = dict(zip(speed["method"], speed["vs closed form (one)"], strict=True))
    batch = dict(zip(speed["method"], speed[[c for c in speed.columns if c.startswith("vs closed form (batch")][0]],
                     strict=True))
    nets = ("MLP 3-5-3", "RBF 20 neurons")
    fastest = min(min(one[m] for m in nets), min(batch[m] for m in nets))
    split = ex.make_split(res["df"], normalized=True, seed=0)
    t_mlp, _ = best_time(lambda: LMRegressor(max_epochs=222, random_state=0).fit(split.x_train, split.y_train), 1)
    t_rbf, _ = best_time(lambda: NewRBRegressor(spread=2.0, max_neurons=20).fit(split.x_train, split.y_train), 1)
    faster = ("a network is over twice as fast as the closed form somewhere" if fastest <= 0.5 else
              "no network is even twice as fast as the exact closed form" if fastest < 1 else
              "every network is slower than the exact closed form")
    rows = [
        {"item": "Section 5: speed", "paper": "networks 'considerably faster than robot's normal kinematic calculation'",
         "companion": f"one pose: MLP {one['MLP 3-5-3']:.2f}×, RBF {one['RBF 20 neurons']:.2f}× the closed form's time; "
                      f"10^6 poses: MLP {batch['MLP 3-5-3']:.2f}×, RBF {batch['RBF 20 neurons']:.2f}×; {faster}",
         "evidence": {"kind": "claim", "holds": bool(fastest <= 0.5)},
         "short": f"one pose: MLP {one['MLP 3-5-3']:.2f}×, RBF {one['RBF 20 neurons']:.2f}× the closed form's time"}]
    if "compiled" in res:
        comp = res["compiled"]
        ratios = {m: r for m, r in zip(comp["method"], comp["vs closed form (loop)"], strict=True)
                  if "closed form" not in m}
        rows.append({
            "item": "Section 5: speed, compiled (chapter 13)",
            "paper": "networks 'considerably faster than robot's normal kinematic calculation'",
            "companion": "numba, in a compiled loop: " + ", ".join(f"{m} {r:.2f}× the closed form's time"
                                                                   for m, r in ratios.items()),
            "evidence": {"kind": "claim", "holds": bool(min(ratios.values()) < 0.5)},
            "short": "compiled: " + ", ".join(f"{m.split()[0]} {r:.2f}×" for m, r in ratios.items()) + " the closed form's time"})
    rows.append({"item": "Section 3: RBF trains faster", "paper": "RBF networks usually train much faster than an MLP",
                 "companion": f"fit on the normalized data: newrb (20 neurons) {t_rbf:.2f} s, trainlm (222 epochs) "
                              f"{t_mlp:.2f} s",
                 "evidence": {"kind": "claim", "holds": bool(t_rbf < 0.5 * t_mlp)}})
    return _timed(_judged(rows))


def figure_manifest_markdown() -> str:
    """The figure manifest as a Markdown table, each figure linked to the cell that draws it."""
    manifest = read_manifest()
    # Three columns, the chapter by name: the table fits the book's column.
    lines = ["| figure | drawn in | parameters; commit |", "|---|---|---|"]
    for name, entry in manifest.items():
        nb = entry["notebook"]
        chapter = f"[{Path(nb).stem}]({Path(nb).name})" if nb else "?"
        params = ", ".join(f"{k}={v}" for k, v in entry["parameters"].items())
        lines.append(f"| {{ref}}`{entry['file']} <{name}>` | {chapter} | {params}; `{entry['commit']}` |")
    return "\n".join(lines) + "\n"


#: The colour of each verdict's badge in the book (sphinx-design's badge roles).
BADGES = {REPRODUCED: "success", DIFFERS: "warning", WRONG: "danger", NOT_TESTABLE: "info",
          USED: "secondary", MATCHED: "secondary"}

# Where each row is computed: an item (exact, else its start) → chapter[#section].
_SECTIONS = {
    "Eq. (1)": "01_kinematics.ipynb#loop-closure-eqs-1-and-2",
    "Eq. (2)": "01_kinematics.ipynb#loop-closure-eqs-1-and-2",
    "Eq. (3)": "03_mlp.ipynb", "Eq. (4)": "03_mlp.ipynb",
    "Eq. (5)": "04_rbf.ipynb", "Eq. (6)": "04_rbf.ipynb", "Eq. (7)": "04_rbf.ipynb",
    "Eq. (8)": "01_kinematics.ipynb#the-joint-positions-eq-8-and-the-base-eq-9",
    "Eq. (9)": "01_kinematics.ipynb#the-joint-positions-eq-8-and-the-base-eq-9",
    "Eq. (10)": "01_kinematics.ipynb#the-leg-lengths-eqs-1012",
    "Eq. (11)": "01_kinematics.ipynb#the-leg-lengths-eqs-1012",
    "Eq. (12)": "01_kinematics.ipynb#the-leg-lengths-eqs-1012",
    "text after (8)": "01_kinematics.ipynb#the-leg-lengths-eqs-1012",
    "(8) vs Figure 1": "01_kinematics.ipynb#the-passive-leg-eq-8-or-figure-1",
    "Figure 1": "01_kinematics.ipynb#figure-1-redrawn",
    "Figures 2": "03_mlp.ipynb",
    "Figure 4": "02_data.ipynb#the-trajectory",
    "Figures 5": "03_mlp.ipynb",
    "Figure 7": "05_errors.ipynb",
    "Section 4: dimensions": "02_data.ipynb#reconstructing-the-geometry-from-table-1",
    "Section 4: 4818": "02_data.ipynb#the-data-set",
    "Section 4.1": "03_mlp.ipynb",
    "MLP": "03_mlp.ipynb",
    "RBF": "04_rbf.ipynb#what-rounding-decides",
    "Section 4.4": "05_errors.ipynb",
    "'proper accuracy'": "06_speed.ipynb",
    "goal error": "05_errors.ipynb",
    "Table 1": "02_data.ipynb#table-1-regenerated",
    "Table 2": "02_data.ipynb#table-2-regenerated",
    "Section 5": "06_speed.ipynb",
    "Section 5: speed, compiled": "13_compiled_speed.ipynb",
    "'proper accuracy', what it would take": "12_learning_curves.ipynb",
    "Section 4: the workspace's conditioning": "11_conditioning.ipynb",
    "Section 3": "04_rbf.ipynb",
}


def section_of(item: str) -> str | None:
    """The chapter (and section) that computes the report row ``item``, as a link target
    relative to the chapters, or None."""
    if not isinstance(item, str):
        raise TypeError(f"item={item!r} must be a str")
    if item in _SECTIONS:
        return _SECTIONS[item]
    starts = [key for key in _SECTIONS if item.startswith(key)]
    return _SECTIONS[max(starts, key=len)] if starts else None


def badge(verdict: str) -> str:
    """A verdict word as a coloured badge (MyST, sphinx-design)."""
    return f"{{bdg-{BADGES[check_verdict(verdict)]}}}`{verdict}`"


def _escape(value) -> str:
    return str(value).replace("|", "\\|").replace("\n", " ")


def to_markdown(table: pd.DataFrame, *, links: bool = True) -> str:
    """A DataFrame as a Markdown table (pipes in cells escaped).

    A report table (columns item, paper, companion, verdict) is rendered for reading: each item
    linked to the chapter section that computes it (``links``), the verdict as a coloured badge.
    """
    if not isinstance(table, pd.DataFrame):
        raise TypeError(f"table={type(table).__name__} must be a pandas DataFrame")
    cols = [str(c) for c in table.columns]
    report = {"item", "verdict"} <= set(cols)
    out = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for row in table.itertuples(index=False):
        cells = [_escape(v) for v in row]
        if report:
            values = dict(zip(cols, row, strict=True))
            target = section_of(str(values["item"])) if links else None
            if target:
                cells[cols.index("item")] = f"[{cells[cols.index('item')]}]({target})"
            cells[cols.index("verdict")] = badge(str(values["verdict"]))
        out.append("| " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


def verdict_counts(table: pd.DataFrame) -> str:
    """One line: how many rows, and how many of each verdict."""
    check_dataframe(table, "table", ("verdict",))
    counts = table["verdict"].value_counts()
    return f"{len(table)} rows: " + ", ".join(f"{counts.get(v, 0)} {v}" for v in BADGES) + "\n"


#: The groups of the landing page's summary, in order, each with its heading.
SUMMARY_GROUPS = ((REPRODUCED, "What holds"), (DIFFERS, "What differs"), (WRONG, "What cannot be right as printed"),
                  (NOT_TESTABLE, "What cannot be tested"), (MATCHED, "Matched by construction"),
                  (USED, "Used as stated"))


def summary_markdown(table: pd.DataFrame, *, prefix: str = "") -> str:
    """The report at a glance: for each verdict, the rows that got it, each linked to the chapter
    section that computes it; the cells of Tables 1–2 counted rather than listed.

    Parameters
    ----------
    table : DataFrame
        :func:`reproduction_table` (columns item and verdict at least).
    prefix : str
        The path from the reader's page to the chapters (``"chapters/"`` from the intro).
    """
    check_dataframe(table, "table", ("item", "verdict"))
    if not isinstance(prefix, str):
        raise TypeError(f"prefix={prefix!r} must be a str")
    lines = []
    for verdict, intro in SUMMARY_GROUPS:
        items = [str(i) for i in table.loc[table["verdict"] == verdict, "item"]]
        if not items:
            continue
        linked = []
        for item in (i for i in items if not i.startswith("Table ")):
            target = section_of(item)
            linked.append(f"[{_escape(item)}]({prefix}{target})" if target else _escape(item))
        for number in ("1", "2"):
            cells = sum(i.startswith(f"Table {number},") for i in items)
            if cells:
                linked.append(f"[{cells} cell{'s' * (cells > 1)} of Table {number}]({prefix}{_SECTIONS[f'Table {number}']})")
        lines.append(f"- {badge(verdict)} **{intro}** ({len(items)}): " + "; ".join(linked) + ".")
    return "\n".join(lines) + "\n"


#: The rows of the landing page's headline table, by item (exact, else its start), in order:
#: the four MSEs, the plateau and the breakpoint, Section 4.4's error shares, the speed claims,
#: the accuracy over the workspace, the geometry.
HEADLINE = ("MLP MSE, normalized data", "MLP MSE, real data", "RBF MSE, normalized data", "RBF MSE, real data",
            "RBF plateau", "MLP breakpoint", "Section 4.4", "Section 5: speed", "'proper accuracy' (Abstract",
            "Section 4: dimensions")


def headline_table(rows: list[dict]) -> pd.DataFrame:
    """The landing page's headline table from :func:`report_rows` (with the speed rows): for
    each claim of :data:`HEADLINE`, the paper's value, ours in short (its range and what the
    range is over) and the report's verdict, row for row the report's."""
    if not isinstance(rows, list) or not all(isinstance(r, dict) and "item" in r for r in rows):
        raise TypeError("rows must be the list of dicts report_rows() returns")
    out = []
    for key in HEADLINE:
        for r in rows:
            if r["item"] == key or r["item"].startswith(key):
                out.append({"item": r["item"], "paper": r["paper"], "ours": r.get("short", r["companion"]),
                            "verdict": r["verdict"]})
    missing = [k for k in HEADLINE if not any(o["item"].startswith(k) for o in out)]
    if missing:
        raise ValueError(f"the report has no row for the headline claim(s) {missing}")
    return pd.DataFrame(out, columns=["item", "paper", "ours", "verdict"])


def rule_markdown() -> str:
    """The verdict rule as the report page states it, with what each verdict word means."""
    words = "\n".join(f"- {badge(v)} {meaning}" for v, meaning in VERDICTS.items())
    return f"{RULE}\n\nWhich MSE: the {MSE_USED} for both networks ({_MSE_WHY}).\n\n{words}\n"


_MSE_WHY = ("the paper names no split; the training MSE is what both toolboxes report by default — trainlm's "
            "training record, newrb's goal — and the only one newrb has")
