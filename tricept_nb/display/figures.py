"""One function per figure of the book, each taking data and returning a matplotlib Figure."""

from __future__ import annotations

import io
import weakref
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from ..pipeline.paths import figures_dir
from ..robot.geometry import TriceptGeometry, check_geometry, check_passive_leg
from ..robot.kinematics import check_poses, joint_positions, rotation_from_angles
from ..validation import ParameterTypeError, check_dataframe, check_numbers, check_real

#: Width [in] of a figure that fills the book's text column, and the resolution figures are
#: drawn at: at these, text in a figure reads at the size of the text around it, and stays sharp.
COLUMN_WIDTH = 7.0
DPI = 150

__all__ = ["mechanism_points", "fig1_mechanism", "fig1_mechanism_models", "fig1_mechanism_panels",
           "fig2_mlp_diagram", "fig3_rbf_diagram", "fig4_input_distribution", "fig5_6_performance",
           "fig_rbf_variants", "fig_rbf_rounding", "fig7_error_histograms", "fig_geometry_sweep", "fig_baselines", "save_figure",
           "saved_png"]


def _check_model(model, kind: str, fitted: str, inputs, outputs) -> None:
    # A fitted network (by its learned attributes), and one label per input and output.
    if not hasattr(model, fitted):
        raise TypeError(f"model={model!r:.60} must be a fitted {kind} (it has no {fitted})")
    if kind == "LMRegressor":
        n_in, n_out = np.shape(model.coefs_[0])[1], np.shape(model.coefs_[1])[0]
    else:
        n_in, n_out = np.shape(model.centres_)[1], np.shape(model.coef_)[1]
    for name, labels, n in (("inputs", inputs, n_in), ("outputs", outputs, n_out)):
        if not isinstance(labels, (list, tuple)) or len(labels) != n or not all(isinstance(t, str) for t in labels):
            raise TypeError(f"{name}={labels!r} must be {n} str labels")


def _one_pose(pose) -> np.ndarray:
    # One pose (θ, ψ, c), checked as tricept_nb.check_poses checks poses.
    x = check_poses(pose, "pose")
    if x.shape[0] != 1:
        raise ValueError(f"pose must be one pose (θ, ψ, c), got {x.shape[0]} rows")
    return x[0]


def mechanism_points(pose, geometry: TriceptGeometry, *, passive_leg: str = "fixed") -> dict:
    """Points that draw the mechanism at one pose.

    Parameters
    ----------
    pose : array-like, shape (3,)
        θ [rad], ψ [rad], c [mm].

    Returns
    -------
    dict
        ``"A"`` (3, 3) spherical joints, ``"B"`` (3, 3) universal joints, ``"O"``, ``"C"``
        (tip of the passive prismatic leg) and ``"P"`` (platform centre), each (3,) [mm].
    """
    check_passive_leg(passive_leg)
    check_geometry(geometry)
    x = _one_pose(pose)
    rot = rotation_from_angles(x[0], x[1])
    ez = np.array([0.0, 0.0, 1.0])
    if passive_leg == "fixed":
        tip = x[2] * ez
    else:
        tip = rot @ (x[2] * ez)
    return {
        "A": joint_positions(x[np.newaxis], geometry, passive_leg=passive_leg)[0],
        "B": geometry.base_points(),
        "O": np.zeros(3),
        "C": tip,
        "P": tip + rot @ (geometry.d * ez),
    }


