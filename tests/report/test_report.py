import numpy as np
import pandas as pd
import pytest

from tricept_nb.report import reproduction as report
from tricept_nb.text import as_printed


def test_to_markdown_escapes_pipes():
    md = report.to_markdown(pd.DataFrame({"a": ["x|y"], "b": [1]}))
    assert md.splitlines()[0] == "| a | b |" and "x\\|y" in md


def test_equation_rows_cover_every_equation_with_verdicts():
    rows = report.equation_rows()
    items = {r["item"] for r in rows}
    assert {f"Eq. ({k})" for k in range(1, 13)} <= items
    wrong = {r["item"] for r in rows if r["verdict"] == report.WRONG}
    assert {"Eq. (1)", "Eq. (8)", "Eq. (10)", "Eq. (11)", "Eq. (12)"} <= wrong
    assert "Eq. (9)" not in wrong and "Eq. (2)" not in wrong


def test_table_rows_cover_all_cells():
    from tricept_nb import TriceptGeometry
    from tricept_nb.paper.data import make_dataset

    rows = report.table_rows(make_dataset(TriceptGeometry.paper_fit()))
    assert len(rows) == 2 * 6 * 5
    verdict = {r["item"]: r["verdict"] for r in rows}
    assert verdict["Table 1, q2 max"] == report.WRONG
    assert verdict["Table 2, c mean"] == report.WRONG
    assert verdict["Table 1, c median"] == report.REPRODUCED


def test_manifest_markdown_links_each_figure(tmp_path, monkeypatch):
    import matplotlib.pyplot as plt

    from tricept_nb.display.figures import save_figure
    from tricept_nb.pipeline import provenance

    monkeypatch.setenv("TRICEPT_BUILD", str(tmp_path))
    provenance.set_context("03_mlp", {"seeds": [0]})
    save_figure(plt.figure(), "fig5a_mlp_normalized")
    md = report.figure_manifest_markdown()
    assert "{ref}`fig5a_mlp_normalized.png <fig5a_mlp_normalized>`" in md and "[03_mlp](03_mlp.ipynb)" in md


def test_verdicts_come_from_one_vocabulary():
    from tricept_nb import TriceptGeometry
    from tricept_nb.paper import verdicts
    from tricept_nb.paper.data import make_dataset

    assert report.REPRODUCED == verdicts.REPRODUCED and report.WRONG == verdicts.WRONG
    assert verdicts.claim_verdict(True) == verdicts.REPRODUCED
    assert verdicts.claim_verdict(False) == verdicts.DIFFERS
    with pytest.raises(ValueError, match="verdict='holds'"):
        verdicts.check_verdict("holds")
    rows = report.equation_rows() + report.table_rows(make_dataset(TriceptGeometry.paper_fit()))
    assert {r["verdict"] for r in rows} <= set(verdicts.VERDICTS)


def test_report_rows_render_with_badges_links_and_printed_values():
    table = pd.DataFrame([{"item": "Eq. (10)", "paper": as_printed(6649422.0), "companion": "x", "verdict": "differs"},
                          {"item": "Table 1, q1 min", "paper": as_printed(470.2868), "companion": "y",
                           "verdict": "reproduced"}])
    md = report.to_markdown(table)
    assert "[Eq. (10)](01_kinematics.ipynb#the-leg-lengths-eqs-1012)" in md
    assert "| 6649422 |" in md and "| 470.2868 |" in md
    assert "{bdg-warning}`differs`" in md and "{bdg-success}`reproduced`" in md
    assert report.verdict_counts(table).startswith("2 rows: 1 reproduced, 1 differs")
    summary = report.summary_markdown(table, prefix="chapters/")
    assert "[1 cell of Table 1](chapters/02_data.ipynb#table-1-regenerated)" in summary


def test_every_report_row_links_to_a_chapter():
    rows = report.equation_rows()
    assert all(report.section_of(r["item"]) for r in rows), [r["item"] for r in rows if not report.section_of(r["item"])]


