"""Run a check of `make test` once per set of inputs, as a build system caches a test's result.

Usage: ``python tests/once.py NAME [--input PATH]... [--stat PATH]... -- COMMAND [ARG]...``

The inputs are hashed: every file of the working tree that git tracks or would track, the
``--input`` files and folders by content (ignored build outputs such as ``book/_build/html``),
the ``--stat`` files by path, size and modification time (a browser binary), the Python
version, the installed distributions and their versions, and the command itself. When
``build/checks/NAME.sha256`` holds that hash, the check passed on exactly these inputs before:
this says so in one line and exits 0. Otherwise it runs COMMAND and, only when it exits 0,
records the hash. ``RERUN=1`` in the environment runs the check whatever was recorded. Outside a
git checkout nothing is recorded and the check always runs.
"""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
import sysconfig
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
STAMPS = ROOT / "build" / "checks"


def _tree_files() -> list[Path] | None:
    try:
        out = subprocess.run(["git", "ls-files", "-z", "-co", "--exclude-standard"], cwd=ROOT,
                             capture_output=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return None
    return sorted(ROOT / name for name in out.decode().split("\0") if name)


def _hash_file(h, path: Path) -> None:
    h.update(str(path.relative_to(ROOT) if path.is_relative_to(ROOT) else path).encode() + b"\0")
    if path.is_file():
        h.update(hashlib.sha256(path.read_bytes()).digest())
    else:
        h.update(b"(missing)")


def inputs_key(inputs: list[str], stats: list[str], command: list[str]) -> str | None:
    """The hash of everything the check depends on (see the module docstring), or None
    outside a git checkout."""
    files = _tree_files()
    if files is None:
        return None
    h = hashlib.sha256()
    for path in files:
        _hash_file(h, path)
    for name in inputs:
        path = (ROOT / name).resolve()
        for f in sorted(path.rglob("*")) if path.is_dir() else [path]:
            if not f.is_dir():
                _hash_file(h, f)
    for name in stats:
        path = Path(name).resolve()
        st = path.stat() if path.exists() else None
        h.update(repr((str(path), st and (st.st_size, st.st_mtime_ns))).encode())
    site = Path(sysconfig.get_paths()["purelib"])
    h.update(repr((sys.version, sorted(p.name for p in site.glob("*.dist-info")), command)).encode())
    return h.hexdigest()


def main(argv: list[str]) -> int:
    if "--" not in argv or argv.index("--") < 1 or argv.index("--") == len(argv) - 1:
        print("usage: python tests/once.py NAME [--input PATH]... [--stat PATH]... -- COMMAND [ARG]...",
              file=sys.stderr)
        return 2
    split = argv.index("--")
    name, options, command = argv[0], argv[1:split], argv[split + 1:]
    inputs, stats = [], []
    if len(options) % 2:
        print(f"once.py: {options[-1]!r} needs a path", file=sys.stderr)
        return 2
    for flag, value in zip(options[::2], options[1::2], strict=True):
        if flag not in ("--input", "--stat"):
            print(f"once.py: unknown option {flag!r}: --input PATH or --stat PATH", file=sys.stderr)
            return 2
        (inputs if flag == "--input" else stats).append(value)
    stamp = STAMPS / f"{name}.sha256"
    key = inputs_key(inputs, stats, command)
    if key and not os.environ.get("RERUN") and stamp.is_file() and stamp.read_text().strip() == key:
        print(f"{name}: passed before on the same inputs, not run again (RERUN=1 runs it)")
        return 0
    stamp.unlink(missing_ok=True)
    code = subprocess.call(command)
    if code == 0 and key:
        STAMPS.mkdir(parents=True, exist_ok=True)
        stamp.write_text(key + "\n")
    return code


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
