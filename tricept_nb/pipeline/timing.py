"""Wall-clock timing: the best of a few runs, as every speed measurement of the package takes it."""

from __future__ import annotations

import time

import numpy as np

from ..validation import ParameterTypeError, check_count

__all__ = ["best_time", "MAX_REPEAT"]

#: The most repeats a timing takes.
MAX_REPEAT = 1000


def best_time(func, repeat: int = 3) -> tuple[float, object]:
    """Best wall time of ``func()`` over ``repeat`` runs [s], and its last result."""
    if not callable(func):
        raise ParameterTypeError(f"func={func!r} must be callable")
    repeat = check_count(repeat, "repeat", maximum=MAX_REPEAT)
    best, out = np.inf, None
    for _ in range(repeat):
        start = time.perf_counter()
        out = func()
        best = min(best, time.perf_counter() - start)
    return best, out
