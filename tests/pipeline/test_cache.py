import importlib
import multiprocessing
import pickle
import sys
import textwrap
import time
import warnings

import numpy as np
import pytest

from tricept_nb.pipeline import cache
from tricept_nb.pipeline.cache import CacheWarning, cache_key, cached, code_fingerprint, prune

calls = []


def slow_square(x, *, offset=0):
    calls.append(x)
    return x * x + offset


def counted(path, x):
    # Appends a line per computation, so several processes can count them.
    with open(path, "a") as fh:
        fh.write("computed\n")
    time.sleep(0.3)
    return np.arange(10_000.0) * x


@pytest.fixture
def build(tmp_path, monkeypatch):
    monkeypatch.setenv("TRICEPT_BUILD", str(tmp_path))
    calls.clear()
    return tmp_path


def test_cached_computes_once_per_arguments(build):
    assert cached(slow_square, 3) == 9
    assert cached(slow_square, 3) == 9
    assert cached(slow_square, 3, offset=1) == 10
    assert calls == [3, 3]
    assert len(list((build / "cache").glob("*.pkl"))) == 2
    assert len(code_fingerprint()) == 64


def test_key_is_by_content_not_repr(build):
    import pandas as pd

    a = pd.DataFrame({"x": np.arange(1000.0)})
    b = a.copy()
    b.loc[500, "x"] = -1.0  # same repr (truncated), other content
    assert repr(a) == repr(b)
    assert cached(np.sum, a["x"].to_numpy()) != cached(np.sum, b["x"].to_numpy())
    cached(slow_square, 4)
    cached(slow_square, 4)
    assert calls == [4]


def test_lambdas_nested_and_main_functions_are_refused(build):
    with pytest.raises(ValueError, match="lambda or nested"):
        cached(lambda: 1)
    with pytest.raises(ValueError, match="lambda or nested"):
        cached(lambda: 2)

    def inner():
        return 1

    with pytest.raises(ValueError, match="lambda or nested"):
        cached(inner)
    script = {}
    exec("def f():\n    return 1\n", {"__name__": "__main__"}, script)
    with pytest.raises(ValueError, match="__main__"):
        cached(script["f"])
    with pytest.raises(TypeError, match="not callable"):
        cached(3)


def test_a_function_that_its_name_no_longer_refers_to_is_refused(build, monkeypatch):
    old = slow_square
    monkeypatch.setattr(sys.modules[__name__], "slow_square", lambda x: x)
    with pytest.raises(ValueError, match="not the object that name refers to"):
        cached(old, 2)


@pytest.fixture
def live_module(tmp_path, monkeypatch):
    folder = tmp_path / "src"
    folder.mkdir()
    monkeypatch.syspath_prepend(str(folder))
    path = folder / "cache_probe_mod.py"

    def write(body):
        path.write_text(textwrap.dedent(body))
        importlib.invalidate_caches()

    write("def f(x):\n    return x + 1\n")
    mod = importlib.import_module("cache_probe_mod")
    yield mod, write
    sys.modules.pop("cache_probe_mod", None)


def test_source_edited_and_reloaded_is_seen(build, live_module):
    mod, write = live_module
    assert cached(mod.f, 1) == 2
    write("def f(x):\n    return x + 100  # edited\n")
    importlib.reload(mod)
    assert cached(mod.f, 1) == 101


def test_source_changed_after_import_is_not_stored_under_the_new_key(build, live_module, caplog):
    mod, write = live_module
    write("def f(x):\n    return x + 100  # edited, not reloaded\n")
    with caplog.at_level("INFO", logger="tricept_nb.pipeline.cache"):
        assert cached(mod.f, 1) == 2  # the loaded (old) code runs
    assert "changed on disk since they were imported" in caplog.text
    assert not list((build / "cache").glob("*.pkl"))
    importlib.reload(mod)  # what a later process sees
    assert cached(mod.f, 1) == 101


