import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_array_equal

from tricept_nb import TriceptGeometry
from tricept_nb.nets.rbf import NewRBRegressor
from tricept_nb.paper.data import make_dataset
from tricept_nb.paper.verdicts import DIFFERS, NOT_TESTABLE, REPRODUCED
from tricept_nb.studies import experiments as ex
from tricept_nb.studies import rounding


@pytest.fixture(scope="module")
def df():
    return make_dataset(TriceptGeometry.paper_fit(), 400)


def test_row_order_is_the_rows_as_given_then_seeded_permutations():
    assert_array_equal(rounding.row_order(50, 3, 0), np.arange(50))
    a, b = rounding.row_order(50, 3, 1), rounding.row_order(50, 3, 1)
    assert_array_equal(a, b) and sorted(a) == list(range(50)) and not np.array_equal(a, np.arange(50))
    assert not np.array_equal(a, rounding.row_order(50, 4, 1))
    assert not np.array_equal(a, rounding.row_order(50, 3, 2))
    with pytest.raises(ValueError, match="draw"):
        rounding.row_order(50, 3, -1)


def test_draw_zero_is_the_chapter_run_and_resolved_variants_are_fitted_ones(df):
    out = rounding.rounding_draw(df, False, 1, 0, neurons=8, spread=200.0, at=(4, 8))
    runs = pd.DataFrame(out["runs"]).set_index(["variant", "neurons"])
    assert set(runs.index.get_level_values(0)) == set(ex.RBF_VARIANTS)
    for variant in ex.RBF_VARIANTS:
        r = ex.run_rbf(df, normalized=False, seed=1, neurons=8, variant=variant)
        assert runs.loc[(variant, 8), "train MSE"] == r.train_mse
        assert runs.loc[(variant, 8), "test MSE"] == r.test_mse
        assert runs.loc[(variant, 4), "train MSE"] == r.model.loss_curve_[3]
    # Another row order: the minimum-norm rows are what NewRBRegressor(solver="lstsq") gives.
    out = rounding.rounding_draw(df, True, 1, 3, neurons=8, spread=2.0, at=(4, 8))
    runs = pd.DataFrame(out["runs"]).set_index(["variant", "neurons"])
    split = ex.make_split(df, normalized=True, seed=1)
    order = rounding.row_order(len(split.x_train), 1, 3)
    for variant in ("minimum-norm solver", "distinct, minimum-norm"):
        m = NewRBRegressor(spread=2.0, max_neurons=8, **ex.RBF_VARIANTS[variant]).fit(split.x_train[order],
                                                                                      split.y_train[order])
        assert runs.loc[(variant, 4), "train MSE"] == m.loss_curve_[3]
        assert runs.loc[(variant, 8), "train MSE"] == m.loss_curve_[7]
        assert runs.loc[(variant, 8), "test MSE"] == float(np.mean((split.y_test - m.predict(split.x_test)) ** 2))
    picks = pd.DataFrame(out["picks"])
    assert set(picks.variant) == {"toolbox", "distinct inputs", "stable selection"}
    assert not picks[picks.variant != "toolbox"].repeat.any()


def test_study_is_the_same_for_any_number_of_workers(df):
    a = rounding.rounding_study(df, [0, 1], 1, neurons=4, at=(2, 4), n_jobs=1)
    b = rounding.rounding_study(df, [0, 1], 1, neurons=4, at=(2, 4), n_jobs=2)
    pd.testing.assert_frame_equal(a["runs"], b["runs"])
    pd.testing.assert_frame_equal(a["picks"], b["picks"])
    assert len(a["runs"]) == 2 * 2 * 2 * 5 * 2  # data × seeds × draws × variants × counts


def test_paper_side_on_both_sides_of_each_quantile():
    v = np.arange(1.0, 101.0)
    # 5 % and 95 % quantiles: all runs 5.95, 95.05; even positions 5.9, 94.1; odd 6.9, 95.1.
    assert rounding.paper_side(5.8, v) == "below"
    assert rounding.paper_side(7.0, v) == "inside"
    assert rounding.paper_side(94.0, v) == "inside"
    assert rounding.paper_side(95.2, v) == "above"
    # Inside the band of all runs and of one half, below the other half's: at the edge.
    assert rounding.paper_side(6.5, v) == "at the edge"
    assert rounding.paper_side(94.5, v) == "at the edge"
    with pytest.raises(ValueError, match="at least 4"):
        rounding.paper_side(1.0, [1.0, 2.0])
    with pytest.raises(ValueError, match="increasing"):
        rounding.paper_side(1.0, v, (0.9, 0.1))


