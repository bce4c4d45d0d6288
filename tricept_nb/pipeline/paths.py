"""Where generated artefacts go: ``build/`` at the repository root."""

from __future__ import annotations

import fcntl
import os
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

__all__ = ["PACKAGE_DIR", "ROOT", "build_dir", "figures_dir", "data_dir", "locked"]

#: The package's own folder, and the folder above it (the repository, in a checkout).
PACKAGE_DIR = Path(__file__).resolve().parents[1]
ROOT = PACKAGE_DIR.parent


def build_dir() -> Path:
    """The build folder: ``$TRICEPT_BUILD`` if set, else ``build/`` beside the package."""
    root = os.environ.get("TRICEPT_BUILD")
    path = Path(root) if root else ROOT / "build"
    path.mkdir(parents=True, exist_ok=True)
    return path


def figures_dir() -> Path:
    """``build/figures``, created if missing."""
    path = build_dir() / "figures"
    path.mkdir(parents=True, exist_ok=True)
    return path


def data_dir() -> Path:
    """``build/data``, created if missing."""
    path = build_dir() / "data"
    path.mkdir(parents=True, exist_ok=True)
    return path


@contextmanager
def locked(lock_path: Path) -> Iterator[None]:
    """Hold an exclusive ``flock`` on ``lock_path`` (created if missing) for the ``with`` block:
    one writer at a time among processes sharing a build folder (the chapters run two at once)."""
    with open(lock_path, "a+b") as fh:
        fcntl.flock(fh.fileno(), fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(fh.fileno(), fcntl.LOCK_UN)
