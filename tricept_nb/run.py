"""Run a notebook with papermill, refusing parameter names the notebook does not declare.

Usage: ``python -m tricept_nb.run INPUT.ipynb OUTPUT.ipynb [-p NAME VALUE]... [-k KERNEL] [--timeout S]``;
values are read as Python literals where they parse as one (``-p seed 3``,
``-p pose "[0.1, 0, 500]"``), else kept as strings.

Exit status: 0 on success; 2 when a parameter is refused (an unknown name, or a value the
notebook's checks reject), with one line naming it; 1 when a later cell fails or a cell runs
longer than ``--timeout`` seconds (default 1800), with one line naming the cell and the error.
"""

from __future__ import annotations

import argparse
import ast
import sys

from .notebook import DEFAULT_TIMEOUT_S, run_notebook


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


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m tricept_nb.run", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("input")
    parser.add_argument("output")
    parser.add_argument("-p", "--parameter", nargs=2, action="append", default=[],
                        metavar=("NAME", "VALUE"))
    parser.add_argument("-k", "--kernel", default=None, help="kernel name (default: the notebook's)")
    parser.add_argument("--timeout", type=_timeout, default=DEFAULT_TIMEOUT_S,
                        help="seconds a cell may run (default %(default)s)")
    args = parser.parse_args(argv)
    params = {name: _value(value) for name, value in args.parameter}
    import papermill as pm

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
    return 0


if __name__ == "__main__":
    sys.exit(main())
