"""What the chapters display in the book: tables that fit its column, the paper's numbers as
printed, links to download what a chapter wrote.

The chapters display their tables through :func:`markdown_table` rather than pandas' HTML: no
index column, one number format per column (chosen from the column's values unless given),
missing values as a dash, numbers right-aligned. :func:`~tricept_nb.text.as_printed` writes a number of the
paper the way the paper prints it; :func:`download_links` offers a chapter's data and figures.
"""

from __future__ import annotations

import base64
import os
from pathlib import Path

import numpy as np
import pandas as pd

from ..pipeline.paths import ROOT
from ..text import MISSING, as_printed, column_format
from ..validation import ParameterTypeError

__all__ = ["markdown_table", "statistics_beside_printed", "download_links", "show_figure", "SYMBOLS"]

#: How the chapters name the paper's inputs and targets.
SYMBOLS = {"theta": "θ", "psi": "ψ", "c": "c", "q1": "q1", "q2": "q2", "q3": "q3"}

# The book renders the chapters from here (make book-render copies them in).
_CHAPTERS = ROOT / "book" / "chapters"

def _cell(value, fmt) -> str:
    if value is None or (isinstance(value, (float, np.floating)) and not np.isfinite(value)):
        return MISSING if value is None or np.isnan(value) else str(value)
    if isinstance(value, (bool, np.bool_)):
        return "yes" if value else "no"
    if fmt is not None and isinstance(value, (int, float, np.integer, np.floating)):
        return fmt(value) if callable(fmt) else format(value, fmt)
    return str(value).replace("|", "\\|").replace("\n", " ")


def markdown_table(table: pd.DataFrame, formats: dict | None = None) -> str:
    """``table`` as a Markdown table, without its index.

    Parameters
    ----------
    table : DataFrame
        Flat column names; a column's unit belongs in its name (``"a [mm]"``).
    formats : dict, optional
        Column name → a format spec (``".3f"``) or a callable; other numeric columns get
        :func:`~tricept_nb.text.column_format` of their values.

    Returns
    -------
    str
        The table, one line per row, numeric columns right-aligned.
    """
    if not isinstance(table, pd.DataFrame):
        raise ParameterTypeError(f"table={type(table).__name__} must be a pandas DataFrame")
    if formats is not None and not isinstance(formats, dict):
        raise ParameterTypeError(f"formats={formats!r:.60} must be a dict of column name: format")
    formats = dict(formats or {})
    unknown = [k for k in formats if k not in map(str, table.columns)]
    bad = [k for k, f in formats.items() if not (isinstance(f, str) or callable(f))]
    if unknown or bad:
        raise ValueError(f"formats: {'no such column ' + repr(unknown) if unknown else ''}"
                         f"{'; ' if unknown and bad else ''}{'not a format spec or callable: ' + repr(bad) if bad else ''}")
    cols = [str(c) for c in table.columns]
    numeric = []
    for name, col in zip(cols, table.columns, strict=True):
        series = table[col]
        is_num = pd.api.types.is_numeric_dtype(series) and not pd.api.types.is_bool_dtype(series)
        numeric.append(is_num)
        if is_num and name not in formats:
            formats[name] = column_format(series.to_numpy(dtype=float))
    out = ["| " + " | ".join(c.replace("|", "\\|") for c in cols) + " |",
           "|" + "".join("---:|" if n else "---|" for n in numeric)]
    for row in table.itertuples(index=False):
        out.append("| " + " | ".join(_cell(v, formats.get(c) if n else None)
                                     for v, c, n in zip(row, cols, numeric, strict=True)) + " |")
    return "\n".join(out) + "\n"


def statistics_beside_printed(ours: pd.DataFrame, printed: dict, units: dict | None = None) -> pd.DataFrame:
    """A regenerated statistics table beside the printed one, one row per cell, for reading.

    Parameters
    ----------
    ours : DataFrame
        Rows ``"theta"``, …, ``"q3"``; columns ``"min"``, …, ``"variance"``
        (:func:`tricept_nb.paper.trajectory.statistics_table`).
    printed : dict
        The paper's table, row → statistic → value (:data:`tricept_nb.paper.printed.TABLE1`).
    units : dict, optional
        Row → unit (``"mm"``); the statistic names carry it, squared for the variance.

    Returns
    -------
    DataFrame
        Columns quantity (named once per group), statistic, printed (a string, as printed),
        ours and ours − printed (missing where the printed cell is not a number).
    """
    from ..paper.trajectory import compare_tables

    compare_tables(ours, printed)  # the same checks: a statistics table, and every printed cell
    rows = []
    for name in ours.index:
        unit = (units or {}).get(name)
        for k, stat in enumerate(ours.columns):
            p = printed[name][stat]
            value = float(ours.loc[name, stat])
            try:
                diff = value - float(p)
            except ValueError:
                diff = float("nan")
            label = stat if unit is None else f"{stat} [{unit}²]" if stat == "variance" else f"{stat} [{unit}]"
            rows.append({"quantity": SYMBOLS.get(name, name) if k == 0 else "", "statistic": label,
                         "printed": as_printed(p), "ours": value, "ours − printed": diff})
    return pd.DataFrame(rows)


