import numpy as np
import pandas as pd
import pytest

from tricept_nb.studies import baselines as bl
from tricept_nb.studies.baselines import RBFInterpolatorRegressor, baseline_models, compare_baselines


def test_rbf_interpolator_merges_duplicates_and_interpolates():
    rng = np.random.default_rng(0)
    x = rng.uniform(0, 1, (50, 3))
    x = np.vstack([x, x[:10]])
    y = np.column_stack([x.sum(axis=1), x[:, 0] * x[:, 1]])
    m = RBFInterpolatorRegressor().fit(x, y)
    assert m.n_unique_ == 50
    assert np.abs(m.predict(x) - y).max() < 1e-8


def test_baseline_models_are_fixed():
    names = list(baseline_models())
    assert names[:3] == ["polynomial, degree 2", "polynomial, degree 3", "polynomial, degree 4"]
    assert "paper MLP 3-5-3 (LM)" in names and "paper RBF (newrb, 20)" in names


def test_the_box_predicted_in_blocks_is_each_model_s_own_prediction_to_the_bit():
    # More rows than a block, the last block short; each model's predict on all rows at once
    # (its library's code) is the reference.
    rng = np.random.default_rng(3)
    x, box = rng.uniform(0, 1, (400, 3)), rng.uniform(0, 1, (2 * bl._PREDICT_BLOCK + 37, 3))
    y = np.column_stack([np.sin(3 * x[:, 0]) + x[:, 1], x[:, 1] * x[:, 2], np.cos(x.sum(axis=1))])
    for name, model in baseline_models().items():
        model.fit(x, y)
        assert np.array_equal(bl._predict_by_blocks(model, box), model.predict(box)), name


def test_compare_baselines_rejects_bad_training():
    with pytest.raises(ValueError, match="training='grid'"):
        compare_baselines("paper_fit", training="grid")


def _scores(net_mse, poly_mse, plate_mse, net_box, other_box):
    models = ["polynomial, degree 4", "RBFInterpolator (thin plate)", "kernel ridge (Gaussian)", *bl.PAPER_NETWORKS]
    return pd.DataFrame({"model": models, "test MSE": [poly_mse, plate_mse, 1.0, net_mse, 10 * net_mse],
                         "max |error| box [mm]": [other_box, 10 * other_box, 20 * other_box, net_box, 10 * net_box]})


def test_trajectory_findings_on_both_sides():
    tables = {("a", "trajectory"): _scores(1e-9, 1e-13, 1e-17, 0.35, 45.0)}
    text = bl.trajectory_findings(tables, ["a"])
    assert "the degree-4 polynomial's MSE is 4.0 decades below the better network's" in text
    assert "miss by 0.35 – 900 mm" in text
    assert "than either network, by the decades above, and the exact thin-plate interpolant more so still." in text
    tables[("b", "trajectory")] = _scores(1e-13, 1e-11, 1e-10, 0.35, 45.0)
    text = bl.trajectory_findings(tables, ["a", "b"])
    assert "2.0 decades above the better network's" in text
    assert "more accurate than either network on a," in text and "not everywhere more so." in text
    text = bl.trajectory_findings(tables, ["b"])
    assert "the better network is more accurate than a polynomial of degree 4" in text


def test_box_verdict_on_both_sides():
    tables = {("a", "box"): _scores(1, 1, 1, 0.071, 0.0009), ("b", "box"): _scores(1, 1, 1, 0.01, 0.1)}
    text = bl.box_verdict(tables, ["a"])
    assert text.startswith("**Verdict: differs.** The paper's networks are not the best tool.")
    assert "polynomial, degree 4 misses by at most 0.0009 mm over the box, the better network by 0.071 mm (1.9 decades)" in text
    text = bl.box_verdict(tables, ["b"])
    assert text.startswith("**Verdict: reproduced.** The paper's networks are the best of these tools.")
    assert "the better network (paper MLP 3-5-3 (LM)) misses by at most 0.01 mm over the box" in text
    assert "The paper's networks are the best tool only on b." in bl.box_verdict(tables, ["a", "b"])
