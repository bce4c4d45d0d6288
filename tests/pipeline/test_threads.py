import sys
import types

import pytest
from threadpoolctl import threadpool_info, threadpool_limits

from tricept_nb.pipeline import threads as _threads
from tricept_nb.pipeline.threads import one_blas_thread


def blas_threads():
    return [lib["num_threads"] for lib in threadpool_info() if lib["user_api"] == "blas"]


def test_one_blas_thread_inside_and_the_counts_restored_after():
    with threadpool_limits(limits=2, user_api="blas"):
        check_one_thread_then_restored()


def check_one_thread_then_restored():
    before = blas_threads()
    assert before  # numpy's OpenBLAS at least
    if set(before) != {2}:
        pytest.skip(f"the BLAS libraries run {before} threads at most here, not 2")
    with one_blas_thread():
        assert blas_threads() == [1] * len(before)
    assert blas_threads() == before
    with one_blas_thread():  # the kept controller, entered again
        assert blas_threads() == [1] * len(before)
    assert blas_threads() == before


def test_the_libraries_are_found_again_after_an_import(monkeypatch):
    with one_blas_thread():
        pass
    kept = _threads._CONTROLLER[1]
    with one_blas_thread():
        pass
    assert _threads._CONTROLLER[1] is kept
    monkeypatch.setitem(sys.modules, "tricept_probe_module", types.ModuleType("tricept_probe_module"))
    with one_blas_thread():
        pass
    assert _threads._CONTROLLER[1] is not kept