def fig1_mechanism(
    pose, geometry: TriceptGeometry, *, passive_leg: str = "fixed", ax=None, legend: bool = True
) -> Figure:
    """The companion's Figure 1: the Tricept drawn in 3D at one pose.

    Base triangle (grey), moving triangle (blue), the three actuated legs A_i B_i (orange) and
    the passive leg O–C–P (black; dashed: the constant offset d). A moving platform too small
    to label beside the base (under 15 % of it, as the 0.4 mm one reconstructed in chapter 2) is
    also drawn enlarged, seen from above, in an inset.
    """
    pts = mechanism_points(pose, geometry, passive_leg=passive_leg)
    if ax is None:
        fig = plt.figure(figsize=(COLUMN_WIDTH * 0.75, COLUMN_WIDTH * 0.75), dpi=DPI)
        ax = fig.add_subplot(projection="3d")
    else:
        fig = ax.figure
    tiny = geometry.a < 0.15 * geometry.b
    base = np.vstack([pts["B"], pts["B"][:1]])
    top = np.vstack([pts["A"], pts["A"][:1]])
    ax.plot(*base.T, color="0.4", lw=2, label="base B1B2B3")
    ax.plot(*top.T, color="tab:blue", lw=2, label="moving platform A1A2A3")
    for i in range(3):
        seg = np.vstack([pts["B"][i], pts["A"][i]])
        ax.plot(*seg.T, color="tab:orange", lw=3, label="actuated legs $q_i$" if i == 0 else None)
        if not tiny:
            ax.text(*pts["A"][i], f"A{i + 1}", color="tab:blue")
        ax.text(*pts["B"][i], f"B{i + 1}", color="0.3")
    if tiny:
        # Three labels on one spot would print over each other: one label, the inset for detail.
        ax.text(*pts["A"].mean(axis=0), "  A1–A3", color="tab:blue")
    ax.plot(*np.vstack([pts["O"], pts["C"]]).T, color="black", lw=2, label="passive leg $c$")
    ax.plot(*np.vstack([pts["C"], pts["P"]]).T, color="black", lw=1, ls="--", label="offset $d$")
    ax.scatter(*np.vstack([pts["O"], pts["C"], pts["P"]]).T, color="black", s=12)
    everything = np.vstack([pts["A"], pts["B"], pts["O"], pts["C"], pts["P"]])
    centre = (everything.max(0) + everything.min(0)) / 2
    half = (everything.max(0) - everything.min(0)).max() / 2
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_xlabel("x [mm]", labelpad=-2)
    ax.set_ylabel("y [mm]", labelpad=-2)
    ax.set_zlabel("z [mm]", labelpad=-2)
    ax.tick_params(labelsize="small", pad=0)
    theta, psi, c = np.asarray(pose, dtype=float).ravel()
    ax.set_title(f"θ = {theta:.3f} rad, ψ = {psi:.3f} rad, c = {c:.1f} mm ({passive_leg} leg)", fontsize="medium")
    if tiny:
        _platform_inset(ax, pts)
    if legend:
        ax.legend(loc="upper left", fontsize="small")
    return fig


def _platform_inset(ax, pts: dict) -> None:
    """The moving platform seen from above, enlarged, in the upper left of ``ax`` (the far
    corner of the 3D box, where the mechanism is not)."""
    box = ax.get_position()
    inset = ax.figure.add_axes([box.x0 + 0.02 * box.width, box.y0 + 0.64 * box.height,
                                0.3 * box.width, 0.3 * box.height])
    xy = pts["A"][:, :2] - pts["P"][:2]
    ring = np.vstack([xy, xy[:1]])
    inset.plot(*ring.T, color="tab:blue", lw=1.5)
    inset.plot(0, 0, "k.", ms=4)
    for i, (x, y) in enumerate(xy):
        inset.annotate(f"A{i + 1}", (x, y), xytext=(3, 3), textcoords="offset points", color="tab:blue",
                       fontsize="x-small")
    span = np.abs(xy).max() * 1.6
    inset.set_xlim(-span, span)
    inset.set_ylim(-span, span)
    inset.set_aspect("equal")
    inset.set_xticks([])
    inset.set_yticks([])
    side = np.linalg.norm(xy[0] - xy[1])
    inset.set_title(f"side {side:.2g} mm", fontsize="x-small", pad=2)  # no wider than the inset


def fig1_mechanism_panels(panels, *, title: str | None = None) -> Figure:
    """Several mechanisms side by side, the column's width, with one legend below.

    Parameters
    ----------
    panels : sequence of (title, pose, geometry, passive_leg)
    title : str, optional
        Above all panels.
    """
    if not isinstance(panels, (list, tuple)) or not panels or not all(
            isinstance(p, (list, tuple)) and len(p) == 4 for p in panels):
        raise TypeError(f"panels={panels!r:.60} must be a non-empty list of (title, pose, geometry, passive_leg)")
    for _, pose, geometry, leg in panels:
        _one_pose(pose), check_geometry(geometry, "panels: geometry"), check_passive_leg(leg)
    n = len(panels)
    fig = plt.figure(figsize=(COLUMN_WIDTH, COLUMN_WIDTH / n + 1.0), dpi=DPI)
    axes = []
    for k in range(n):
        axes.append(fig.add_subplot(1, n, k + 1, projection="3d"))
    fig.subplots_adjust(left=0.02, right=0.96, bottom=0.16, top=0.86 if title else 0.92, wspace=0.15)
    for ax, (label, pose, geometry, leg) in zip(axes, panels, strict=True):
        fig1_mechanism(pose, geometry, passive_leg=leg, ax=ax, legend=False)
        if n > 2:
            # A narrow panel: the box drawn smaller, so that its z label stays inside the panel.
            ax.set_box_aspect(None, zoom=0.82)
        if label:
            ax.set_title(label, fontsize="medium")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=3, fontsize="small", frameon=False)
    if title:
        fig.suptitle(title, fontsize="medium")
    return fig


