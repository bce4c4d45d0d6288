"""``{verdict-summary}`` and ``{headline-table}``: the reproduction report at a glance, for the
intro page.

Both are read from what the report chapter displays (``chapters/15_report.ipynb``, executed by
papermill), never recomputed: the summary from every row of its report tables (header
``item | paper | companion | verdict``), each ending in a verdict badge, worded by
``tricept_nb.report.reproduction.summary_markdown``; the headline table is the report's own
"At a glance" table (header ``item | paper | ours | verdict``), its links pointed at the
chapters. So the intro says exactly what the report says. A report without verdicts is a build
error, not an empty summary.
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
REPORT_HEADER = "| item | paper | companion | verdict |"
HEADLINE_HEADER = "| item | paper | ours | verdict |"


def _tables(path: Path) -> list[tuple[str, list[str]]]:
    # (header, lines) of every Markdown table the report chapter displays.
    out = []
    for cell in json.loads(path.read_text(encoding="utf-8"))["cells"]:
        for output in cell.get("outputs", []):
            text = output.get("data", {}).get("text/markdown", "")
            text = text if isinstance(text, str) else "".join(text)
            lines = text.splitlines()
            if lines and lines[0].startswith("|"):
                out.append((lines[0].strip(), lines))
    return out


def _rows(lines: list[str]) -> list[dict]:
    rows = []
    for line in lines:
        m = _ROW.match(line)
        if m:
            link = _LINK.match(m["item"])
            item = (link["text"] if link else m["item"]).replace("\\|", "|")
            rows.append({"item": item, "verdict": m["verdict"]})
    return rows


def report_rows(path: Path) -> pd.DataFrame:
    """Item and verdict of every row of the report chapter's report tables."""
    rows = [r for header, lines in _tables(path) if header == REPORT_HEADER for r in _rows(lines)]
    return pd.DataFrame(rows, columns=["item", "verdict"])


def headline_rows(path: Path) -> pd.DataFrame:
    """Item and verdict of every row of the report chapter's headline table."""
    rows = [r for header, lines in _tables(path) if header == HEADLINE_HEADER for r in _rows(lines)]
    return pd.DataFrame(rows, columns=["item", "verdict"])


def headline_markdown(path: Path, prefix: str) -> str:
    """The report chapter's headline table, its links to chapters relative to ``prefix``."""
    tables = [lines for header, lines in _tables(path) if header == HEADLINE_HEADER]
    if len(tables) != 1:
        raise ValueError(f"{path} displays {len(tables)} headline tables, not one")
    text = "\n".join(tables[0])
    return re.sub(r"\]\((?![a-z]+:|#|/)([^)]+)\)", lambda m: f"]({prefix}{m.group(1)})", text) + "\n"


_COUNTS = re.compile(r"^(?P<n>\d+) rows: (?P<counts>.+)$")


def disagreements(path: Path) -> list[str]:
    """Where the report chapter's headline table, its count line and its report tables
    disagree: a headline row without its report row or with another verdict, a count of the
    count line that differs from the rows that carry that verdict. Empty when they agree."""
    rows = report_rows(path)
    verdict = dict(zip(rows["item"], rows["verdict"], strict=True))
    out = []
    for r in headline_rows(path).itertuples():
        if r.item not in verdict:
            out.append(f"headline row {r.item!r} is not a row of the report")
        elif verdict[r.item] != r.verdict:
            out.append(f"headline row {r.item!r} says {r.verdict!r}, the report {verdict[r.item]!r}")
    lines = [t for c in json.loads(path.read_text(encoding="utf-8"))["cells"] for o in c.get("outputs", [])
             if o.get("name") == "stdout" for t in ("".join(o["text"]) if isinstance(o["text"], list) else o["text"]).splitlines()]
    counts = [m for m in map(_COUNTS.match, lines) if m]
    if len(counts) != 1:
        return out + [f"the report prints {len(counts)} count lines, not one"]
    if int(counts[0]["n"]) != len(rows):
        out.append(f"the count line says {counts[0]['n']} rows, the report's tables hold {len(rows)}")
    tally = rows["verdict"].value_counts()
    for part in counts[0]["counts"].split(", "):
        n, word = part.split(" ", 1)
        if int(n) != int(tally.get(word, 0)):
            out.append(f"the count line says {n} {word}, the report's tables {int(tally.get(word, 0))}")
    return out


class _FromReport(SphinxDirective):
    has_content = False

    def _report(self) -> Path:
        path = Path(self.env.srcdir) / REPORT
        self.env.note_dependency(str(path))
        return path

    def _prefix(self) -> str:
        return "/".join([".."] * self.env.docname.count("/") + ["chapters", ""])


class VerdictSummary(_FromReport):
    def run(self):
        from tricept_nb.report.reproduction import summary_markdown

        rows = report_rows(self._report())
        if rows.empty:
            raise self.error(f"{REPORT} displays no verdicts: run the report chapter first")
        return self.parse_text_to_nodes(summary_markdown(rows, prefix=self._prefix()))


class HeadlineTable(_FromReport):
    def run(self):
        try:
            text = headline_markdown(self._report(), self._prefix())
        except ValueError as err:
            raise self.error(f"{err}: run the report chapter first") from err
        return self.parse_text_to_nodes(text)


def setup(app):
    app.add_directive("verdict-summary", VerdictSummary)
    app.add_directive("headline-table", HeadlineTable)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
