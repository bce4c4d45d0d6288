"""Test markers are for nbval, not for readers: drop ``# NBVAL_*`` comment lines from the code
cells the book displays. Chapters mark cells with nbval's cell tags instead
(``nbval-ignore-output``), which never show; this keeps the older comment form out of sight too.
"""

from __future__ import annotations

import re

from docutils import nodes

_MARKER = re.compile(r"^[ \t]*# NBVAL_[A-Z_]+[ \t]*\n", re.M)


def _drop_markers(app, doctree) -> None:
    for block in doctree.findall(nodes.literal_block):
        text = block.astext()
        if "# NBVAL_" in text:
            block.children = [nodes.Text(_MARKER.sub("", text))]
            block.rawsource = block.children[0]


def setup(app):
    app.connect("doctree-read", _drop_markers)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