def fig1_mechanism_models(pose, geometry: TriceptGeometry) -> Figure:
    """Figure 1 twice, side by side: the model of Eq. (8) (passive leg along z) and the
    mechanism of the paper's Figure 1 (passive leg turning with the platform)."""
    check_geometry(geometry)
    theta, psi, c = _one_pose(pose)
    return fig1_mechanism_panels(
        [("Eq. (8): passive leg along z", pose, geometry, "fixed"),
         ("Figure 1: passive leg turns", pose, geometry, "rotating")],
        title=f"θ = {theta:.3f} rad, ψ = {psi:.3f} rad, c = {c:.1f} mm; a = {geometry.a:.3g} mm, "
              f"b = {geometry.b:.4g} mm, d = {geometry.d:.3g} mm",
    )


def fig4_input_distribution(poses) -> Figure:
    """The paper's Figure 4, extended: the distribution of θ, ψ and c.

    One row per input: its histogram, and its value over the sample index; below, the path in
    (θ, ψ), coloured by c.
    """
    x = check_poses(poses)
    fig, axes = plt.subplot_mosaic("AD;BE;CF;GG", figsize=(COLUMN_WIDTH, 9.0), dpi=DPI,
                                   gridspec_kw={"width_ratios": [1, 2], "height_ratios": [1, 1, 1, 2.2]},
                                   layout="constrained")
    labels = ("θ [rad]", "ψ [rad]", "c [mm]")
    for k, (h, t) in enumerate((("A", "D"), ("B", "E"), ("C", "F"))):
        axes[h].hist(x[:, k], bins=50, color="tab:blue")
        axes[h].set_xlabel(labels[k])
        axes[h].set_ylabel("samples")
        axes[h].yaxis.set_major_locator(MaxNLocator(integer=True, nbins=4))
        axes[t].plot(np.arange(len(x)), x[:, k], lw=0.8, color="tab:blue")
        axes[t].set_xlabel("sample")
        axes[t].set_ylabel(labels[k])
        axes[t].xaxis.set_major_locator(MaxNLocator(nbins=5, integer=True))
    sc = axes["G"].scatter(x[:, 0], x[:, 1], c=x[:, 2], s=3, cmap="viridis")
    axes["G"].plot(x[:, 0], x[:, 1], lw=0.3, color="0.6", zorder=0)
    axes["G"].set_xlabel("θ [rad]")
    axes["G"].set_ylabel("ψ [rad]")
    axes["G"].set_aspect("equal")
    fig.colorbar(sc, ax=axes["G"], label="c [mm]", shrink=0.9)
    fig.suptitle(f"Input trajectory: {len(x)} samples", fontsize="medium")
    return fig


