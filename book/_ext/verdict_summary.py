"""``{verdict-summary}``: the reproduction report at a glance, for the intro page.

The rows are read from what the report chapter displays (``chapters/15_report.ipynb``, executed
by papermill): each Markdown table row that ends in a verdict badge. So the intro says exactly
what the report says, without recomputing it, and ``tricept_nb.report.reproduction.summary_markdown`` words
the summary. A report without verdicts is a build error, not an empty summary.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pandas as pd
from sphinx.util.docutils import SphinxDirective

REPORT = "chapters/15_report.ipynb"
_ROW = re.compile(r"^\|\s*(?P<item>.+?)\s*\|.*\{bdg-[a-z]+\}`(?P<verdict>[^`]+)`\s*\|\s*$")
_LINK = re.compile(r"^\[(?P<text>.+)\]\((?P<target>[^)]*)\)$")


def report_rows(path: Path) -> pd.DataFrame:
    """Item and verdict of every row the report chapter displays."""
    rows = []
    for cell in json.loads(path.read_text(encoding="utf-8"))["cells"]:
        for output in cell.get("outputs", []):
            text = output.get("data", {}).get("text/markdown", "")
            for line in (text if isinstance(text, str) else "".join(text)).splitlines():
                m = _ROW.match(line)
                if m:
                    link = _LINK.match(m["item"])
                    item = (link["text"] if link else m["item"]).replace("\\|", "|")
                    rows.append({"item": item, "verdict": m["verdict"]})
    return pd.DataFrame(rows, columns=["item", "verdict"])


class VerdictSummary(SphinxDirective):
    has_content = False

    def run(self):
        from tricept_nb.report.reproduction import summary_markdown

        path = Path(self.env.srcdir) / REPORT
        self.env.note_dependency(str(path))
        rows = report_rows(path)
        if rows.empty:
            raise self.error(f"{REPORT} displays no verdicts: run the report chapter first")
        prefix = "/".join([".."] * self.env.docname.count("/") + ["chapters", ""])
        return self.parse_text_to_nodes(summary_markdown(rows, prefix=prefix))


def setup(app):
    app.add_directive("verdict-summary", VerdictSummary)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
