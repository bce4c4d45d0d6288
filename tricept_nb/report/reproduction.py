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
from ..paper.verdicts import DIFFERS, NOT_TESTABLE, REPRODUCED, WRONG, check_verdict, claim_verdict
from ..pipeline.cache import cached
from ..pipeline.provenance import read_manifest
from ..pipeline.timing import best_time
from ..robot import symbolic
from ..robot.geometry import TriceptGeometry
from ..studies import experiments as ex
from ..studies import rounding
from ..studies.learning import reach_phrase
from ..text import as_printed
from ..validation import check_dataframe

__all__ = ["chapter_results", "reproduction_table", "timing_table", "figure_manifest_markdown", "to_markdown",
           "BADGES", "badge", "section_of", "verdict_counts", "summary_markdown", "equation_rows", "table_rows",
           "network_ranges", "toolbox_repeats", "rbf_rows", "beyond_rows"]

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
            f"{e.term}: {e.explanation}" for e in found), "verdict": WRONG if found else REPRODUCED})
    rows.insert(1, {"item": "Eq. (2)", "paper": "leg length from (1) dotted with n_li",
                    "companion": "follows from (1) corrected (l_i n_li); l_i² = v_iᵀv_i checked symbolically"
                    if closure else "does not follow", "verdict": REPRODUCED if closure else DIFFERS})
    defs = {"(3)": "tansig, used by LMRegressor(activation='tansig')",
            "(4)": "logsig, LMRegressor(activation='logsig')",
            "(5)": "RBF output; NewRBRegressor adds the bias newrb has",
            "(6)": "Gaussian; newrb's radbas is (6) with β = (0.8326/spread)²",
            "(7)": "holds for any β > 0"}
    for eq, text in defs.items():
        rows.append({"item": f"Eq. {eq}", "paper": "definition", "companion": text, "verdict": REPRODUCED})
    rows.append({"item": "Eq. (9)", "paper": "base joints B",
                 "companion": "as printed; b is the side length, not the radius (see text errata)",
                 "verdict": REPRODUCED})
    for eq in ("(10)", "(11)", "(12)"):
        found = by(eq)
        rows.append({"item": f"Eq. {eq}", "paper": f"q{int(eq[1:-1]) - 9}²",
                     "companion": "; ".join(f"{e.term}: printed {e.printed}, derived {e.derived}" for e in found)
                     or "equals |A_i − B_i|²", "verdict": WRONG if found else REPRODUCED})
    rows.sort(key=lambda r: int(r["item"][5:-1]))
    for e in errata:
        if e.equation.startswith("text") or "Figure" in e.equation:
            rows.append({"item": e.equation, "paper": e.printed, "companion": f"{e.derived}: {e.explanation}",
                         "verdict": WRONG})
    return rows


def table_rows(df: pd.DataFrame) -> list[dict]:
    """The report's rows for Tables 1 and 2: each printed cell beside ours from ``df`` (the data set)."""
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
                    verdict, note = WRONG, flagged[key]
                elif table == "1" and row in ("theta", "psi", "c") and stat in ("mean", "variance"):
                    verdict, note = REPRODUCED, "matched by construction: trajectory durations fitted to it"
                else:
                    tol = {"min": 0.05, "max": 0.05, "mean": 0.05, "median": 0.5}.get(stat, 0.01 * abs(float(p)))
                    if table == "2":
                        tol = 0.002
                    diff = o - float(p)
                    ok = abs(diff) <= tol
                    verdict = REPRODUCED if ok else DIFFERS
                    note = f"difference {diff:+.4g}" + ("" if ok else "; depends on the unknown trajectory")
                rows.append({"item": f"Table {table}, {row} {stat}", "paper": _g(p), "companion": f"{o:.6g}; {note}",
                             "verdict": verdict})
    return rows


def _kink(curve: np.ndarray, start: int) -> int:
    # Epoch of the largest change of slope of log10(MSE), from `start` on.
    slope = np.diff(np.log10(np.maximum(curve, 1e-300)))
    return int(np.argmax(np.abs(np.diff(slope[start:]))) + start + 1)


def network_ranges(res: dict) -> list[dict]:
    """The networks' MSE: the MLP's test MSE as a range over seeds and both trainlm scalings;
    the RBF's training MSE at the paper's neuron counts as a distribution over seeds × row
    orders (rounding decides it), as the toolbox runs it: lo and hi are its 5 % and 95 %
    quantiles, side is where the paper's value lies against them (rounding.paper_side), and
    "reached by" the variants whose band holds the paper's value."""
    out = []
    for data, key in (("normalized", "mse_normalized"), ("real", "mse_real")):
        tests = [r.test_mse for runs in (res["mlp"], res["mlp_sum"]) for r in runs if r.data == data]
        lo, hi, paper = float(np.min(tests)), float(np.max(tests)), MLP[key]
        out.append({"network": "MLP", "data": data, "neurons": None, "paper": paper, "lo": lo, "hi": hi,
                    "side": "inside" if lo <= paper <= hi else ("below" if paper < lo else "above"),
                    "reached by": [], "variants": 2})
    out += _rbf_distribution(res["rounding"])
    return out


