"""The conditioning map of chapter 11: κ of the homogeneous IK Jacobian and the surrogates' errors."""

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest

from tricept_nb import TriceptGeometry, inverse_kinematics, jacobian
from tricept_nb.display.figures_beyond import fig_condition_slices, fig_error_vs_condition
from tricept_nb.studies import conditioning as co


class Exact:
    """A 'surrogate' off by a known leg error."""

    def __init__(self, geometry, offset):
        self.geometry, self.offset = geometry, np.asarray(offset, dtype=float)

    def predict(self, poses):
        return inverse_kinematics(poses, self.geometry) + self.offset


def test_homogeneous_jacobian_scales_the_tilt_columns(random_poses, geometry):
    jh = co.homogeneous_jacobian(random_poses, geometry, length=200.0)
    j = jacobian(random_poses, geometry)
    np.testing.assert_allclose(jh[:, :, :2], j[:, :, :2] / 200.0)
    np.testing.assert_array_equal(jh[:, :, 2], j[:, :, 2])


def test_condition_number_is_invariant_to_nothing_but_units(random_poses):
    g = TriceptGeometry.machine_size()
    kappa = co.condition_numbers(random_poses, g)
    assert np.all(kappa >= 1.0)
    s = np.linalg.svd(co.homogeneous_jacobian(random_poses, g), compute_uv=False)
    np.testing.assert_allclose(kappa, s[:, 0] / s[:, -1])
    # A different lever changes κ: the mixed units are why L is a parameter.
    assert not np.allclose(kappa, co.condition_numbers(random_poses, g, length=50.0))


def test_level_singularity_of_the_extremes_fit():
    g = TriceptGeometry.extremes_fit()
    c_level = -g.b * g.d / g.a  # a c + b d = 0, chapter 2
    kappa = co.condition_numbers([[0.0, 0.0, c_level - 5.0], [0.0, 0.0, c_level], [0.0, 0.0, c_level + 5.0]], g)
    assert kappa[1] > 1e3 * max(kappa[0], kappa[2])


def test_condition_slices_shapes_and_signs():
    s = co.condition_slices(TriceptGeometry.extremes_fit(), [450.0, 520.0], n_grid=9)
    assert s["kappa"].shape == s["det"].shape == (2, 9, 9)
    assert s["theta"].shape == s["psi"].shape == (9,)
    assert s["det"].min() < 0 < s["det"].max()
    level = co.condition_slices(TriceptGeometry.machine_size(), n_grid=9)
    assert level["c"].shape == (5,) and np.all(level["det"] < 0)


def test_summary_tells_the_presets_apart(random_poses):
    geoms = {name: TriceptGeometry.preset(name) for name in ("paper_fit", "extremes_fit", "machine_size")}
    table = co.conditioning_summary(random_poses, geoms).set_index("geometry")
    assert table.loc["machine_size", "κ max"] < 20 < 1000 < table.loc["paper_fit", "κ min"]
    assert table.loc["extremes_fit", "det J changes sign"] and not table.loc["machine_size", "det J changes sign"]


def test_pose_error_is_the_linearized_inverse(random_poses):
    g = TriceptGeometry.machine_size()
    offset = [0.01, -0.02, 0.005]
    per_pose = co.surrogate_pose_errors(random_poses, g, {"shifted": Exact(g, offset)})
    np.testing.assert_allclose(per_pose["shifted |δq| [mm]"], 0.02, rtol=1e-6)
    jh = co.homogeneous_jacobian(random_poses, g)
    expected = np.linalg.norm(np.linalg.solve(jh, np.broadcast_to(offset, (len(random_poses), 3))[..., None])[..., 0], axis=1)
    np.testing.assert_allclose(per_pose["shifted pose error [mm]"], expected, rtol=1e-10)
    # Bounded by the singular values: |δq| / σ_max ≤ |J⁻¹ δq| ≤ |δq| / σ_min.
    s = np.linalg.svd(jh, compute_uv=False)
    norm = np.linalg.norm(offset)
    assert np.all(expected <= norm / s[:, -1] * (1 + 1e-9)) and np.all(expected >= norm / s[:, 0] * (1 - 1e-9))


def test_error_bins_and_correlations():
    rng = np.random.default_rng(0)
    kappa = rng.uniform(1, 100, 500)
    per_pose = pd.DataFrame({"κ": kappa, "a pose error [mm]": 2 * kappa, "b pose error [mm]": rng.uniform(size=500)})
    bins = co.error_bins(per_pose, 4)
    assert list(bins["poses"]) == [125] * 4 and bins["poses"].sum() == 500
    assert np.all(np.diff(bins["median a pose error [mm]"]) > 0)
    rho = co.error_correlations(per_pose)
    assert rho["a pose error [mm]"] == pytest.approx(1.0) and abs(rho["b pose error [mm]"]) < 0.2


def test_figures_draw_the_data(random_poses):
    g = TriceptGeometry.extremes_fit()
    slices = {"extremes_fit": co.condition_slices(g, [450.0, 520.0], n_grid=9)}
    fig = fig_condition_slices(slices)
    assert len(fig.axes) == 3  # two slices and a colour bar
    assert len(fig.axes[1].collections) == 2  # κ and the singular curve det J = 0 crossing c = 520 mm
    plt.close(fig)
    per_pose = co.surrogate_pose_errors(random_poses, g, {"shifted": Exact(g, [0.1, 0.0, 0.0])})
    fig = fig_error_vs_condition({"extremes_fit": per_pose})
    assert len(fig.axes) == 2
    plt.close(fig)


