"""Figures of the chapters beyond the paper's (conditioning map, learning curves): one function
per figure, each taking data and returning a matplotlib Figure; save with
:func:`tricept_nb.display.figures.save_figure`."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.colors import LogNorm
from matplotlib.figure import Figure
from matplotlib.ticker import NullFormatter

from ..validation import ParameterTypeError, check_dataframe
from .figures import COLUMN_WIDTH, DPI

__all__ = ["fig_condition_slices", "fig_error_vs_condition", "fig_learning_curves", "fig_search_frontier"]

_SLICE_KEYS = ("theta", "psi", "c", "kappa", "det")


def _check_named(value, name: str, check) -> dict:
    if not isinstance(value, dict) or not value:
        raise ParameterTypeError(f"{name}={value!r:.80} must be a non-empty dict of geometry name to data")
    return {k: check(v, f"{name}[{k!r}]") for k, v in value.items()}


def _check_slices(value, name: str) -> dict:
    if not isinstance(value, dict) or any(k not in value for k in _SLICE_KEYS):
        raise ValueError(f"{name} must be a dict of condition_slices with keys {_SLICE_KEYS}")
    kappa = np.asarray(value["kappa"], dtype=float)
    if kappa.ndim != 3 or kappa.shape != (len(value["c"]), len(value["theta"]), len(value["psi"])):
        raise ValueError(f"{name}['kappa'] has shape {kappa.shape}, not (n_c, n_theta, n_psi)")
    return value


def fig_condition_slices(slices: dict) -> Figure:
    """log κ of the homogeneous IK Jacobian on θ–ψ slices, one row per geometry, one column per
    stroke c, with the singular curves det J = 0 drawn in black.

    Parameters
    ----------
    slices : dict of str to dict
        Geometry name → :func:`tricept_nb.studies.conditioning.condition_slices` (same ``c`` in each).
    """
    slices = _check_named(slices, "slices", _check_slices)
    n_rows, n_cols = len(slices), max(len(s["c"]) for s in slices.values())
    # The column's width, so that its text reads at the size of the text around it.
    fig, axes = plt.subplots(n_rows, n_cols, squeeze=False, sharex=True, sharey=True,
                             figsize=(COLUMN_WIDTH, (COLUMN_WIDTH / (n_cols + 0.6)) * n_rows + 0.6), dpi=DPI,
                             layout="constrained")
    for row, (name, s) in zip(axes, slices.items(), strict=True):
        kappa = np.asarray(s["kappa"], dtype=float)
        finite = kappa[np.isfinite(kappa)]
        norm = LogNorm(vmin=finite.min(), vmax=max(finite.max(), finite.min() * 1.01))
        th, ps = np.degrees(s["theta"]), np.degrees(s["psi"])
        for k, ax in enumerate(row):
            if k >= len(s["c"]):
                ax.set_visible(False)
                continue
            mesh = ax.pcolormesh(ps, th, kappa[k], norm=norm, cmap="viridis", shading="auto")
            det = np.asarray(s["det"][k], dtype=float)
            if det.min() < 0 < det.max():
                ax.contour(ps, th, det, levels=[0.0], colors="black", linewidths=1.5)
            ax.set_title(f"c = {s['c'][k]:.0f} mm", fontsize="small")
            if k == 0:
                ax.set_ylabel(f"{name}\nθ [°]", fontsize="small")
            ax.set_aspect("equal")
            ax.tick_params(labelsize="x-small")
        for ax in axes[-1]:
            ax.set_xlabel("ψ [°]", fontsize="small")
        bar = fig.colorbar(mesh, ax=list(row), shrink=0.9, aspect=12, pad=0.02)
        bar.set_label("κ", fontsize="small")
        bar.ax.tick_params(labelsize="x-small")
    return fig


def _log_ticks(lo: float, hi: float) -> list[float]:
    # κ may span less than a decade (machine_size: 5 to 10): then label 1-2-3-5 steps.
    decades = range(int(np.floor(np.log10(lo))), int(np.ceil(np.log10(hi))) + 1)
    steps = (1.0,) if np.log10(hi / lo) > 1.5 else (1.0, 1.5, 2.0, 3.0, 5.0, 7.0)
    ticks = [m * 10.0**k for k in decades for m in steps if lo <= m * 10.0**k <= hi]
    if len(ticks) < 2:  # less than a 1-2-3-5 step apart: three ticks, two digits
        return [float(f"{t:.2g}") for t in np.geomspace(lo, hi, 3)]
    return ticks[:: max(1, len(ticks) // 6)]


def _check_per_pose(value, name: str) -> pd.DataFrame:
    df = check_dataframe(value, name, ("κ",))
    if not any(c.endswith("pose error [mm]") for c in df.columns):
        raise ValueError(f"{name} has no '<model> pose error [mm]' column")
    return df


def fig_error_vs_condition(per_pose: dict, *, max_points: int = 4000) -> Figure:
    """Each surrogate's leg error |δq| and the pose error J⁻¹δq it causes, against κ, one
    column per geometry (log–log scatter of up to ``max_points`` poses).

    Parameters
    ----------
    per_pose : dict of str to DataFrame
        Geometry name → :func:`tricept_nb.studies.conditioning.surrogate_pose_errors`.
    """
    per_pose = _check_named(per_pose, "per_pose", _check_per_pose)
    fig, axes = plt.subplots(2, len(per_pose), squeeze=False, figsize=(COLUMN_WIDTH, 5.6), dpi=DPI)
    for k, (name, df) in enumerate(per_pose.items()):
        df = df.iloc[:max_points]
        models = [c.removesuffix(" pose error [mm]") for c in df.columns if c.endswith(" pose error [mm]")]
        for row, (suffix, label) in enumerate(((" |δq| [mm]", "largest leg error |δq| [mm]"),
                                               (" pose error [mm]", "pose error ‖J_h⁻¹ δq‖ [mm]"))):
            ax = axes[row, k]
            for model in models:
                ax.scatter(df["κ"], df[model + suffix], s=2, alpha=0.3, label=model, rasterized=True)
            ax.set_xscale("log")
            ax.set_yscale("log")
            ticks = _log_ticks(float(df["κ"].min()), float(df["κ"].max()))
            ax.set_xticks(ticks, [f"{t:g}" for t in ticks])
            ax.xaxis.set_minor_formatter(NullFormatter())
            ax.grid(True, which="both", alpha=0.3)
            ax.tick_params(labelsize="x-small")
            if k == 0:
                ax.set_ylabel(label, fontsize="small")
            if row == 0:
                ax.set_title(name, fontsize="medium")
            else:
                ax.set_xlabel("condition number κ", fontsize="small")
        axes[0, k].legend(markerscale=5, fontsize="x-small")
    fig.tight_layout()
    return fig


_CURVE_COLUMNS = ("network", "size", "samples", "max |error| [mm]")


def fig_learning_curves(tables: dict, thresholds=(0.01, 0.001)) -> Figure:
    """Largest error over the workspace box against neurons, one line per network kind and
    number of training samples, one panel per geometry, with the accuracy ``thresholds`` [mm].

    Parameters
    ----------
    tables : dict of str to DataFrame
        Geometry name → :func:`tricept_nb.studies.learning.learning_curves`.
    thresholds : sequence of float
        Horizontal lines [mm].
    """
    tables = _check_named(tables, "tables", lambda v, n: check_dataframe(v, n, _CURVE_COLUMNS))
    fig, axes = plt.subplots(1, len(tables), squeeze=False, sharey=True,
                             figsize=(COLUMN_WIDTH, COLUMN_WIDTH * (0.6 if len(tables) > 1 else 0.55)), dpi=DPI)
    for ax, (name, table) in zip(axes[0], tables.items(), strict=True):
        for (net, n), grp in table.groupby(["network", "samples"], sort=True):
            grp = grp.sort_values("size")
            ax.plot(grp["size"], grp["max |error| [mm]"], marker="o" if net == "MLP" else "s",
                    ls="-" if net == "MLP" else "--", label=f"{net}, {n} samples")
        for t in thresholds:
            ax.axhline(t, color="grey", lw=1, ls=":")
            ax.annotate(f"{t * 1000:g} µm", (1.0, t), xycoords=("axes fraction", "data"), ha="right",
                        va="bottom", fontsize="small", color="grey")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("neurons (hidden for the MLP)", fontsize="small")
        ax.set_title(name, fontsize="medium")
        ax.grid(True, which="both", alpha=0.3)
        ax.tick_params(labelsize="x-small")
        ax.legend(fontsize="x-small")
    axes[0, 0].set_ylabel("largest |error| over the box [mm]", fontsize="small")
    fig.tight_layout()
    return fig


def fig_search_frontier(configs: pd.DataFrame, quantities, *, factor: float = 2.0, labels=None) -> Figure:
    """The four ratios ours/printed of the best configurations of the search, one line each, on a
    log axis, with the band of ``factor`` around 1 shaded.

    Parameters
    ----------
    configs : DataFrame
        Rows of :func:`tricept_nb.studies.search.search_grid` (best first), one column per
        printed MSE named in ``quantities``.
    quantities : sequence of str
        The ratio columns, in the order of the x axis.
    factor : float
        The half-width of the shaded band (2: from 1/2 to 2).
    labels : sequence of str, optional
        One legend entry per row (by default its rank).
    """
    if isinstance(quantities, str) or not isinstance(quantities, (list, tuple)) or not quantities \
            or not all(isinstance(q, str) for q in quantities):
        raise ParameterTypeError(f"quantities={quantities!r:.80} must be a non-empty list of column names")
    configs = check_dataframe(configs, "configs", quantities)
    if not factor > 1:
        raise ValueError(f"factor={factor!r} must be > 1")
    labels = [f"#{k + 1}" for k in range(len(configs))] if labels is None else list(labels)
    if len(labels) != len(configs):
        raise ValueError(f"labels has {len(labels)} entries for {len(configs)} configurations")
    ratios = configs[quantities].to_numpy(dtype=float)
    fig, ax = plt.subplots(figsize=(COLUMN_WIDTH, COLUMN_WIDTH * 0.5 + 0.16 * (len(configs) + 1)), dpi=DPI,
                           layout="constrained")
    x = np.arange(len(quantities))
    ax.axhspan(1 / factor, factor, color="tab:green", alpha=0.15, lw=0, label=f"within a factor {factor:g}")
    ax.axhline(1.0, color="tab:green", lw=1)
    for k, (row, label) in enumerate(zip(ratios, labels, strict=True)):
        ax.plot(x, row, marker="o", lw=2.0 if k == 0 else 0.8, alpha=1.0 if k == 0 else 0.6,
                color="black" if k == 0 else None, label=label, zorder=3 if k == 0 else 2)
    ax.set_yscale("log")
    ax.set_xticks(x, [q.replace(", ", "\n") for q in quantities], fontsize="small")
    ax.set_ylabel("ours / printed MSE", fontsize="small")
    ax.grid(True, which="both", axis="y", alpha=0.3)
    ax.tick_params(axis="y", labelsize="x-small")
    # Below the axes: the labels name whole configurations and would cover the lines.
    fig.legend(*ax.get_legend_handles_labels(), loc="outside lower center", ncol=1, fontsize="x-small", frameon=False)
    return fig