def fig5_6_performance(curves: dict, title: str, paper_mse: float | None = None, ax=None) -> Figure:
    """One panel of the paper's Figures 5 and 6: MSE against epoch (MLP) or neuron (RBF).

    ``curves`` as :func:`tricept_nb.studies.experiments.performance_curves` returns them: the median
    over seeds of the training and the test MSE as lines, their range over seeds as bands, the
    first seed's validation MSE and kept epoch (MLP), and the paper's final MSE dashed.
    """
    need = ("step", "train", "test", "validation", "kept", "seeds", "unit", "kind")
    if not isinstance(curves, dict) or any(k not in curves for k in need):
        raise TypeError(f"curves must be the dict performance_curves returns (keys {need})")
    if not isinstance(title, str):
        raise TypeError(f"title={title!r} must be a str")
    if paper_mse is not None:
        check_real(paper_mse, "paper_mse", minimum=0.0, exclusive_minimum=True)
    if ax is None:
        fig, ax = plt.subplots(figsize=(COLUMN_WIDTH, COLUMN_WIDTH * 0.6), dpi=DPI)
    else:
        fig = ax.figure
    steps, n = curves["step"], len(curves["seeds"])
    for key, color in (("train", "tab:blue"), ("test", "tab:orange")):
        values = curves[key]
        with np.errstate(all="ignore"):
            lo, mid, hi = np.nanmin(values, 0), np.nanmedian(values, 0), np.nanmax(values, 0)
        ax.semilogy(steps, mid, color=color, label=f"{key} (median of {n} seeds)" if n > 1 else key)
        if n > 1:
            ax.fill_between(steps, lo, hi, color=color, alpha=0.2, lw=0, label=f"{key}: range over seeds")
    if len(curves["validation"]):
        ax.semilogy(steps[: len(curves["validation"])], curves["validation"], color="tab:green", lw=0.8,
                    label=f"validation (seed {curves['seeds'][0]})")
        ax.axvline(curves["kept"], color="0.5", lw=0.8, ls=":", label=f"kept: epoch {curves['kept']}")
    if paper_mse is not None:
        ax.axhline(paper_mse, color="tab:red", ls="--", label=f"paper: {paper_mse:g}")
    ax.set_xlabel(curves["kind"])
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_ylabel(f"MSE [{curves['unit']}]")
    ax.set_title(title)
    ax.legend(fontsize="small")
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    return fig


def fig_rbf_variants(curves, paper: dict, neurons_marked=()) -> Figure:
    """Training MSE against neurons for each newrb variant (median line, range over seeds as a
    band), normalized and real data side by side, with the paper's printed points.

    ``curves`` as :func:`tricept_nb.studies.experiments.rbf_curves`; ``paper`` maps the data kind to
    ``(neurons, mse)`` points.
    """
    check_dataframe(curves, "curves", ("variant", "data", "seed", "neurons", "train MSE"))
    if not isinstance(paper, dict) or not all(k in paper for k in ("normalized", "real")):
        raise TypeError(f"paper={paper!r:.60} must map 'normalized' and 'real' to (neurons, mse) points")
    fig, axes = plt.subplots(2, 1, figsize=(COLUMN_WIDTH, COLUMN_WIDTH * 1.05), dpi=DPI)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, data in zip(axes, ("normalized", "real"), strict=True):
        sub = curves[curves.data == data]
        # Variants that agree draw on top of each other: widths and dashes keep each visible.
        styles = [("-", 3.0), ("--", 2.2), ("-", 1.6), (":", 2.2), ("-.", 1.2)]
        for k, (variant, grp) in enumerate(sub.groupby("variant", sort=False)):
            color, (ls, lw) = colors[k % len(colors)], styles[k % len(styles)]
            table = grp.pivot(index="neurons", columns="seed", values="train MSE")
            ax.semilogy(table.index, table.median(axis=1), color=color, ls=ls, lw=lw, label=variant)
            ax.fill_between(table.index, table.min(axis=1), table.max(axis=1), color=color, alpha=0.15, lw=0)
        for k, (n, mse) in enumerate(paper[data]):
            ax.plot([n], [mse], marker="*", ms=12, color="tab:red", ls="none", label="paper" if k == 0 else None)
        for n in neurons_marked:
            ax.axvline(n, color="0.6", lw=0.8, ls=":")
        ax.set_title(f"{data} data")
        ax.set_xlabel("neurons")
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        ax.set_ylabel("training MSE [mm²]" if data == "real" else "training MSE [normalized²]")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize="small")
    fig.tight_layout()
    return fig


