import numpy as np
import pandas as pd
import pytest

from tricept_nb import TriceptGeometry
from tricept_nb.paper import trajectory as tr
from tricept_nb.paper.printed import MLP, RBF
from tricept_nb.studies import experiments as ex
from tricept_nb.studies import members as M
from tricept_nb.studies import search as S

PRINTED = {("MLP", "normalized"): MLP["mse_normalized"], ("MLP", "real"): MLP["mse_real"],
           ("RBF", "normalized"): RBF["mse_normalized"], ("RBF", "real"): RBF["mse_real"]}
Q = list(M.QUANTITIES)


def _runs(factor, seeds=(0, 1, 2)) -> pd.DataFrame:
    # ``factor(member, net, data, option, seed, neurons)`` × printed for every run; the test rows
    # at twice the training MSE, all rows at 1.5 times, the toolbox's record at 3, validation at 4.
    rows = []
    for member in ("A", "B"):
        for (net, data), p in PRINTED.items():
            for option in (M.SCALINGS if net == "MLP" else tuple(ex.RBF_VARIANTS)):
                for seed in seeds:
                    for neurons in ((0,) if net == "MLP" else (14, 20)):
                        f = factor(member, net, data, option, seed, neurons)
                        rows.append({"member": member, "network": net, "data": data, "option": option,
                                     "seed": seed, "neurons": neurons, "train MSE": f * p, "test MSE": 2 * f * p,
                                     "all MSE": 1.5 * f * p, "fit MSE": 3 * f * p,
                                     "validation MSE": 4 * f * p if net == "MLP" else np.nan})
    return pd.DataFrame(rows)


def _far(*_):
    return 10.0


def _planted(member, net, data, option, seed, neurons):
    # Member B, trainlm "sum", newrb "stable selection", seed 1: ratios 1.5, 0.8, 1.2, 0.6 on the
    # training rows (the RBF at its printed neuron count); everything else 10× off.
    if member == "B" and seed == 1 and option in ("sum", "stable selection"):
        return {("MLP", "normalized"): 1.5, ("MLP", "real"): 0.8, ("RBF", "normalized"): 1.2 if neurons == 20 else 9.0,
                ("RBF", "real"): 0.6 if neurons == 14 else 9.0}[(net, data)]
    return 10.0


def test_the_grid_is_exhaustive_and_the_best_ratios_recompute_from_the_runs():
    runs = _runs(_planted)
    grid = S.search_grid(runs)
    n_mlp, n_rbf = len(M.SCALINGS) * len(M.ROWS["MLP"]), len(ex.RBF_VARIANTS) * len(M.ROWS["RBF"])
    assert len(grid) == 2 * 3 * n_mlp * n_rbf
    best = S.best_configurations(grid, 1).iloc[0]
    assert tuple(best[list(S.CONFIG)]) == ("B", "sum", "stable selection", "train", "train", "1")
    # Independently: each ratio is the run's MSE over the printed one.
    for q, (net, data, neurons, printed) in M.QUANTITIES.items():
        sel = runs[(runs.member == "B") & (runs.network == net) & (runs.data == data) & (runs.seed == 1)
                   & (runs.option == (best["scaling"] if net == "MLP" else best["variant"]))
                   & (runs.neurons == (neurons or 0))]
        assert best[q] == pytest.approx(float(sel["train MSE"].iloc[0]) / printed)
    assert best["worst |log2|"] == pytest.approx(np.log2(1 / 0.6))
    assert best["worst ratio"] == pytest.approx(0.6)
    # Within 2×: the RBF over its training rows (0.6 … 1.5) and over all rows (1.5 × 1.2 = 1.8).
    hits = S.within_factor(grid, 2.0)
    assert sorted(hits["RBF rows"]) == ["all", "train"] and set(hits["MLP rows"]) == {"train"}
    assert "2 give all four printed MSEs within a factor 2" in S.search_finding(grid)


def test_no_configuration_within_the_factor_is_said_so_with_the_closest():
    grid = S.search_grid(_runs(_far))
    assert S.within_factor(grid, 2.0).empty
    text = S.search_finding(grid)
    assert "none gives all four printed MSEs within a factor 2" in text and "factor 10 at worst" in text
    # The test rows double every MSE: 20×, the worst; the validation rows (MLP) 40×.
    both = (grid["MLP rows"] == "test") & (grid["RBF rows"] == "test")
    assert grid.loc[both, "worst ratio"].eq(20.0).all()
    assert grid.loc[grid["MLP rows"] == "validation", "worst ratio"].ge(40.0).all()


