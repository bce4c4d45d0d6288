"""One set of input checks for every public entry point of the package.

Each ``check_*`` returns the validated value (use it, not the input) or raises an error whose
message starts with the parameter's name:

- :class:`ParameterTypeError` (a ``TypeError`` that is also a ``ValueError``, so code that
  caught ``ValueError`` before keeps working) for a value of the wrong kind: a ``str``,
  ``bool``, ``complex`` or ``None`` where a number is expected, a preset name where a
  geometry is;
- ``ValueError`` for a value of the right kind outside its range: NaN or infinity, a negative
  count, an array of the wrong shape, a size above its cap.

Numpy scalars are accepted wherever Python scalars are (``np.int64(3)`` as ``3``). Sizes are
capped (:data:`MAX_SAMPLES`) and checked before anything is allocated, so a mistyped
``n = 10**9`` fails at once instead of after half a minute of swapping.
"""

from __future__ import annotations

import math
import numbers
import sys
from collections.abc import Iterable, Sequence
from pathlib import Path

import numpy as np

__all__ = [
    "MAX_SAMPLES",
    "ParameterTypeError",
    "check_int",
    "check_count",
    "check_real",
    "check_bool",
    "check_choice",
    "check_str",
    "check_random_state",
    "check_seed",
    "check_array",
    "check_numbers",
    "check_finite",
    "check_int_sequence",
    "check_real_sequence",
    "check_choice_sequence",
    "check_dataframe",
    "check_path",
    "check_estimator_params",
]

#: The most rows (poses, samples) any function of the package builds or accepts at once:
#: 10⁷ poses are 240 MB of float64, and a few such arrays fit in memory.
MAX_SAMPLES = 10_000_000


class ParameterTypeError(TypeError, ValueError):
    """A parameter of the wrong kind; catchable as ``TypeError`` or as ``ValueError``."""


def _is_int(value) -> bool:
    return isinstance(value, (numbers.Integral, np.integer)) and not isinstance(value, (bool, np.bool_))


def _is_real(value) -> bool:
    return (isinstance(value, (numbers.Real, np.floating, np.integer))
            and not isinstance(value, (bool, np.bool_)))


def _range_text(minimum, maximum, exclusive_minimum=False, exclusive_maximum=False) -> str:
    lo = "-inf" if minimum is None else f"{minimum}"
    hi = "inf" if maximum is None else f"{maximum}"
    left = "(" if exclusive_minimum or minimum is None else "["
    right = ")" if exclusive_maximum or maximum is None else "]"
    return f"{left}{lo}, {hi}{right}"


def check_int(value, name: str, *, minimum: int | None = None, maximum: int | None = None) -> int:
    """``value`` as a Python ``int`` if it is an integer (Python or numpy, not ``bool``) in
    ``[minimum, maximum]``.

    Raises
    ------
    TypeError
        If ``value`` is not an integer (a float, even ``3.0``, a str, a bool).
    ValueError
        If it lies outside the range.
    """
    if not _is_int(value):
        raise ParameterTypeError(f"{name}={value!r} must be an integer, not {type(value).__name__}")
    value = int(value)
    if (minimum is not None and value < minimum) or (maximum is not None and value > maximum):
        raise ValueError(f"{name}={value!r} is outside the allowed range {_range_text(minimum, maximum)}")
    return value


def check_count(value, name: str, *, minimum: int = 1, maximum: int = MAX_SAMPLES) -> int:
    """A number of samples, neurons, grid points…: an integer in ``[minimum, maximum]``,
    capped by default at :data:`MAX_SAMPLES`."""
    return check_int(value, name, minimum=minimum, maximum=maximum)


def check_real(value, name: str, *, minimum: float | None = None, maximum: float | None = None,
               exclusive_minimum: bool = False, exclusive_maximum: bool = False) -> float:
    """``value`` as a finite Python ``float`` if it is a real number (Python or numpy, not
    ``bool``, ``complex`` or ``str``) within the bounds.

    Raises
    ------
    TypeError
        If ``value`` is not a real number.
    ValueError
        If it is NaN, infinite, or outside the bounds.
    """
    if not _is_real(value):
        raise ParameterTypeError(f"{name}={value!r} must be a real number, not {type(value).__name__}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name}={value!r} must be finite")
    low = minimum is not None and (value <= minimum if exclusive_minimum else value < minimum)
    high = maximum is not None and (value >= maximum if exclusive_maximum else value > maximum)
    if low or high:
        raise ValueError(f"{name}={value!r} is outside the allowed range "
                         f"{_range_text(minimum, maximum, exclusive_minimum, exclusive_maximum)}")
    return value


def check_bool(value, name: str) -> bool:
    """``value`` as a ``bool`` if it is one (Python or numpy); ``1`` and ``"yes"`` are refused."""
    if not isinstance(value, (bool, np.bool_)):
        raise ParameterTypeError(f"{name}={value!r} must be True or False, not {type(value).__name__}")
    return bool(value)


