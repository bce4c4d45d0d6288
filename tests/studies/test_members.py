import numpy as np
import pandas as pd
import pytest

from tricept_nb import TriceptGeometry
from tricept_nb.paper import reconstruction as rec
from tricept_nb.paper import trajectory as tr
from tricept_nb.paper.data import make_dataset
from tricept_nb.paper.printed import MLP, RBF
from tricept_nb.studies import experiments as ex
from tricept_nb.studies import members as M

SMALL = TriceptGeometry(0.4057, 345.3793, 0.2669)
LARGE = TriceptGeometry(32.9338, 486.4124, -35.1339)


def _members(bounds):
    # Members at the chapters' counts; ``bounds`` per member: (q1, q2, q3) median bounds [mm].
    counts = " ".join(str(c) for c in tr.chapters_stroke_counts())
    rows = []
    for k, (g, b) in enumerate(zip((SMALL, LARGE), bounds, strict=True)):
        rows.append({"member": f"m{k}", "solution": f"s{k}", "start": 0, "a": g.a, "b": g.b, "d": g.d, "loss": 1.0,
                     "counts": counts, "bound q1": b[0], "bound q2": b[1], "bound q3": b[2]})
    return pd.DataFrame(rows)


def test_a_median_below_the_bound_is_unreachable_and_reported_not_dropped():
    above = rec.printed_medians() + 0.2
    cells = M.member_cells(_members([above, [np.nan] * 3]))
    kinds = cells.groupby("member")["kind"].value_counts().unstack(fill_value=0)
    assert kinds.loc["m0", "unreachable"] == 3 and kinds.loc["m1"].get("unreachable", 0) == 0
    assert kinds.loc["m0", "reachable"] + 3 == kinds.loc["m1", "reachable"]
    miss = M.unreachable_cells(cells)
    assert miss["cell"].tolist() == ["q1 median", "q2 median", "q3 median"]
    np.testing.assert_allclose(miss["below the bound [mm]"], 0.2, atol=1e-9)
    summary = M.reconstruction_set(cells, 1e9)
    assert summary.set_index("member").loc["m0", "unreachable"] == 3
    assert "proven out of reach" in M.set_finding(summary, 1e9)


def test_a_member_outside_the_tolerance_is_excluded():
    cells = M.member_cells(_members([[np.nan] * 3, [np.nan] * 3]))
    summary = M.reconstruction_set(cells, 1e9).set_index("member")
    worst = summary["worst |z|"]
    assert worst["m0"] != worst["m1"]
    between = float(np.sqrt(worst["m0"] * worst["m1"]))
    inside = M.reconstruction_set(cells, between).set_index("member")["in set"]
    assert inside[worst.idxmin()] and not inside[worst.idxmax()]
    # The worst cell is the largest |residual| over the reachable cells.
    reach = cells[(cells.member == "m1") & (cells.kind == "reachable")]
    assert worst["m1"] == pytest.approx(reach["in precisions"].abs().max())


def test_bad_inputs_raise_naming_the_value():
    cells = M.member_cells(_members([[np.nan] * 3, [np.nan] * 3]))
    with pytest.raises(ValueError, match="tolerance=-1"):
        M.reconstruction_set(cells, -1.0)
    with pytest.raises(ValueError, match="member='nobody'"):
        M.member_geometry(_members([[np.nan] * 3] * 2), "nobody")
    with pytest.raises(ValueError, match="quantity='MLP'"):
        M.quantity_values(_runs({"m0": 1.0}), "m0", "MLP")
    with pytest.raises(ValueError, match="rows='val'"):
        M.quantity_values(_runs({"m0": 1.0}), "m0", "MLP, real", rows="val")
    with pytest.raises(ValueError, match="rows='validation'"):
        M.quantity_values(_runs({"m0": 1.0}), "m0", "RBF, real, 14 neurons", rows="validation")
    with pytest.raises(ValueError, match="option='fast'"):
        M.run_member(make_dataset(SMALL), "MLP", normalized=True, seed=0, option="fast")
    with pytest.raises(ValueError, match="is not a file"):
        M.read_members("no/such/members.csv")
    twice = _members([[np.nan] * 3] * 2).assign(member="m0")
    with pytest.raises(ValueError, match="'m0' twice"):
        M.check_members(twice)


