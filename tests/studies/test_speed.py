import numpy as np
import pandas as pd
from numpy.testing import assert_allclose

from tricept_nb import TriceptGeometry, inverse_kinematics
from tricept_nb.nets import scaled
from tricept_nb.paper import workspace
from tricept_nb.studies import speed


def test_closed_form_single_matches_vectorized(random_poses, geometry):
    ref = inverse_kinematics(random_poses[:50], geometry)
    got = np.array([speed.closed_form_single(*p, geometry.a, geometry.b, geometry.d) for p in random_poses[:50]])
    assert np.abs(got - ref).max() < 1e-9


def test_closed_form_batch_matches(random_poses, geometry):
    ref = inverse_kinematics(random_poses, geometry)
    got = speed.closed_form_batch(random_poses, geometry.a, geometry.b, geometry.d)
    assert np.abs(got - ref).max() < 1e-9


def test_fast_network_paths_match_predict():
    mlp, rbf = speed.trained_pair(TriceptGeometry.paper_fit())
    poses = workspace.random_workspace_poses(20, seed=3)
    f_mlp, f_rbf = scaled.mlp_single(mlp), scaled.rbf_single(rbf)
    assert_allclose([f_mlp(p) for p in poses], mlp.predict(poses), rtol=1e-10, atol=1e-9)
    # The RBF's weights cancel: two summation orders agree only to the rounding bound.
    bound = scaled.rbf_rounding_bound(scaled.free_variables(f_rbf, scaled.RBF_FOLDED), poses)
    assert np.all(np.abs(np.array([f_rbf(p) for p in poses]) - rbf.predict(poses)) <= bound + 1e-9)


def testrbf_rounding_bound_holds_and_is_not_vacuous():
    # Against the output summed exactly (math.fsum of the same products): within half the
    # bound (one summation order's share); and the bound is within a few hundred ulps of Σ|terms|.
    import math

    _, rbf = speed.trained_pair(TriceptGeometry.preset("machine_size"))
    f_rbf = scaled.rbf_single(rbf)
    cells = dict(zip(scaled.RBF_FOLDED, scaled.free_variables(f_rbf, scaled.RBF_FOLDED), strict=True))
    poses = workspace.random_workspace_poses(50, seed=4)
    bound = scaled.rbf_rounding_bound(tuple(cells.values()), poses)
    for pose, b in zip(poses, bound, strict=True):
        act = np.exp(-((cells["centres"] - pose) ** 2) @ cells["weight"])
        exact = [math.fsum([*(act * cells["coef"][:, k]), cells["bias"][k]]) for k in range(3)]
        assert np.all(np.abs(f_rbf(pose) - exact) <= b / 2)
        terms = np.abs(act) @ np.abs(cells["coef"]) + np.abs(cells["bias"])
        assert np.all(b < 200 * np.finfo(float).eps * terms)
    # The weights do cancel: Σ|terms| is far larger than the outputs.
    assert np.max(np.abs(act) @ np.abs(cells["coef"])) > 1e3 * np.max(np.abs(exact))


def test_speed_table_shape_and_errors():
    g = TriceptGeometry.paper_fit()
    mlp, rbf = speed.trained_pair(g)
    table = speed.speed_table(g, mlp, rbf, n_batch=2000, n_single=50, repeat=1)
    assert table["method"].tolist() == ["closed form (10)-(12)", "inverse_kinematics (checked, general)",
                                        "MLP 3-5-3", "RBF 20 neurons"]
    assert (table.loc[:1, "max |error| [mm]"] < 1e-9).all()
    assert (table.loc[2:, "max |error| [mm]"] > 1e-3).all()
    assert table.loc[0, "vs closed form (one)"] == 1.0


def test_random_workspace_poses_in_box():
    x = workspace.random_workspace_poses(1000, seed=1)
    assert x.shape == (1000, 3)
    assert np.abs(x[:, :2]).max() <= 0.5027 and 426 <= x[:, 2].min() and x[:, 2].max() <= 634


def _speed_table(one=(1.10, 1.64), batch=(2.07, 3.42), general=(25.0, 4.2), closed_error=2.3e-13):
    rows = [("closed form (10)-(12)", 2.37, 1.0, 0.093, 1.0, closed_error),
            ("inverse_kinematics (checked, general)", 2.37 * general[0], general[0], 0.093 * general[1], general[1], 0.0),
            ("MLP 3-5-3", 2.37 * one[0], one[0], 0.093 * batch[0], batch[0], 0.36),
            ("RBF 20 neurons", 2.37 * one[1], one[1], 0.093 * batch[1], batch[1], 10.8)]
    return pd.DataFrame(rows, columns=["method", "one pose [µs]", "vs closed form (one)", "1e+06 poses [s]",
                                       "vs closed form (batch)", "max |error| [mm]"])


def test_speed_verdict_when_the_closed_form_wins():
    text = speed.speed_verdict(_speed_table())
    assert text.startswith("**Verdict: differs.** The speed claim does not hold.")
    assert "take 2.4 – 3.9 µs in Python (the table), within a factor of 1.64 of each other, the closed form the fastest" in text
    assert "the closed form is exact while the networks err" in text
    assert "vectorized closed form is faster than every network's `predict`" in text
    assert "slower than the bare formula but still exact." in text
    assert text.endswith("the forward direction (chapter 9).")


def test_speed_verdict_when_a_network_wins():
    text = speed.speed_verdict(_speed_table(one=(0.9, 1.64), batch=(0.8, 3.42), general=(25.0, 0.9), closed_error=1e-6))
    assert text.startswith("**Verdict: reproduced.** The speed claim holds.")
    assert "and MLP 3-5-3 is the faster" in text and "the closed form the fastest" not in text
    assert "the closed form errs by 1.00e-06 mm" in text and "is exact" not in text
    assert "slower than the `predict` of MLP 3-5-3" in text
    assert "as fast as or faster than the bare formula and exact." in text
    assert "forward direction" not in text
