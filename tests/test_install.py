"""make install's uv: a copy kept in the user's cache is taken only when it runs and names the
pinned version; otherwise uv is fetched (here a stub stands in for pip) and the fetched one kept.

The Makefile's own recipe text (GET_UV) runs, in a make of its own with a scratch venv folder
and cache, so nothing here touches the project's .venv or the user's cache.
"""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.skipif(shutil.which("make") is None, reason="needs make")


def _make(tmp_path: Path, *args: str) -> str:
    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path / "cache")}
    done = subprocess.run(["make", "-s", "--no-print-directory", "-f", str(ROOT / "Makefile"), *args],
                          cwd=ROOT, env=env, capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    return done.stdout.strip()


def _uv_version(tmp_path: Path) -> str:
    return _make(tmp_path, "--eval", "uv-version: ; @echo $(UV_VERSION)", "uv-version")


def _fake_uv(path: Path, says: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(f"#!/bin/sh\necho '{says}'\n")
    path.chmod(0o755)


def _get_uv(tmp_path: Path) -> str:
    # GET_UV into tmp_path/venv/bin, with pip's fetch replaced by a stub that writes a uv
    # naming the pinned version and "fetched".
    bin_ = tmp_path / "venv" / "bin"
    bin_.mkdir(parents=True, exist_ok=True)
    version = _uv_version(tmp_path)
    fetch = f"printf '#!/bin/sh\\necho \"uv {version} (fetched)\"\\n' > {bin_}/uv && chmod +x {bin_}/uv"
    _make(tmp_path, "--eval", "get-uv: ; @$(GET_UV)", "get-uv", f"BIN={bin_}", f"FETCH_UV={fetch}")
    return subprocess.run([str(bin_ / "uv"), "--version"], capture_output=True, text=True).stdout.strip()


def _kept(tmp_path: Path) -> Path:
    machine = os.uname().machine
    return tmp_path / "cache" / "tricept-nb" / f"uv-{_uv_version(tmp_path)}-{machine}" / "uv"


def test_a_fresh_machine_fetches_uv_and_keeps_it(tmp_path):
    assert _get_uv(tmp_path).endswith("(fetched)")
    assert "(fetched)" in _kept(tmp_path).read_text()


def test_a_kept_uv_of_the_pinned_version_is_copied_not_fetched(tmp_path):
    _fake_uv(_kept(tmp_path), f"uv {_uv_version(tmp_path)} (kept)")
    assert _get_uv(tmp_path).endswith("(kept)")


def test_a_kept_uv_of_another_version_is_replaced_by_a_fetched_one(tmp_path):
    _fake_uv(_kept(tmp_path), "uv 0.0.1 (kept)")
    assert _get_uv(tmp_path).endswith("(fetched)")
    assert "(fetched)" in _kept(tmp_path).read_text()
