"""The compiled (numba) closed form and networks of chapter 13 compute what their Python forms do."""

import numpy as np
import pytest

from tricept_nb import TriceptGeometry, inverse_kinematics
from tricept_nb import compiled as co
from tricept_nb.data import make_dataset
from tricept_nb.experiments import make_split, run_mlp, run_rbf
from tricept_nb.speed import ScaledModel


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
