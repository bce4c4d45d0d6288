"""Where each figure in ``build/figures`` came from: notebook, parameters and commit.

A notebook calls :func:`set_context` once its parameters are validated;
:func:`tricept_nb.display.figures.save_figure` then records every figure it writes in
``build/figures/manifest.json``.

What the manifest guarantees:

- **Only runs that finish write it.** Inside a notebook kernel (papermill, nbval, Jupyter), a
  figure is written to a staging folder and its entry kept in memory; both are moved into place
  when the kernel exits, and only if no cell raised since :func:`set_context`. A run that fails
  leaves the figures and the manifest of the last good run untouched. Outside a kernel (a
  script, a test) each figure is recorded at once; :func:`finish` commits explicitly.
- **Safe under concurrent writers.** Every update is a read-modify-write under a file lock
  (``fcntl``), written to a temporary file of its own and renamed into place: two chapters run
  at once (``make -j2``) keep every entry of both.
- **Strict JSON.** Parameters must be JSON values; NaN and infinities are refused (they are
  not JSON). A manifest that does not parse is set aside as ``manifest.json.corrupt`` with a
  warning and rebuilt, instead of failing every later ``save_figure``.
"""

from __future__ import annotations

import atexit
import hashlib
import json
import os
import shutil
import subprocess
import tempfile
import time
import warnings
from pathlib import Path

from ..validation import check_path
from .paths import ROOT, figures_dir, locked

__all__ = ["set_context", "current_context", "record", "read_manifest", "commit", "staged_path",
           "finish", "discard"]

_CONTEXT: dict = {"notebook": None, "parameters": {}}
# The run in a kernel: figures staged but not yet committed, and whether a cell failed.
_RUN: dict = {"pending": {}, "failed": False, "hooked": False, "staging": None}


def _kernel():
    # The IPython kernel this code runs in, or None (a plain interpreter, pytest).
    try:
        from IPython import get_ipython
    except ImportError:
        return None
    shell = get_ipython()
    return shell if shell is not None and getattr(shell, "kernel", None) is not None else None


def _after_cell(result) -> None:
    if not result.success:
        _RUN["failed"] = True


def _hook(shell) -> None:
    if not _RUN["hooked"]:
        shell.events.register("post_run_cell", _after_cell)
        atexit.register(finish)
        _RUN["hooked"] = True


def _json_parameters(parameters) -> dict:
    if not isinstance(parameters, dict):
        raise TypeError(f"parameters={parameters!r} must be a dict of JSON values")
    for key, value in parameters.items():
        if not isinstance(key, str):
            raise TypeError(f"parameters: the name {key!r} must be a str")
        try:
            json.dumps(value, allow_nan=False)
        except ValueError as exc:
            raise ValueError(f"parameters[{key!r}]={value!r} is not finite: the manifest is strict "
                             "JSON, which has no NaN or infinity") from exc
        except TypeError as exc:
            raise TypeError(f"parameters[{key!r}]={value!r} is not a JSON value: {exc}") from exc
    return json.loads(json.dumps(parameters, allow_nan=False))


def set_context(notebook: str, parameters: dict) -> None:
    """Declare the notebook (e.g. ``"03_mlp"``) and parameters that the next figures come from.

    In a kernel this starts a run: figures staged by an earlier run that failed are dropped.

    Raises
    ------
    TypeError
        If ``notebook`` is not a str or a parameter is not a JSON value.
    ValueError
        If a parameter is NaN or infinite.
    """
    if not isinstance(notebook, str) or not notebook or "/" in notebook:
        raise TypeError(f"notebook={notebook!r} must be a chapter name such as '03_mlp'")
    parameters = _json_parameters(parameters)
    _CONTEXT["notebook"] = notebook
    _CONTEXT["parameters"] = parameters
    shell = _kernel()
    if shell is not None:
        _hook(shell)
        discard()


def current_context() -> dict:
    """The notebook and parameters last set."""
    return dict(_CONTEXT)


def commit() -> str:
    """``git describe --always --dirty`` of the repository, or ``"unknown"`` outside git."""
    root = ROOT
    try:
        out = subprocess.run(["git", "describe", "--always", "--dirty", "--abbrev=12"], cwd=root,
                             capture_output=True, text=True, timeout=10, check=True)
        return out.stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def staged_path(path: Path) -> Path:
    """Where to write the figure whose final place is ``path``: ``path`` itself outside a
    kernel; in a kernel, a staging folder whose files :func:`finish` moves into place."""
    path = check_path(path)
    if _kernel() is None:
        return path
    if _RUN["staging"] is None or not Path(_RUN["staging"]).exists():
        _sweep_staging(path.parent)
        _RUN["staging"] = tempfile.mkdtemp(prefix=".staging-", dir=path.parent)
    return Path(_RUN["staging"]) / path.name


