"""The Makefile under ``make -n``: what it would run is printed, not run."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.skipif(shutil.which("make") is None, reason="needs make")


@pytest.mark.parametrize("chromium", ["/bin/true", ""])
def test_a_dry_run_of_the_browser_check_runs_nothing(tmp_path, chromium):
    # A recipe line that names $(MAKE) runs even under -n; the browser check's did, with a
    # Chromium or without one. ONCE stands in for the check's runner: run, it leaves a file.
    ran = tmp_path / "ran"
    done = subprocess.run(["make", "-n", "--no-print-directory", "-o", "install", "test-browser-check",
                           f"CHROMIUM={chromium}", f"ONCE=touch {ran}; :"],
                          cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert not ran.exists()
    assert ("tests/browser_check.py" if chromium else "browser-check") in done.stdout
