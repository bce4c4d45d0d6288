"""Learning curves over the workspace box (chapter 12)."""

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest

from tricept_nb import TriceptGeometry
from tricept_nb.display.figures_beyond import fig_learning_curves
from tricept_nb.paper.printed import WORKSPACE
from tricept_nb.studies import learning as le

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


def _curve(mlp, rbf):
    """A learning_curves table: mlp {(hidden, samples): error}, rbf {(neurons, samples): error}."""
    rows = [("MLP", s, n, e, 1.0, 0.2) for (s, n), e in mlp.items()]
    rows += [("RBF", s, n, e, 1.0, 2.0) for (s, n), e in rbf.items()]
    return pd.DataFrame(rows, columns=["network", "size", "samples", "max |error| [mm]", "fit [s]",
                                       "predict [µs/pose]"])


def _refs(baseline_error, closed_time=0.05, closed_error=2e-13):
    return pd.DataFrame([("closed form (10)-(12)", 0, 0, closed_error, 0.0, closed_time),
                         ("kernel ridge (Gaussian) (chapter 8)", np.nan, 4095, baseline_error, 1.0, 30.0)],
                        columns=["network", "size", "samples", "max |error| [mm]", "fit [s]", "predict [µs/pose]"])


UNSTEADY_MLP = {(5, 500): 5.5, (10, 500): 3.8, (5, 2000): 4.6, (10, 2000): 0.9, (20, 2000): 2.0}
STEADY_MLP = {(5, 500): 0.5, (10, 500): 0.004, (5, 2000): 0.3, (10, 2000): 0.0008}


def test_learning_verdict_nothing_reached():
    # The RBF's best, 0.06 mm, is more than RBF_MARGIN times 10 µm away: not reached, for certain.
    curves = {"machine_size": _curve(UNSTEADY_MLP, {(10, 250): 50.0, (100, 250): 0.4, (200, 250): 0.09,
                                                    (100, 500): 0.25, (200, 500): 0.07, (400, 500): 0.06})}
    text = le.learning_verdict(curves, {"machine_size": _refs(0.065)}, 200)
    assert "On the machine-size platform nothing in the sweep reaches 10 µm." in text
    assert "reached: yes" not in text and " reaches 10 µm with" not in text
    assert "do not help steadily within 200 LM epochs" in text
    assert "largest error falls with its neurons, from 50 mm at 10 to 0.06 mm at 400 (500 poses)" in text
    assert "not steadily" not in text
    # 0.09 -> 0.07 at 200 neurons: far less than the factor two newrb results can differ by.
    assert ("; whether more samples lower it, rounding decides (less than a factor 25 apart) (with 200 neurons: "
            "0.09 mm from 250 poses") in text
    assert "misses by 0.065 mm, more than 10 µm." in text
    assert "Nothing but the closed form comes within 1 µm." in text


@pytest.mark.parametrize("rbf_best, side", [(0.0019, "reaches"), (0.0021, "line"), (0.0099, "line"),
                                             (0.0101, "line"), (0.049, "line"), (0.051, "not")])
def test_the_rbf_reaches_a_threshold_only_beyond_rounding(rbf_best, side):
    # newrb is decided by rounding (one result moved by 4.85x between two machines): an RBF is on
    # one side of 10 µm only beyond a factor RBF_MARGIN = 5; between, the sentence says rounding decides.
    rbf = {(100, 500): 0.3, (200, 500): rbf_best}
    text = le.learning_verdict({"paper_fit": _curve(UNSTEADY_MLP, rbf)}, {"paper_fit": _refs(0.02)}, 200)
    phrase = le.reach_phrase(_curve(UNSTEADY_MLP, rbf), 0.01)
    assert le.RBF_MARGIN == 5 and le.RBF_TREND == 25
    if side == "reaches":
        assert "the RBF network reaches 10 µm, with a margin beyond rounding's reach, with 200 neurons" in text
        assert phrase.startswith("RBF 200 on 500 poses")
    elif side == "line":
        assert f"the RBF network comes to the 10 µm line (its best, {rbf_best:.3g} mm with 200 neurons" in text
        assert "rounding decides which side newrb lands on" in text and "nothing in the sweep" not in text
        assert phrase.startswith("RBF at the line (its best") and "rounding decides the side" in phrase
    else:
        assert "nothing in the sweep reaches 10 µm" in text and "line" not in text
        assert phrase.startswith("none of the sizes tried (best RBF 200")