def test_per_run_seeds_pick_the_best_seed_of_each_mse():
    def factor(member, net, data, option, seed, neurons):
        good = {("MLP", "normalized"): 0, ("MLP", "real"): 1, ("RBF", "normalized"): 2, ("RBF", "real"): 0}
        return 1.1 if member == "A" and seed == good[(net, data)] else 5.0

    runs = _runs(factor)
    shared = S.search_grid(runs)
    per_run = S.search_grid(runs, seeds="per run")
    assert S.within_factor(shared).empty
    best = S.best_configurations(per_run, 1).iloc[0]
    assert best["seed"] == "0 / 1 / 2 / 0" and best["worst |log2|"] == pytest.approx(np.log2(1.1))
    assert len(per_run) == 2 * len(M.SCALINGS) * len(M.ROWS["MLP"]) * len(ex.RBF_VARIANTS) * len(M.ROWS["RBF"])


def test_the_frontier_drops_dominated_configurations():
    grid = S.search_grid(_runs(_planted))
    front = S.frontier(grid)
    logs = grid[[f"|log2| {q}" for q in Q]].to_numpy()
    for _, row in front.iterrows():
        mine = row[[f"|log2| {q}" for q in Q]].to_numpy(dtype=float)
        assert not np.any(np.all(logs <= mine, axis=1) & np.any(logs < mine, axis=1))
    assert front.iloc[0]["member"] == "B" and len(front) < len(grid)


def test_bad_inputs_raise_naming_the_value():
    runs = _runs(_far)
    with pytest.raises(ValueError, match="seeds='each'"):
        S.search_grid(runs, seeds="each")
    grid = S.search_grid(runs)
    with pytest.raises(ValueError, match="factor=1"):
        S.within_factor(grid, 1.0)
    with pytest.raises(ValueError, match="lacks the column"):
        S.frontier(grid.drop(columns="worst |log2|"))
    members = pd.DataFrame([{"member": "A", "solution": "s", "start": 0, "a": 0.4057, "b": 345.3793, "d": 0.2669,
                             "loss": 1.0, "counts": " ".join(map(str, tr.chapters_stroke_counts())),
                             "bound q1": np.nan, "bound q2": np.nan, "bound q3": np.nan}])
    config = {"member": "A", "scaling": "mean", "variant": "toolbox", "MLP rows": "train", "RBF rows": "train"}
    with pytest.raises(ValueError, match="RBF rows='validation'"):
        S.recompute_configuration(members, {**config, "RBF rows": "validation", "seed": 0})
    with pytest.raises(ValueError, match="seed='1 / 2'"):
        S.recompute_configuration(members, {**config, "seed": "1 / 2"})
    with pytest.raises(ValueError, match="lacks"):
        S.recompute_configuration(members, {"member": "A", "seed": 0})


def test_recompute_configuration_trains_the_four_networks_again():
    g = TriceptGeometry(0.4057, 345.3793, 0.2669)
    members = pd.DataFrame([{"member": "A", "solution": "s", "start": 0, "a": g.a, "b": g.b, "d": g.d, "loss": 1.0,
                             "counts": " ".join(map(str, tr.chapters_stroke_counts())),
                             "bound q1": np.nan, "bound q2": np.nan, "bound q3": np.nan}])
    config = {"member": "A", "scaling": "mean", "variant": "stable selection", "MLP rows": "test",
              "RBF rows": "test", "seed": "0 / 1 / 0 / 1"}
    ratios = S.recompute_configuration(members, config)
    df = M.member_dataset(members, "A")
    mlp_real = ex.run_mlp(df, normalized=False, seed=1)
    assert ratios["MLP, real"] == pytest.approx(mlp_real.test_mse / MLP["mse_real"], rel=1e-12)
    rbf_norm = ex.run_rbf(df, normalized=True, seed=0, variant="stable selection")
    assert ratios[Q[2]] == pytest.approx(rbf_norm.test_mse / RBF["mse_normalized"], rel=1e-12)
    on_all = S.recompute_configuration(members, {**config, "RBF rows": "fit"})
    assert on_all[Q[3]] == pytest.approx(
        M.rbf_on_all_rows(df, normalized=False, option="stable selection")[14] / RBF["mse_real"], rel=1e-12)


def test_the_frontier_figure_draws_one_line_per_configuration():
    from tricept_nb.display.figures_beyond import fig_search_frontier

    front = S.frontier(S.search_grid(_runs(_planted))).head(3)
    fig = fig_search_frontier(front, Q)
    ax = fig.axes[0]
    assert len(ax.get_lines()) == 1 + 3  # the line at 1, then one per configuration
    np.testing.assert_allclose(ax.get_lines()[1].get_ydata(), front.iloc[0][Q].to_numpy(dtype=float))
    with pytest.raises(ValueError, match="labels has 1 entries for 3"):
        fig_search_frontier(front, Q, labels=["one"])
    with pytest.raises(ValueError, match="factor=1"):
        fig_search_frontier(front, Q, factor=1)
    with pytest.raises(TypeError, match="quantities='MLP'"):
        fig_search_frontier(front, "MLP")
