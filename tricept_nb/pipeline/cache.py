"""A small on-disk cache for slow, deterministic computations, keyed by code and arguments.

The key is the SHA-256 of the function's module and qualified name, the pickled arguments,
the versions of Python and of the libraries that compute (numpy, scipy, scikit-learn, sympy,
pandas), what decides their rounding on this machine (the CPU and the variables that emulate
another, :func:`numeric_environment`), and the source of every module of the package and of the
function's own module, read at call time. Entries live in ``build/cache`` (``make clean`` removes them).

What the cache guarantees:

- **Never stale.** The source is re-read at every call (its ``mtime`` and size first, the hash
  only when they change), so an edit followed by a reload gives a new key. When the code a
  process has loaded no longer matches the source on disk (a module edited after import and
  not reloaded), or when the source changes while the function runs, the result is computed but
  not stored (logged at INFO on ``tricept_nb.pipeline.cache``): storing it would file the old code's
  result under the new code's key. Only functions defined at the top level of an
  importable module can be cached: lambdas, nested functions and functions of ``__main__``
  (a script, a notebook) are refused, since their name does not identify their code.
- **Never broken.** An entry is written to a temporary file of its own and renamed into place,
  and carries a checksum: a reader sees a complete entry or none. An entry that does not load
  (truncated, corrupt, from an incompatible pickle) is discarded with a warning and recomputed.
- **One computation per key.** Writers of one key take a file lock (``fcntl``), so two
  processes asking for the same result (``make -j2``) compute it once.
- **Bounded.** After each write the least recently used entries beyond ``max_bytes``
  (``$TRICEPT_CACHE_MAX_BYTES``, default 2 GiB) are removed, and leftover temporary files of
  killed writers are swept.
"""

from __future__ import annotations

import hashlib
import importlib.machinery
import importlib.metadata
import inspect
import logging
import os
import pickle
import platform
import sys
import tempfile
import time
import types
import warnings
from pathlib import Path

import numpy as np

from .paths import PACKAGE_DIR, build_dir, locked

__all__ = ["cached", "code_fingerprint", "cache_key", "library_versions", "numeric_environment", "prune",
           "CacheWarning"]

#: Libraries whose results the cached functions depend on; their versions enter the key.
LIBRARIES = ("numpy", "scipy", "scikit-learn", "sympy", "pandas")

_log = logging.getLogger(__name__)
_MAGIC = b"TRICEPT-CACHE-1\n"
_DEFAULT_MAX_BYTES = 2 * 1024**3
_STALE_TMP_S = 3600.0
_STALE_LOCK_S = 7 * 86400.0

# path -> ((mtime_ns, size), sha256 of the bytes, compiled code or None)
_SOURCES: dict[Path, tuple[tuple[int, int], str, types.CodeType | None]] = {}


class CacheWarning(UserWarning):
    """A cache entry could not be read and was discarded (it is recomputed)."""


def _source(path: Path) -> tuple[str, types.CodeType | None]:
    # Hash (and compiled code) of a source file, recomputed only when mtime or size changes.
    st = path.stat()
    stamp = (st.st_mtime_ns, st.st_size)
    known = _SOURCES.get(path)
    if known is not None and known[0] == stamp:
        return known[1], known[2]
    data = path.read_bytes()
    try:
        code = compile(data, str(path), "exec", dont_inherit=True)
    except SyntaxError:
        code = None
    entry = (stamp, hashlib.sha256(data).hexdigest(), code)
    _SOURCES[path] = entry
    return entry[1], entry[2]


def code_fingerprint() -> str:
    """SHA-256 over the source of every module in ``tricept_nb``, as it is on disk now."""
    digest = hashlib.sha256()
    for path in sorted(PACKAGE_DIR.rglob("*.py")):
        digest.update(path.relative_to(PACKAGE_DIR).as_posix().encode())
        digest.update(_source(path)[0].encode())
    return digest.hexdigest()


