import hashlib

import numpy as np
import pytest
from numpy.testing import assert_allclose

from tricept_nb import TriceptGeometry, inverse_kinematics
from tricept_nb.display.figures import fig1_mechanism, mechanism_points, save_figure


@pytest.mark.parametrize("passive_leg", ["fixed", "rotating"])
def test_mechanism_points_are_consistent(passive_leg):
    g = TriceptGeometry.machine_size()
    pose = (0.3, -0.2, 500.0)
    pts = mechanism_points(pose, g, passive_leg=passive_leg)
    legs = np.linalg.norm(pts["A"] - pts["B"], axis=1)
    assert_allclose(legs, inverse_kinematics(pose, g, passive_leg=passive_leg), rtol=1e-14)
    assert np.linalg.norm(pts["C"] - pts["O"]) == pytest.approx(500.0)
    assert np.linalg.norm(pts["P"] - pts["C"]) == pytest.approx(abs(g.d), abs=1e-12)
    assert_allclose(pts["A"].mean(axis=0), pts["P"], atol=1e-9)


def test_fig1_draws_every_leg_with_its_length():
    g = TriceptGeometry.paper_fit()
    pose = (0.2, 0.1, 530.0)
    fig = fig1_mechanism(pose, g)
    ax = fig.axes[0]
    lines = ax.get_lines()
    legs = [ln for ln in lines if ln.get_color() == "tab:orange"]
    assert len(legs) == 3
    lengths = [np.linalg.norm(np.diff(np.array(ln.get_data_3d()).T, axis=0)) for ln in legs]
    assert_allclose(lengths, inverse_kinematics(pose, g), rtol=1e-12)
    assert "θ = 0.200 rad" in ax.get_title()


def test_save_figure_is_reproducible(tmp_path, monkeypatch):
    monkeypatch.setenv("TRICEPT_BUILD", str(tmp_path))
    g = TriceptGeometry.machine_size()
    digests = []
    for _ in range(2):
        path = save_figure(fig1_mechanism((0.1, 0.1, 500.0), g), "fig1_mechanism")
        digests.append(hashlib.sha256(path.read_bytes()).hexdigest())
    assert path == tmp_path / "figures" / "fig1_mechanism.png"
    assert digests[0] == digests[1]
    with pytest.raises(ValueError, match="plain file stem"):
        save_figure(fig1_mechanism((0.1, 0.1, 500.0), g), "../x")


def test_fig4_plots_the_trajectory():
    from tricept_nb.display.figures import fig4_input_distribution
    from tricept_nb.paper.trajectory import paper_trajectory

    x = paper_trajectory(600).poses
    fig = fig4_input_distribution(x)
    series = [ax.get_lines()[0].get_ydata() for ax in fig.axes if ax.get_xlabel() == "sample"]
    assert len(series) == 3
    for k in range(3):
        assert_allclose(series[k], x[:, k])
    hist_counts = [sum(p.get_height() for p in ax.patches) for ax in fig.axes if ax.get_ylabel() == "samples"]
    assert hist_counts == [600, 600, 600]
    path_ax = [ax for ax in fig.axes if ax.get_xlabel() == "θ [rad]" and ax.get_ylabel() == "ψ [rad]"][0]
    assert_allclose(path_ax.collections[0].get_offsets(), x[:, :2])


def test_save_figure_records_provenance(tmp_path, monkeypatch):
    import json

    from tricept_nb.pipeline import provenance

    monkeypatch.setenv("TRICEPT_BUILD", str(tmp_path))
    provenance.set_context("01_kinematics", {"seed": 3})
    save_figure(fig1_mechanism((0.1, 0.1, 500.0), TriceptGeometry.machine_size()), "fig1_mechanism")
    manifest = json.loads((tmp_path / "figures" / "manifest.json").read_text())
    entry = manifest["fig1_mechanism"]
    assert entry["notebook"] == "notebooks/01_kinematics.ipynb" and entry["parameters"] == {"seed": 3}
    assert entry["file"] == "fig1_mechanism.png" and len(entry["sha256"]) == 64 and entry["commit"]
    with pytest.raises(TypeError):
        provenance.set_context("x", {"bad": object()})


def test_mechanism_explorer_has_three_sliders_over_the_workspace():
    from tricept_nb.display.widgets import mechanism_explorer

    ui = mechanism_explorer(TriceptGeometry.machine_size())
    sliders = {s.description: (s.min, s.max) for s in ui.children[:3]}
    assert sliders == {"θ [rad]": (-0.5027, 0.5027), "ψ [rad]": (-0.5027, 0.5027), "c [mm]": (426.0, 634.0)}


def test_fig_rbf_rounding_draws_every_run_its_band_and_the_paper_line():
    import matplotlib.patches as mpatches
    import pandas as pd

    from tricept_nb.display.figures import fig_rbf_rounding

    rng = np.random.default_rng(0)
    rows = [{"variant": v, "data": d, "seed": s, "draw": k, "neurons": n, "train MSE": float(10 ** rng.uniform(-6, -3))}
            for v in ("toolbox", "stable selection") for d in ("normalized", "real") for s in (0, 1)
            for k in range(5) for n in (14, 20)]
    runs = pd.DataFrame(rows)
    fig = fig_rbf_rounding(runs, {"normalized": 1e-9, "real": 8.8e-5})
    for ax, (data, paper) in zip(fig.axes, (("normalized", 1e-9), ("real", 8.8e-5)), strict=True):
        assert ax.get_yscale() == "log" and [t.get_text() for t in ax.get_xticklabels()] == ["toolbox", "stable\nselection"]
        lines = {line.get_label(): line for line in ax.get_lines()}
        assert_allclose(lines[f"paper: {paper:g}"].get_ydata(), [paper, paper])
        points = {c.get_gid(): c for c in ax.collections}
        bands = {p.get_gid(): p for p in ax.patches if isinstance(p, mpatches.Rectangle) and p.get_gid()}
        for v in ("toolbox", "stable selection"):
            for n in (14, 20):
                want = runs[(runs.data == data) & (runs.variant == v) & (runs.neurons == n)]
                want = want.sort_values(["seed", "draw"])["train MSE"].to_numpy()
                assert_allclose(points[f"{data}|{v}|{n}"].get_offsets()[:, 1], want)
                band = bands[f"band|{data}|{v}|{n}"]
                assert_allclose([band.get_y(), band.get_y() + band.get_height()], np.quantile(want, [0.05, 0.95]))
