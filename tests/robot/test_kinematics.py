import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy.spatial.transform import Rotation

from tricept_nb import (
    TriceptGeometry,
    check_leg_lengths,
    forward_kinematics,
    inverse_kinematics,
    jacobian,
    joint_positions,
    rotation_from_angles,
)
from tricept_nb.paper.printed import C_RANGE, THETA_RANGE


def independent_leg_lengths(pose, g, passive_leg):
    """Pose by pose, with scipy's rotations and explicit joint coordinates."""
    theta, psi, c = pose
    rot = Rotation.from_euler("YX", [theta, psi]).as_matrix()  # intrinsic: R_y(θ) R_x(ψ)
    s3 = np.sqrt(3.0)
    out = []
    for ang in (0.0, 2 * np.pi / 3, 4 * np.pi / 3):
        a_i = g.a / s3 * np.array([np.cos(ang), np.sin(ang), 0.0])
        b_i = g.b / s3 * np.array([np.cos(ang), np.sin(ang), 0.0])
        if passive_leg == "fixed":
            joint = np.array([0, 0, c]) + rot @ (a_i + np.array([0, 0, g.d]))
        else:
            joint = rot @ (a_i + np.array([0, 0, c + g.d]))
        out.append(np.linalg.norm(joint - b_i))
    return out


@pytest.mark.parametrize("passive_leg", ["fixed", "rotating"])
def test_agrees_with_independent_implementation(geometry, random_poses, passive_leg):
    q = inverse_kinematics(random_poses, geometry, passive_leg=passive_leg)
    ref = np.array([independent_leg_lengths(p, geometry, passive_leg) for p in random_poses])
    assert q.shape == (len(random_poses), 3)
    assert np.max(np.abs(q - ref)) < 1e-9


def test_rotation_matches_ry_times_rx():
    theta, psi = np.array([0.3, -0.2]), np.array([-0.1, 0.45])
    ref = Rotation.from_euler("YX", np.column_stack([theta, psi])).as_matrix()
    assert_allclose(rotation_from_angles(theta, psi), ref, atol=1e-15)


def test_untilted_pose_closed_form():
    g = TriceptGeometry(100.0, 400.0, 20.0)
    q = inverse_kinematics([0.0, 0.0, 500.0], g)
    assert q.shape == (3,)
    assert_allclose(q, np.sqrt((400 - 100) ** 2 / 3 + 520.0**2), rtol=1e-15)


def test_rotating_and_fixed_agree_when_untilted_and_differ_when_tilted(geometry):
    x = np.array([[0.0, 0.0, 500.0], [0.4, -0.3, 500.0]])
    fixed = inverse_kinematics(x, geometry, passive_leg="fixed")
    rot = inverse_kinematics(x, geometry, passive_leg="rotating")
    assert_allclose(fixed[0], rot[0], rtol=1e-14)
    assert np.abs(fixed[1] - rot[1]).max() > 1.0


def test_joint_positions_keep_platform_rigid(geometry, random_poses):
    pts = joint_positions(random_poses, geometry)
    for i, j in ((0, 1), (1, 2), (0, 2)):
        assert_allclose(np.linalg.norm(pts[:, i] - pts[:, j], axis=1), geometry.a, rtol=1e-12)


@pytest.mark.parametrize("passive_leg", ["fixed", "rotating"])
def test_jacobian_matches_finite_differences(geometry, random_poses, passive_leg):
    x = random_poses[:50]
    jac = jacobian(x, geometry, passive_leg=passive_leg)
    h = np.array([1e-6, 1e-6, 1e-4])
    num = np.stack(
        [
            (
                inverse_kinematics(x + h[k] * np.eye(3)[k], geometry, passive_leg=passive_leg)
                - inverse_kinematics(x - h[k] * np.eye(3)[k], geometry, passive_leg=passive_leg)
            )
            / (2 * h[k])
            for k in range(3)
        ],
        axis=-1,
    )
    assert_allclose(jac, num, rtol=1e-6, atol=1e-6)


@pytest.mark.parametrize("passive_leg", ["fixed", "rotating"])
def test_forward_recovers_poses_of_singularity_free_geometry(random_poses, passive_leg):
    g = TriceptGeometry.machine_size()
    q = inverse_kinematics(random_poses, g, passive_leg=passive_leg)
    res = forward_kinematics(q, g, passive_leg=passive_leg)
    assert res.converged.all()
    assert_allclose(res.poses, random_poses, atol=1e-8)
    assert res.residual.max() <= 1e-10
    assert res.n_iter.max() <= 10


def test_extremes_fit_has_two_assembly_modes_inside_the_workspace(random_poses):
    # A singularity crosses this workspace: from the default start some samples converge to
    # another pose with the same leg lengths, also inside the box.
    g = TriceptGeometry.extremes_fit()
    q = inverse_kinematics(random_poses, g)
    res = forward_kinematics(q, g)
    ok = res.converged
    assert ok.mean() > 0.9
    other = np.abs(res.poses - random_poses).max(axis=1) > 1e-3
    assert (other & ok).any()
    assert_allclose(inverse_kinematics(res.poses[ok], g), q[ok], atol=1e-9)
    warm = forward_kinematics(q, g, initial=random_poses + [1e-4, -1e-4, 0.01])
    assert_allclose(warm.poses, random_poses, atol=1e-8)


