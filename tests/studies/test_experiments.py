import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

from tricept_nb import TriceptGeometry
from tricept_nb.paper import data
from tricept_nb.paper.printed import RBF
from tricept_nb.studies import experiments as ex


@pytest.fixture(scope="module")
def small_df():
    return data.make_dataset(TriceptGeometry.paper_fit(), 600)


def test_input_repeats_counts_dwelling_rows():
    x = np.array([[0.0, 1.0], [0.0, 1.0], [2.0, 3.0], [0.0, 1.0], [4.0, 5.0], [4.0, 5.0]])
    assert ex.input_repeats(x) == {"rows": 6, "distinct": 3, "largest": 3, "repeated_inputs": 2,
                                   "rows_in_repeats": 5}


def test_performance_curves_end_at_the_reported_errors(small_df):
    runs = ex.run_seeds(small_df, "RBF", [0, 1], neurons=6)
    for kind in ("normalized", "real"):
        c = ex.performance_curves(small_df, runs, kind)
        assert c["kind"] == "neurons" and c["step"][0] == 1 and c["train"].shape == (2, 6)
        mine = [r for r in runs if r.data == kind]
        assert_allclose(c["test"][:, -1], [r.test_mse for r in mine], rtol=1e-12)
        assert_allclose(c["train"][:, -1], [r.train_mse for r in mine], rtol=1e-12)
    mlp = ex.run_seeds(small_df, "MLP", [0], epochs=8)
    c = ex.performance_curves(small_df, mlp, "normalized")
    assert c["kind"] == "epoch" and c["step"][0] == 0 and c["kept"] == mlp[0].model.best_epoch_
    assert len(c["validation"]) == len(mlp[0].model.validation_curve_)
    with pytest.raises(ValueError, match="data='other'"):
        ex.performance_curves(small_df, mlp, "other")


def test_variant_ranges_and_verdicts():
    # Two variants, two seeds, curves written by hand: the range and the verdict follow.
    rows = []
    for variant, base in (("toolbox", 1e-3), ("stable selection", 1e-6)):
        for seed in (0, 1):
            for n in range(1, 21):
                rows.append({"variant": variant, "data": "real", "seed": seed, "neurons": n,
                             "train MSE": base * (1 + seed) / n, "repeat picks": 0})
    curves = pd.DataFrame(rows)
    table = ex.rbf_range_table(curves, at=(14,))
    assert table["variant"].tolist() == ["toolbox", "stable selection"]
    toolbox = table[table.variant == "toolbox"].iloc[0]
    assert toolbox["min"] == pytest.approx(1e-3 / 14) and toolbox["max"] == pytest.approx(2e-3 / 14)
    verdict = ex.rbf_range_verdicts(table).iloc[0]
    assert verdict["paper MSE"] == RBF["mse_real"]
    assert verdict["paper inside"] == (1e-6 / 14 <= RBF["mse_real"] <= 2e-3 / 14)
    assert verdict["reached by"] == "toolbox, stable selection"


def test_plateau_counts_the_seeds_on_which_the_mse_stays():
    # Toolbox: flat after 14 neurons on seed 0 (repeats picked), 1/n on seed 1; the stable
    # selection keeps falling on both seeds, and one of its runs stopped at 17 neurons.
    rows = []
    for variant in ("stable selection", "toolbox"):
        for seed in (0, 1):
            for n in range(1, 21):
                flat = variant == "toolbox" and seed == 0 and n > 14
                if variant == "stable selection" and seed == 1 and n > 17:
                    continue
                rows.append({"variant": variant, "data": "real", "seed": seed, "neurons": n,
                             "train MSE": 1.0 / min(n, 14) if flat else 1.0 / n,
                             "repeat picks": n - 14 if flat else 0})
    table = ex.rbf_plateau(pd.DataFrame(rows), after=14, until=20)
    assert table["variant"].tolist() == ["toolbox", "stable selection"]  # RBF_VARIANTS' order
    tb, st = table.iloc[0], table.iloc[1]
    assert tb["flat seeds"] == 1 and tb["seeds"] == 2 and tb["repeat picks between (max)"] == 6
    assert tb["max"] == 1.0 and tb["min"] == pytest.approx(14 / 20)
    assert st["flat seeds"] == 0 and st["min"] == pytest.approx(14 / 20) and st["max"] == pytest.approx(14 / 17)
    with pytest.raises(ValueError, match="until=14 must be greater than after=14"):
        ex.rbf_plateau(pd.DataFrame(rows), after=14, until=14)


def test_variant_runs_name_their_variant(small_df):
    runs = ex.rbf_variant_runs(small_df, [0], neurons=4)
    names = {r.network for r in runs}
    assert names == {f"RBF, {v}" for v in ex.RBF_VARIANTS}
    curves = ex.rbf_curves(runs)
    assert set(curves.variant) == set(ex.RBF_VARIANTS)
    assert curves.groupby(["variant", "data"]).size().max() == 4
    with pytest.raises(ValueError, match="variant='fast'"):
        ex.run_rbf(small_df, normalized=True, seed=0, variant="fast")