def _rbf_distribution(study: dict) -> list[dict]:
    # The RBF rows of _network_ranges, from a rounding study.
    table = rounding.distribution_table(study["runs"])
    lo_key, hi_key = (f"{q:.0%}" for q in rounding.QUANTILES)
    out = []
    for data, n in (("normalized", RBF["max_neurons"]), ("real", RBF["neurons_at_mse_real"])):
        grp = table[(table.data == data) & (table.neurons == n)]
        tb = grp[grp.variant == "toolbox"].iloc[0]
        reached = grp.loc[grp["paper lies"].isin(("inside", "at the edge")), "variant"].tolist()
        out.append({"network": "RBF", "data": data, "neurons": n, "paper": float(tb["paper MSE"]),
                    "lo": float(tb[lo_key]), "hi": float(tb[hi_key]), "median": float(tb["median"]),
                    "side": tb["paper lies"], "runs": int(tb["runs"]), "above": int(tb["runs above paper"]),
                    "below": int(tb["runs below paper"]), "reached by": reached, "variants": len(grp),
                    "draws": rounding.draws_phrase(study)})
    return out


def toolbox_repeats(res: dict) -> tuple[int, int]:
    """Fewest and most repeat picks of newrb as the toolbox runs it, in 20 neurons, over seeds ×
    row orders and both kinds of data."""
    runs = res["rounding"]["runs"]
    picks = runs.loc[(runs.variant == "toolbox") & (runs.neurons == RBF["max_neurons"]), "repeat picks"]
    return int(picks.min()), int(picks.max())


def rbf_rows(study: dict) -> list[dict]:
    """The report's RBF MSE rows and the plateau row, each stating its frequency over seeds ×
    row orders; verdicts by rounding.side_verdict and rounding.plateau_holds."""
    rows = []
    for r in _rbf_distribution(study):
        others = [v for v in r["reached by"] if v != "toolbox"]
        reached = (f"; of the other newrb variants, the band of {', '.join(others)} holds it" if others
                   else f"; it lies outside the band of every one of the {r['variants']} newrb variants"
                   if r["side"] in ("below", "above") else "")
        rows.append({"item": f"RBF MSE, {r['data']} data, {r['neurons']} neurons", "paper": _g(r["paper"]),
                     "companion": f"training MSE as the toolbox runs it, {r['runs']} runs ({r['draws']}): median "
                                  f"{r['median']:.2g}, 5–95 % {r['lo']:.2g} – {r['hi']:.2g}; the paper's value lies "
                                  f"{r['side']} that band, below {r['above']} of the {r['runs']} runs" + reached
                                  + " (chapter 4, What rounding decides)",
                     # The toolbox is what the paper ran; the other variants qualify the verdict.
                     "verdict": rounding.side_verdict(r["side"])})
    plateau = rounding.plateau_distribution(study["runs"])
    real = plateau[plateau.data == "real"].set_index("variant")
    tb, st = real.loc["toolbox"], real.loc["stable selection"]
    n_after, n_until = RBF["neurons_at_mse_real"], RBF["max_neurons"]
    holds = rounding.plateau_holds(tb)
    rows.append({"item": "RBF plateau, Section 4.3", "paper": f"no change after {n_after} neurons (real data)",
                 "companion": f"MSE({n_until})/MSE({n_after}) as the toolbox runs it, {tb['runs']} runs "
                              f"({rounding.draws_phrase(study)}): median {tb['median']:.2g}, 5–95 % "
                              f"{tb['5%']:.2g} – {tb['95%']:.2g}; flat (less than {ex.FLAT_SHARE:.0%} lower) in "
                              f"{tb['flat runs']} of them" + ("" if holds else ", under 95 %: one draw's plateau")
                              + f"; with the stable selection median {st['median']:.2g}, flat in {st['flat runs']} "
                              "(chapter 4, What rounding decides)",
                 "verdict": claim_verdict(holds)})
    return rows