def check_str(value, name: str) -> str:
    """``value`` if it is a ``str``."""
    if not isinstance(value, str):
        raise ParameterTypeError(f"{name}={value!r} must be a str, not {type(value).__name__}")
    return value


def check_choice(value, name: str, choices: Iterable):
    """``value`` if it is one of ``choices`` (and of the same type: ``1`` is not ``True``)."""
    choices = tuple(choices)
    try:
        ok = any(type(value) is type(c) and value == c for c in choices)
    except (TypeError, ValueError):  # an array compared with a str
        ok = False
    if not ok:
        raise ValueError(f"{name}={value!r} is not allowed; choose one of {choices}")
    return value


def check_random_state(value, name: str = "random_state"):
    """``None``, an integer ≥ 0 (Python or numpy) or a ``numpy.random.Generator``."""
    if value is None or isinstance(value, np.random.Generator):
        return value
    if isinstance(value, np.random.RandomState):
        return value
    return check_int(value, name, minimum=0, maximum=2**63 - 1)


def check_seed(value, name: str = "seed") -> int:
    """A seed: an integer ≥ 0 (Python or numpy), as a Python int."""
    return check_int(value, name, minimum=0, maximum=2**63 - 1)


def _pandas():
    return sys.modules.get("pandas")


def _numeric_array(value, name: str) -> np.ndarray:
    pd = _pandas()
    if value is None or isinstance(value, (str, bytes, dict, set)):
        raise ParameterTypeError(f"{name}={value!r} must be an array of real numbers, not {type(value).__name__}")
    if pd is not None and isinstance(value, pd.DataFrame):
        value = value.to_numpy()
    try:
        arr = np.asarray(value)
    except (ValueError, TypeError) as exc:  # ragged nested lists
        raise ValueError(f"{name} is not a rectangular array of numbers: {exc}") from None
    kind = arr.dtype.kind
    if kind == "O":
        bad = [v for v in arr.ravel()[:1] if arr.ndim == 0] + [v for v in arr.ravel() if not _is_real(v)][:1]
        if bad:
            raise ParameterTypeError(f"{name} must hold real numbers, found {bad[0]!r} (float() argument must be "
                                     f"a string or a real number, not {type(bad[0]).__name__!r})")
        arr = arr.astype(float)
    elif kind not in "iuf":
        what = {"b": "booleans", "c": "complex numbers (Complex data not supported)", "U": "strings",
                "S": "bytes"}.get(kind, arr.dtype)
        raise ParameterTypeError(f"{name} must hold real numbers, not {what}")
    return np.asarray(arr, dtype=float)


def check_array(value, name: str, *, ncols: int | None = None, columns: Sequence[str] | None = None,
                aliases: Sequence[Sequence[str]] = (), ndim: int = 2, allow_single: bool = False,
                min_rows: int = 1, max_rows: int = MAX_SAMPLES, finite: bool = True) -> np.ndarray:
    """``value`` as a float array of shape ``(n, ncols)`` (``ndim=2``) or ``(n,)`` (``ndim=1``).

    Parameters
    ----------
    columns : sequence of str, optional
        The column names, for the messages and for DataFrames: a DataFrame is matched by
        column name (``columns`` or one of ``aliases``), in any order, or refused; it is never
        read by position.
    allow_single : bool
        Accept one row of shape ``(ncols,)`` as ``(1, ncols)``.
    finite : bool
        Refuse NaN and infinities, naming the first one.

    Raises
    ------
    TypeError
        If it does not hold real numbers (strings, booleans, complex, None).
    ValueError
        On a wrong shape, too few or too many rows, or a non-finite entry.
    """
    pd = _pandas()
    if pd is not None and isinstance(value, pd.DataFrame) and columns is not None:
        have = [str(c) for c in value.columns]
        for names in (tuple(columns), *map(tuple, aliases)):
            if set(names) <= set(have):
                value = value[list(names)]
                break
        else:
            raise ValueError(f"{name} is a DataFrame with columns {have}; it needs the columns "
                             f"{list(columns)} (matched by name, in any order)")
    arr = _numeric_array(value, name)
    if allow_single and ndim == 2 and arr.ndim == 1:
        arr = arr[np.newaxis, :]
    shape = f"(n_samples, {ncols or 'n_features'})" if ndim == 2 else "(n_samples,)"
    if arr.ndim != ndim or (ndim == 2 and ncols is not None and arr.shape[1] != ncols):
        cols = f" with columns {tuple(columns)}" if columns else ""
        hint = "; Reshape your data (one row per sample)" if ndim == 2 and arr.ndim == 1 else ""
        raise ValueError(f"{name} must have shape {shape}{cols}, got shape {arr.shape}{hint}")
    if not min_rows <= arr.shape[0] <= max_rows:
        raise ValueError(f"{name} has n_samples = {arr.shape[0]} rows; between {min_rows} and {max_rows} "
                         "are allowed")
    if finite:
        bad = ~np.isfinite(arr)
        if bad.any():
            where = tuple(int(i) for i in np.argwhere(bad)[0])
            col = f" ({columns[where[1]]})" if columns and len(where) > 1 else ""
            raise ValueError(f"{name}[{', '.join(map(str, where))}]{col} = {arr[where]} is not finite (NaN or inf)")
    return arr