def test_paper_fit_is_ill_conditioned(random_poses):
    # Its 0.4 mm platform barely constrains the tilt: |det J| is 1e5 times smaller than for
    # a machine-size platform, so a 1e-9 mm leg error moves θ, ψ by ~1e-6 rad or more.
    g = TriceptGeometry.paper_fit()
    det = np.abs(np.linalg.det(jacobian(random_poses, g)))
    det_machine = np.abs(np.linalg.det(jacobian(random_poses, TriceptGeometry.machine_size())))
    assert det.max() < 1.0 < 1e4 < det_machine.min()


def test_forward_reports_non_convergence():
    g = TriceptGeometry.paper_fit()
    q = inverse_kinematics([[0.3, 0.2, 500.0]], g)
    res = forward_kinematics(q, g, max_iter=1)
    assert not res.converged[0] and res.n_iter[0] == 1 and res.residual[0] > 1e-10


angle = st.floats(*THETA_RANGE, allow_nan=False)
length = st.floats(*C_RANGE, allow_nan=False)


@settings(max_examples=300, deadline=None)
@given(theta=angle, psi=angle, c=length, preset=st.sampled_from(["extremes_fit", "machine_size"]),
       passive_leg=st.sampled_from(["fixed", "rotating"]))
def test_property_forward_inverts_inverse(theta, psi, c, preset, passive_leg):
    # extremes_fit has two assembly modes in the box, so it is solved from a nearby start, as
    # a controller tracking a path would; machine_size from the default start. (paper_fit, a
    # near-point platform, is ill-conditioned everywhere: see test_paper_fit_is_ill_conditioned.)
    g = TriceptGeometry.preset(preset)
    x = np.array([[theta, psi, c]])
    initial = x + [1e-4, -1e-4, 0.01] if preset == "extremes_fit" else None
    res = forward_kinematics(inverse_kinematics(x, g, passive_leg=passive_leg), g,
                             passive_leg=passive_leg, initial=initial)
    assert res.converged[0]
    assert_allclose(res.poses, x, atol=1e-7)


bad_value = st.sampled_from([np.nan, np.inf, -np.inf])


@settings(max_examples=50, deadline=None)
@given(col=st.integers(0, 2), value=bad_value)
def test_property_non_finite_poses_raise(col, value):
    x = np.array([[0.1, 0.1, 500.0]])
    x[0, col] = value
    with pytest.raises(ValueError, match=r"poses\[0, %d\]" % col):
        inverse_kinematics(x, TriceptGeometry.paper_fit())


@settings(max_examples=50, deadline=None)
@given(c=st.floats(-1e6, 0.0))
def test_property_non_positive_c_raises(c):
    with pytest.raises(ValueError, match="c > 0"):
        inverse_kinematics([[0.0, 0.0, c]], TriceptGeometry.paper_fit())


@pytest.mark.parametrize(
    "poses, match",
    [
        (np.zeros((4, 2)), r"shape \(n_samples, 3\).*got shape \(4, 2\)"),
        (np.zeros((2, 3, 1)), "got shape"),
        ([[1.6, 0.0, 500.0]], r"theta = 1.6 rad, outside the allowed range"),
        ([[0.0, -2.0, 500.0]], r"psi = -2.0 rad, outside the allowed range"),
    ],
)
def test_bad_poses_raise(poses, match):
    with pytest.raises(ValueError, match=match):
        inverse_kinematics(poses, TriceptGeometry.paper_fit())


@pytest.mark.parametrize("n", [1, 8, 9])
def test_a_bad_pose_among_a_few_is_named(n):
    # Up to 8 poses are checked in plain Python, more with numpy: both name the same row.
    x = np.tile([0.1, 0.2, 500.0], (n, 1))
    x[n - 1, 1] = np.pi / 2
    with pytest.raises(ValueError, match=rf"poses\[{n - 1}\] has psi = 1.57\d* rad, outside the allowed range"):
        inverse_kinematics(x, TriceptGeometry.paper_fit())


@pytest.mark.parametrize("passive_leg", ["fixed", "rotating"])
def test_one_pose_at_a_time_gives_the_batchs_bits(geometry, random_poses, passive_leg):
    # Newton and the geometry fit evaluate one pose at a time: the same numbers, to the bit.
    batch_q = inverse_kinematics(random_poses, geometry, passive_leg=passive_leg)
    batch_j = jacobian(random_poses, geometry, passive_leg=passive_leg)
    for i in range(0, len(random_poses), 25):
        one = random_poses[i:i + 1]
        assert np.array_equal(inverse_kinematics(one, geometry, passive_leg=passive_leg), batch_q[i:i + 1])
        assert np.array_equal(jacobian(one, geometry, passive_leg=passive_leg), batch_j[i:i + 1])