def library_versions() -> dict[str, str]:
    """Versions of Python and of :data:`LIBRARIES` (``"absent"`` when one is not installed)."""
    out = {"python": platform.python_version()}
    for name in LIBRARIES:
        try:
            out[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            out[name] = "absent"
    return out


#: Environment variables that change how the same code rounds (they emulate another CPU on
#: this one); their values enter the key beside the CPU's own description.
NUMERIC_ENVIRONMENT = ("NPY_DISABLE_CPU_FEATURES", "NPY_ENABLE_CPU_FEATURES", "OPENBLAS_CORETYPE",
                       "GLIBC_TUNABLES", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def numeric_environment() -> dict[str, str]:
    """What decides the rounding of the same code on this machine: the CPU (its model and the
    features numpy dispatches to) and the variables of ``NUMERIC_ENVIRONMENT``.

    Results computed under one of these are not reused under another: a cached newrb fit from an
    AVX-512 machine is not the fit an AVX2 machine computes.
    """
    try:
        from numpy._core._multiarray_umath import __cpu_features__ as features
    except ImportError:  # numpy < 2
        from numpy.core._multiarray_umath import __cpu_features__ as features
    out = {name: os.environ.get(name, "") for name in NUMERIC_ENVIRONMENT}
    out["machine"] = platform.machine()
    out["cpu"] = _cpu_model()
    out["numpy features"] = ",".join(sorted(k for k, on in features.items() if on))
    return out


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text(encoding="utf-8", errors="replace").splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


def _check_cacheable(func) -> None:
    if not callable(func):
        raise TypeError(f"func={func!r} is not callable")
    qualname = getattr(func, "__qualname__", None)
    module = getattr(func, "__module__", None)
    if not isinstance(qualname, str) or not isinstance(module, str):
        raise TypeError(f"func={func!r} has no module and qualified name to key the cache by")
    if "<lambda>" in qualname or "<locals>" in qualname:
        raise ValueError(
            f"func={module}.{qualname} cannot be cached: a lambda or nested function is not "
            "identified by its name; define it at the top level of a module"
        )
    if module == "__main__" or module not in sys.modules:
        raise ValueError(
            f"func={module}.{qualname} cannot be cached: functions of a script or notebook "
            "(__main__) can be redefined under the same name; move it into a module"
        )
    obj = sys.modules[module]
    for part in qualname.split("."):
        obj = getattr(obj, part, None)
    if obj is not func and getattr(obj, "__func__", None) is not getattr(func, "__func__", func):
        raise ValueError(
            f"func={module}.{qualname} cannot be cached: it is not the object that name refers "
            "to in its module (redefined or not importable)"
        )


def _module_file(name: str) -> Path | None:
    module = sys.modules.get(name)
    file = getattr(module, "__file__", None)
    if not file or not file.endswith(".py"):
        return None
    return Path(file).resolve()


def _codes(code: types.CodeType, out: dict) -> None:
    out.setdefault(code.co_qualname, []).append(code)
    for const in code.co_consts:
        if isinstance(const, types.CodeType):
            _codes(const, out)


def _loaded_codes(module: types.ModuleType, path: Path):
    # The code objects of the functions a module holds now (after any reload), from its file.
    seen: set[int] = set()
    files = {str(path), getattr(module, "__file__", None)}
    stack = list(vars(module).values())
    while stack:
        obj = stack.pop()
        if id(obj) in seen:
            continue
        seen.add(id(obj))
        if callable(obj) and not isinstance(obj, type):
            try:
                obj = inspect.unwrap(obj)
            except (ValueError, TypeError):
                pass
        if isinstance(obj, (classmethod, staticmethod)):
            obj = obj.__func__
        if isinstance(obj, property):
            stack.extend(f for f in (obj.fget, obj.fset, obj.fdel) if f is not None)
        elif isinstance(obj, types.FunctionType):
            if obj.__code__.co_filename in files:
                yield obj.__code__
        elif isinstance(obj, type) and obj.__module__ == module.__name__:
            stack.extend(vars(obj).values())


def _out_of_date(names) -> list[str]:
    # Loaded modules whose functions differ from the source now on disk.
    stale = []
    for name in names:
        path = _module_file(name)
        loader = getattr(getattr(sys.modules[name], "__spec__", None), "loader", None)
        # A module another loader compiled (pytest rewrites asserts) cannot be compared.
        if path is None or not path.exists() or type(loader) is not importlib.machinery.SourceFileLoader:
            continue
        _, compiled = _source(path)
        if compiled is None:
            stale.append(name)
            continue
        on_disk: dict = {}
        _codes(compiled, on_disk)
        for code in _loaded_codes(sys.modules[name], path):
            if not any(code == other for other in on_disk.get(code.co_qualname, ())):
                stale.append(name)
                break
    return stale


def _watched_modules(func) -> list[str]:
    names = sorted(n for n in sys.modules if n == "tricept_nb" or n.startswith("tricept_nb."))
    if func.__module__ not in names and _module_file(func.__module__) is not None:
        names.append(func.__module__)
    return names


def _code_state(func) -> str:
    # The package's source and that of the function's own module (if outside the package).
    own = _module_file(func.__module__)
    extra = _source(own)[0] if own is not None and not own.is_relative_to(PACKAGE_DIR) and own.exists() else ""
    return f"{code_fingerprint()}:{extra}"


def cache_key(func, /, *args, **kwargs) -> str:
    """The cache key of ``func(*args, **kwargs)`` (hex SHA-256); see the module docstring."""
    _check_cacheable(func)
    digest = hashlib.sha256()
    digest.update(f"{func.__module__}.{func.__qualname__}\n{_code_state(func)}\n".encode())
    digest.update(repr(sorted(library_versions().items())).encode())
    digest.update(repr(sorted(numeric_environment().items())).encode())
    # Arguments by content (pickle), not by repr: a DataFrame's repr is truncated and an
    # object's repr may hold its address.
    try:
        digest.update(pickle.dumps((args, sorted(kwargs.items())), protocol=4))
    except (pickle.PicklingError, TypeError, AttributeError) as exc:
        raise TypeError(f"the arguments of {func.__qualname__} cannot be cached: {exc}") from exc
    return digest.hexdigest()


def _folder() -> Path:
    folder = build_dir() / "cache"
    folder.mkdir(parents=True, exist_ok=True)
    return folder


_MISSING = object()


def _load(path: Path):
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        return _MISSING
    head = len(_MAGIC) + 32
    try:
        if data[: len(_MAGIC)] != _MAGIC or hashlib.sha256(data[head:]).digest() != data[len(_MAGIC):head]:
            raise ValueError("checksum mismatch (truncated or corrupt)")
        value = pickle.loads(data[head:])
    except Exception as exc:  # any failure to load means: not a usable entry
        warnings.warn(f"discarding cache entry {path.name}: {exc}; recomputing", CacheWarning,
                      stacklevel=3)
        path.unlink(missing_ok=True)
        return _MISSING
    try:
        os.utime(path)  # least recently used is pruned first
    except OSError:
        pass
    return value


def _store(path: Path, value) -> None:
    payload = pickle.dumps(value, protocol=4)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(_MAGIC + hashlib.sha256(payload).digest() + payload)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def prune(max_bytes: int | None = None) -> int:
    """Remove the least recently used entries beyond ``max_bytes`` and old temporary files.

    Returns the number of files removed.
    """
    if max_bytes is None:
        env = os.environ.get("TRICEPT_CACHE_MAX_BYTES", str(_DEFAULT_MAX_BYTES))
        if not env.isdigit():
            raise ValueError(f"TRICEPT_CACHE_MAX_BYTES={env!r} must be a number of bytes")
        max_bytes = int(env)
    elif isinstance(max_bytes, bool) or not isinstance(max_bytes, (int, np.integer)) or max_bytes < 0:
        raise TypeError(f"max_bytes={max_bytes!r} must be an integer >= 0 (bytes) or None")
    folder = _folder()
    removed, now, entries = 0, time.time(), []
    for p in folder.iterdir():
        try:
            st = p.stat()
        except FileNotFoundError:
            continue
        if p.suffix == ".tmp" and now - st.st_mtime > _STALE_TMP_S:
            p.unlink(missing_ok=True)
            removed += 1
        elif p.suffix == ".pkl":
            entries.append((st.st_mtime, st.st_size, p))
        elif p.suffix == ".lock" and now - st.st_mtime > _STALE_LOCK_S and not p.with_suffix(".pkl").exists():
            p.unlink(missing_ok=True)  # a lock file is empty; only old ones of gone entries go
            removed += 1
    total = sum(size for _, size, _ in entries)
    for _, size, p in sorted(entries):
        if total <= max_bytes:
            break
        p.unlink(missing_ok=True)
        total -= size
        removed += 1
    return removed


def cached(func, /, *args, **kwargs):
    """``func(*args, **kwargs)``, from ``build/cache`` when the same call ran before.

    Raises
    ------
    ValueError
        If ``func`` is a lambda, a nested function or a function of ``__main__``.
    TypeError
        If ``func`` is not callable or its arguments cannot be pickled.
    """
    key = cache_key(func, *args, **kwargs)
    folder = _folder()
    path = folder / f"{func.__qualname__}-{key[:24]}.pkl"
    value = _load(path)
    if value is not _MISSING:
        return value
    with locked(path.with_suffix(".lock")):
        value = _load(path)  # another process may have computed it while we waited
        if value is not _MISSING:
            return value
        state = _code_state(func)
        stale = _out_of_date(_watched_modules(func))
        value = func(*args, **kwargs)
        # Not storing is always safe; it is logged, not warned, so that editing the package
        # while a notebook runs does not add output to the notebook.
        if stale:
            _log.info("not caching %s: module(s) %s changed on disk since they were imported; restart "
                      "the kernel (or reload them) to cache again", func.__qualname__, stale)
            return value
        if _code_state(func) != state or _out_of_date(_watched_modules(func)):
            _log.info("not caching %s: the source changed while it ran", func.__qualname__)
            return value
        _store(path, value)
    prune()
    return value
