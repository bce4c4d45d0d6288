"""What the chapters display in the book: tables that fit its column, the paper's numbers as
printed, links to download what a chapter wrote.

The chapters display their tables through :func:`markdown_table` rather than pandas' HTML: no
index column, one number format per column (chosen from the column's values unless given),
missing values as a dash, numbers right-aligned. :func:`as_printed` writes a number of the
paper the way the paper prints it; :func:`download_links` offers a chapter's data and figures.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pandas as pd

from .validation import ParameterTypeError, check_bool, check_int, check_numbers, check_real

__all__ = ["as_printed", "column_format", "fixed", "rounding_level", "markdown_table", "statistics_beside_printed",
           "download_links", "show_figure", "word_list", "MISSING", "SYMBOLS"]

#: How the chapters name the paper's inputs and targets.
SYMBOLS = {"theta": "θ", "psi": "ψ", "c": "c", "q1": "q1", "q2": "q2", "q3": "q3"}

# The book renders the chapters from here (make book-render copies them in).
_CHAPTERS = Path(__file__).resolve().parents[1] / "book" / "chapters"

#: How a missing value (NaN, None) appears in a table.
MISSING = "—"


def as_printed(value) -> str:
    """A number of the paper as the paper prints it: ``470.2868``, ``6649422``, ``-6e-4``, ``0``.

    Strings (cells that are not numbers as printed, e.g. ``"26.86.7"``) come back unchanged.
    Positional notation down to 1e-3, scientific with a one-digit exponent below, as in the
    paper's tables and text.
    """
    if isinstance(value, str):
        return value
    x = check_real(value, "value")
    if x == 0:
        return "0"
    if abs(x) < 1e-3:
        return np.format_float_scientific(x, trim="-", exp_digits=1)
    return np.format_float_positional(x, trim="-")


def column_format(values) -> Callable[[float], str]:
    """One format for a numeric column: fixed decimals (four significant digits of its smallest
    non-zero magnitude) when its values span less than four decades, else ``1.23e-05``."""
    x = check_numbers(values, "values", finite=False)
    if x.ndim != 1:
        raise ValueError(f"values must be one column, of shape (n,), got shape {x.shape}")
    x = np.abs(x[np.isfinite(x)])
    if x.size and np.all(x == np.round(x)) and x.max() < 1e9:
        return lambda v: f"{v:.0f}"
    nonzero = x[x > 0]
    if not nonzero.size:
        return lambda v: f"{v:g}"
    small, large = nonzero.min(), nonzero.max()
    if small < 1e-3 or large >= 1e6 or large / small >= 1e4:
        return lambda v: f"{v:.2e}"
    decimals = min(6, max(0, 3 - math.floor(math.log10(small))))
    return lambda v: f"{v:.{decimals}f}"


def fixed(decimals: int, *, sign: bool = False) -> Callable[[float], str]:
    """A fixed-decimals format that never prints ``-0.000`` (``sign``: always a leading sign)."""
    decimals = check_int(decimals, "decimals", minimum=0, maximum=20)
    sign = check_bool(sign, "sign")
    spec = f"{'+' if sign else ''}.{decimals}f"
    return lambda v: format(round(float(v), decimals) + 0.0, spec)


def rounding_level(spec: str, floor: float = 1e-9) -> Callable[[float], str]:
    """A format that prints magnitudes below ``floor`` as ``< 1e-09``: a residual of a few ulps
    (a closed form against the general kinematics, 1e-13 mm) is rounding, and which few ulps it is
    depends on the machine's libm and vector units; its order of magnitude does not."""
    if not isinstance(spec, str):
        raise ParameterTypeError(f"spec={spec!r} must be a format spec such as '.3g'")
    floor = check_real(floor, "floor", minimum=0.0, exclusive_minimum=True)
    return lambda v: f"< {floor:g}" if abs(float(v)) < floor else format(float(v), spec)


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
        :func:`column_format` of their values.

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
        (:func:`tricept_nb.trajectory.statistics_table`).
    printed : dict
        The paper's table, row → statistic → value (:data:`tricept_nb.paper.TABLE1`).
    units : dict, optional
        Row → unit (``"mm"``); the statistic names carry it, squared for the variance.

    Returns
    -------
    DataFrame
        Columns quantity (named once per group), statistic, printed (a string, as printed),
        ours and ours − printed (missing where the printed cell is not a number).
    """
    from .trajectory import compare_tables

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


def show_figure(fig, path) -> None:
    """Display ``fig`` in the notebook and, below it, a link to download its PNG at ``path``.

    The figure is closed afterwards, so that the inline backend does not show it a second time.
    """
    import matplotlib.pyplot as plt
    from IPython.display import Markdown, display
    from matplotlib.figure import Figure

    if not isinstance(fig, Figure):
        raise ParameterTypeError(f"fig={fig!r:.60} must be a matplotlib Figure")
    if not isinstance(path, (str, Path)):
        raise ParameterTypeError(f"path={path!r} must be a str or Path")
    display(fig)
    plt.close(fig)
    display(Markdown(download_links([path])))


def word_list(items, conjunction: str = "and") -> str:
    """``items`` as prose: ``"a"``, ``"a and b"``, ``"a, b and c"`` (``conjunction`` between
    the last two). A generated sentence calls it so that one, two or many items read alike."""
    items = [str(i) for i in items]
    if not items:
        raise ValueError("word_list needs at least one item")
    if len(items) == 1:
        return items[0]
    return ", ".join(items[:-1]) + f" {conjunction} " + items[-1]