def halving_one_at_a_time(x, step, err_norm, target, geometry, passive_leg, halvings=40, used=None):
    """Newton's backtracking as the plain loop: each sample's step halved and tried in turn."""
    trial, res, accepted = x.copy(), np.full(len(x), np.inf), np.zeros(len(x), dtype=bool)
    for n in range(len(x)):
        s, tried = step[n].copy(), 0
        for k in range(halvings):
            pose = x[n] - s
            if abs(pose[0]) < np.pi / 2 and abs(pose[1]) < np.pi / 2 and pose[2] > 0:
                e = inverse_kinematics(pose[np.newaxis], geometry, passive_leg=passive_leg)[0] - target[n]
                if np.linalg.norm(e[np.newaxis], axis=1)[0] < err_norm[n]:
                    trial[n], res[n], accepted[n], tried = pose, np.max(np.abs(e)), True, k + 1
                    break
            s = s * 0.5
        if not accepted[n]:
            res[n] = np.max(np.abs(inverse_kinematics(x[n:n + 1], geometry, passive_leg=passive_leg)[0] - target[n]))
        if used is not None:
            used.append(tried)
    return trial, res, accepted


@pytest.mark.parametrize("passive_leg", ["fixed", "rotating"])
def test_newton_halves_its_steps_as_the_plain_loop_does(random_poses, passive_leg, monkeypatch):
    # _backtrack tries several halvings at once: the same poses, iterations and residuals, to
    # the bit, as trying one at a time, on a geometry where a singularity crosses the box (steps
    # halved dozens of times, samples stuck) and from a start far off.
    from tricept_nb.robot import kinematics

    g = TriceptGeometry.extremes_fit()
    q = inverse_kinematics(random_poses[:40], g, passive_leg=passive_leg)
    runs = {"default start": (q[:10], None), "far start": (q, np.array([0.3, -0.2, 400.0]))}
    fast = {name: forward_kinematics(legs, g, passive_leg=passive_leg, initial=x0)
            for name, (legs, x0) in runs.items()}
    used = []
    monkeypatch.setattr(kinematics, "_backtrack", lambda *a, **k: halving_one_at_a_time(*a, **k, used=used))
    for name, (legs, x0) in runs.items():
        plain = forward_kinematics(legs, g, passive_leg=passive_leg, initial=x0)
        for field in ("poses", "converged", "n_iter", "residual"):
            assert np.array_equal(getattr(fast[name], field), getattr(plain, field)), (name, field)
    if passive_leg == "fixed":  # every batch of halvings was exercised
        assert max(used) > 12 and 0 in used and 1 in used


def test_bad_passive_leg_raises():
    with pytest.raises(ValueError, match="passive_leg='tilted' is not a known model"):
        inverse_kinematics([[0, 0, 500.0]], TriceptGeometry.paper_fit(), passive_leg="tilted")


@pytest.mark.parametrize(
    "q, match",
    [
        ([[500.0, -1.0, 500.0]], r"q\[0, 1\] = -1.0 mm; leg lengths must be > 0"),
        ([[500.0, np.nan, 500.0]], "not finite"),
        ([[100.0, 2000.0, 500.0]], "no pose of this geometry makes them differ by more than"),
    ],
)
def test_impossible_leg_lengths_raise(q, match):
    g = TriceptGeometry.paper_fit()
    with pytest.raises(ValueError, match=match):
        forward_kinematics(q, g)
    with pytest.raises(ValueError, match=match):
        check_leg_lengths(q, g)


def test_forward_rejects_bad_options():
    g = TriceptGeometry.paper_fit()
    q = [[560.0, 560.0, 560.0]]
    with pytest.raises(ValueError, match="tol"):
        forward_kinematics(q, g, tol=0.0)
    with pytest.raises(ValueError, match="max_iter"):
        forward_kinematics(q, g, max_iter=0)


def test_the_passive_leg_gap_with_no_pose_of_small_tilt():
    # Chapter 1 at n_check = 1 used to fail: no pose with a small tilt left the maximum of an
    # empty array. One tilted pose: no small-tilt maximum, and the gap is that pose's.
    from tricept_nb.robot.kinematics import passive_leg_gap

    g = TriceptGeometry.paper_fit()
    pose = np.array([[0.3, -0.2, 520.0]])
    gap = passive_leg_gap(pose, g)
    direct = np.abs(inverse_kinematics(pose, g, passive_leg="rotating") - inverse_kinematics(pose, g))
    assert gap["n_small"] == 0 and gap["small_max"] is None
    assert gap["max"] == direct.max() and gap["median"] == np.median(direct)
    poses = np.array([[0.01, 0.02, 520.0], [0.3, -0.2, 520.0], [0.0, 0.04, 540.0]])
    gap = passive_leg_gap(poses, g)
    small = np.abs(inverse_kinematics(poses[[0, 2]], g, passive_leg="rotating") - inverse_kinematics(poses[[0, 2]], g))
    assert gap["n_small"] == 2 and gap["small_max"] == small.max()
    with pytest.raises(ValueError, match="small_tilt"):
        passive_leg_gap(poses, g, small_tilt=0.0)
