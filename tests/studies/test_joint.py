import numpy as np
import pandas as pd
import pytest

from tricept_nb import TriceptGeometry
from tricept_nb.paper import reconstruction as rec
from tricept_nb.paper import trajectory as tr
from tricept_nb.studies import joint as J

SMALL = TriceptGeometry(0.4057, 345.3793, 0.2669)


def test_fit_cells_leave_out_the_flagged_misprints():
    cells = {(r, s) for r, s, _, _ in J.fit_cells()}
    assert len(cells) == 24
    assert ("q2", "max") not in cells and ("q3", "variance") not in cells and ("theta", "variance") not in cells
    assert ("q1", "median") in cells and ("c", "variance") in cells


def test_fast_statistics_equal_the_table1_residuals():
    counts = tr.chapters_stroke_counts()
    member = J._Member(SMALL, "fixed", J.fit_cells())
    slow = J.member_residuals(counts, SMALL)
    np.testing.assert_allclose(member.z(counts), slow.loc[slow.fitted, "in precisions"].to_numpy(), atol=1e-6)


def test_fit_member_keeps_the_total_and_does_not_get_worse():
    counts = tr.chapters_stroke_counts()
    start = J._loss(J._Member(SMALL, "fixed", J.fit_cells()).z(counts))
    fit = J.fit_member(SMALL, counts, seed=0, candidates=2, max_steps=1, polish=False)
    assert fit["counts"].sum() == 4818 and fit["counts"].min() >= 0
    assert fit["loss"] <= start
    assert J.fit_member(SMALL, counts, seed=0, candidates=2, max_steps=1, polish=False)["counts"].tolist() == \
        fit["counts"].tolist()


@pytest.mark.parametrize("counts, match", [
    (np.ones(5, dtype=int), "66 entries"),
    (np.full(66, 73.5), "whole numbers"),
    (np.r_[-1, np.full(65, 4819 // 65)], ">= 0"),
    (np.full(66, 72), "sum to 4818"),
])
def test_bad_counts_are_rejected(counts, match):
    with pytest.raises(ValueError, match=match):
        J.fit_member(SMALL, counts)


def _fake_study(worst, q1_z, bound):
    # Two members of one solution; q1's median at q1_z precisions; bound for q1 at `bound`.
    cells = J.fit_cells()
    rows = []
    for seed, _w in enumerate(worst):
        for r, s, v, p in cells:
            z = q1_z if (r, s) == ("q1", "median") else 0.0
            rows.append({"solution": "S", "seed": seed, "row": r, "statistic": s, "printed": v, "precision": p,
                         "in precisions": z, "fitted": True})
    members = pd.DataFrame({"solution": "S", "seed": range(len(worst)), "a": 1.0, "b": 2.0, "d": 0.0,
                            "loss": worst, "steps": 1, "worst |z|": worst,
                            "counts": [tr.chapters_stroke_counts()] * len(worst)})
    bounds = {"S": pd.DataFrame({"leg": ["q1", "q2", "q3"], "bound [mm]": [bound, np.nan, np.nan]})}
    return {"members": members, "residuals": pd.DataFrame(rows), "bounds": bounds}


def test_set_and_its_spread_on_both_sides_of_the_tolerance():
    study = _fake_study([0.5, 20.0], 0.5, 500.0)
    assert len(J.member_set(study, 1.0)) == 1
    assert len(J.member_set(study, 20.0)) == 2
    spread = J.set_spread(J.member_set(study, 20.0))
    assert spread["members"].tolist() == [2]
    with pytest.raises(ValueError, match="tolerance"):
        J.member_set(study, -1.0)


def test_unreached_cells_name_the_bound_when_it_proves_them():
    printed = rec.printed_medians()[0]
    proven = _fake_study([9000.0], 9000.0, printed + 0.2)
    miss = J.unreached_cells(proven, 10.0)
    assert miss[["row", "statistic"]].values.tolist() == [["q1", "median"]] and bool(miss.proven.iloc[0])
    assert "below the median bound" in J.joint_finding(proven, 10.0)
    assert "none bring" in J.joint_finding(proven, 10.0)
    open_ = _fake_study([9000.0], 9000.0, printed - 0.2)
    assert not J.unreached_cells(open_, 10.0).proven.iloc[0]
    assert "no bound rules them out" in J.joint_finding(open_, 10.0)
    reached = _fake_study([0.5], 0.5, printed + 0.2)
    assert J.unreached_cells(reached, 10.0).empty
    assert "every fitted cell is reached" in J.joint_finding(reached, 10.0)
    assert "1 bring" in J.joint_finding(reached, 10.0)


def test_best_member_and_its_residuals_per_solution():
    study = _fake_study([20.0, 0.5], 0.5, 500.0)
    best = J.best_members(study)
    assert best["seed"].tolist() == [1]
    table = J.residuals_table(study)
    assert len(table) == len(J.fit_cells()) and "S" in table
    with pytest.raises(TypeError):
        J.best_members({"members": None})
