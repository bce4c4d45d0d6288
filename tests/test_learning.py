"""Learning curves over the workspace box (chapter 12)."""

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest

from tricept_nb import TriceptGeometry
from tricept_nb import learning as le
from tricept_nb.figures_beyond import fig_learning_curves
from tricept_nb.paper import WORKSPACE

SMALL = dict(hidden=(2, 4), mlp_samples=(60,), neurons=(3, 8, 1000), rbf_samples=(40,), epochs=5, n_eval=200)


@pytest.fixture(scope="module")
def table():
    return le.learning_curves("machine_size", **SMALL)


def test_evaluation_poses_hold_the_box_corners():
    poses = le.evaluation_poses(100, 0)
    assert poses.shape == (127, 3)
    lo = [WORKSPACE[k][0] for k in ("theta", "psi", "c")]
    hi = [WORKSPACE[k][1] for k in ("theta", "psi", "c")]
    assert np.all(poses >= lo) and np.all(poses <= hi)
    assert any(np.allclose(p, lo) for p in poses) and any(np.allclose(p, hi) for p in poses)


def test_box_training_set_is_exact_and_scaled():
    x, y, sx, sy = le.box_training_set(TriceptGeometry.machine_size(), 50, 1)
    assert x.shape == y.shape == (50, 3)
    assert sx.transform(x).min() == pytest.approx(0.0) and sy.transform(y).max() == pytest.approx(1.0)
    np.testing.assert_array_equal(x, le.box_training_set(TriceptGeometry.machine_size(), 50, 1)[0])


def test_learning_curves_rows(table):
    assert list(table.columns) == ["network", "size", "samples", "max |error| [mm]", "fit [s]", "predict [µs/pose]"]
    mlp, rbf = table[table.network == "MLP"], table[table.network == "RBF"]
    assert list(mlp["size"]) == [2, 4] and set(mlp["samples"]) == {60}
    assert list(rbf["size"]) == [3, 8]  # 1000 neurons exceed the 40 samples
    assert np.all(table["max |error| [mm]"] > 0)
    # The RBF of a longer growth, cut at 3 neurons, is the 3-neuron growth.
    alone = le.rbf_curve("machine_size", 40, (3,), n_eval=200)[0]
    assert alone["max |error| [mm]"] == rbf.iloc[0]["max |error| [mm]"]


def test_learning_curves_identical_whatever_n_jobs(table):
    parallel = le.learning_curves("machine_size", **SMALL, n_jobs=2, backend="threading")
    cols = ["network", "size", "samples", "max |error| [mm]"]
    pd.testing.assert_frame_equal(parallel[cols], table[cols], check_exact=True)


def test_smallest_reaching_picks_the_smallest_or_the_best():
    table = pd.DataFrame({"network": ["RBF"] * 3 + ["MLP"], "size": [10, 20, 40, 5], "samples": [100] * 4,
                          "max |error| [mm]": [0.1, 0.005, 0.0001, 1.0], "fit [s]": [1.0] * 4,
                          "predict [µs/pose]": [1.0] * 4})
    out = le.smallest_reaching(table, (0.01, 0.001)).set_index(["network", "threshold [mm]"])
    assert out.loc[("RBF", 0.01), "size"] == 20 and out.loc[("RBF", 0.001), "size"] == 40
    assert not out.loc[("MLP", 0.01), "reached"] and out.loc[("MLP", 0.01), "size"] == 5


def test_reference_rows():
    baselines = pd.DataFrame({"model": ["a", "b"], "max |error| box [mm]": [0.5, 0.05], "fit [s]": [1.0, 2.0],
                              "predict 723 [s]": [0.001, 0.002]})
    refs = le.reference_rows("machine_size", baselines, n_eval=100, repeat=1)
    assert refs["max |error| [mm]"].iloc[0] < 1e-9
    assert refs["network"].iloc[1] == "b (chapter 8)" and refs["predict [µs/pose]"].iloc[1] == pytest.approx(2e3 / 723)


def test_figure_draws_every_curve(table):
    fig = fig_learning_curves({"machine_size": table})
    assert len(fig.axes[0].lines) == 2 + 2  # MLP 60 samples, RBF 40 samples, two thresholds
    plt.close(fig)


@pytest.mark.parametrize(("call", "match"), [
    (lambda: le.evaluation_poses(0), "n_random"),
    (lambda: le.box_training_set(TriceptGeometry.machine_size(), 5), "n_samples"),
    (lambda: le.mlp_point("tiny", 5, 100), "geometry_preset"),
    (lambda: le.mlp_point("machine_size", 0, 100), "hidden"),
    (lambda: le.rbf_curve("machine_size", 20, (50,)), "neurons"),
    (lambda: le.rbf_curve("machine_size", 20, (5,), spread=0.0), "spread"),
    (lambda: le.learning_curves("machine_size", hidden=()), "hidden"),
    (lambda: le.learning_curves("machine_size", n_jobs=0), "n_jobs"),
    (lambda: le.smallest_reaching(pd.DataFrame({"network": ["MLP"]})), "table"),
    (lambda: le.reference_rows("machine_size", pd.DataFrame({"model": ["a"]})), "baselines"),
    (lambda: fig_learning_curves({}), "tables"),
])
def test_bad_input_names_the_parameter(call, match):
    with pytest.raises((ValueError, TypeError), match=match):
        call()