def test_side_verdict_is_the_reports_rule():
    assert rounding.side_verdict("inside", 1.0, 2.0) == REPRODUCED
    assert rounding.side_verdict("at the edge", 1.0, 2.0) == REPRODUCED
    assert rounding.side_verdict("below", 1.0, 2.0) == DIFFERS and rounding.side_verdict("above", 1.0, 2.0) == DIFFERS
    # Inside a band wider than a factor 10, one run cannot be told from another.
    assert rounding.side_verdict("inside", 1e-6, 1e-3) == NOT_TESTABLE
    with pytest.raises(ValueError, match="side="):
        rounding.side_verdict("near", 1.0, 2.0)


def _runs(values_by_variant, data="real", neurons=14):
    rows = []
    for variant, values in values_by_variant.items():
        for k, v in enumerate(values):
            rows.append({"data": data, "seed": k // 10, "draw": k % 10, "variant": variant, "neurons": neurons,
                         "train MSE": v, "test MSE": 2 * v, "repeat picks": k % 3})
    return pd.DataFrame(rows)


def test_distribution_table_counts_runs_on_each_side_of_the_paper():
    paper = rounding._PAPER_MSE["real"]
    runs = _runs({"toolbox": paper * np.linspace(0.5, 40, 100), "stable selection": paper * np.linspace(2, 3, 100)})
    t = rounding.distribution_table(runs).set_index("variant")
    tb, st = t.loc["toolbox"], t.loc["stable selection"]
    assert tb["runs"] == 100 and tb["runs below paper"] + tb["runs above paper"] == 100
    assert tb["runs below paper"] == int(np.sum(np.linspace(0.5, 40, 100) < 1))
    assert tb["paper lies"] == "below" and tb["verdict"] == DIFFERS  # only 2 runs below: under 5 %
    assert st["runs above paper"] == 100 and st["paper lies"] == "below"
    assert tb["min"] <= tb["5%"] <= tb["median"] <= tb["95%"] <= tb["max"]
    assert tb["repeat picks (max)"] == 2
    inside = rounding.distribution_table(_runs({"toolbox": paper * np.linspace(0.5, 2, 100)})).iloc[0]
    assert inside["paper lies"] == "inside" and inside["verdict"] == REPRODUCED
    # Inside a band wider than a factor 10: our runs cannot tell the paper's value apart.
    wide = rounding.distribution_table(_runs({"toolbox": paper * np.linspace(0.1, 10, 100)})).iloc[0]
    assert wide["paper lies"] == "inside" and wide["verdict"] == NOT_TESTABLE


def test_distribution_sentence_is_generated_whole_for_each_side():
    paper = rounding._PAPER_MSE["real"]
    for factor, side, verdict, span in ((3.0, "below the band", DIFFERS, 5), (0.1, "above the band", DIFFERS, 5),
                                        (1.0, "inside the band", REPRODUCED, 2), (1.0, "inside the band", NOT_TESTABLE, 5)):
        values = paper * factor * np.linspace(1 / span, span, 100)
        row = rounding.distribution_table(_runs({"toolbox": values})).iloc[0]
        s = rounding.distribution_sentence(row, draws="10 seeds × 10 row orders")
        assert s.startswith("Real data, 14 neurons, toolbox: median") and "(10 seeds × 10 row orders)" in s
        assert f"the paper's {paper:g} lies {side}" in s and s.endswith(f"Verdict: **{verdict}**.")
    row = rounding.distribution_table(_runs({"toolbox": paper * np.linspace(2, 5, 100)})).iloc[0]
    assert "every one of the 100 runs lies above it" in rounding.distribution_sentence(row)
    row = rounding.distribution_table(_runs({"toolbox": paper * np.linspace(0.1, 3, 100)})).iloc[0]
    assert f"{row['runs above paper']} of the 100 runs lie above it and {row['runs below paper']} below" in \
        rounding.distribution_sentence(row)


