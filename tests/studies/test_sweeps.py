"""Sweeps through joblib: identical results whatever the workers, on cores or on a Dask cluster."""

import numpy as np
import pandas as pd
import pytest

from tricept_nb import TriceptGeometry
from tricept_nb.paper.data import make_dataset
from tricept_nb.paper.workspace import random_workspace_poses
from tricept_nb.studies.experiments import run_seeds
from tricept_nb.studies.sensitivity import geometry_sweep, geometry_task
from tricept_nb.studies.sweeps import check_n_jobs, run_sweep, seed_runs

SMALL = {"epochs": 15}  # a short LM run: the identity, not the accuracy, is under test


@pytest.fixture(scope="module")
def df():
    return make_dataset(TriceptGeometry.machine_size(), n_samples=400)


def _same_runs(a, b):
    assert len(a) == len(b)
    for x, y in zip(a, b, strict=True):
        assert (x.network, x.data, x.seed) == (y.network, y.data, y.seed)
        assert x.train_mse == y.train_mse and x.test_mse == y.test_mse
        np.testing.assert_array_equal(x.test_errors, y.test_errors)
        np.testing.assert_array_equal(x.model.loss_curve_, y.model.loss_curve_)


def test_seed_runs_bit_identical_serial_and_two_processes(df):
    reference = run_seeds(df, "MLP", [0, 1], **SMALL)
    _same_runs(seed_runs(df, "MLP", [0, 1], n_jobs=1, **SMALL), reference)
    _same_runs(seed_runs(df, "MLP", [0, 1], n_jobs=2, backend="loky", **SMALL), reference)


def test_geometry_sweep_on_two_workers_matches_the_serial_run_value_for_value(monkeypatch):
    # 400 poses per geometry rather than the paper's 4818: the identity, not the accuracy, is
    # under test (the threads share this process, so they see the smaller data set too).
    from tricept_nb.studies import sensitivity

    monkeypatch.setattr(sensitivity, "make_dataset", lambda g: make_dataset(g, n_samples=400))
    args = (2, (0,), 100)
    parallel = geometry_sweep(*args, n_jobs=2, backend="threading")
    pd.testing.assert_frame_equal(parallel, geometry_sweep(*args), check_exact=True)
    # The frame is chapter 7's: one row per geometry, its MSEs and box errors filled in.
    assert len(parallel) == 2 and parallel.notna().all().all()


def test_sweep_on_a_dask_local_cluster_equals_the_serial_run(df):
    distributed = pytest.importorskip("distributed")
    reference = run_seeds(df, "RBF", [0, 1], neurons=10)
    # One worker process (and its nanny): the tasks and their results still cross a process
    # boundary, pickled, as on a cluster; a second worker would add only its start-up (3 s of a core).
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, distributed.Client(cluster):
        on_cluster = seed_runs(df, "RBF", [0, 1], n_jobs=-1, backend="dask", neurons=10)
    _same_runs(on_cluster, reference)


def test_run_sweep_keeps_task_order():
    tasks = [{"n": n, "seed": s} for s in (5, 0, 3) for n in (1, 4)]
    parallel = run_sweep(random_workspace_poses, tasks, n_jobs=2, backend="threading")
    for task, out in zip(tasks, parallel, strict=True):
        np.testing.assert_array_equal(out, random_workspace_poses(**task))


def test_dask_without_a_client_says_so(df):
    with pytest.raises(ValueError, match="backend='dask' needs a connected"):
        seed_runs(df, "MLP", [0], backend="dask", **SMALL)


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"n_jobs": 0}, "n_jobs=0"), ({"n_jobs": 1.5}, "n_jobs"), ({"n_jobs": "2"}, "n_jobs"),
    ({"backend": "spark"}, "backend='spark'"), ({"tasks": {"a": 1}}, "tasks"),
    ({"tasks": [1, 2]}, r"tasks\[0\]"), ({"tasks": "abc"}, "tasks"), ({"func": 3}, "func"),
])
def test_run_sweep_refuses_bad_input(kwargs, match):
    args = {"func": geometry_task, "tasks": [], "n_jobs": 1, "backend": None, **kwargs}
    with pytest.raises((ValueError, TypeError), match=match):
        run_sweep(args.pop("func"), args.pop("tasks"), **args)


def test_check_n_jobs():
    assert check_n_jobs(None) == 1 and check_n_jobs(-1) == -1 and check_n_jobs(np.int64(3)) == 3
    with pytest.raises(TypeError, match="n_jobs"):
        check_n_jobs(True)


def test_sweep_functions_check_their_arguments(df):
    with pytest.raises(ValueError, match="network='CNN'"):
        seed_runs(df, "CNN", [0])
    with pytest.raises(ValueError, match="seeds"):
        seed_runs(df, "MLP", [-1])
    with pytest.raises(ValueError, match="n_points=1"):
        geometry_sweep(1)
    with pytest.raises(ValueError, match="normalized=False"):
        geometry_task(TriceptGeometry.paper_fit(), "MLP", False, 0, box=np.zeros((2, 3)))
