"""Sweeps that scale out: the studies' independent runs through joblib, on cores or a cluster.

Every sweep of the companion (seeds, geometries, learning curves) is a list of independent
tasks: one module-level function called with one set of keyword arguments, each task carrying
its own seed. :func:`run_sweep` hands them to :class:`joblib.Parallel`, so the same call runs
serially (``n_jobs=1``), on the cores of one machine (``n_jobs=2``, joblib's process-based
``loky`` backend) or on a Dask cluster (joblib's ``dask`` backend, with a
:class:`dask.distributed.Client` connected)::

    from dask.distributed import Client
    client = Client("tcp://scheduler-host:8786")      # or Client(LocalCluster(...))
    results = seed_runs(df, "MLP", range(100), n_jobs=-1, backend="dask")

Results come back in task order and are bit-identical whatever the number of workers or the
backend: no task depends on another's random state, and each runs with its BLAS pinned to one
thread (a multithreaded BLAS sums in a different order, and on the companion's tiny matrices
is slower anyway). Workers must run the same versions of numpy and the package as the client
for the identity to hold across machines.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

import numpy as np
import pandas as pd
from joblib import Parallel, delayed, parallel_config

from ..paper.data import INPUT_COLUMNS, TARGET_COLUMNS
from ..pipeline.threads import one_blas_thread
from ..validation import ParameterTypeError, check_choice, check_dataframe, check_int, check_int_sequence
from .experiments import RunResult, run_seeds

__all__ = ["BACKENDS", "check_n_jobs", "run_sweep", "seed_runs"]

#: joblib backends a sweep may name; ``None`` keeps whatever ``joblib.parallel_config`` set.
BACKENDS = ("loky", "threading", "sequential", "dask")

#: The most tasks one sweep accepts: far above any study here, low enough to catch a runaway
#: product of grids before it is scheduled.
MAX_TASKS = 1_000_000


def check_n_jobs(n_jobs, name: str = "n_jobs") -> int:
    """``n_jobs`` as joblib reads it: a positive count of workers, or −1 for all cores
    (−2 for all but one, …); ``None`` means 1. Zero is refused."""
    if n_jobs is None:
        return 1
    n_jobs = check_int(n_jobs, name, minimum=-1024, maximum=1024)
    if n_jobs == 0:
        raise ValueError(f"{name}=0 runs nothing: give a count of workers ≥ 1, or -1 for all cores")
    return n_jobs


def _check_tasks(tasks) -> list[dict]:
    if isinstance(tasks, (str, bytes, Mapping)) or not isinstance(tasks, (Sequence, np.ndarray)):
        raise ParameterTypeError(
            f"tasks must be a sequence of dicts of keyword arguments, got {type(tasks).__name__}")
    if len(tasks) > MAX_TASKS:
        raise ValueError(f"tasks has {len(tasks)} entries, more than the cap {MAX_TASKS}")
    out = []
    for i, task in enumerate(tasks):
        if not isinstance(task, Mapping) or not all(isinstance(k, str) for k in task):
            raise ParameterTypeError(f"tasks[{i}] must be a dict of keyword arguments, got {task!r:.80}")
        out.append(dict(task))
    return out


def _call(func: Callable, kwargs: dict):
    # One BLAS thread in every worker and in the serial path alike: the same summation order.
    with one_blas_thread():
        return func(**kwargs)


def run_sweep(func: Callable, tasks, *, n_jobs: int | None = 1, backend: str | None = None) -> list:
    """``[func(**task) for task in tasks]``, run by joblib on ``n_jobs`` workers.

    Parameters
    ----------
    func : callable
        A module-level function (workers import it by name; a lambda runs under ``loky`` but
        not reliably on a cluster).
    tasks : sequence of dict, length n_tasks
        Keyword arguments of each call; each must carry its own seed.
    n_jobs : int or None, default 1
        Workers: 1 runs in this process, −1 uses every core (or every worker of a cluster).
    backend : {"loky", "threading", "sequential", "dask"} or None
        joblib backend; ``"dask"`` needs a connected :class:`dask.distributed.Client`. ``None``
        uses joblib's default or the one set by ``joblib.parallel_config``.

    Returns
    -------
    list, length n_tasks
        The results in task order, identical to the serial run.

    Raises
    ------
    ValueError
        If ``n_jobs`` is 0, ``backend`` is unknown, or ``backend="dask"`` finds no client.
    TypeError
        If ``func`` is not callable or a task is not a dict of keyword arguments.
    """
    if not callable(func):
        raise ParameterTypeError(f"func must be callable, got {type(func).__name__}")
    tasks = _check_tasks(tasks)
    n_jobs = check_n_jobs(n_jobs)
    if backend is not None:
        backend = check_choice(backend, "backend", BACKENDS)
    if backend == "dask":
        _require_dask_client()
    calls = (delayed(_call)(func, task) for task in tasks)
    if backend is None:
        return list(Parallel(n_jobs=n_jobs)(calls))
    with parallel_config(backend=backend):  # registers the external "dask" backend on use
        return list(Parallel(n_jobs=n_jobs)(calls))


def _require_dask_client() -> None:
    try:
        from distributed import get_client
    except ImportError as err:  # pragma: no cover - distributed is a pinned dependency
        raise ValueError("backend='dask' needs the distributed package installed") from err
    try:
        get_client()
    except ValueError as err:
        raise ValueError(
            "backend='dask' needs a connected dask.distributed.Client: create one first, e.g. "
            "Client(LocalCluster()) or Client('tcp://scheduler-host:8786')") from err


def seed_runs(df: pd.DataFrame, network: str, seeds, *, n_jobs: int | None = 1,
              backend: str | None = None, **kwargs) -> list[RunResult]:
    """:func:`~tricept_nb.studies.experiments.run_seeds` with the seeds spread over ``n_jobs`` workers.

    Parameters
    ----------
    df : DataFrame, shape (n_samples, 6)
        A data set of :func:`~tricept_nb.paper.data.make_dataset`.
    network : {"MLP", "RBF"}
    seeds : sequence of int
    n_jobs, backend
        As :func:`run_sweep`.
    **kwargs
        Passed to ``run_seeds`` (``epochs``, ``hidden``, ``spread``, ``neurons`` …).

    Returns
    -------
    list of RunResult
        In ``run_seeds``' order (every seed on normalized data, then on real data), each
        identical to the serial run's.
    """
    df = check_dataframe(df, "df", (*INPUT_COLUMNS, *TARGET_COLUMNS))
    network = check_choice(network, "network", ("MLP", "RBF"))
    seeds = check_int_sequence(seeds, "seeds", minimum=0)
    tasks = [dict(df=df, network=network, seeds=[s], **kwargs) for s in seeds]
    parts = run_sweep(run_seeds, tasks, n_jobs=n_jobs, backend=backend)
    return [p[0] for p in parts] + [p[1] for p in parts]