def _network_rows(res: dict) -> list[dict]:
    rows = []
    for r in network_ranges(res):
        if r["network"] != "MLP":
            continue
        companion = (f"test MSE over {len(SEEDS)} seeds and both trainlm scalings: {r['lo']:.2g} – {r['hi']:.2g}; "
                     f"the paper's value lies {r['side']} the range (chapter 3, Which trainlm)")
        rows.append({"item": f"MLP MSE, {r['data']} data", "paper": _g(r["paper"]), "companion": companion,
                     "verdict": REPRODUCED if r["side"] == "inside" else DIFFERS})
    rbf = rbf_rows(res["rounding"])
    rows += rbf[:-1]
    mlp_n = next(r for r in res["mlp"] if r.data == "normalized" and r.seed == 0).model
    rows.append({"item": "MLP curve, Section 4.2", "paper": "rapid fall over the first 10 epochs, then mild slope",
                 "companion": f"MSE falls {mlp_n.loss_curve_[0] / mlp_n.loss_curve_[10]:.3g}× in 10 epochs, "
                              f"{mlp_n.loss_curve_[10] / mlp_n.loss_curve_[-1]:.3g}× in the remaining {mlp_n.n_iter_ - 10}",
                 "verdict": REPRODUCED})
    rows.append({"item": "MLP breakpoint, Section 4.2", "paper": f"a breakpoint at epoch {MLP['breakpoint_epoch_normalized']}",
                 "companion": "largest change of slope of log MSE after epoch 20, per seed: epochs "
                              + ", ".join(str(_kink(r.model.loss_curve_, 20)) for r in res["mlp"] if r.data == "normalized")
                              + "; each where μ drops by a decade: run-dependent, not a property of the method",
                 "verdict": DIFFERS})
    rows.append(rbf[-1])
    for r in ex.fractions_table(res["mlp"] + res["rbf"]).itertuples(index=False):
        rows.append({"item": f"Section 4.4, {r.network} {r.data}, {r.paper}", "paper": r.paper,
                     "companion": f"share below the level: {r[3]:.3f} (range {r.range})",
                     "verdict": r.verdict})
    speed = res["speed"]
    rows.append({"item": "'proper accuracy' (Abstract, Section 5)", "paper": f"goal error {GOAL_ERROR:g}",
                 "companion": "max |error| over the workspace box: " + ", ".join(
                     f"{m} {e:.3g} mm" for m, e in zip(speed["method"], speed["max |error| [mm]"], strict=True)
                     if "MLP" in m or "RBF" in m) + ": off the training trajectory",
                 "verdict": DIFFERS})
    rows.append({"item": "goal error, Section 4", "paper": "errors below 1e-3 are 'ideal'",
                 "companion": "1e-3 is compared with MSEs in normalized units and in mm²; 1e-3 mm² is an RMS "
                              "error of 32 µm, 1e-3 normalized² one of 6 mm: one level for two units",
                 "verdict": WRONG})
    rows += beyond_rows(res)
    return rows


def beyond_rows(res: dict) -> list[dict]:
    """Chapters 11–12: what a surrogate would need, and where the workspace is ill-conditioned."""
    rows = []
    if "learning" in res:
        parts = []
        for g, curves in res["learning"].items():
            for target in (0.01, 0.001):
                # newrb's results are read against a threshold only beyond rounding's reach.
                parts.append(f"{g}, {target * 1000:g} µm: {reach_phrase(curves, target)}")
        rows.append({"item": "'proper accuracy', what it would take (chapter 12)",
                     "paper": "the networks replace the kinematics with proper accuracy",
                     "companion": "trained on poses of the whole box, the smallest network reaching a maximum error "
                                  "over the box of: " + "; ".join(parts),
                     "verdict": DIFFERS})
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
                     "verdict": NOT_TESTABLE})
    return rows


def _figure_rows(res: dict) -> list[dict]:
    fits = res["fits"]
    best = min(f.max_residual for f in fits)
    return [
        {"item": "Figure 1", "paper": "Tricept whose passive leg turns with the platform",
         "companion": "redrawn in both models; (8) models a passive leg kept vertical", "verdict": DIFFERS},
        {"item": "Figures 2, 3", "paper": "generic network schemes", "companion":
         "drawn from the trained networks, weights as line widths and colours (chapters 3, 4)",
         "verdict": NOT_TESTABLE},
        {"item": "Figure 4", "paper": "distribution of θ, ψ, C", "companion":
         "regenerated from the reconstructed trajectory; the paper's path is not described", "verdict": DIFFERS},
        {"item": "Figures 5a, 5b, 6a, 6b", "paper": "MSE curves", "companion":
         "regenerated with test curves and the spread over seeds (chapters 3–4); levels as in the MSE rows",
         "verdict": DIFFERS},
        {"item": "Figure 7", "paper": "four error histograms, 7(a)–(b) captioned RBF", "companion":
         "regenerated; the caption cannot be right: 7(a)–(b) must be the MLP (four simulations, two networks)",
         "verdict": WRONG},
        {"item": "Section 4: dimensions", "paper": "not stated", "companion":
         f"fitted to Table 1's extremes: best residual {best:.2g} mm (extremes alone: several solutions); only a "
         f"{TriceptGeometry.paper_fit().a:.2g} mm platform also matches the means", "verdict": NOT_TESTABLE},
        {"item": "Section 4: 4818 samples", "paper": str(N_SAMPLES), "companion": f"{len(res['df'])} samples",
         "verdict": REPRODUCED},
        {"item": "Section 4.1: settings", "paper": f"MLP {MLP['hidden_neurons']} neurons, {MLP['epochs']} epochs; RBF "
         f"≤ {RBF['max_neurons']} neurons, spread {RBF['spread_normalized']:g} / {RBF['spread_real']:g}",
         "companion": "used as printed", "verdict": REPRODUCED},
    ]


