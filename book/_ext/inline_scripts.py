"""Inline scripts once per page (Sphinx 7.4; fixed upstream in sphinx-doc/sphinx#13402).

``Sphinx.add_js_file(None, body=...)`` hands ``None`` to the HTML builder, which stores the
script under that name; ``prepare_writing`` then adds every registered script again under
``''``, and because ``None != ''`` each inline script added after the builder started (the
toggle-button selector, sphinx-thebe's ``const THEBE_JS_URL``) is written twice. The second
``const`` is a SyntaxError on every page. As upstream does, name inline scripts ``''`` from the
start, so the second addition is recognised as a duplicate.
"""

from __future__ import annotations


def _name_inline_scripts(app) -> None:
    builder = app.builder
    if not hasattr(builder, "add_js_file"):
        return
    add = builder.add_js_file

    def add_js_file(filename, **kwargs):
        add(filename or "", **kwargs)

    builder.add_js_file = add_js_file


def setup(app):
    # Before any other builder-inited handler adds an inline script.
    app.connect("builder-inited", _name_inline_scripts, priority=0)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
