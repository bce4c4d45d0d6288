"""The compiled (numba) closed form and networks of chapter 13 compute what their Python forms do."""

import numpy as np
import pandas as pd
import pytest

from tricept_nb import TriceptGeometry, inverse_kinematics
from tricept_nb.nets.scaled import ScaledModel
from tricept_nb.paper.data import make_dataset
from tricept_nb.studies import compiled as co
from tricept_nb.studies.experiments import make_split, run_mlp, run_rbf


@pytest.fixture(scope="module")
def pair():
    g = TriceptGeometry.machine_size()
    df = make_dataset(g, n_samples=300)
    split = make_split(df, normalized=True, seed=0)
    mlp = run_mlp(df, normalized=True, seed=0, epochs=10).model
    rbf = run_rbf(df, normalized=True, seed=0, neurons=8).model
    return g, ScaledModel(mlp, split.x_scaler, split.y_scaler), ScaledModel(rbf, split.x_scaler, split.y_scaler)


def test_compiled_closed_form_is_the_inverse_kinematics(random_poses, geometry):
    np.testing.assert_allclose(co.compiled_closed_form(geometry)(random_poses),
                               inverse_kinematics(random_poses, geometry), rtol=1e-12, atol=1e-9)


def test_compiled_networks_predict_as_the_estimators(pair, random_poses):
    _, mlp, rbf = pair
    np.testing.assert_allclose(co.compiled_mlp(mlp)(random_poses), mlp.predict(random_poses), rtol=1e-10, atol=1e-8)
    np.testing.assert_allclose(co.compiled_rbf(rbf)(random_poses), rbf.predict(random_poses), rtol=1e-10, atol=1e-8)


def test_speed_table(pair):
    g, mlp, rbf = pair
    table = co.compiled_speed_table(g, mlp, rbf, n_batch=2000, n_single=50, repeat=1)
    assert list(table["method"]) == ["closed form (10)-(12)", "MLP 3-5-3", "RBF 20 neurons"]
    assert table["vs closed form (one)"].iloc[0] == 1.0 and np.all(table["one call [µs]"] > 0)
    assert table["max |error| [mm]"].iloc[0] < 1e-9 < table["max |error| [mm]"].iloc[1]


@pytest.mark.parametrize(("call", "match"), [
    (lambda: co.compiled_closed_form("machine_size"), "geometry"),
    (lambda: co.compiled_closed_form(TriceptGeometry.machine_size())([[0.0, 0.0]]), "poses"),
    (lambda: co.compiled_mlp(3), "scaled"),
    (lambda: co.compiled_rbf(None), "scaled"),
    (lambda: co.compiled_speed_report("tiny"), "geometry_preset"),
    (lambda: co.compiled_speed_report("machine_size", n_batch=0), "n_batch"),
])
def test_bad_input_names_the_parameter(call, match):
    with pytest.raises((ValueError, TypeError), match=match):
        call()


def _beside(loop, one=(0.4, 0.7, 0.6), closed_error=2e-13):
    """A compiled_beside_python table for two geometries: loop ratios of the MLP and the RBF."""
    rows = []
    for g in ("paper_fit", "machine_size"):
        for m, r, t in zip(("closed form (10)-(12)", "MLP 3-5-3", "RBF 20 neurons"), (1.0, *loop), one, strict=True):
            rows.append({"geometry": g, "method": m, "compiled, one call [µs]": t,
                         "compiled, in a loop [µs/pose]": 0.025 * r, "loop vs closed form": r,
                         "Python, one pose [µs]": 2.0, "numpy batch [µs/pose]": 0.09, "batch vs closed form": 1.0})
    errors = pd.DataFrame({g: [closed_error, 36.5, 16.5] for g in ("paper_fit", "machine_size")},
                          index=["closed form (10)-(12)", "MLP 3-5-3", "RBF 20 neurons"])
    return pd.DataFrame(rows), errors


def test_compiled_verdict_when_the_closed_form_is_faster():
    text = co.compiled_verdict(*_beside((4.8, 6.0)))
    assert text.startswith("**Verdict: in compiled code the speed claim does not hold.**")
    assert "costs about 25 ns per pose in a loop on the machine-size platform — 3.6 times less than vectorized numpy" in text
    assert "the MLP (five `tanh`) 4.8 times as much and the RBF (twenty `exp`) 6.0 times as much" in text
    assert "(on `paper_fit`: 4.8 and 6.0)" in text
    assert "whichever is computed: the call, not the arithmetic." in text
    assert "buy nothing for their cost: on the machine-size platform the networks miss by up to 36.5 mm (MLP)" in text
    assert text.endswith("the closed form is both faster and right.")


def test_compiled_verdict_when_a_network_is_faster():
    table, errors = _beside((0.9, 6.0), one=(0.4, 0.9, 0.6), closed_error=1e-6)
    text = co.compiled_verdict(table, errors)
    assert "the speed claim holds" in text and "buy nothing" not in text and "both faster and right" not in text
    assert "depending on what is computed: the arithmetic shows through the call." in text
    assert "What MLP 3-5-3 gains in time it pays in accuracy" in text
    assert "where the closed form errs by 1.0e-06 mm" in text
    assert text.endswith("MLP 3-5-3 is faster than the closed form.")
