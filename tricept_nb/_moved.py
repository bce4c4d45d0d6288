"""The module paths of release 0.1, before the package was grouped into layers.

``import tricept_nb.kinematics`` keeps working for one release: it gives the module now at
``tricept_nb.robot.kinematics`` (the same object, not a copy) with a ``DeprecationWarning``
naming the new path. A module of 0.1 whose names now live in several modules (``bench``,
``book``, ``speed``) gives its old module with the moved names added back.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.machinery
import sys
import types
import warnings

__all__ = ["MOVED", "MOVED_NAMES", "install"]

#: Old module path → new module path.
MOVED = {
    "tricept_nb.paths": "tricept_nb.pipeline.paths",
    "tricept_nb.cache": "tricept_nb.pipeline.cache",
    "tricept_nb.provenance": "tricept_nb.pipeline.provenance",
    "tricept_nb.notebook": "tricept_nb.pipeline.notebook",
    "tricept_nb.run": "tricept_nb.pipeline.run",
    "tricept_nb.geometry": "tricept_nb.robot.geometry",
    "tricept_nb.kinematics": "tricept_nb.robot.kinematics",
    "tricept_nb.symbolic": "tricept_nb.robot.symbolic",
    "tricept_nb.mlp": "tricept_nb.nets.mlp",
    "tricept_nb.rbf": "tricept_nb.nets.rbf",
    "tricept_nb.verdicts": "tricept_nb.paper.verdicts",
    "tricept_nb.trajectory": "tricept_nb.paper.trajectory",
    "tricept_nb.data": "tricept_nb.paper.data",
    "tricept_nb.reconstruction": "tricept_nb.paper.reconstruction",
    "tricept_nb.experiments": "tricept_nb.studies.experiments",
    "tricept_nb.speed": "tricept_nb.studies.speed",
    "tricept_nb.compiled": "tricept_nb.studies.compiled",
    "tricept_nb.sensitivity": "tricept_nb.studies.sensitivity",
    "tricept_nb.sweeps": "tricept_nb.studies.sweeps",
    "tricept_nb.baselines": "tricept_nb.studies.baselines",
    "tricept_nb.forward": "tricept_nb.studies.forward",
    "tricept_nb.conditioning": "tricept_nb.studies.conditioning",
    "tricept_nb.learning": "tricept_nb.studies.learning",
    "tricept_nb.rounding": "tricept_nb.studies.rounding",
    "tricept_nb.findings": "tricept_nb.studies.findings",
    "tricept_nb.bench": "tricept_nb.studies.bench",
    "tricept_nb.book": "tricept_nb.display.tables",
    "tricept_nb.figures": "tricept_nb.display.figures",
    "tricept_nb.figures_beyond": "tricept_nb.display.figures_beyond",
    "tricept_nb.animation": "tricept_nb.display.animation",
    "tricept_nb.widgets": "tricept_nb.display.widgets",
    "tricept_nb.readme": "tricept_nb.report.readme",
}

#: Names of a 0.1 module that moved to another module than the module's own: old module →
#: {name: new module}. (``tricept_nb.paper`` and ``tricept_nb.report`` are packages now whose
#: ``__init__`` gives the old names.)
MOVED_NAMES = {
    "tricept_nb.book": {n: "tricept_nb.text" for n in
                        ("as_printed", "column_format", "fixed", "rounding_level", "word_list", "MISSING")},
    "tricept_nb.speed": {**{n: "tricept_nb.nets.scaled" for n in ("ScaledModel", "mlp_single", "rbf_single")},
                         "random_workspace_poses": "tricept_nb.paper.workspace"},
    "tricept_nb.bench": {"best_time": "tricept_nb.pipeline.timing"},
}


def _warn(old: str, new: str) -> None:
    warnings.warn(f"{old} is deprecated: it moved to {new} (the old path goes in the next release)",
                  DeprecationWarning, stacklevel=4)


class _Alias(importlib.abc.Loader):
    def __init__(self, new: str):
        self.new = new

    def create_module(self, spec):
        module = importlib.import_module(self.new)
        moved = MOVED_NAMES.get(spec.name)
        if not moved:
            return module
        # The old module: the new one with the names that moved elsewhere added back.
        shim = types.ModuleType(spec.name, module.__doc__)
        shim.__dict__.update({k: v for k, v in vars(module).items() if not k.startswith("__")})
        for name, where in moved.items():
            setattr(shim, name, getattr(importlib.import_module(where), name))
        shim.__all__ = sorted(set(getattr(module, "__all__", ())) | set(moved))
        return shim

    def exec_module(self, module):
        pass


class _Finder(importlib.abc.MetaPathFinder):
    def find_spec(self, fullname, path=None, target=None):
        new = MOVED.get(fullname)
        if new is None:
            return None
        _warn(fullname, new)
        return importlib.machinery.ModuleSpec(fullname, _Alias(new))


def install() -> None:
    """Put the finder of the old paths on ``sys.meta_path`` (once)."""
    if not any(isinstance(f, _Finder) for f in sys.meta_path):
        sys.meta_path.append(_Finder())