def test_learning_verdict_reached_on_both_sides_of_each_threshold():
    # The MLP at 0.0008 mm reaches 1 µm and 10 µm (LM is robust: no margin); the RBF at 0.001 mm
    # reaches 10 µm beyond rounding and rises more than 25-fold at 400.
    rbf = {(100, 250): 0.3, (200, 250): 0.03, (100, 500): 0.1, (200, 500): 0.001, (400, 500): 0.03}
    curves = {"paper_fit": _curve(STEADY_MLP, rbf)}
    text = le.learning_verdict(curves, {"paper_fit": _refs(0.0009)}, 200)
    assert "On the reconstructed `paper_fit`" in text and "nothing in the sweep" not in text
    assert ("the MLP reaches 10 µm with 10 hidden neurons from 500 poses and the RBF network reaches 10 µm, with a "
            "margin beyond rounding's reach, with 200") in text
    assert "The MLP improves steadily with hidden neurons and samples, to 0.0008 mm" in text
    assert "but not steadily: from 200 to 400 neurons (500 poses) its error rises from 0.001 to 0.03 mm" in text
    assert ", and more samples lower it (with 200 neurons: 0.03 mm from 250 poses and 0.001 mm from 500 poses)" in text
    assert "misses by 0.0009 mm, within 10 µm." in text
    assert ("Within 1 µm: the MLP with 10 hidden neurons on `paper_fit` and chapter 8's kernel ridge (Gaussian) on "
            "`paper_fit`, besides the closed form.") in text
    rbf[(400, 500)] = 0.02                  # a rise of less than 25-fold is not read as one
    text = le.learning_verdict({"paper_fit": _curve(STEADY_MLP, rbf)}, {"paper_fit": _refs(0.0009)}, 200)
    assert "not steadily" not in text
    # The MLP at 0.0101 mm does not reach 10 µm (no margin for LM); nothing within 1 µm.
    mlp = {(5, 500): 0.5, (10, 500): 0.0101}
    text = le.learning_verdict({"paper_fit": _curve(mlp, {(100, 500): 0.5})}, {"paper_fit": _refs(0.0011)}, 200)
    assert "nothing in the sweep reaches 10 µm" in text and "Nothing but the closed form comes within 1 µm." in text
    mlp[(10, 500)] = 0.0099
    text = le.learning_verdict({"paper_fit": _curve(mlp, {(100, 500): 0.5})}, {"paper_fit": _refs(0.0011)}, 200)
    assert "the MLP reaches 10 µm with 10 hidden neurons" in text
    assert le.reach_phrase(_curve(mlp, {(100, 500): 0.5}), 0.01) == "MLP 10 on 500 poses (9.9 µm)"


def test_learning_verdict_samples_that_do_not_help():
    rbf = {(100, 250): 0.1, (200, 250): 0.001, (100, 500): 0.2, (200, 500): 0.03}
    text = le.learning_verdict({"machine_size": _curve(UNSTEADY_MLP, rbf)}, {"machine_size": _refs(0.06)}, 50)
    assert "; more samples do not help steadily (with 200 neurons: 0.001 mm from 250 poses and 0.03 mm" in text
    assert "more samples lower it" not in text


def test_learning_verdict_checks_its_input():
    with pytest.raises(ValueError, match="same, non-empty set"):
        le.learning_verdict({"a": _curve(STEADY_MLP, {})}, {}, 10)


def test_learning_speed_verdict_on_both_sides():
    curves = {"machine_size": _curve(UNSTEADY_MLP, {(100, 500): 0.03}), "paper_fit": _curve(STEADY_MLP, {(100, 500): 0.005})}
    text = le.learning_speed_verdict(curves, {g: _refs(0.06) for g in curves})
    assert "agrees with the general inverse kinematics to rounding (2.0e-13 mm)" in text
    assert "it is the fastest per pose on every geometry, and the next fastest takes 4.0 times as long" in text
    assert "would still lose to ten lines of trigonometry" in text and "larger and trained longer" in text
    reached = {"paper_fit": curves["paper_fit"]}
    text = le.learning_speed_verdict(reached, {"paper_fit": _refs(0.06)})
    assert "fastest per pose on `paper_fit`" in text and "Where a network of the sweep reaches" in text
    text = le.learning_speed_verdict(curves, {"machine_size": _refs(0.06, closed_time=0.5, closed_error=1e-6),
                                              "paper_fit": _refs(0.06)})
    assert "differs from the general inverse kinematics by up to 1.0e-06 mm" in text
    assert "per pose it is not the fastest on the machine-size platform (MLP takes 0.40 times as long)" in text
    assert "fastest per pose on every geometry" not in text and "it errs where the closed form does not" in text