def test_beyond_the_paper_rows_name_their_chapters():
    curves = pd.DataFrame([{"network": "RBF", "size": 200, "samples": 500, "max |error| [mm]": 0.0078},
                           {"network": "MLP", "size": 5, "samples": 500, "max |error| [mm]": 0.09}])
    kappa = pd.DataFrame({"κ": [5.0, 9.8]})
    res = {"learning": {"paper_fit": curves},
           "conditioning": {"paper_fit": {"per_pose": kappa, "correlations": {"MLP pose error [mm]": 0.5}}}}
    rows = {r["item"]: r for r in report.beyond_rows(res)}
    learning = rows["'proper accuracy', what it would take (chapter 12)"]
    # newrb's 7.8 µm is within a factor 5 of 10 µm: the side is rounding's (learning.RBF_MARGIN).
    assert ("paper_fit, 10 µm: RBF at the line (its best 7.8 µm, 200 on 500 poses; within a factor 5, rounding "
            "decides the side)") in learning["companion"]
    assert "paper_fit, 1 µm: none of the sizes tried (best RBF 200, 7.8 µm)" in learning["companion"]
    assert report.section_of(learning["item"]) == "12_learning_curves.ipynb"
    cond = rows["Section 4: the workspace's conditioning (chapter 11)"]
    assert "κ 5 – 9.8" in cond["companion"] and report.section_of(cond["item"]) == "11_conditioning.ipynb"
    assert report.section_of("Section 5: speed, compiled (chapter 13)") == "13_compiled_speed.ipynb"


def _study(factor_toolbox: float, flat: int):
    # 2 seeds × 10 row orders; the toolbox's MSE at the paper's counts is factor × the paper's
    # value times a spread, the other variants 10× above; ``flat`` runs keep their MSE from 14 to 20.
    import numpy as np

    from tricept_nb.studies import rounding
    from tricept_nb.studies.experiments import RBF_VARIANTS

    rows = []
    for data in ("normalized", "real"):
        paper = rounding._PAPER_MSE[data]
        for variant in RBF_VARIANTS:
            base = paper * (factor_toolbox if variant == "toolbox" else 10.0) * np.linspace(0.5, 2.0, 20)
            for k, v in enumerate(base):
                for n, mse in ((14, v), (20, v if k < flat else v / 2)):
                    rows.append({"data": data, "seed": k // 10, "draw": k % 10, "variant": variant, "neurons": n,
                                 "train MSE": mse, "test MSE": mse, "repeat picks": k % 4 if variant == "toolbox" else 0})
    return {"runs": pd.DataFrame(rows), "picks": pd.DataFrame(), "seeds": [0, 1], "n_draws": 9}


def test_rbf_rows_state_the_distribution_and_its_verdict():
    rows = {r["item"]: r for r in report.rbf_rows(_study(5.0, 20))}
    real = rows["RBF MSE, real data, 14 neurons"]
    assert real["verdict"] == report.DIFFERS and "20 runs (2 seeds × 10 row orders)" in real["companion"]
    assert "lies below that band, below 20 of the 20 runs" in real["companion"]
    assert "no band of the 5 newrb variants reproduces it" in real["companion"]
    assert rows["RBF MSE, normalized data, 20 neurons"]["verdict"] == report.DIFFERS
    plateau = rows["RBF plateau, Section 4.3"]
    assert plateau["verdict"] == report.REPRODUCED and "flat (less than 10% lower) in 20 of them" in plateau["companion"]
    rows = {r["item"]: r for r in report.rbf_rows(_study(1.0, 1))}
    real = rows["RBF MSE, real data, 14 neurons"]
    assert real["verdict"] == report.REPRODUCED and "lies inside or at the edge of that band" in real["companion"]
    # One run of 20 flat is 5 %: one run of ours could have shown the paper's plateau.
    plateau = rows["RBF plateau, Section 4.3"]
    assert plateau["verdict"] == report.REPRODUCED and "in 1 of them" in plateau["companion"]
    plateau = {r["item"]: r for r in report.rbf_rows(_study(1.0, 0))}["RBF plateau, Section 4.3"]
    assert plateau["verdict"] == report.DIFFERS and "in 0 of them" in plateau["companion"]
    assert report.toolbox_repeats({"rounding": _study(1.0, 0)}) == (0, 3)