def download_links(paths, labels=None) -> str:
    """Markdown (MyST) links that let a reader of the book download ``paths``.

    Parameters
    ----------
    paths : sequence of path-like
        Files a chapter wrote (under ``build/``).
    labels : sequence of str, optional
        Link texts; the file names by default.
    """
    if isinstance(paths, (str, Path)) or not isinstance(paths, (list, tuple)) or not paths or not all(
            isinstance(p, (str, Path)) for p in paths):
        raise ParameterTypeError(f"paths={paths!r:.60} must be a non-empty list of paths")
    if labels is not None and (isinstance(labels, str) or not isinstance(labels, (list, tuple))
                               or not all(isinstance(t, str) for t in labels)):
        raise ParameterTypeError(f"labels={labels!r:.60} must be a list of str, one per path")
    paths = [Path(p) for p in paths]
    labels = list(labels) if labels is not None else [p.name for p in paths]
    if len(labels) != len(paths):
        raise ValueError(f"labels has {len(labels)} entries for {len(paths)} paths")
    links = (f"{{download}}`{label} <{os.path.relpath(p.resolve(), _CHAPTERS)}>`"
             for label, p in zip(labels, paths, strict=True))
    return "Download: " + ", ".join(links) + "\n"


def show_figure(fig, path, *, alt: str | None = None, caption: str | None = None) -> None:
    """Display ``fig`` in the notebook and, below it, its caption and a link to download its PNG.

    The image shown is the PNG that ``save_figure`` wrote to ``path`` for ``fig``, as
    :func:`~tricept_nb.display.figures.saved_png` returns it: the reader sees the file the link
    downloads, and the figure is drawn once. A figure not saved there is drawn as the inline
    backend draws it.

    Parameters
    ----------
    fig : matplotlib Figure
    path : path-like
        The PNG that :func:`~tricept_nb.display.figures.save_figure` wrote.
    alt : str, optional
        What the figure shows, for a reader who cannot see it. It is the figure's ``text/plain``
        representation, which a notebook shows only where it cannot show the image, and the
        book makes it the image's alt text (``book/_ext/figure_captions.py``).
    caption : str, optional
        One paragraph of MyST, naming the paper's figure this one redraws (or saying it has
        none); the download link follows it. The book sets the figure and this paragraph as one
        ``<figure>`` with its ``<figcaption>``.

    The figure is closed afterwards, so that the inline backend does not show it a second time.
    """
    import matplotlib.pyplot as plt
    from IPython.core.pylabtools import print_figure
    from IPython.display import Markdown, display
    from matplotlib.figure import Figure

    if not isinstance(fig, Figure):
        raise ParameterTypeError(f"fig={fig!r:.60} must be a matplotlib Figure")
    if not isinstance(path, (str, Path)):
        raise ParameterTypeError(f"path={path!r} must be a str or Path")
    for name, text in (("alt", alt), ("caption", caption)):
        if text is not None and (not isinstance(text, str) or not text.strip()):
            raise ParameterTypeError(f"{name}={text!r:.60} must be a non-empty str")
    from .figures import saved_png

    png = saved_png(fig, path)
    if alt is None and png is None:
        display(fig)
    else:
        # The PNG save_figure wrote there (the download), else the one the inline backend would
        # show, with the description as its text form.
        data = base64.b64encode(png).decode("ascii") if png is not None else print_figure(fig, "png", base64=True)
        display({"image/png": data, "text/plain": repr(fig) if alt is None else " ".join(alt.split())}, raw=True)
    plt.close(fig)
    link = download_links([path])
    display(Markdown(link if caption is None else " ".join(caption.split()) + " " + link))
