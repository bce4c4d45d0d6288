"""The figures of chapters 3-5 are checked by their data."""

import numpy as np
import pandas as pd
from numpy.testing import assert_allclose

from tricept_nb.display.figures import fig5_6_performance, fig7_error_histograms, fig_rbf_variants


def _curves(kind="neurons"):
    steps = np.arange(1, 6)
    train = np.array([[1.0, 0.5, 0.2, 0.1, 0.05], [2.0, 1.0, 0.4, np.nan, np.nan]])
    return {"step": steps, "train": train, "test": train * 1.1, "validation": np.empty(0), "kept": None,
            "seeds": [0, 1], "unit": "mm²", "kind": kind}


def test_fig5_6_draws_medians_bands_and_the_paper_line():
    fig = fig5_6_performance(_curves(), "t", paper_mse=0.3)
    ax = fig.axes[0]
    lines = {line.get_label(): line for line in ax.get_lines()}
    train = lines["train (median of 2 seeds)"]
    assert_allclose(train.get_ydata(), [1.5, 0.75, 0.3, 0.1, 0.05])
    assert_allclose(lines["test (median of 2 seeds)"].get_ydata(), np.array([1.5, 0.75, 0.3, 0.1, 0.05]) * 1.1)
    assert_allclose(lines["paper: 0.3"].get_ydata(), [0.3, 0.3])
    assert len(ax.collections) == 2  # one band per curve
    assert all(float(t).is_integer() for t in ax.get_xticks())
    assert ax.get_ylabel() == "MSE [mm²]"


def test_fig5_6_marks_the_kept_epoch():
    c = _curves("epoch")
    c["validation"], c["kept"] = np.array([3.0, 2.0, 2.5]), 1
    ax = fig5_6_performance(c, "t").axes[0]
    labels = [line.get_label() for line in ax.get_lines()]
    assert "validation (seed 0)" in labels and "kept: epoch 1" in labels


def test_fig7_marks_each_section_4_4_level_with_its_share():
    errors = np.array([-2e-4, -5e-5, 0.0, 5e-6, 3e-5, 2e-4])
    fig = fig7_error_histograms([("a", errors, [1e-5, 1e-4]), ("b", errors)])
    ax = fig.axes[0]
    levels = sorted(abs(line.get_xdata()[0]) for line in ax.get_lines() if line.get_color() == "tab:red")
    assert_allclose(levels, [1e-5, 1e-5, 1e-4, 1e-4])
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == ["±1e-05: 33% inside", "±0.0001: 67% inside"]
    assert fig.axes[1].get_legend() is None


def test_fig_rbf_variants_draws_every_variant_and_the_paper_points():
    rows = [{"variant": v, "data": d, "seed": s, "neurons": n, "train MSE": (1 + k) / n}
            for k, v in enumerate(("toolbox", "stable selection")) for d in ("normalized", "real")
            for s in (0, 1) for n in range(1, 6)]
    fig = fig_rbf_variants(pd.DataFrame(rows), {"normalized": [(5, 0.1)], "real": [(3, 0.2)]})
    for ax, point in zip(fig.axes, ((5, 0.1), (3, 0.2)), strict=True):
        lines = {line.get_label(): line for line in ax.get_lines()}
        assert_allclose(lines["toolbox"].get_ydata(), 1 / np.arange(1, 6))
        assert_allclose(lines["stable selection"].get_ydata(), 2 / np.arange(1, 6))
        assert lines["toolbox"].get_linestyle() != lines["stable selection"].get_linestyle()
        assert (lines["paper"].get_xdata()[0], lines["paper"].get_ydata()[0]) == point


def test_fig2_draws_each_weight_with_its_magnitude_and_sign():
    from tricept_nb.display.figures import fig2_mlp_diagram
    from tricept_nb.nets.mlp import LMRegressor

    x = np.random.default_rng(0).uniform(-1, 1, (20, 2))
    model = LMRegressor(hidden_layer_size=2, max_epochs=0, random_state=0).fit(x, x[:, 0])
    model.coefs_ = [np.array([[1.0, -2.0], [0.5, 0.0]]), np.array([[-4.0, 2.0]])]
    ax = fig2_mlp_diagram(model, inputs=("a", "b"), outputs=("y",)).axes[0]
    links = [line for line in ax.get_lines() if len(line.get_xdata()) == 2]
    widths = sorted(round(line.get_linewidth(), 6) for line in links)
    # Layer 1 relative to 2, layer 2 relative to 4; the zero weight is not drawn.
    assert widths == sorted(round(0.3 + 4.0 * v, 6) for v in (0.5, 1.0, 0.25, 1.0, 0.5))
    colors = sorted(line.get_color() for line in links)
    assert colors.count("tab:red") == 2 and colors.count("tab:blue") == 3


def test_fig3_marks_repeated_centres_hollow():
    from tricept_nb.display.figures import fig3_rbf_diagram
    from tricept_nb.nets.rbf import NewRBRegressor

    x = np.array([[0.0, 1.0], [0.0, 1.0], [2.0, 2.0], [1.0, 0.0]])
    model = NewRBRegressor(max_neurons=3).fit(x, x[:, 0] + x[:, 1] ** 2)
    model.centres_, model.coef_, model.n_iter_ = x[:3], np.array([[1.0], [0.0], [-1.0]]), 3
    ax = fig3_rbf_diagram(model, inputs=("a", "b"), outputs=("y",)).axes[0]
    assert "1 of 3 centres repeat" in ax.get_title()
    faces = [tuple(c.get_facecolor()[0][:3]) for c in ax.collections if len(c.get_offsets()) == 1]
    assert faces.count((1.0, 1.0, 1.0)) == 1  # the second neuron only