def _read(path: Path) -> dict:
    try:
        text = path.read_text()
    except FileNotFoundError:
        return {}
    try:
        manifest = json.loads(text, parse_constant=_refuse_constant)
        if not isinstance(manifest, dict):
            raise ValueError("not a JSON object")
        return manifest
    except ValueError as exc:
        warnings.warn(f"{path.name} is corrupt ({exc}); set aside as {path.name}.corrupt and "
                      "rebuilt from the figures recorded from now on", stacklevel=3)
        os.replace(path, path.with_name(path.name + ".corrupt"))
        return {}


def _refuse_constant(name: str):
    raise ValueError(f"{name} is not JSON")


def _write(path: Path, manifest: dict) -> None:
    text = json.dumps(dict(sorted(manifest.items())), indent=2, allow_nan=False) + "\n"
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".manifest.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
        os.chmod(tmp, 0o644)  # mkstemp creates it private
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _update(manifest_path: Path, entries: dict, moves: list[tuple[Path, Path]]) -> None:
    with locked(manifest_path.with_name(manifest_path.name + ".lock")):
        manifest = _read(manifest_path)
        for src, dst in moves:
            os.replace(src, dst)
        manifest.update(entries)
        _write(manifest_path, manifest)


def record(name: str, path: Path) -> dict:
    """Add or replace the manifest entry of figure ``name`` whose final place is ``path``.

    The figure itself is read from :func:`staged_path` of ``path``. Outside a kernel the
    manifest is updated at once; in a kernel, when the run finishes.
    """
    if not isinstance(name, str) or not name or "/" in name:
        raise TypeError(f"name={name!r} must be a figure name such as 'fig1_mechanism'")
    path = check_path(path)
    written = staged_path(path)
    if not written.is_file():
        raise ValueError(f"path={str(path)!r}: no figure was written there")
    entry = {
        "file": path.name,
        "notebook": f"notebooks/{_CONTEXT['notebook']}.ipynb" if _CONTEXT["notebook"] else None,
        "parameters": _CONTEXT["parameters"],
        "commit": commit(),
        "sha256": hashlib.sha256(written.read_bytes()).hexdigest(),
    }
    manifest_path = path.parent / "manifest.json"
    if written == path:
        _update(manifest_path, {name: entry}, [])
    else:
        _RUN["pending"][name] = (manifest_path, written, path, entry)
    return entry


def finish() -> int:
    """Commit the figures staged by this kernel's run, unless a cell failed; return how many.

    Called when the kernel exits; a run that failed is discarded instead.
    """
    if _RUN["failed"]:
        discard()
        return 0
    pending, _RUN["pending"] = _RUN["pending"], {}
    by_manifest: dict[Path, tuple[dict, list]] = {}
    for name, (manifest_path, written, path, entry) in pending.items():
        entries, moves = by_manifest.setdefault(manifest_path, ({}, []))
        entries[name] = entry
        moves.append((written, path))
    for manifest_path, (entries, moves) in by_manifest.items():
        _update(manifest_path, entries, moves)
    _drop_staging()
    return len(pending)


def discard() -> None:
    """Forget the figures staged by this run (a failed run), and start afresh."""
    _RUN["pending"] = {}
    _RUN["failed"] = False
    _drop_staging()


def _sweep_staging(folder: Path, max_age_s: float = 86400.0) -> None:
    # Staging folders of kernels that were killed (no exit handler ran) and are a day old.
    now = time.time()
    for old in folder.glob(".staging-*"):
        try:
            if now - old.stat().st_mtime > max_age_s:
                shutil.rmtree(old, ignore_errors=True)
        except FileNotFoundError:
            pass


def _drop_staging() -> None:
    if _RUN["staging"] is not None:
        shutil.rmtree(_RUN["staging"], ignore_errors=True)
        _RUN["staging"] = None


def read_manifest() -> dict:
    """``build/figures/manifest.json`` as a dict (empty if none yet, or if it is corrupt)."""
    path = figures_dir() / "manifest.json"
    with locked(path.with_name(path.name + ".lock")):
        return _read(path)