def fig_rbf_rounding(runs, paper: dict, quantiles=(0.05, 0.95)) -> Figure:
    """The training MSE of each newrb variant over seeds × rounding draws, one point per run
    (log scale), at each neuron count of ``runs``, normalized and real data one above the other;
    a bar marks each group's median and a box the band between ``quantiles``; the paper's
    printed value is a dashed line.

    ``runs`` as :func:`tricept_nb.studies.rounding.rounding_study` returns them (``["runs"]``);
    ``paper`` maps the data kind to the printed MSE. Points are spread sideways by their draw
    number, so the figure is the same on every run.
    """
    check_dataframe(runs, "runs", ("variant", "data", "seed", "draw", "neurons", "train MSE"), max_rows=10_000_000)
    if not isinstance(paper, dict) or not all(k in paper for k in ("normalized", "real")):
        raise TypeError(f"paper={paper!r:.60} must map 'normalized' and 'real' to a printed MSE")
    lo, hi = quantiles
    fig, axes = plt.subplots(2, 1, figsize=(COLUMN_WIDTH, COLUMN_WIDTH * 1.15), dpi=DPI)
    colors = {"14": "tab:blue", "20": "tab:orange"}
    variants = list(dict.fromkeys(runs["variant"]))
    counts = sorted(runs["neurons"].unique())
    palette = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    width = 0.8 / len(counts)
    n_draws = int(runs["draw"].max()) + 1
    for ax, data in zip(axes, ("normalized", "real"), strict=True):
        sub = runs[runs.data == data]
        for j, n in enumerate(counts):
            color = colors.get(str(n), palette[j % len(palette)])
            for i, variant in enumerate(variants):
                grp = sub[(sub.variant == variant) & (sub.neurons == n)].sort_values(["seed", "draw"])
                if grp.empty:
                    continue
                v = grp["train MSE"].to_numpy()
                x0 = i + (j - (len(counts) - 1) / 2) * width
                offset = (grp["draw"].to_numpy() / max(n_draws - 1, 1) - 0.5) * width * 0.7
                ax.scatter(x0 + offset, v, s=6, color=color, alpha=0.6, lw=0,
                           label=f"{n} neurons" if i == 0 else None, gid=f"{data}|{variant}|{n}")
                q_lo, med, q_hi = np.quantile(v, [lo, 0.5, hi])
                ax.add_patch(plt.Rectangle((x0 - width * 0.42, q_lo), width * 0.84, q_hi - q_lo, fill=False,
                                           ec=color, lw=1.0, gid=f"band|{data}|{variant}|{n}"))
                ax.plot([x0 - width * 0.42, x0 + width * 0.42], [med, med], color="k", lw=1.2)
        ax.axhline(paper[data], color="tab:red", ls="--", lw=1.0, label=f"paper: {paper[data]:g}")
        ax.set_yscale("log")
        ax.set_xticks(range(len(variants)))
        ax.set_xticklabels([v.replace(", ", ",\n").replace(" selection", "\nselection")
                            .replace(" inputs", "\ninputs").replace(" solver", "\nsolver") for v in variants],
                           fontsize="small")
        ax.set_ylabel("training MSE [mm²]" if data == "real" else "training MSE [normalized²]")
        ax.set_title(f"{data} data: {sub.groupby(['seed', 'draw']).ngroups} runs per box "
                     f"(box {lo:.0%}–{hi:.0%}, bar median)", fontsize="medium")
        ax.grid(True, which="both", axis="y", alpha=0.3)
        ax.legend(fontsize="x-small", loc="best")
    fig.tight_layout()
    return fig


def fig7_error_histograms(panels) -> Figure:
    """The paper's Figure 7: histograms of the errors (target − output), one panel per run.

    Parameters
    ----------
    panels : sequence of (title, errors) or (title, errors, thresholds)
        ``errors`` of any shape; all outputs are pooled. ``thresholds``: the error levels of
        Section 4.4 for that run, drawn at ± each level with the share of errors inside.
    """
    if not isinstance(panels, (list, tuple)) or not panels or not all(
            isinstance(p, (list, tuple)) and len(p) in (2, 3) for p in panels):
        raise TypeError(f"panels={panels!r:.60} must be a non-empty list of (title, errors[, thresholds])")
    for p in panels:
        check_numbers(p[1], "panels: errors")
    fig, axes = plt.subplots(2, (len(panels) + 1) // 2, figsize=(COLUMN_WIDTH, COLUMN_WIDTH * 0.8), dpi=DPI,
                             squeeze=False)
    styles = ("--", "-.", ":")
    for ax, panel in zip(axes.ravel(), panels, strict=False):
        title, errors, *rest = panel
        e = np.asarray(errors).ravel()
        ax.hist(e, bins=40, color="tab:blue")
        ax.axvline(0.0, color="tab:orange", lw=1)
        for style, level in zip(styles, rest[0] if rest else (), strict=False):
            share = float(np.mean(np.abs(e) < level))
            for sign in (-1, 1):
                ax.axvline(sign * level, color="tab:red", lw=1, ls=style,
                           label=f"±{level:g}: {share:.0%} inside" if sign > 0 else None)
        ax.set_title(title)
        ax.set_xlabel("error (target − output)")
        ax.set_ylabel("instances")
        ax.ticklabel_format(axis="x", style="sci", scilimits=(-2, 2))
        if rest:
            # Headroom above the tallest bar, where the legend goes: it never covers the data.
            ax.set_ylim(0, ax.get_ylim()[1] * (1.25 + 0.15 * len(rest[0])))
            ax.legend(fontsize="x-small", loc="upper left", frameon=False)
    fig.tight_layout()
    return fig