def _synthetic_rows():
    from tricept_nb import TriceptGeometry
    from tricept_nb.paper.data import make_dataset

    curves = pd.DataFrame([{"network": "MLP", "size": 5, "samples": 500, "max |error| [mm]": 0.09}])
    res = {"learning": {"paper_fit": curves},
           "conditioning": {"paper_fit": {"per_pose": pd.DataFrame({"κ": [5.0, 9.8]}),
                                          "correlations": {"MLP pose error [mm]": 0.5}}}}
    return (report.equation_rows() + report.table_rows(make_dataset(TriceptGeometry.paper_fit()))
            + report.rbf_rows(_study(5.0, 20)) + report.beyond_rows(res))


def test_every_row_carries_evidence_and_the_rule_chooses_its_verdict():
    from tricept_nb.paper import verdicts

    rows = _synthetic_rows()
    for row in rows:
        assert row["evidence"]["kind"] in verdicts.KINDS, row["item"]
        assert row["verdict"] == verdicts.judge(row["evidence"]), row["item"]
    kinds = {r["evidence"]["kind"] for r in rows}
    assert {"definition", "fitted", "erratum", "untestable", "claim", "value", "band", "share"} <= kinds
    by_item = {r["item"]: r["verdict"] for r in rows}
    # Definitions are used as stated, the cells the reconstruction was fitted to matched by it.
    assert by_item["Eq. (3)"] == verdicts.USED
    assert by_item["Table 1, q1 min"] == by_item["Table 1, theta mean"] == verdicts.MATCHED
    assert by_item["Table 2, q3 max"] == verdicts.MATCHED
    assert by_item["Table 1, q1 median"] != verdicts.MATCHED


def test_the_headline_table_is_the_reports_rows():
    rows = [{"item": key if key.endswith(")") or "MSE" in key else key + ", x", "paper": "p", "companion": "long",
             "short": f"short {k}", "verdict": "differs", "evidence": {"kind": "claim", "holds": False}}
            for k, key in enumerate(report.HEADLINE)]
    table = report.headline_table(rows)
    assert list(table.columns) == ["item", "paper", "ours", "verdict"]
    assert len(table) == len(report.HEADLINE) and table["ours"].tolist()[0] == "short 0"
    with pytest.raises(ValueError, match="no row for the headline claim"):
        report.headline_table(rows[1:])
    assert "Which MSE: the training MSE for both networks" in report.rule_markdown()


def test_the_network_verdicts_over_the_reconstructions_count_the_set():
    # The report's words over chapter 10's reconstruction set: for each printed MSE, the members
    # on each side of their own 5–95 % band, counted here from the runs on file.
    from tricept_nb.report import reproduction as report
    from tricept_nb.studies import members as M

    cells = M.member_cells(M.read_members())
    runs = M.read_runs()
    freq = report.reconstruction_frequencies({"member_cells": cells, "member_runs": runs})
    summary = M.reconstruction_set(cells, M.TOLERANCE)
    in_set = summary.loc[summary["in set"], "member"].tolist()
    assert set(freq) == set(M.QUANTITIES) and in_set
    for quantity, (_, _, _, printed) in M.QUANTITIES.items():
        below = above = 0
        for member in in_set:
            values = M.quantity_values(runs, member, quantity)
            below += bool(printed < np.quantile(values, 0.05))
            above += bool(printed > np.quantile(values, 0.95))
        r = freq[quantity]
        assert r["members"] == len(in_set)
        assert r["paper below"] + r["paper inside or at the edge of"] + r["paper above"] == len(in_set)
        # Beyond the band, unless the two halves of the runs disagree (then "at the edge").
        assert r["paper below"] <= below and r["paper above"] <= above
        long, short = report._over_members(freq, quantity)
        dep = "depends on the reconstruction" if r["depends on the reconstruction"] else "does not depend"
        assert dep in long and dep in short and f"({len(in_set)} reconstructions: " in short