def check_numbers(value, name: str, *, finite: bool = True, max_size: int = 3 * MAX_SAMPLES) -> np.ndarray:
    """A real number or an array of them, of any shape, as a float array (finite by default)."""
    arr = _numeric_array(value, name)
    if arr.size > max_size:
        raise ValueError(f"{name} has {arr.size} entries; at most {max_size} are allowed")
    if finite and not np.all(np.isfinite(arr)):
        where = tuple(int(i) for i in np.argwhere(~np.isfinite(arr))[0])
        raise ValueError(f"{name}{list(where) if where else ''} = {arr[where]} is not finite (NaN or inf)")
    return arr


def check_finite(result, name: str):
    """``result`` if every number in it is finite, else ``ValueError``: a computation that would
    return NaN or infinity silently reports it instead."""
    arr = np.asarray(result, dtype=float)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}: the result is not finite (NaN or infinity); the input is "
                         "outside the domain of the computation")
    return result


def check_int_sequence(value, name: str, *, minimum: int | None = None, maximum: int | None = None,
                       min_length: int = 1, max_length: int = 10_000) -> tuple[int, ...]:
    """A non-empty list or tuple of integers, as a tuple of Python ints."""
    if isinstance(value, np.ndarray) and value.ndim == 1:
        value = value.tolist()
    if not isinstance(value, (list, tuple, range)):
        raise ParameterTypeError(f"{name}={value!r} must be a list or tuple of integers, not {type(value).__name__}")
    if not min_length <= len(value) <= max_length:
        raise ValueError(f"{name}={value!r} must hold between {min_length} and {max_length} integers")
    return tuple(check_int(v, f"{name}[{i}]", minimum=minimum, maximum=maximum) for i, v in enumerate(value))


def check_real_sequence(value, name: str, *, length: int | None = None, minimum: float | None = None,
                        maximum: float | None = None, exclusive_minimum: bool = False) -> tuple[float, ...]:
    """A list or tuple (or 1-D array) of finite real numbers, as a tuple of floats."""
    if isinstance(value, np.ndarray) and value.ndim == 1:
        value = value.tolist()
    if not isinstance(value, (list, tuple)):
        raise ParameterTypeError(f"{name}={value!r} must be a list or tuple of numbers, not {type(value).__name__}")
    if length is not None and len(value) != length:
        raise ValueError(f"{name}={value!r} must hold {length} numbers")
    return tuple(check_real(v, f"{name}[{i}]", minimum=minimum, maximum=maximum,
                            exclusive_minimum=exclusive_minimum) for i, v in enumerate(value))


def check_choice_sequence(value, name: str, choices: Iterable, *, max_length: int = 10_000) -> tuple:
    """A non-empty list or tuple whose every item is one of ``choices`` (as :func:`check_choice`)."""
    choices = tuple(choices)
    if not isinstance(value, (list, tuple)) or not 1 <= len(value) <= max_length:
        raise ParameterTypeError(f"{name}={value!r} must be a non-empty list drawn from {choices}")
    return tuple(check_choice(v, f"{name}[{i}]", choices) for i, v in enumerate(value))


def check_dataframe(value, name: str, columns: Sequence[str], *, max_rows: int = MAX_SAMPLES):
    """``value`` if it is a pandas DataFrame holding ``columns`` (by name) and 1 to
    ``max_rows`` rows."""
    import pandas as pd

    if not isinstance(value, pd.DataFrame):
        raise ParameterTypeError(f"{name}={type(value).__name__} must be a pandas DataFrame with columns {list(columns)}")
    missing = [c for c in columns if c not in value.columns]
    if missing:
        raise ValueError(f"{name} lacks the column(s) {missing}; it has {list(map(str, value.columns))}")
    if not 1 <= len(value) <= max_rows:
        raise ValueError(f"{name} has {len(value)} rows; between 1 and {max_rows} are allowed")
    return value


def check_estimator_params(estimator, kinds: dict) -> None:
    """Check the kind of each hyperparameter of ``estimator`` named in ``kinds`` (see
    :data:`~tricept_nb.nets.mlp.LM_PARAMS`); parameters the estimator does not have are skipped."""
    params = estimator.get_params(deep=False)
    for name, kind in kinds.items():
        if name not in params:
            continue
        value = params[name]
        if isinstance(kind, tuple):
            check_int(value, name, maximum=kind[1])
        elif kind == "real":
            check_real(value, name)
        elif kind == "bool":
            check_bool(value, name)
        elif kind == "str":
            check_str(value, name)
        elif kind == "random_state":
            check_random_state(value, name)


def check_path(value, name: str = "path") -> Path:
    """``value`` as a :class:`~pathlib.Path` if it is a ``str`` or a ``Path``."""
    if not isinstance(value, (str, Path)):
        raise ParameterTypeError(f"{name}={value!r} must be a str or Path, not {type(value).__name__}")
    return Path(value)
