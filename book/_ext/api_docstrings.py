"""The package's docstrings as reStructuredText, for the API reference (api.md).

The docstrings are numpydoc, written to be read in a terminal too: ``|θ|`` means an absolute
value, not a substitution, and ``grid``² a squared parameter. Both are escaped here, outside
literals and roles, instead of in the source. Names re-exported by ``tricept_nb`` (written
``tricept_nb.inverse_kinematics``) resolve to where they are documented; the metadata-routing
methods scikit-learn adds to every estimator are left to scikit-learn's documentation.
"""

from __future__ import annotations

import importlib
import re

from docutils import nodes

_CODE = re.compile(r"(`[^`]*`+)")  # literals, roles' targets, links: left alone
_PIPES = re.compile(r"\|(?=\S)([^|\n]*?\S)\|")
# A whole inline literal, as reStructuredText finds one (its start-string after a space, an
# opening bracket or quote, or the line's start, and followed by a non-space; its end-string
# after a non-space): not the gap between two literals, which reads as one from the first
# literal's end-string to the next one's start-string.
_LITERAL_THEN_CHAR = re.compile(r"(?<![^\s(\[{<'\"\-/:])(``(?=\S)[^`]*[^`\s]``)(?=[^\s\-.,:;!?\\/'\")\]}>`])")


def _escape(line: str) -> str:
    if line.lstrip().startswith(("+", "|", "..")):  # tables, line blocks, directives
        return line
    parts = _CODE.split(line)
    for k in range(0, len(parts), 2):
        parts[k] = _PIPES.sub(r"\\|\1\\|", parts[k])
    return _LITERAL_THEN_CHAR.sub(r"\1\\ ", "".join(parts))


def _process_docstring(app, what, name, obj, options, lines):
    lines[:] = [_escape(line) for line in lines]


def _resolve_reexport(app, env, node, contnode):
    target = node.get("reftarget", "")
    if node.get("refdomain") != "py" or not target.startswith("tricept_nb.") or target.count(".") != 1:
        return None
    obj = getattr(importlib.import_module("tricept_nb"), target.split(".", 1)[1], None)
    module = getattr(obj, "__module__", None)
    if module is None or module == "tricept_nb":
        return None
    node = node.deepcopy()
    node["reftarget"] = f"{module}.{target.split('.', 1)[1]}"
    found = env.domains["py"].resolve_xref(env, node["refdoc"], app.builder, node["reftype"], node["reftarget"],
                                           node, contnode)
    return found if isinstance(found, nodes.Element) else None


def _skip_member(app, what, name, obj, skip, options):
    # scikit-learn generates set_fit_request & co. on every estimator: its API, not ours.
    if name.startswith("set_") and name.endswith("_request"):
        return True
    return None


def setup(app):
    # After numpydoc (priority 500) has turned its sections into reStructuredText.
    app.connect("autodoc-process-docstring", _process_docstring, priority=900)
    app.connect("missing-reference", _resolve_reexport)
    app.connect("autodoc-skip-member", _skip_member)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