def test_key_covers_library_versions(build, monkeypatch):
    key = cache_key(slow_square, 1)
    versions = cache.library_versions()
    assert set(versions) >= {"numpy", "scipy", "scikit-learn", "sympy", "pandas", "python"}
    monkeypatch.setattr(cache, "library_versions", lambda: {**versions, "numpy": "0.0"})
    assert cache_key(slow_square, 1) != key


def test_corrupt_or_truncated_entry_is_discarded_and_recomputed(build):
    assert cached(slow_square, 5) == 25
    (path,) = (build / "cache").glob("*.pkl")
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])  # a write killed midway
    with pytest.warns(CacheWarning, match="discarding cache entry"):
        assert cached(slow_square, 5) == 25
    path.write_bytes(b"\x00" * len(data))  # a zero-filled file
    with pytest.warns(CacheWarning, match="discarding cache entry"):
        assert cached(slow_square, 5) == 25
    # an old-format entry (plain pickle, no checksum)
    path.write_bytes(pickle.dumps(0))
    with pytest.warns(CacheWarning):
        assert cached(slow_square, 5) == 25
    assert calls == [5, 5, 5, 5]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert cached(slow_square, 5) == 25
    assert calls == [5, 5, 5, 5]


def _worker(build, log, x, out):
    import os

    os.environ["TRICEPT_BUILD"] = build
    sys.path.insert(0, str(__import__("pathlib").Path(__file__).parent))
    import test_cache as me

    value = cached(me.counted, log, x)
    out.put(float(value.sum()))


def test_concurrent_processes_compute_a_key_once(build):
    ctx = multiprocessing.get_context("spawn")
    log = build / "log.txt"
    out = ctx.Queue()
    procs = [ctx.Process(target=_worker, args=(str(build), str(log), 2.0, out)) for _ in range(3)]
    for p in procs:
        p.start()
    for p in procs:
        p.join(60)
    assert [p.exitcode for p in procs] == [0, 0, 0]
    expected = float(np.arange(10_000.0).sum() * 2)
    assert sorted(out.get(timeout=5) for _ in procs) == [expected] * 3
    assert log.read_text().count("computed") == 1
    assert not list((build / "cache").glob("*.tmp"))


def test_prune_removes_least_recently_used(build):
    for x in range(4):
        cached(slow_square, x)
    entries = sorted((build / "cache").glob("*.pkl"), key=lambda p: p.stat().st_mtime)
    size = entries[0].stat().st_size
    import os

    for age, p in enumerate(entries):
        os.utime(p, (1000 + age, 1000 + age))
    stale_tmp = build / "cache" / ".x.tmp"
    stale_tmp.write_bytes(b"half")
    os.utime(stale_tmp, (0, 0))
    assert prune(max_bytes=2 * size) == 3
    left = sorted(p.name for p in (build / "cache").glob("*.pkl"))
    assert left == sorted(p.name for p in entries[2:])


def test_source_changed_while_running_is_not_stored(build, live_module):
    mod, write = live_module
    write("import pathlib\n\ndef f(x):\n    p = pathlib.Path(__file__)\n"
          "    p.write_text(p.read_text() + '# edited while running\\n')\n    return x\n")
    importlib.reload(mod)
    assert cached(mod.f, 1) == 1
    assert not list((build / "cache").glob("*.pkl"))


def test_key_covers_the_numeric_environment(build, monkeypatch):
    # A result computed under another BLAS kernel or CPU dispatch is not the one this machine
    # computes: it is not reused (the knobs that emulate another machine get their own entries).
    monkeypatch.delenv("OPENBLAS_CORETYPE", raising=False)
    base = cache_key(slow_square, 3)
    monkeypatch.setenv("OPENBLAS_CORETYPE", "Prescott")
    assert cache_key(slow_square, 3) != base
    monkeypatch.delenv("OPENBLAS_CORETYPE")
    assert cache_key(slow_square, 3) == base
    monkeypatch.setattr(cache, "_cpu_model", lambda: "another CPU")
    assert cache_key(slow_square, 3) != base