def test_run_member_recomputes_the_experiments_training_mse():
    df = make_dataset(SMALL)
    mlp = M.run_member(df, "MLP", normalized=True, seed=1, option="sum")
    assert len(mlp) == 1
    ref = ex.run_mlp(df, normalized=True, seed=1, jacobian_scaling="sum")
    assert mlp[0]["train MSE"] == pytest.approx(ref.train_mse, rel=1e-12)
    assert mlp[0]["test MSE"] == pytest.approx(ref.test_mse, rel=1e-12)
    n_train, n_test = 4818 - round(0.15 * 4818), round(0.15 * 4818)
    weighted = (n_train * mlp[0]["train MSE"] + n_test * mlp[0]["test MSE"]) / 4818
    assert mlp[0]["all MSE"] == pytest.approx(weighted, rel=1e-12)
    kept = ref.model.best_epoch_
    assert mlp[0]["fit MSE"] == pytest.approx(ref.model.loss_curve_[kept], rel=1e-12)
    assert mlp[0]["validation MSE"] == pytest.approx(ref.model.validation_curve_[kept], rel=1e-12)
    assert mlp[0]["fit MSE"] != pytest.approx(mlp[0]["train MSE"], rel=1e-9)  # 70 % of the rows, not 85 %
    rbf = M.run_member(df, "RBF", normalized=False, seed=0, option="stable selection")
    assert [r["neurons"] for r in rbf] == [RBF["neurons_at_mse_real"], RBF["max_neurons"]]
    ref = ex.run_rbf(df, normalized=False, seed=0, variant="stable selection")
    assert rbf[1]["train MSE"] == pytest.approx(ref.train_mse, rel=1e-9)
    assert rbf[0]["train MSE"] >= rbf[1]["train MSE"]
    share = float(np.mean(np.abs(ref.test_errors) < 1e-2))
    assert rbf[1]["share < 0.01"] == pytest.approx(share)
    assert np.isnan(rbf[1]["fit MSE"]) and np.isnan(rbf[1]["validation MSE"])


def test_newrb_on_all_rows_fits_every_row_in_the_data_sets_order():
    from tricept_nb.nets.rbf import NewRBRegressor

    df = make_dataset(SMALL)
    on_all = M.rbf_on_all_rows(df, normalized=False, option="stable selection")
    x, y = df[["theta_rad", "psi_rad", "c_mm"]].to_numpy(), df[["q1_mm", "q2_mm", "q3_mm"]].to_numpy()
    model = NewRBRegressor(spread=RBF["spread_real"], max_neurons=RBF["max_neurons"], selection="stable").fit(x, y)
    assert on_all[RBF["max_neurons"]] == pytest.approx(np.mean((model.predict(x) - y) ** 2), rel=1e-9)
    assert on_all[RBF["neurons_at_mse_real"]] == pytest.approx(model.loss_curve_[RBF["neurons_at_mse_real"] - 1])