def fig_geometry_sweep(table, paper: dict) -> Figure:
    """Test MSE of each network against the moving-platform side ``a`` (chapter 7).

    Parameters
    ----------
    table : DataFrame
        :func:`tricept_nb.studies.sensitivity.geometry_sweep` output.
    paper : dict
        Column name → the paper's MSE, drawn as dashed lines.
    """
    columns = [f"{net} {kind}" for net in ("MLP", "RBF") for kind in ("normalized", "real")]
    check_dataframe(table, "table", ["a [mm]", *columns])
    if not isinstance(paper, dict) or any(c not in paper for c in columns):
        raise TypeError(f"paper={paper!r:.60} must map each of {columns} to the paper's MSE")
    fig, axes = plt.subplots(1, 2, figsize=(COLUMN_WIDTH, 3.4), dpi=DPI, layout="constrained")
    for ax, kind in zip(axes, ("normalized", "real"), strict=True):
        for net, color in (("MLP", "tab:blue"), ("RBF", "tab:green")):
            col = f"{net} {kind}"
            ax.loglog(table["a [mm]"], table[col], "o-", color=color, label=f"{net} (ours)")
            ax.axhline(paper[col], color=color, ls="--", lw=1, label=f"{net} (paper)")
        ax.set_xlabel("moving-platform side a [mm]")
        ax.set_ylabel("test MSE" + (" [mm²]" if kind == "real" else " (normalized)"))
        ax.set_title(f"{kind} data", fontsize="medium")
        ax.legend(fontsize="small")
        ax.grid(True, which="both", alpha=0.3)
    return fig


def fig_baselines(tables: dict, column: str = "max |error| box [mm]") -> Figure:
    """Chapter 8 as a chart: one error measure of every model, per geometry and training set.

    Parameters
    ----------
    tables : dict
        ``(geometry, training)`` → :func:`tricept_nb.studies.baselines.compare_baselines` output.
    column : str
        The measure drawn, on a log scale (default: the largest error over the workspace box).
    """
    if not isinstance(tables, dict) or not tables:
        raise TypeError(f"tables={tables!r:.60} must be a non-empty dict of (geometry, training) → DataFrame")
    for key, table in tables.items():
        check_dataframe(table, f"tables[{key!r}]", ["model", column])
    geometries = list(dict.fromkeys(g for g, _ in tables))
    trainings = list(dict.fromkeys(t for _, t in tables))
    models = list(next(iter(tables.values()))["model"])
    fig, axes = plt.subplots(1, len(trainings), figsize=(COLUMN_WIDTH, 0.32 * len(models) * len(geometries) + 1.3),
                             dpi=DPI, sharey=True, squeeze=False, layout="constrained")
    height = 0.8 / len(geometries)
    y = np.arange(len(models))
    colors = ("tab:blue", "tab:orange", "tab:green", "tab:red")
    for ax, training in zip(axes[0], trainings, strict=True):
        for k, geometry in enumerate(geometries):
            table = tables.get((geometry, training))
            if table is None:
                continue
            values = table.set_index("model").loc[models, column].to_numpy(dtype=float)
            ax.barh(y + (k - (len(geometries) - 1) / 2) * height, values, height, color=colors[k % 4], label=geometry)
        ax.set_xscale("log")
        ax.set_title(f"trained on the {training}", fontsize="medium")
        ax.set_xlabel(column)
        ax.grid(True, axis="x", which="both", alpha=0.3)
    axes[0, 0].set_yticks(y, models, fontsize="small")
    axes[0, 0].invert_yaxis()
    # Below the panels, not over the bars.
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=len(geometries), fontsize="small",
               title="geometry", title_fontsize="small", frameon=False)
    return fig


