import numpy as np
from numpy.testing import assert_allclose

from tricept_nb import TriceptGeometry, inverse_kinematics, speed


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
    poses = speed.random_workspace_poses(20, seed=3)
    f_mlp, f_rbf = speed.mlp_single(mlp), speed.rbf_single(rbf)
    assert_allclose([f_mlp(p) for p in poses], mlp.predict(poses), rtol=1e-10, atol=1e-9)
    # The RBF's weights cancel: two summation orders agree only to the rounding bound.
    bound = speed._rbf_rounding_bound(speed._free_variables(f_rbf, speed.RBF_FOLDED), poses)
    assert np.all(np.abs(np.array([f_rbf(p) for p in poses]) - rbf.predict(poses)) <= bound + 1e-9)


def test_rbf_rounding_bound_holds_and_is_not_vacuous():
    # Against the output summed exactly (math.fsum of the same products): within half the
    # bound (one summation order's share); and the bound is within a few hundred ulps of Σ|terms|.
    import math

    _, rbf = speed.trained_pair(TriceptGeometry.preset("machine_size"))
    f_rbf = speed.rbf_single(rbf)
    cells = dict(zip(speed.RBF_FOLDED, speed._free_variables(f_rbf, speed.RBF_FOLDED), strict=True))
    poses = speed.random_workspace_poses(50, seed=4)
    bound = speed._rbf_rounding_bound(tuple(cells.values()), poses)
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
    x = speed.random_workspace_poses(1000, seed=1)
    assert x.shape == (1000, 3)
    assert np.abs(x[:, :2]).max() <= 0.5027 and 426 <= x[:, 2].min() and x[:, 2].max() <= 634