def test_plateau_sentence_on_both_sides_of_the_share():
    base = _runs({"toolbox": np.ones(100)}, neurons=14)
    for flat, verdict in ((95, REPRODUCED), (6, REPRODUCED), (5, REPRODUCED), (4, DIFFERS), (0, DIFFERS)):
        at20 = np.where(np.arange(100) < flat, 0.95, 0.5)
        runs = pd.concat([base, _runs({"toolbox": at20}, neurons=20)])
        row = rounding.plateau_distribution(runs).iloc[0]
        assert row["flat runs"] == flat and row["runs"] == 100
        flags = rounding.plateau_flags(runs)
        assert flags == [k < flat for k in range(100)]
        s = rounding.plateau_sentence(row)
        assert f"in {flat} of 100 runs" in s and s.endswith(f'Verdict on "no change": **{verdict}**.')
        assert ("one run could have shown the paper's plateau" in s) == (flat >= 5)
        assert ("one run would hardly show the paper's plateau" in s) == (flat < 5)
    # Another variant's sentence gives its count, not a verdict.
    row = rounding.plateau_distribution(runs).iloc[0].to_dict() | {"variant": "stable selection"}
    assert rounding.plateau_sentence(row).endswith("in 0 of 100 runs.")

def test_seed_spread_separates_rounding_from_the_split():
    rows = [{"data": "real", "seed": s, "draw": d, "variant": "toolbox", "neurons": 14,
             "train MSE": 10.0 ** s * (100.0 if d == 1 else 1.0)} for s in (0, 1) for d in (0, 1, 2)]
    t = rounding.seed_spread(pd.DataFrame(rows)).iloc[0]
    assert t["within seed, decades (median)"] == pytest.approx(2.0)
    assert t["within seed ratio (max)"] == pytest.approx(100.0)
    assert t["between seeds, decades"] == pytest.approx(1.0)


def test_repeat_pick_summary_counts_runs_with_repeats():
    rows = []
    for draw in range(4):
        for pick in range(1, 21):
            repeat = draw < 2 and pick == (10 if draw == 0 else 16)
            rows.append({"data": "real", "seed": 0, "draw": draw, "variant": "toolbox", "pick": pick,
                         "score": 0.5 if repeat else 0.1, "repeat": repeat})
    s = rounding.repeat_pick_summary(pd.DataFrame(rows)).iloc[0]
    assert s["runs"] == 4 and s["runs with a repeat by 14"] == 1 and s["runs with a repeat by 20"] == 2
    assert s["repeat picks per run (max)"] == 1 and s["repeat picks per run (median)"] == 0.5
    assert s["score of repeat picks (median)"] == 0.5 and s["score of genuine picks (median)"] == 0.1


def test_distribution_verdicts_name_the_variants_whose_band_holds_the_paper():
    paper = rounding._PAPER_MSE["real"]
    runs = _runs({"toolbox": paper * np.linspace(2, 5, 100), "stable selection": paper * np.linspace(0.2, 5, 100),
                  "distinct inputs": paper * np.linspace(3, 5, 100)})
    md = rounding.distribution_verdicts(rounding.distribution_table(runs), draws="x")
    assert md.count("\n- ") == 0 and md.startswith("- Real data, 14 neurons, toolbox:")
    assert "Verdict: **differs**. Of the other 2 variants, the band of stable selection holds it." in md
    runs = _runs({"toolbox": paper * np.linspace(2, 5, 100), "distinct inputs": paper * np.linspace(0.9, 5, 100)})
    md = rounding.distribution_verdicts(rounding.distribution_table(runs))
    assert "No other variant's band holds it either (of all 200 runs, 3 lie below it)." in md
    with pytest.raises(ValueError, match="variant='nope'"):
        rounding.distribution_verdicts(rounding.distribution_table(runs), variant="nope")


def test_repeat_pick_sentence_compares_the_scores():
    row = {"data": "real", "runs": 105, "runs with a repeat by 14": 104, "runs with a repeat by 20": 105,
           "repeat picks per run (median)": 3.0, "repeat picks per run (max)": 5,
           "score of repeat picks (median)": 8e-6, "score of genuine picks (median)": 2e-7}
    s = rounding.repeat_pick_sentence(row)
    assert "in 104 of 105 runs and among the first 20 in 105" in s and "8e-06, higher than the 2e-07" in s
    assert "lower than" in rounding.repeat_pick_sentence({**row, "score of repeat picks (median)": 1e-8})
    assert rounding.draws_phrase({"seeds": [0, 1, 2, 3, 4], "n_draws": 20}) == "5 seeds × 21 row orders"
