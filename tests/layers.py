"""The package's layers, read from its own imports (``tests/test_layers.py`` runs it).

A module imports only from its own subpackage or from a subpackage of a lower layer; no module
imports another module's private names or reads private attributes of another module's objects
(``model._w``); the import graph of the package's modules has no cycle.
"""

from __future__ import annotations

import ast
import functools
from pathlib import Path

#: Layer of each top-level module or subpackage of ``tricept_nb``. Two subpackages on the same
#: layer do not import each other.
LAYERS = {
    "_lazy": 0, "_moved": 0, "validation": 0,
    "text": 1, "pipeline": 1,
    "robot": 2, "nets": 2,
    "paper": 3,
    "studies": 4,
    "display": 5,
    "report": 6,
}

#: Attribute bases that are not another module's objects.
_OWN = {"self", "cls", "super()", "np", "sys", "os", "importlib", "ast", "type(self)"}


def modules(package: Path) -> dict[str, Path]:
    """Dotted name → file of every module under ``package`` (a ``tricept_nb`` folder)."""
    out = {}
    for path in sorted(package.rglob("*.py")):
        parts = list(path.relative_to(package.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def _resolve(name: str, is_package: bool, node: ast.ImportFrom) -> str:
    if not node.level:
        return node.module or ""
    base = name.split(".") if is_package else name.split(".")[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


@functools.lru_cache(maxsize=None)
def _nodes(source: str) -> tuple[ast.AST, ...]:
    # The imports and the reads of private attributes in a module's source, in ast.walk's order:
    # each source is parsed and walked once (the planted-breach tests check copies of the whole
    # package that differ in one file).
    return tuple(node for node in ast.walk(ast.parse(source))
                 if isinstance(node, (ast.Import, ast.ImportFrom))
                 or (isinstance(node, ast.Attribute) and node.attr.startswith("_") and not node.attr.startswith("__")))


def imports(name: str, path: Path, known: dict) -> list[tuple[str, int, str | None]]:
    """(imported module, line, imported name or None) for every import of the package's own
    modules in ``path``, at any depth (function-level imports count)."""
    out = []
    for node in _nodes(path.read_text()):
        if isinstance(node, ast.ImportFrom):
            target = _resolve(name, path.name == "__init__.py", node)
            if not target.startswith("tricept_nb"):
                continue
            for alias in node.names:
                full = f"{target}.{alias.name}"
                if full in known:  # a submodule: from . import kinematics
                    out.append((full, node.lineno, None))
                else:
                    out.append((target, node.lineno, alias.name))
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith("tricept_nb"):
                    out.append((alias.name, node.lineno, None))
    return out


def _unit(name: str) -> str:
    parts = name.split(".")
    return parts[1] if len(parts) > 1 else ""


def violations(package: Path) -> list[str]:
    """Every breach of the layer rules in ``package``, as ``"module:line: what"`` lines."""
    known = modules(package)
    problems = []
    graph: dict[str, set[str]] = {m: set() for m in known}
    for name, path in known.items():
        if name == "tricept_nb":  # the front door re-exports from every layer
            continue
        unit = _unit(name)
        if unit not in LAYERS:
            problems.append(f"{name}: not in any layer (add it to LAYERS)")
            continue
        for target, line, what in imports(name, path, known):
            module = target if target in known else target.rpartition(".")[0]
            if module not in known:
                problems.append(f"{name}:{line}: imports {target}, which does not exist")
                continue
            if module != "tricept_nb" and module != name:
                graph[name].add(module)
            other = _unit(module)
            if other and other != unit:
                if other not in LAYERS:
                    problems.append(f"{name}:{line}: imports {module}, which is in no layer")
                elif LAYERS[other] > LAYERS[unit]:
                    problems.append(f"{name}:{line}: imports {module} from a higher layer "
                                    f"({other}: {LAYERS[other]} > {unit}: {LAYERS[unit]})")
                elif LAYERS[other] == LAYERS[unit] and other != unit:
                    problems.append(f"{name}:{line}: imports {module} from {other}, beside it on layer {LAYERS[unit]}")
                elif module.rpartition(".")[2].startswith("_") and other not in ("_lazy",):
                    problems.append(f"{name}:{line}: imports the private module {module} of another subpackage")
            if what is not None and what.startswith("_") and module != name:
                problems.append(f"{name}:{line}: imports the private name {what} from {module}")
        for node in _nodes(path.read_text()):
            if isinstance(node, ast.Attribute):
                base = ast.unparse(node.value)
                if base in _OWN:
                    continue
                problems.append(f"{name}:{node.lineno}: reads the private attribute {base}.{node.attr}")
    problems += [f"import cycle: {' -> '.join(c)}" for c in cycles(graph)]
    return problems


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """One cycle through each strongly connected component of ``graph`` with more than one node."""
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp) + [sorted(comp)[0]])

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


#: Modules that are commands (``python -m``), not library API: not in their subpackage's exports.
COMMANDS = {("pipeline", "run"), ("pipeline", "kernel")}


def write_exports(package: Path) -> list[Path]:
    """Rewrite the export lists of each subpackage's ``__init__`` from its modules' ``__all__``
    (``python tests/layers.py --write-exports``): the lists ``test_layers`` checks."""
    import re
    import textwrap

    changed = []
    for init in sorted(package.glob("*/__init__.py")):
        exports = {}
        for path in sorted(init.parent.glob("*.py")):
            if path.name == "__init__.py" or path.name.startswith("_") or (init.parent.name, path.stem) in COMMANDS:
                continue
            for node in ast.parse(path.read_text()).body:
                if isinstance(node, ast.Assign) and any(getattr(t, "id", None) == "__all__" for t in node.targets):
                    exports[path.stem] = sorted(ast.literal_eval(node.value))
        body = "".join(f'    "{m}": [\n' + "".join(f"        {w}\n" for w in textwrap.wrap(
            ", ".join(f'"{n}"' for n in names), 110)) + "    ],\n" for m, names in exports.items())
        text = init.read_text()
        new = re.sub(r"(attach\(__name__, \{\n).*?(\}\)\n)", lambda m, body=body: m.group(1) + body + m.group(2),
                     text, flags=re.S)
        if new != text:
            init.write_text(new)
            changed.append(init)
    return changed


if __name__ == "__main__":
    import sys

    if sys.argv[1:] == ["--write-exports"]:
        for path in write_exports(Path(__file__).resolve().parents[1] / "tricept_nb"):
            print("rewrote", path)