def _runs(mse_by_member: dict, *, seeds=(0, 1, 2, 3), spread=1.5) -> pd.DataFrame:
    # Every run of every member at ``factor × printed`` for the member's factor, spread over
    # the seeds between factor/spread and factor·spread; shares all 1.
    rows = []
    printed = {("MLP", "normalized"): MLP["mse_normalized"], ("MLP", "real"): MLP["mse_real"],
               ("RBF", "normalized"): RBF["mse_normalized"], ("RBF", "real"): RBF["mse_real"]}
    for member, factor in mse_by_member.items():
        for (net, data), p in printed.items():
            options = M.SCALINGS if net == "MLP" else tuple(ex.RBF_VARIANTS)
            for option in options:
                for k, seed in enumerate(seeds):
                    f = factor * spread ** (2 * k / (len(seeds) - 1) - 1)
                    for neurons in ((0,) if net == "MLP" else (14, 20)):
                        rows.append({"member": member, "network": net, "data": data, "option": option,
                                     "seed": seed, "neurons": neurons, "train MSE": f * p, "test MSE": 2 * f * p,
                                     "all MSE": 1.1 * f * p, "fit MSE": 0.9 * f * p,
                                     "validation MSE": 1.2 * f * p if net == "MLP" else np.nan,
                                     "share < 1e-05": 1.0, "share < 0.0001": 1.0,
                                     "share < 0.01": 1.0})
    return pd.DataFrame(rows)


def test_verdicts_over_members_count_how_often_and_say_if_they_depend_on_the_member():
    runs = _runs({"low": 1.0, "high": 10.0, "higher": 30.0})
    verdicts = M.member_verdicts(runs, ["low", "high", "higher"])
    assert set(verdicts.loc[verdicts.member == "low", "verdict"]) == {"reproduced"}
    assert set(verdicts.loc[verdicts.member == "high", "paper lies"]) == {"below"}
    freq = M.verdict_frequencies(verdicts).set_index("quantity")
    assert freq["paper below"].tolist() == [2] * 4 and freq["paper inside or at the edge of"].tolist() == [1] * 4
    assert freq["depends on the reconstruction"].all()
    sentences = M.verdict_sentences(freq.reset_index())
    assert "below the band in 2 of 3 members" in sentences[0]
    one = M.verdict_frequencies(M.member_verdicts(runs, ["high", "higher"]))
    assert not one["depends on the reconstruction"].any()
    assert "in all 2 members" in M.verdict_sentences(one)[0]
    # The RBF is held against the toolbox runs at its printed neuron count, the MLP against both scalings.
    assert len(M.quantity_values(runs, "low", "RBF, real, 14 neurons")) == 4
    assert len(M.quantity_values(runs, "low", "MLP, real")) == 8
    np.testing.assert_allclose(M.quantity_values(runs, "low", "MLP, real", rows="test"),
                               2 * M.quantity_values(runs, "low", "MLP, real"))
    # newrb on every row is one fit, whatever the seed.
    assert len(M.quantity_values(runs, "low", "RBF, real, 14 neurons", rows="fit")) == 1


def test_share_verdicts_follow_the_runs_shares():
    runs = _runs({"a": 1.0, "b": 1.0})
    runs.loc[(runs.member == "b") & (runs.network == "RBF"), "share < 0.01"] = 0.5
    shares = M.share_verdicts(runs, ["a", "b"])
    rbf_real = shares[(shares.network == "RBF") & (shares.data == "real") & (shares.claim != M.PLATEAU_CLAIM)
                      ].set_index("member")
    assert rbf_real.loc["a", "verdict"] == "reproduced" and rbf_real.loc["b", "verdict"] == "differs"
    freq = M.share_frequencies(shares)
    row = freq[(freq.network == "RBF") & (freq.data == "real")].iloc[0]
    assert row["depends on the reconstruction"] and row["runs holding"] == "4 of 8"
    # The plateau: flat where MSE(20) is within 10 % of MSE(14).
    plateau = shares[shares.claim == M.PLATEAU_CLAIM].set_index("member")
    assert plateau["holds in"].tolist() == [4, 4] and set(plateau["verdict"]) == {"reproduced"}
    at20 = (runs.network == "RBF") & (runs.neurons == 20) & (runs.data == "real") & (runs.member == "b")
    runs.loc[at20, "train MSE"] *= 0.5
    plateau = M.share_verdicts(runs, ["a", "b"]).query("claim == @M.PLATEAU_CLAIM").set_index("member")
    assert plateau.loc["b", "holds in"] == 0 and plateau.loc["b", "verdict"] == "differs"