@pytest.mark.parametrize(("call", "match"), [
    (lambda: co.homogeneous_jacobian([[0, 0, 500]], TriceptGeometry.machine_size(), length=0.0), "length"),
    (lambda: co.condition_numbers([[0, 0, 500]], "machine_size"), "geometry"),
    (lambda: co.condition_slices(TriceptGeometry.machine_size(), n_grid=1), "n_grid"),
    (lambda: co.condition_slices(TriceptGeometry.machine_size(), c_values=[-1.0]), "c_values"),
    (lambda: co.conditioning_summary([[0, 0, 500]], {}), "geometries"),
    (lambda: co.surrogate_pose_errors([[0, 0, 500]], TriceptGeometry.machine_size(), {"x": 3}), "models"),
    (lambda: co.error_bins(pd.DataFrame({"κ": [1.0]}), 1), "error column"),
    (lambda: co.error_bins(pd.DataFrame({"κ": [1.0], "e [mm]": [1.0]}), 0), "n_bins"),
    (lambda: co.conditioning_study("tiny"), "geometry_preset"),
    (lambda: fig_condition_slices({}), "slices"),
    (lambda: fig_condition_slices({"g": {"c": [1]}}), "slices"),
    (lambda: fig_error_vs_condition({"g": pd.DataFrame({"κ": [1.0]})}), "pose error"),
])
def test_bad_input_names_the_parameter(call, match):
    with pytest.raises((ValueError, TypeError), match=match):
        call()


def _summary(rows):
    return pd.DataFrame(rows, columns=["geometry", "κ min", "κ median", "κ 99 %", "κ max", "share κ > 100",
                                       "det J changes sign"])


SUMMARY = _summary([("paper_fit", 2100, 2510, 3240, 3570, 1.0, "no"),
                    ("extremes_fit", 173, 757, 4e4, 2.2e6, 1.0, True),
                    ("machine_size", 5, 5.71, 8.15, 9.84, 0.0, "no"),
                    ("fit a = 84.7 mm", 27.7, 159, 8e3, 1.6e6, 0.67, "yes")])


def test_conditioning_finding_names_each_kind():
    levels = {"paper_fit": None, "extremes_fit": 518.9, "machine_size": None, "fit a = 84.7 mm": 600.0}
    text = co.conditioning_finding(SUMMARY, levels)
    assert text.startswith("Three different machines.")
    assert "The **machine-size** platform is well conditioned everywhere (median $\\kappa$ = 5.71, at most 9.84)" in text
    assert "is uniformly ill-conditioned (median 2510, at least 2100) without being singular" in text
    assert "is cut by a singular surface: for a level platform it lies at $a c + b d = 0$, c = 518.9 mm" in text
    assert "other machine-like solution is cut the same way, higher in the stroke." in text
    # Across each threshold: κ max 10.1 is no longer well conditioned, κ min 99 no longer uniformly ill.
    other = _summary([("machine_size", 5, 6, 9, 10.1, 0.0, "no"), ("paper_fit", 99, 2510, 3240, 3570, 0.99, "no"),
                      ("fit", 27.7, 159, 8e3, 1.6e6, 0.67, "yes")])
    text = co.conditioning_finding(other, {"machine_size": None, "paper_fit": None, "fit": 400.0})
    assert "well conditioned" not in text and "uniformly ill-conditioned" not in text and "different machines" not in text
    assert "ranges from $\\kappa$ = 5 to 10.1" in text and "cut the same way." in text


def _per_pose(leg, pose):
    return pd.DataFrame({"κ": [1.0, 2.0], "MLP |δq| [mm]": [0.0, leg], "MLP pose error [mm]": [0.0, pose]})


def test_conditioning_verdict_on_both_sides():
    corr = pd.DataFrame([("paper_fit", 0.05, 0.5, 0.1), ("extremes_fit", -0.2, 0.4, 0.0), ("machine_size", 0.6, 0.7, 0.8)],
                        columns=["geometry", "MLP |δq| [mm]", "MLP pose error [mm]", "κ with largest tilt"])
    per_pose = {"paper_fit": _per_pose(0.4, 50.0), "extremes_fit": _per_pose(3.0, 900.0),
                "machine_size": _per_pose(30.0, 40.0)}
    text = co.conditioning_verdict(SUMMARY.iloc[:3], corr, per_pose)
    assert text.startswith("**Verdict.** The leg errors the paper reports do not track the conditioning by themselves: "
                           "on the extremes-only fit of chapter 2 the MLP's leg error is slightly anticorrelated")
    assert "the pose error it causes correlated with $\\kappa$ (ρ = +0.40)" in text and "reaches 900 mm" in text
    assert "amplified without bound" in text
    assert "but there $\\kappa$ stays below 10 and grows with the tilt" in text
    assert "every pose is ill-conditioned ($\\kappa \\ge$ 2100)" in text and "its MLP, sub-millimetre in the legs" in text
    assert text.endswith("not the network, sets the bound.")
    corr["MLP |δq| [mm]"] = [0.5, 0.4, 0.6]
    corr["κ with largest tilt"] = [0.1, 0.0, 0.2]
    per_pose = {"paper_fit": _per_pose(2.0, 5.0), "extremes_fit": _per_pose(3.0, 20.0), "machine_size": _per_pose(30.0, 40.0)}
    text = co.conditioning_verdict(SUMMARY.iloc[:3], corr, per_pose)
    assert "grow with the conditioning on every geometry here" in text and "amplified without bound" not in text
    assert "the conditioning cannot amplify the leg error much" in text and "up to 2 mm in the legs" in text
    assert text.endswith("in the pose.")
