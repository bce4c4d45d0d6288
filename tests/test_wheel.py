"""The package as a library: a wheel, installed into a fresh virtual environment with only its
declared runtime dependencies, computes the kinematics and fits both estimators.

The environment lives in ``build/wheel/`` and is rebuilt only when pyproject.toml, environment.txt
(the constraints it installs under) or the Python version change; the wheel is rebuilt and
re-checked only when the package or this test changes. Nothing changed: the earlier pass stands.
"""

from __future__ import annotations

import email
import fcntl
import hashlib
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SMOKE = Path(__file__).with_name("wheel_smoke.py")
# What a wheel is built from: the sdist's content, never the working tree's build/ or caches.
SOURCES = ("pyproject.toml", "README.md", "LICENSE")


def _digest(paths) -> str:
    h = hashlib.sha256(sys.version.encode())
    for path in paths:
        h.update(path.relative_to(ROOT).as_posix().encode() + b"\0" + path.read_bytes())
    return h.hexdigest()


def _run(*cmd, **kwargs) -> str:
    done = subprocess.run(cmd, capture_output=True, text=True, **kwargs)
    assert done.returncode == 0, f"{' '.join(map(str, cmd))} failed:\n{done.stdout}\n{done.stderr}"
    return done.stdout


@pytest.fixture(scope="module")
def wheel_dir():
    folder = ROOT / "build" / "wheel" / f"py{sys.version_info.major}{sys.version_info.minor}"
    folder.mkdir(parents=True, exist_ok=True)
    with (folder / "lock").open("w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)  # parallel `make unit` runs share the folder
        yield folder


def _build_wheel(out: Path) -> Path:
    src = out / "src"
    shutil.rmtree(src, ignore_errors=True)
    src.mkdir(parents=True)
    for name in SOURCES:
        shutil.copy2(ROOT / name, src / name)
    shutil.copytree(ROOT / "tricept_nb", src / "tricept_nb", ignore=shutil.ignore_patterns("__pycache__"))
    dist = out / "dist"
    shutil.rmtree(dist, ignore_errors=True)
    _run(sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps", "--no-build-isolation",
         "--wheel-dir", str(dist), str(src))
    shutil.rmtree(src)
    (wheel,) = dist.glob("tricept_nb-*.whl")
    return wheel


def test_wheel_installs_alone_and_runs(wheel_dir):
    package = sorted((ROOT / "tricept_nb").glob("*.py"))
    deps_key = _digest([ROOT / "pyproject.toml", ROOT / "environment.txt"])
    key = _digest([*package, *(ROOT / n for n in SOURCES), SMOKE, Path(__file__)])
    passed = wheel_dir / "passed"
    if passed.exists() and passed.read_text() == key:
        return

    wheel = _build_wheel(wheel_dir)
    with zipfile.ZipFile(wheel) as zf:
        names = zf.namelist()
        meta = email.message_from_bytes(zf.read(next(n for n in names if n.endswith(".dist-info/METADATA"))))
    assert any(n.endswith(".dist-info/licenses/LICENSE") for n in names)
    assert meta["License-Expression"] == "MIT"
    runtime = [r for r in meta.get_all("Requires-Dist") if "extra ==" not in r]
    assert {r.split(">")[0].split("<")[0].strip() for r in runtime} >= {"numpy", "scipy", "scikit-learn"}
    assert set(meta.get_all("Provides-Extra")) >= {"notebooks", "book", "test"}

    venv = wheel_dir / "venv"
    python = venv / "bin" / "python"
    fresh = not python.exists() or (wheel_dir / "deps").read_text() != deps_key
    if fresh:
        (wheel_dir / "deps").unlink(missing_ok=True)
        _run(sys.executable, "-m", "venv", "--clear", str(venv))
        # The runtime dependencies the wheel declares, at the versions environment.txt pins.
        # --no-compile: byte-compiling sympy, scipy and pandas whole would take most of a minute.
        _run(str(python), "-m", "pip", "install", "--quiet", "--disable-pip-version-check", "--no-compile",
             "-c", str(ROOT / "environment.txt"), str(wheel))
        (wheel_dir / "deps").write_text(deps_key)
    else:
        _run(str(python), "-m", "pip", "install", "--quiet", "--disable-pip-version-check",
             "--no-deps", "--force-reinstall", str(wheel))
    # -I: no PYTHONPATH, no user site, not the repository's own tricept_nb; run outside the tree.
    out = _run(str(python), "-I", str(SMOKE), cwd=wheel_dir,
               env={"PATH": "/usr/bin:/bin", "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"})
    assert "wheel smoke test passed" in out
    passed.write_text(key)


def test_pins_satisfy_the_declared_ranges():
    """environment.txt pins, with ==, every dependency pyproject.toml declares (and no other but
    the build backend), each inside its declared range."""
    import tomllib

    from packaging.requirements import Requirement
    from packaging.utils import canonicalize_name

    project = tomllib.loads((ROOT / "pyproject.toml").read_text())
    declared = [Requirement(r) for r in project["project"]["dependencies"]]
    declared += [Requirement(r) for group in project["project"]["optional-dependencies"].values() for r in group]
    declared = {canonicalize_name(r.name): r for r in declared if canonicalize_name(r.name) != "tricept-nb"}
    lines = [line.strip() for line in (ROOT / "environment.txt").read_text().splitlines()]
    pins = [Requirement(line) for line in lines if line and not line.startswith("#")]
    assert all(str(r.specifier).startswith("==") and len(r.specifier) == 1 for r in pins), pins
    pinned = {canonicalize_name(r.name): next(iter(r.specifier)).version for r in pins}
    build = {canonicalize_name(Requirement(r).name) for r in project["build-system"]["requires"]}
    assert set(pinned) - build == set(declared)
    ranges = {**declared, **{canonicalize_name(Requirement(r).name): Requirement(r) for r in project["build-system"]["requires"]}}
    outside = {name: v for name, v in pinned.items() if v not in ranges[name].specifier}
    assert not outside, f"pins outside pyproject.toml's ranges: {outside}"
