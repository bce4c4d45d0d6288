"""Helpers for the notebooks: parameter checks and a papermill runner that refuses unknown names.

papermill only warns about a ``-p`` name the notebook does not declare; :func:`run_notebook`
turns that into a ``ValueError``, and the ``check_*`` functions give each notebook's
parameters cell a clear error for a bad value. Each check returns the validated value, which
the notebook uses from then on (``seed = check_int("seed", seed, 0)``): ``seed=0.0`` becomes
``0``, not a float that fails deep in numpy later. A failed check raises
:class:`ParameterError`, which :func:`run_notebook` reports as one line.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from pathlib import Path

import numpy as np

__all__ = ["ParameterError", "check_bool", "check_choice", "check_choice_list", "check_int", "check_int_list",
           "check_float", "declared_parameters", "run_notebook", "DEFAULT_TIMEOUT_S"]

#: Seconds a single cell may run under :func:`run_notebook` before the run is stopped.
DEFAULT_TIMEOUT_S = 1800


class ParameterError(ValueError):
    """A notebook parameter with a bad value; the message names the parameter."""


def _is_int(value) -> bool:
    return isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_))


def check_choice(name: str, value, choices: Iterable):
    """Return ``value`` if it is one of ``choices``, else raise ``ValueError`` naming both."""
    choices = tuple(choices)
    try:
        ok = any(type(value) is type(c) and value == c for c in choices)
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise ParameterError(f"parameter {name}={value!r} is not allowed; choose one of {choices}")
    return value


def check_bool(name: str, value) -> bool:
    """Return ``value`` if it is ``True`` or ``False``; ``1``, ``0`` and ``"yes"`` are refused."""
    if not isinstance(value, (bool, np.bool_)):
        raise ParameterError(f"parameter {name}={value!r} must be True or False")
    return bool(value)


def check_int(name: str, value, minimum: int | None = None, maximum: int | None = None) -> int:
    """Return ``value`` as an int if it is an integer within [minimum, maximum].

    A float with an integral value (``3.0``, as papermill may pass it) is returned as ``3``.
    """
    if not _is_int(value):
        if isinstance(value, (float, np.floating)) and math.isfinite(value) and float(value).is_integer():
            value = int(value)
        else:
            raise ParameterError(f"parameter {name}={value!r} must be an integer")
    value = int(value)
    if (minimum is not None and value < minimum) or (maximum is not None and value > maximum):
        raise ParameterError(
            f"parameter {name}={value!r} is outside the allowed range [{minimum}, {maximum}]"
        )
    return value


def check_int_list(name: str, value, minimum: int | None = None) -> list[int]:
    """Return ``value`` as a list of ints if it is a non-empty list or tuple of integers ≥ minimum."""
    if not isinstance(value, (list, tuple)) or not value:
        raise ParameterError(f"parameter {name}={value!r} must be a non-empty list of integers")
    return [check_int(name, v, minimum) for v in value]


def check_choice_list(name: str, value, choices: Iterable) -> list:
    """Return ``value`` as a list if it is a non-empty list or tuple of allowed choices."""
    choices = tuple(choices)
    if not isinstance(value, (list, tuple)) or not value:
        raise ParameterError(f"parameter {name}={value!r} must be a non-empty list drawn from {choices}")
    return [check_choice(name, v, choices) for v in value]


def check_float(name: str, value, minimum: float | None = None, maximum: float | None = None,
                *, exclusive_minimum: bool = False) -> float:
    """Return ``value`` as a float if it is a finite number within the given bounds."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ParameterError(f"parameter {name}={value!r} must be a number")
    value = float(value)
    low_bad = minimum is not None and (value <= minimum if exclusive_minimum else value < minimum)
    if not math.isfinite(value) or low_bad or (maximum is not None and value > maximum):
        bracket = "(" if exclusive_minimum else "["
        raise ParameterError(
            f"parameter {name}={value!r} is outside the allowed range "
            f"{bracket}{minimum}, {maximum}]"
        )
    return value


def declared_parameters(path: str | Path) -> dict:
    """The names and defaults of a notebook's ``parameters`` cell (via papermill)."""
    path = _notebook_path(path, "path")
    import papermill as pm

    return {name: info["default"] for name, info in pm.inspect_notebook(str(path)).items()}


def _notebook_path(path, name: str) -> Path:
    if not isinstance(path, (str, Path)):
        raise TypeError(f"{name}={path!r} must be a str or Path to a .ipynb file")
    path = Path(path)
    if path.suffix != ".ipynb" or not path.is_file():
        raise ValueError(f"{name}={str(path)!r} is not a notebook file (.ipynb)")
    return path


def run_notebook(path: str | Path, output: str | Path, parameters: dict | None = None, *,
                 timeout: float | None = DEFAULT_TIMEOUT_S, **kwargs):
    """Execute a notebook with papermill after checking every parameter name it is given.

    Parameters
    ----------
    timeout : float or None
        Seconds each cell may run (papermill's ``execution_timeout``); ``None`` for no limit.

    Raises
    ------
    ValueError
        If a name in ``parameters`` is not declared in the notebook's parameters cell.
    ParameterError
        If the notebook's check of a parameter fails: the check's one-line message, without the
        papermill traceback.
    papermill.PapermillExecutionError
        If another cell fails.
    """
    path = _notebook_path(path, "path")
    if not isinstance(output, (str, Path)):
        raise TypeError(f"output={output!r} must be a str or Path")
    if parameters is not None and not isinstance(parameters, dict):
        raise TypeError(f"parameters={parameters!r} must be a dict of name: value")
    if timeout is not None and (isinstance(timeout, bool) or not isinstance(timeout, (int, float))
                                or not 0 < timeout < math.inf):
        raise ValueError(f"timeout={timeout!r} must be a positive number of seconds or None")
    import papermill as pm

    parameters = dict(parameters or {})
    known = declared_parameters(path)
    unknown = sorted(set(parameters) - set(known))
    if unknown:
        raise ValueError(
            f"parameters: unknown parameter(s) {unknown} for {path.name}; it declares {sorted(known)}"
        )
    try:
        return pm.execute_notebook(str(path), str(output), parameters=parameters,
                                   cwd=str(path.parent), progress_bar=False,
                                   execution_timeout=timeout, **kwargs)
    except pm.PapermillExecutionError as exc:
        if exc.ename == "ParameterError" or (_is_check_cell(output, exc.cell_index)
                                             and exc.ename in ("ValueError", "TypeError", "ParameterTypeError")):
            raise ParameterError(f"{path.name}: {exc.evalue}") from None
        raise


def _is_check_cell(output, index: int) -> bool:
    # The first code cell after the parameters (and papermill's injected parameters) checks them.
    import nbformat

    try:
        cells = nbformat.read(str(output), as_version=4).cells
    except (OSError, ValueError):
        return False
    tags = [set(c.metadata.get("tags", [])) for c in cells]
    last = max((i for i, t in enumerate(tags) if t & {"parameters", "injected-parameters"}), default=None)
    if last is None:
        return False
    following = [i for i in range(last + 1, len(cells)) if cells[i].cell_type == "code"]
    return bool(following) and following[0] == index
