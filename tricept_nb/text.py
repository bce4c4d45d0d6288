"""Numbers and lists as the book writes them: the paper's numbers as printed, column formats,
fixed decimals, rounding levels, lists in prose.

The bottom layer, beside :mod:`tricept_nb.validation`: a study's generated sentence and a
chapter's table format their numbers with the same functions.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from .validation import ParameterTypeError, check_bool, check_int, check_numbers, check_real

__all__ = ["as_printed", "column_format", "fixed", "rounding_level", "word_list", "MISSING"]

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


def word_list(items, conjunction: str = "and") -> str:
    """``items`` as prose: ``"a"``, ``"a and b"``, ``"a, b and c"`` (``conjunction`` between
    the last two). A generated sentence calls it so that one, two or many items read alike."""
    items = [str(i) for i in items]
    if not items:
        raise ValueError("word_list needs at least one item")
    if len(items) == 1:
        return items[0]
    return ", ".join(items[:-1]) + f" {conjunction} " + items[-1]
