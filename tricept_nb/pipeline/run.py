"""Run a notebook with papermill, refusing parameter names the notebook does not declare.

Usage: ``python -m tricept_nb.pipeline.run INPUT.ipynb OUTPUT.ipynb [-p NAME VALUE]... [-k KERNEL] [--timeout S]``;
values are read as Python literals where they parse as one (``-p seed 3``,
``-p pose "[0.1, 0, 500]"``), else kept as strings.

Exit status: 0 on success; 2 when a parameter is refused (an unknown name, or a value the
notebook's checks reject), with one line naming it; 1 when a later cell fails or a cell runs
longer than ``--timeout`` seconds (default 1800), with one line naming the cell and the error.

``--skip-unchanged`` does not execute the notebook again when OUTPUT holds a successful run
from the same inputs: the notebook, every module of the package, ``environment.txt`` and
``pyproject.toml``, the Python version, the ``TRICEPT_*`` environment variables (except the
kernel server's socket), the kernel and the parameters, and the figures and data files that run
wrote, still as it wrote them. Their hash is kept beside OUTPUT (``OUTPUT.inputs.json``). A notebook's outputs are a function of
these inputs (the chapters are deterministic, and ``make test`` checks the committed outputs
against them), so an identical run proves nothing new.

Where a kernel server runs (``make``'s chapters: :mod:`tricept_nb.pipeline.kernel`) and this
interpreter was started as the server was (``-Xfrozen_modules=off``), the run is forked by the
server, which has imported papermill and the rest once; the exit status and the messages are
the same.
"""

from __future__ import annotations

import argparse
import ast
import hashlib
import json
import os
import sys
from pathlib import Path

from .notebook import DEFAULT_TIMEOUT_S, run_notebook
from .paths import ROOT

__all__ = ["main"]


def _value(text: str):
    try:
        return ast.literal_eval(text)
    except (ValueError, SyntaxError, MemoryError, RecursionError):
        return text


def _timeout(text: str) -> float:
    value = float(text)
    if not 0 < value < float("inf"):
        raise argparse.ArgumentTypeError(f"--timeout {text} must be a positive number of seconds")
    return value


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _inputs_key(notebook: Path, params: dict, kernel: str | None) -> str:
    # Everything a chapter's outputs depend on, hashed (see the module docstring); the package
    # by the computation cache's own fingerprint of its sources.
    from .cache import code_fingerprint

    h = hashlib.sha256(code_fingerprint().encode())
    files = [notebook] + [ROOT / name for name in ("environment.txt", "pyproject.toml") if (ROOT / name).exists()]
    for path in files:
        h.update(str(path.relative_to(ROOT) if path.is_relative_to(ROOT) else path).encode())
        h.update(_sha256(path).encode())
    from .cache import numeric_environment
    from .kernel import SERVER_ENV

    # The kernel server's socket is where kernels come from, not what they compute.
    env = sorted((k, v) for k, v in os.environ.items() if k.startswith("TRICEPT_") and k != SERVER_ENV)
    env += sorted(numeric_environment().items())
    h.update(repr((sys.version, env, kernel, sorted(params.items(), key=repr))).encode())
    return h.hexdigest()


def _data_files() -> dict[str, tuple[float, int]]:
    from .paths import data_dir

    return {str(p): (p.stat().st_mtime_ns, p.stat().st_size) for p in data_dir().rglob("*") if p.is_file()}


def _written(notebook: str, data_before: dict) -> dict[str, str]:
    # What the run wrote: its figures as the manifest records them (each with its hash), and
    # the data files that are new or changed since it started.
    from .paths import figures_dir
    from .provenance import read_manifest

    name = Path(notebook).name
    wrote = {str(figures_dir() / e["file"]): e["sha256"] for e in read_manifest().values()
             if isinstance(e, dict) and Path(str(e.get("notebook"))).name == name}
    wrote.update({f: _sha256(Path(f)) for f, state in _data_files().items() if data_before.get(f) != state})
    return wrote


def _stamp_path(output: str) -> Path:
    return Path(output + ".inputs.json")


def _unchanged(output: str, key: str) -> bool:
    stamp = _stamp_path(output)
    if not (Path(output).exists() and stamp.exists()):
        return False
    try:
        record = json.loads(stamp.read_text())
        return record["inputs"] == key and all(
            Path(f).exists() and _sha256(Path(f)) == digest for f, digest in record["wrote"].items())
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return False


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m tricept_nb.pipeline.run", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("input")
    parser.add_argument("output")
    parser.add_argument("-p", "--parameter", nargs=2, action="append", default=[],
                        metavar=("NAME", "VALUE"))
    parser.add_argument("-k", "--kernel", default=None, help="kernel name (default: the notebook's)")
    parser.add_argument("--timeout", type=_timeout, default=DEFAULT_TIMEOUT_S,
                        help="seconds a cell may run (default %(default)s)")
    parser.add_argument("--skip-unchanged", action="store_true",
                        help="do not execute again when OUTPUT holds a run from the same inputs")
    args = parser.parse_args(argv)
    params = {name: _value(value) for name, value in args.parameter}
    key = None
    if args.skip_unchanged:
        if not Path(args.input).is_file():
            print(f"error: {args.input}: no such notebook", file=sys.stderr)
            return 2
        key = _inputs_key(Path(args.input).resolve(), params, args.kernel)
        if _unchanged(args.output, key):
            print(f"unchanged: {args.output} is a run from the same inputs (not executed again)")
            return 0
        _stamp_path(args.output).unlink(missing_ok=True)
        before = _data_files()
    import papermill as pm

    # The executed notebook's folder is made here, as make does (papermill refuses a missing one
    # with a traceback).
    Path(args.output).resolve().parent.mkdir(parents=True, exist_ok=True)
    try:
        extra = {"kernel_name": args.kernel} if args.kernel else {}
        run_notebook(args.input, args.output, params, timeout=args.timeout, **extra)
    except (ValueError, TypeError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except pm.PapermillExecutionError as exc:
        print(f"error: {args.input} failed in cell {exc.exec_count}: {exc.ename}: {exc.evalue}",
              file=sys.stderr)
        return 1
    except TimeoutError:
        print(f"error: {args.input}: a cell ran longer than --timeout {args.timeout:g} s", file=sys.stderr)
        return 1
    if key is not None:
        _stamp_path(args.output).write_text(json.dumps({"inputs": key, "wrote": _written(args.input, before)},
                                                       indent=1) + "\n")
    return 0


if __name__ == "__main__":
    # Forked by the kernel server where one serves this interpreter (tricept_nb.pipeline.kernel),
    # else run here.
    from .kernel import forked

    status = forked("run", sys.argv[1:])
    sys.exit(main() if status is None else status)