def _check_results(results) -> dict:
    # What chapter_results returns: a dict holding at least these entries.
    need = ("df", "mlp", "rbf", "fits", "printed_fits", "speed")
    if not isinstance(results, dict) or any(k not in results for k in need):
        raise TypeError(f"results must be None or the dict chapter_results() returns (keys {need}), "
                        f"not {type(results).__name__}")
    return results


def reproduction_table(results: dict | None = None) -> pd.DataFrame:
    """One row per equation, table cell, figure and number of Sections 2–4, with the verdict."""
    res = chapter_results() if results is None else _check_results(results)
    rows = equation_rows() + _figure_rows(res) + _network_rows(res) + table_rows(res["df"])
    for row in rows:
        check_verdict(row["verdict"])
    return pd.DataFrame(rows, columns=["item", "paper", "companion", "verdict"])


def timing_table(results: dict | None = None) -> pd.DataFrame:
    """The claims about speed, with this machine's timings (volatile, unlike the other rows)."""
    res = chapter_results() if results is None else _check_results(results)
    speed = res["speed"]
    one = dict(zip(speed["method"], speed["vs closed form (one)"], strict=True))
    batch = dict(zip(speed["method"], speed[[c for c in speed.columns if c.startswith("vs closed form (batch")][0]],
                     strict=True))
    fastest = min(one["MLP 3-5-3"], one["RBF 20 neurons"], batch["MLP 3-5-3"], batch["RBF 20 neurons"])
    split = ex.make_split(res["df"], normalized=True, seed=0)
    t_mlp, _ = best_time(lambda: LMRegressor(max_epochs=222, random_state=0).fit(split.x_train, split.y_train), 1)
    t_rbf, _ = best_time(lambda: NewRBRegressor(spread=2.0, max_neurons=20).fit(split.x_train, split.y_train), 1)
    return pd.DataFrame([
        {"item": "Section 5: speed", "paper": "networks 'considerably faster than robot's normal kinematic calculation'",
         "companion": f"one pose: MLP {one['MLP 3-5-3']:.2f}×, RBF {one['RBF 20 neurons']:.2f}× the closed form's time; "
                      f"10^6 poses: MLP {batch['MLP 3-5-3']:.2f}×, RBF {batch['RBF 20 neurons']:.2f}×"
                      + ("; no network is even twice as fast as the exact closed form" if fastest > 0.5
                         else "; a network is over twice as fast somewhere, at the error above"),
         "verdict": claim_verdict(bool(fastest <= 0.5))},
        *([] if "compiled" not in res else [{
            "item": "Section 5: speed, compiled (chapter 13)",
            "paper": "networks 'considerably faster than robot's normal kinematic calculation'",
            "companion": "numba, in a compiled loop: " + ", ".join(
                f"{m} {r:.2f}× the closed form's time" for m, r in zip(
                    res["compiled"]["method"], res["compiled"]["vs closed form (loop)"], strict=True)
                if "closed form" not in m),
            "verdict": claim_verdict(bool(res["compiled"]["vs closed form (loop)"].iloc[1:].min() < 0.5))}]),
        {"item": "Section 3: RBF trains faster", "paper": "RBF networks usually train much faster than an MLP",
         "companion": f"fit on the normalized data: newrb (20 neurons) {t_rbf:.2f} s, trainlm (222 epochs) "
                      f"{t_mlp:.2f} s",
         "verdict": claim_verdict(bool(t_rbf < 0.5 * t_mlp))},
    ])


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
BADGES = {REPRODUCED: "success", DIFFERS: "warning", WRONG: "danger", NOT_TESTABLE: "info"}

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
    for verdict, intro in ((REPRODUCED, "What holds"), (DIFFERS, "What differs"),
                           (WRONG, "What cannot be right as printed"), (NOT_TESTABLE, "What cannot be tested")):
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
