"""Lazy re-exports for the subpackages' ``__init__`` (PEP 562).

``from tricept_nb.paper import TABLE1`` must not import sympy because the same subpackage also
holds the geometry reconstruction: each subpackage lists its public names by module, and a name
is imported from its module the first time it is asked for.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable

__all__ = ["attach"]


def attach(package: str, exports: dict[str, list[str]]) -> tuple[list[str], Callable, Callable]:
    """``__all__``, ``__getattr__`` and ``__dir__`` for ``package``, whose module ``m`` (a key
    of ``exports``) defines the public names ``exports[m]``."""
    where = {}
    for module, names in exports.items():
        for name in names:
            if name in where:
                raise ImportError(f"{package}: {name} is exported by both {where[name]} and {module}")
            where[name] = module

    def __getattr__(name: str):
        module = where.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        return getattr(importlib.import_module(f"{package}.{module}"), name)

    def __dir__() -> list[str]:
        return sorted(set(where) | set(exports))

    return sorted(where), __getattr__, __dir__
