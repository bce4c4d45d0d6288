"""The shared validators, and the failures of the issue on input handling, each as a test."""

import time

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

from tricept_nb import TriceptGeometry, forward_kinematics, inverse_kinematics
from tricept_nb.paper import data, trajectory
from tricept_nb.robot.geometry import check_geometry
from tricept_nb.validation import MAX_SAMPLES, ParameterTypeError, check_array, check_count, check_int, check_real

G = TriceptGeometry.machine_size()
POSES = np.array([[0.1, -0.2, 500.0], [-0.3, 0.25, 600.0]])


def test_type_errors_are_also_value_errors():
    with pytest.raises(TypeError, match="n=2.5 must be an integer"):
        check_int(2.5, "n")
    with pytest.raises(ValueError, match="n=2.5 must be an integer"):
        check_int(2.5, "n")
    assert issubclass(ParameterTypeError, TypeError) and issubclass(ParameterTypeError, ValueError)


@pytest.mark.parametrize("bad", [True, "3", 3.0, 3 + 0j, None, float("nan")])
def test_integers_refuse_other_kinds(bad):
    with pytest.raises(ParameterTypeError, match="n="):
        check_int(bad, "n")


@pytest.mark.parametrize("bad", [True, "1.0", 1j, None, [1.0]])
def test_reals_refuse_other_kinds(bad):
    with pytest.raises(ParameterTypeError, match="x="):
        check_real(bad, "x")


def test_numpy_scalars_are_accepted_where_python_scalars_are():
    assert check_int(np.int64(3), "n") == 3 and type(check_int(np.int32(3), "n")) is int
    assert type(check_real(np.float32(0.5), "x")) is float and check_real(np.int16(2), "x") == 2.0
    g = TriceptGeometry(np.float32(1.5), np.int64(300), np.float64(-2.0))
    assert (g.a, g.b, g.d) == (1.5, 300.0, -2.0)
    assert trajectory.paper_trajectory(np.int64(100)).poses.shape == (100, 3)
    assert len(data.dividerand(np.int32(10), np.int64(0))) == 10
    assert forward_kinematics(inverse_kinematics(POSES, G), G, max_iter=np.int64(30)).converged.all()


def test_a_preset_name_where_a_geometry_is_expected_is_a_clear_error():
    with pytest.raises(TypeError, match=r"geometry='paper_fit' must be a TriceptGeometry.*"
                                        r"TriceptGeometry.preset\('paper_fit'\)"):
        inverse_kinematics(POSES, "paper_fit")
    with pytest.raises(TypeError, match="geometry=None must be a TriceptGeometry"):
        check_geometry(None)


def test_dataframes_are_matched_by_column_name_or_refused():
    expected = inverse_kinematics(POSES, G)
    shuffled = pd.DataFrame(POSES, columns=["theta", "psi", "c"])[["c", "theta", "psi"]]
    assert_allclose(inverse_kinematics(shuffled, G), expected)
    with_units = pd.DataFrame(POSES, columns=list(data.INPUT_COLUMNS))[["psi_rad", "c_mm", "theta_rad"]]
    assert_allclose(inverse_kinematics(with_units, G), expected)
    with pytest.raises(ValueError, match=r"poses is a DataFrame with columns \['0', '1', '2'\]"):
        inverse_kinematics(pd.DataFrame(POSES), G)


@pytest.mark.parametrize("bad, kind", [([["0.1", "0", "500"]], "strings"), ([[True, False, True]], "booleans"),
                                       (POSES.astype(complex), "complex")])
def test_arrays_refuse_strings_booleans_and_complex(bad, kind):
    with pytest.raises(ParameterTypeError, match=f"poses must hold real numbers, not {kind}"):
        inverse_kinematics(bad, G)


