"""The package's layout holds: layers, no cycles, no private names across modules, exports."""

import ast
import importlib
import shutil
import warnings
from pathlib import Path

import pytest
from layers import COMMANDS, LAYERS, modules, violations

PACKAGE = Path(__file__).resolve().parents[1] / "tricept_nb"


def test_the_package_keeps_its_layers():
    assert violations(PACKAGE) == []


@pytest.mark.parametrize(("module", "line", "expected"), [
    ("robot/geometry.py", "from ..report.reproduction import badge\n", "from a higher layer"),
    ("nets/mlp.py", "from ..robot.geometry import PRESETS\n", "beside it on layer 2"),
    ("paper/data.py", "from ..nets.mlp import _solve_damped\n", "private name _solve_damped"),
    ("studies/speed.py", "def f(model):\n    return model._w\n", "private attribute model._w"),
    ("robot/geometry.py", "def f():\n    from .kinematics import jacobian\n", "import cycle"),
])
def test_a_planted_breach_is_found(tmp_path, module, line, expected):
    copy = tmp_path / "tricept_nb"
    shutil.copytree(PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__"))
    target = copy / module
    target.write_text(target.read_text() + "\n\n" + line)
    found = violations(copy)
    assert any(expected in v for v in found), found


def test_every_module_is_in_a_layer():
    units = {name.split(".")[1] for name in modules(PACKAGE) if name != "tricept_nb"}
    assert units == set(LAYERS)


def _declared_all(path: Path) -> list[str]:
    for node in ast.parse(path.read_text()).body:
        if isinstance(node, ast.Assign) and any(getattr(t, "id", None) == "__all__" for t in node.targets):
            return list(ast.literal_eval(node.value))
    raise AssertionError(f"{path} defines no __all__")


@pytest.mark.parametrize("sub", sorted(u for u in LAYERS if (PACKAGE / u).is_dir()))
def test_each_subpackage_exports_its_modules_public_names(sub):
    package = importlib.import_module(f"tricept_nb.{sub}")
    expected = set()
    for path in (PACKAGE / sub).glob("*.py"):
        if path.name != "__init__.py" and (sub, path.stem) not in COMMANDS:
            expected |= set(_declared_all(path))
    assert set(package.__all__) == expected
    for name in package.__all__:
        assert getattr(package, name) is not None


def test_subpackages_import_lazily():
    # The paper's printed numbers without sympy (the reconstruction) or scikit-learn.
    import subprocess
    import sys

    code = ("import sys; from tricept_nb.paper import TABLE1; "
            "print(sorted(m for m in ('sympy', 'sklearn') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_old_import_paths_work_for_one_release_with_a_warning():
    from tricept_nb._moved import MOVED, MOVED_NAMES

    for old, new in MOVED.items():
        with pytest.warns(DeprecationWarning, match=f"{old} is deprecated: it moved to {new}"):
            module = importlib.import_module(old)
        if old not in MOVED_NAMES:
            assert module is importlib.import_module(new)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        from tricept_nb.bench import best_time, lm_vs_dense
        from tricept_nb.book import fixed, markdown_table
        from tricept_nb.speed import ScaledModel, random_workspace_poses, speed_report
    from tricept_nb.display.tables import markdown_table as new_table
    from tricept_nb.nets.scaled import ScaledModel as new_scaled
    from tricept_nb.text import fixed as new_fixed
    assert (fixed, markdown_table, ScaledModel) == (new_fixed, new_table, new_scaled)
    assert callable(random_workspace_poses) and callable(speed_report) and callable(best_time) and callable(lm_vs_dense)
    # The two 0.1 modules that are packages now give their old names from the package.
    from tricept_nb.paper import TABLE1
    from tricept_nb.report import reproduction_table
    assert TABLE1 and callable(reproduction_table)


def test_the_front_door_has_the_robot_the_estimators_and_the_data_set():
    import tricept_nb as tn

    for name in ("TriceptGeometry", "inverse_kinematics", "LMRegressor", "NewRBRegressor", "make_dataset",
                 "paper_trajectory"):
        assert name in tn.__all__ and getattr(tn, name) is not None
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        tn.nope  # noqa: B018