def _draw_layer_links(ax, xa, ya, xb, yb, weights, max_width=4.0):
    # One line per weight: width ∝ |w| (of the layer's largest), blue positive, red negative.
    w = np.asarray(weights, dtype=float)
    scale = np.max(np.abs(w)) or 1.0
    for j, y1 in enumerate(yb):
        for i, y0 in enumerate(ya):
            if w[j, i] == 0:  # no connection (a repeated centre's weight is exactly 0)
                continue
            ax.plot([xa, xb], [y0, y1], color="tab:blue" if w[j, i] >= 0 else "tab:red",
                    lw=0.3 + max_width * abs(w[j, i]) / scale, alpha=0.8, zorder=1, solid_capstyle="round")


def _draw_nodes(ax, x, ys, labels, color, hollow=(), size=420):
    for k, (y, label) in enumerate(zip(ys, labels, strict=True)):
        ax.scatter([x], [y], s=size, color="white" if k in hollow else color, edgecolor=color, lw=1.5, zorder=3)
        ax.text(x, y, label, ha="center", va="center", fontsize=7, zorder=4,
                color=color if k in hollow else "white")


def _spread(n: int) -> np.ndarray:
    return np.linspace(0.5, -0.5, n) * (n - 1) / max(n - 1, 1) if n > 1 else np.zeros(1)


def fig2_mlp_diagram(model, inputs=("θ", "ψ", "c"), outputs=("q1", "q2", "q3")) -> Figure:
    """The paper's Figure 2 drawn from a trained :class:`~tricept_nb.nets.mlp.LMRegressor`.

    Inputs, tansig hidden neurons and linear outputs; each connection's width is the weight's
    magnitude (relative to the largest of its layer), its colour the sign (blue +, red −). The
    weights act on the mapminmax-normalized inputs and outputs, as inside the network.
    """
    _check_model(model, "LMRegressor", "coefs_", inputs, outputs)
    (w1, w2), (b1, b2) = model.coefs_, model.intercepts_
    h = w1.shape[0]
    fig, ax = plt.subplots(figsize=(COLUMN_WIDTH, COLUMN_WIDTH * 0.55), dpi=DPI)
    y_in, y_hid, y_out = _spread(len(inputs)) * 0.6, _spread(h), _spread(len(outputs)) * 0.6
    _draw_layer_links(ax, 0.0, y_in, 1.0, y_hid, w1)
    _draw_layer_links(ax, 1.0, y_hid, 2.0, y_out, w2)
    _draw_nodes(ax, 0.0, y_in, inputs, "0.35")
    _draw_nodes(ax, 1.0, y_hid, [f"{b:+.1f}" for b in b1], "tab:purple")
    _draw_nodes(ax, 2.0, y_out, [f"{b:+.1f}" for b in b2], "tab:green")
    for x, y, label in zip((2.18,) * len(outputs), y_out, outputs, strict=True):
        ax.text(x, y, label, va="center", fontsize=9)
    for x, text in ((0.0, "input"), (1.0, f"hidden: {h} tansig"), (2.0, "output: purelin")):
        ax.text(x, 0.62, text, ha="center", fontsize=9)
    ax.set_title("Figure 2: the trained 3-5-3 perceptron (neuron labels: biases)")
    ax.set_xlim(-0.3, 2.45)
    ax.set_ylim(-0.62, 0.72)
    ax.axis("off")
    ax.plot([], [], color="tab:blue", lw=2, label="positive weight")
    ax.plot([], [], color="tab:red", lw=2, label="negative weight")
    ax.legend(loc="lower center", ncol=2, fontsize="small", frameon=False, bbox_to_anchor=(0.5, -0.08))
    fig.tight_layout()
    return fig


