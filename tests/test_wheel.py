"""The package as a library: a wheel, installed into a fresh virtual environment with only its
declared runtime dependencies, computes the kinematics and fits both estimators.

The environment holds the runtime dependencies at the versions environment.txt pins, and nothing
else: it is keyed by the pins, pyproject.toml and the Python version, and kept in the user's cache
(``$XDG_CACHE_HOME/tricept-nb/wheel-envs``, or ``$TRICEPT_WHEEL_ENVS``), so that a fresh clone
with the same pins reuses it rather than unpacking half a gigabyte again. The wheel is rebuilt,
reinstalled into it and re-checked only when its content (every file of the package, the sdist's
other files, the smoke script, this test) or the pins change; nothing changed: the earlier pass
stands.
"""

from __future__ import annotations

import contextlib
import email
import fcntl
import hashlib
import os
import shutil
import subprocess
import sys
import tomllib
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


def _env_home() -> Path:
    if os.environ.get("TRICEPT_WHEEL_ENVS"):
        return Path(os.environ["TRICEPT_WHEEL_ENVS"])
    cache = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(cache) / "tricept-nb" / "wheel-envs"


def _package_files() -> list[Path]:
    # Every file the wheel is built from (the package's subpackages included), in a fixed order.
    files = [p for p in (ROOT / "tricept_nb").rglob("*") if p.is_file() and "__pycache__" not in p.parts]
    return sorted(files, key=lambda p: p.relative_to(ROOT).as_posix())


_TAG = f"py{sys.version_info.major}{sys.version_info.minor}"


@contextlib.contextmanager
def _env_lock():
    with (_env_home() / f"{_TAG}.lock").open("w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        yield


def _runtime_env(deps_key: str, requirements: list[str]) -> Path:
    """An environment of ``requirements`` at the pinned versions, for ``deps_key``, created once.

    A ``complete`` marker is written last: an environment whose creation was killed is made
    again. Environments of other pins for this Python are removed when a new one is made.
    """
    home = _env_home()
    home.mkdir(parents=True, exist_ok=True)
    venv = home / f"{_TAG}-{deps_key[:20]}"
    with _env_lock():  # two clones testing at once build it once
        done = venv / "complete"
        if done.exists() and done.read_text() == deps_key:
            return venv
        for old in home.glob(f"{_TAG}-*"):
            shutil.rmtree(old, ignore_errors=True)
        # No pip inside: this process's pip installs into it (pip --python), which saves
        # bootstrapping one.
        _run(sys.executable, "-m", "venv", "--clear", "--without-pip", str(venv))
        # --no-compile: byte-compiling sympy, scipy and pandas whole would take most of a minute.
        _run(sys.executable, "-m", "pip", "--python", str(venv / "bin" / "python"), "install", "--quiet",
             "--disable-pip-version-check", "--no-compile", "-c", str(ROOT / "environment.txt"), *requirements)
        (venv / "complete").write_text(deps_key)
    return venv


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
    deps_key = _digest([ROOT / "pyproject.toml", ROOT / "environment.txt"])
    key = _digest([*_package_files(), *(ROOT / n for n in SOURCES), SMOKE, Path(__file__),
                   ROOT / "environment.txt"])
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

    # The runtime dependencies the wheel declares, at the versions environment.txt pins.
    venv = _runtime_env(deps_key, runtime)
    python = venv / "bin" / "python"
    # The wheel alone on top, its declared dependencies checked against what the environment
    # holds: a runtime dependency the wheel declares but the environment lacks fails here.
    with _env_lock():
        _run(sys.executable, "-m", "pip", "--python", str(python), "install", "--quiet",
             "--disable-pip-version-check", "--no-deps", "--force-reinstall", "--no-compile", str(wheel))
        _run(sys.executable, "-m", "pip", "--python", str(python), "check", "--disable-pip-version-check")
        # -I: no PYTHONPATH, no user site, not the repository's own tricept_nb; run outside the tree.
        out = _run(str(python), "-I", str(SMOKE), cwd=wheel_dir,
                   env={"PATH": "/usr/bin:/bin", "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"})
    assert "wheel smoke test passed" in out
    passed.write_text(key)


def test_pins_satisfy_the_declared_ranges():
    """environment.txt pins, with ==, every dependency pyproject.toml declares (and no other but
    the build backend), each inside its declared range."""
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
