import numpy as np
import pytest

from tricept_nb import TriceptGeometry, inverse_kinematics
from tricept_nb.display.animation import mechanism_animation, save_animation


@pytest.fixture
def poses():
    t = np.linspace(0, 1, 50)
    return np.column_stack([0.3 * np.sin(2 * np.pi * t), 0.2 * np.cos(2 * np.pi * t), 500 + 50 * t])


def test_each_frame_draws_the_legs_of_its_pose(poses):
    g = TriceptGeometry.machine_size()
    anim = mechanism_animation(poses, g, n_frames=5)
    assert anim.samples_.tolist() == [0, 12, 24, 37, 49]
    fig = anim._fig
    ax_fixed, ax_rot = fig.axes[0], fig.axes[1]
    for k, s in enumerate(anim.samples_):
        anim._func(k)
        for ax, model in ((ax_fixed, "fixed"), (ax_rot, "rotating")):
            legs = ax.get_lines()[2:5]
            lengths = [np.linalg.norm(np.diff(np.column_stack(line.get_data_3d()), axis=0)) for line in legs]
            np.testing.assert_allclose(lengths, inverse_kinematics(poses[s][np.newaxis], g, passive_leg=model)[0],
                                       rtol=1e-9)
        assert fig.axes[2].get_lines()[-1].get_xdata()[0] == s


def test_saved_animation_is_self_contained_and_recorded(poses, tmp_path, monkeypatch):
    monkeypatch.setenv("TRICEPT_BUILD", str(tmp_path))
    from tricept_nb.pipeline import provenance

    provenance.set_context("02_data", {})
    path, html = save_animation(mechanism_animation(poses, TriceptGeometry.machine_size(), n_frames=3), "motion")
    provenance.finish()
    assert path.read_text(encoding="utf-8") == html
    assert html.count("data:image/jpeg;base64,") == 3
    assert "http://" not in html.replace("http://www.w3.org", "") and "https://" not in html
    assert "motion" in provenance.read_manifest()


def test_bad_input():
    with pytest.raises(ValueError, match="n_frames"):
        mechanism_animation(np.zeros((3, 3)) + [0, 0, 500], TriceptGeometry.machine_size(), n_frames=10)
    with pytest.raises(TypeError, match="anim="):
        save_animation("not an animation", "x")


def test_the_same_animation_gives_the_same_bytes(poses):
    from tricept_nb.display.animation import animation_html

    g = TriceptGeometry.machine_size()
    a = animation_html(mechanism_animation(poses, g, n_frames=2))
    b = animation_html(mechanism_animation(poses, g, n_frames=2))
    assert a == b


def test_passive_leg_finding_on_both_sides():
    from tricept_nb.display.animation import passive_leg_finding

    assert "up to 37.2 mm apart: which model Eq. (8) describes is not a detail" in passive_leg_finding(37.2)
    small = passive_leg_finding(0.004)
    assert "within 0.004 mm of each other" in small and "up to" not in small and "not a detail" not in small