def fig3_rbf_diagram(model, inputs=("θ", "ψ", "c"), outputs=("q1", "q2", "q3")) -> Figure:
    """The paper's Figure 3 drawn from a grown :class:`~tricept_nb.nets.rbf.NewRBRegressor`.

    Inputs, one radbas neuron per centre in the order ``newrb`` picked them, linear outputs.
    Inputs reach every neuron through its distance (thin grey lines, no weight); the output
    connections' width is the weight's magnitude and the colour its sign. A hollow neuron's
    centre repeats an input picked before: it adds a column equal to an earlier one.
    """
    _check_model(model, "NewRBRegressor", "centres_", inputs, outputs)
    n = model.n_iter_
    seen, repeats = set(), []
    for k, c in enumerate(map(tuple, model.centres_)):
        if c in seen:
            repeats.append(k)
        seen.add(c)
    fig, ax = plt.subplots(figsize=(COLUMN_WIDTH, max(3.0, 0.2 * n + 1.2)), dpi=DPI)
    y_in, y_hid, y_out = _spread(len(inputs)) * 0.4, _spread(n), _spread(len(outputs)) * 0.4
    for y0 in y_in:
        for y1 in y_hid:
            ax.plot([0.0, 1.0], [y0, y1], color="0.8", lw=0.4, zorder=1)
    _draw_layer_links(ax, 1.0, y_hid, 2.0, y_out, model.coef_.T)
    _draw_nodes(ax, 0.0, y_in, inputs, "0.35")
    _draw_nodes(ax, 1.0, y_hid, [str(k + 1) for k in range(n)], "tab:purple", hollow=repeats,
                size=min(420.0, 2600.0 / n))
    _draw_nodes(ax, 2.0, y_out, outputs, "tab:green")
    for x, text in ((0.0, "input"), (1.0, f"radbas: {n} neurons, spread {model.spread:g}"), (2.0, "output: purelin")):
        ax.text(x, 0.56, text, ha="center", fontsize=9)
    ax.set_title(f"Figure 3: the grown RBF network ({len(repeats)} of {n} centres repeat an earlier input)")
    ax.set_xlim(-0.3, 2.3)
    ax.set_ylim(-0.62, 0.62)
    ax.axis("off")
    ax.scatter([], [], s=60, color="tab:purple", label="new centre")
    ax.scatter([], [], s=60, color="white", edgecolor="tab:purple", label="repeats an earlier input")
    ax.plot([], [], color="tab:blue", lw=2, label="positive weight")
    ax.plot([], [], color="tab:red", lw=2, label="negative weight")
    ax.legend(loc="lower center", ncol=4, fontsize="x-small", frameon=False, bbox_to_anchor=(0.5, -0.06))
    fig.tight_layout()
    return fig


def save_figure(fig: Figure, name: str) -> Path:
    """Write ``fig`` to ``build/figures/<name>.png`` reproducibly and return the path.

    The PNG is the image the notebook shows (:func:`~tricept_nb.display.tables.show_figure`
    displays these bytes, :func:`saved_png`): drawn once, at the figure's own resolution, cropped
    to what it draws (``bbox_inches="tight"``, as IPython's inline display crops). It carries no
    software version or date, so identical figures give identical bytes. The figure is recorded
    in ``build/figures/manifest.json`` with the notebook and parameters of
    :func:`tricept_nb.pipeline.provenance.set_context` and the commit.
    """
    if not isinstance(fig, Figure):
        raise TypeError(f"fig={fig!r} must be a matplotlib Figure")
    if not isinstance(name, str) or not name or "/" in name or name.startswith("."):
        raise ValueError(f"name={name!r} must be a plain file stem such as 'fig1_mechanism'")
    from ..pipeline.provenance import record, staged_path

    path = figures_dir() / f"{name}.png"
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=fig.dpi, bbox_inches="tight", metadata={"Software": None})
    png = buffer.getvalue()
    # In a notebook run the file lands in place only when the run finishes (provenance).
    staged_path(path).write_bytes(png)
    record(name, path)
    _SAVED[fig] = (path, png)
    return path


#: The last PNG :func:`save_figure` wrote for each figure still alive, with its path.
_SAVED: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def saved_png(fig: Figure, path) -> bytes | None:
    """The PNG bytes :func:`save_figure` last wrote for ``fig``, if it wrote them to ``path``;
    else None. Showing these bytes shows the reader the file behind the download link, and the
    figure is not drawn a second time."""
    if not isinstance(fig, Figure):
        raise ParameterTypeError(f"fig={fig!r:.60} must be a matplotlib Figure")
    if not isinstance(path, (str, Path)):
        raise ParameterTypeError(f"path={path!r:.60} must be a str or Path")
    entry = _SAVED.get(fig)
    return entry[1] if entry is not None and Path(entry[0]) == Path(path) else None
