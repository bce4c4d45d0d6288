"""A chapter's figure as one ``<figure>``: its image with its alt text, its caption below.

:func:`tricept_nb.display.tables.show_figure` displays a figure as a PNG whose ``text/plain``
form is what the figure shows, and below it one Markdown paragraph: its caption and download
link. myst-nb renders the two as unrelated outputs and writes the image's file path as its alt
text. Before myst-nb picks one MIME type per output, this makes that text the image's alt text
and sets image and caption as a figure; matplotlib's placeholder (``<Figure size …>``) is not
taken for a description.
"""

import html
import re

from docutils import nodes
from sphinx.transforms.post_transforms import SphinxPostTransform

PLACEHOLDER = re.compile(r"<Figure size [^>]*>|<IPython\.core\.display\.[A-Za-z]+ object>")
SHOWN = ("image/png", "image/jpeg", "image/svg+xml", "text/html")


def _bundle(node) -> bool:
    return isinstance(node, nodes.container) and node.get("nb_element") == "mime_bundle"


def _by_type(bundle) -> dict:
    return {child.get("mime_type"): child for child in bundle.children if isinstance(child, nodes.container)}


class FigureCaptions(SphinxPostTransform):
    # Before myst-nb's SelectMimeType (priority 4) drops every MIME type but one.
    default_priority = 3

    def run(self, **kwargs) -> None:
        for bundle in list(self.document.findall(_bundle)):
            kinds = _by_type(bundle)
            shown = next((kinds[k] for k in SHOWN if k in kinds), None)
            plain = kinds.get("text/plain")
            if shown is None or plain is None:
                continue
            alt = " ".join(plain.astext().split())
            image = next(iter(shown.findall(lambda n: isinstance(n, (nodes.image, nodes.raw)))), None)
            if image is None or not alt or PLACEHOLDER.fullmatch(alt):
                continue
            if isinstance(image, nodes.image):
                image["alt"] = alt
            elif f'alt="{html.escape(alt)}"' not in image.astext():
                continue  # HTML that is not a player described by its text form (a DataFrame, say)
            # The caption: the next output, one Markdown paragraph.
            parent = bundle.parent
            following = parent.children[parent.index(bundle) + 1:] if parent is not None else []
            nxt = following[0] if following else None
            markdown = _by_type(nxt).get("text/markdown") if nxt is not None and _bundle(nxt) else None
            paragraphs = [c for c in markdown.children if isinstance(c, nodes.paragraph)] if markdown else []
            if len(paragraphs) != 1 or len(markdown.children) != 1:
                continue
            figure = nodes.figure(classes=["chapter-figure"])
            self.document.set_id(figure)  # Sphinx numbers and indexes figures by their id
            image.replace_self(figure)
            figure += image
            figure += nodes.caption(paragraphs[0].rawsource, "", *paragraphs[0].children)
            parent.remove(nxt)


def setup(app):
    app.add_post_transform(FigureCaptions)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