def test_sizes_are_capped_before_anything_is_allocated():
    start = time.perf_counter()
    for call in (lambda: trajectory.paper_trajectory(10**9), lambda: data.dividerand(10**9),
                 lambda: check_count(MAX_SAMPLES + 1, "n")):
        with pytest.raises(ValueError, match="outside the allowed range"):
            call()
    assert time.perf_counter() - start < 5.0


def test_small_sample_counts_fail_at_once_instead_of_looping():
    start = time.perf_counter()
    with pytest.raises(ValueError, match=r"n_samples=5 is outside the allowed range \[31, "):
        trajectory.fit_durations(5)
    with pytest.raises(ValueError, match="one per segment"):
        trajectory._scaled_counts(trajectory.DURATIONS, 5)
    assert time.perf_counter() - start < 5.0


def test_both_ends_of_the_ranges_work():
    n_seg = 2 * len(trajectory.WAYPOINTS) - 1
    assert trajectory.paper_trajectory(n_seg).poses.shape == (n_seg, 3)
    assert len(data.make_dataset(G, n_seg)) == n_seg
    assert len(data.dividerand(1, 0)) == 1
    assert trajectory.minimum_jerk([0.0, 1.0]).tolist() == [0.0, 1.0]
    assert trajectory.statistics_table(np.hstack([POSES, POSES])).shape == (6, 5)
    edge = np.nextafter(np.pi / 2, 0)
    assert np.isfinite(inverse_kinematics([[edge, -edge, 1e-9]], G)).all()
    assert forward_kinematics(inverse_kinematics(POSES, G), G, max_iter=1).n_iter.max() == 1
    assert check_count(MAX_SAMPLES, "n") == MAX_SAMPLES and check_count(1, "n") == 1


def test_the_printed_variance_of_a_single_row_is_refused_not_nan():
    with pytest.raises(ValueError, match="data has n_samples = 1 rows"):
        trajectory.statistics_table(np.zeros((1, 6)))


def test_check_array_names_the_first_bad_entry():
    with pytest.raises(ValueError, match=r"poses\[1, 2\] \(c\) = nan is not finite"):
        check_array([[0, 0, 1], [0, 0, np.nan]], "poses", ncols=3, columns=("theta", "psi", "c"))


def test_statistics_tables_read_dataframes_by_column_name():
    df = data.make_dataset(G, 100)
    values = df[list(data.INPUT_COLUMNS + data.TARGET_COLUMNS)].to_numpy()
    expected = trajectory.statistics_table(values)
    shuffled = df[["q3_mm", "split", "theta_rad", "c_mm", "psi_rad", "q1_mm", "q2_mm"]]
    pd.testing.assert_frame_equal(trajectory.statistics_table(shuffled), expected)
    with pytest.raises(ValueError, match="data is a DataFrame with columns"):
        trajectory.statistics_table(pd.DataFrame(values))


def test_speed_table_at_the_smallest_batch_chapter_6_allows():
    from tricept_nb.nets import scaled
    from tricept_nb.nets.mlp import LMRegressor
    from tricept_nb.nets.rbf import NewRBRegressor
    from tricept_nb.studies import speed

    x = np.random.default_rng(1).uniform(0, 1, (30, 3))
    sx, sy = trajectory.minmax_scaler(x), trajectory.minmax_scaler(x**2)
    xs, ys = sx.transform(x), sy.transform(x**2)
    mlp = scaled.ScaledModel(LMRegressor(hidden_layer_size=2, max_epochs=2, random_state=0).fit(xs, ys), sx, sy)
    rbf = scaled.ScaledModel(NewRBRegressor(max_neurons=2).fit(xs, ys), sx, sy)
    table = speed.speed_table(G, mlp, rbf, n_batch=1000, n_single=1000, repeat=1)
    assert len(table) == 4
    with pytest.raises(ValueError, match=r"n_single=2000 is outside the allowed range \[1, 1000\]"):
        speed.speed_table(G, mlp, rbf, n_batch=1000, repeat=1)
