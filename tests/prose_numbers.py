"""Find numbers typed by hand in the book's prose.

A number in a chapter's Markdown (or a page of the book) must come from code: a myst-nb glue
reference, or Markdown a cell generates. What may stay typed: numbers the paper prints
(:mod:`tricept_nb.paper.printed`), references to equations, figures, tables, sections and chapters,
numbers inside math, code or links, and the entries of :data:`ALLOWED`, each with its reason.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

from tricept_nb.paper import printed as paper

ROOT = Path(__file__).resolve().parents[1]

#: Numbers that are fixed by something other than a result, with why.
ALLOWED = {
    "0.8326": "MATLAB's radbas constant sqrt(-ln 0.5), a definition",
    "3-5-3": "the paper's architecture: 3 inputs, 5 hidden neurons, 3 outputs",
    "1e-20": "trainlm's floor on μ, fixed by the toolbox code",
    "2016–2017": "the years of the paper's MATLAB, from its publication date",
    "R2012b": "a MATLAB release name",
    "70/15/15": "dividerand's default shares, fixed by the toolbox",
    "15 %": "dividerand's default test share, fixed by the toolbox",
    "95 %": "the upper quantile of chapter 4's verdict rule (rounding.QUANTILES), a definition",
    "10": "trainlm's μ factors mu_dec 0.1 and mu_inc 10, toolbox defaults",
    "3.11": "a supported Python version",
    "3.12": "a supported Python version",
    "3.13": "a supported Python version",
}

# Bibliographic numbers of a reference list: years, volume(issue), page ranges.
_BIBLIOGRAPHIC = re.compile(r"\b(?:19|20)\d{2}\b|\b\d+\(\d+\)|\b\d+[–\-]\d+\b|\b\d+\b")

# A reference: the word, then numbers of at most two digits (equations and chapters stop at
# 12), joined by dashes, commas, "and", "or", "to".
_REFERENCE = re.compile(
    r"\b(?:Eqs?\.|[Ee]quations?|Figures?|Fig\.|Tables?|Sections?|[Cc]hapters?|[Pp]arts?)"
    r"\s*\(?\d{1,2}(?:\.\d{1,2})*[a-d]?\)?(?:\s*\(?[a-d]\)?(?![a-z]))?"
    r"(?:\s*(?:[–\-]|and|or|,|to)\s*\(?\d{1,2}(?:\.\d{1,2})*[a-d]?\)?(?!\d)(?:\s*\(?[a-d]\)?(?![a-z]))?)*"
    r"|(?<![\w)])\(\d{1,2}\)(?:\s*[–\-]\s*\(\d{1,2}\))?(?:\s*(?:and|,)\s*\(\d{1,2}\))*"
    r"|\b\d+\([a-d]\)(?:\s*[–\-]\s*\([a-d]\))?")
_STRIP = [
    re.compile(r"```.*?```", re.S),            # fenced code and directives
    re.compile(r"\$\$.*?\$\$", re.S),          # display math
    re.compile(r"\$[^$\n]+\$"),                # inline math
    re.compile(r"\{[\w:\-]+\}`[^`]*`"),        # roles: glue, eq, ref, numref, py, doc, download
    re.compile(r"`[^`]*`"),                    # inline code
    re.compile(r"\]\([^)]*\)"),                # link targets
    re.compile(r"<[^>]+>"),                    # HTML, autolinks
    re.compile(r"^\s*\([\w\-]+\)=\s*$", re.M),  # labels
    re.compile(r"https?://\S+|doi:\S+"),
    re.compile(r"^\s*:[\w\-]+:.*$", re.M),     # directive options
    re.compile(r"^#+\s*(?:Chapter\s*)?\d{1,2}\.", re.M),  # a chapter's number in its title
    re.compile(r"^\s*\d{1,2}\.(?=\s)", re.M),  # an ordered list's item numbers
]
_NUMBER = re.compile(r"(?<![\w.\-−/])[-−]?\d+(?:[ ,]\d{3})*(?:\.\d+)?(?:e[-+−]?\d+)?(?:[-–/]\d+(?:[-–/]\d+)*)?"
                     r"(?:\s?%)?(?![\w])")


def _paper_numbers() -> list[float]:
    out = []

    def walk(v):
        if isinstance(v, bool):
            return
        if isinstance(v, (int, float)):
            out.append(float(v))
        elif isinstance(v, str):
            for m in re.findall(r"\d+(?:\.\d+)?(?:e-?\d+)?", v):
                out.append(float(m))
        elif isinstance(v, dict):
            for x in v.values():
                walk(x)
        elif isinstance(v, (list, tuple)):
            for x in v:
                walk(x)

    for name in paper.__all__:
        walk(getattr(paper, name))
    return out


PAPER_NUMBERS = _paper_numbers()


def _is_paper_number(text: str) -> bool:
    try:
        x = float(text.replace("−", "-").replace(" ", "").replace(",", "").rstrip("%").strip())
    except ValueError:
        return False
    return any(math.isclose(abs(x), abs(p), rel_tol=1e-9, abs_tol=0.0) for p in PAPER_NUMBERS)


def hand_typed_numbers(markdown: str, *, bibliography: bool = False) -> list[str]:
    """The numbers in ``markdown`` that are neither glued nor allowed; ``bibliography``: a
    reference list, whose years, volumes and pages are not results."""
    text = markdown
    for pattern in _STRIP:
        text = pattern.sub(" ", text)
    text = _REFERENCE.sub(" ", text)
    if bibliography:
        text = _BIBLIOGRAPHIC.sub(" ", text)
    found = []
    for m in _NUMBER.finditer(text):
        token = m.group(0).strip()
        if token in ALLOWED or token.rstrip("%").strip() in ALLOWED or _is_paper_number(token):
            continue
        found.append(token)
    return found


def sources() -> list[tuple[str, str]]:
    """(where, markdown) for every Markdown cell of the notebooks and every page of the book."""
    out = []
    for nb in sorted((ROOT / "notebooks").glob("*.ipynb")):
        cells = json.loads(nb.read_text(encoding="utf-8"))["cells"]
        for i, cell in enumerate(cells):
            if cell["cell_type"] == "markdown":
                out.append((f"{nb.name} cell {i}", "".join(cell["source"])))
    for page in sorted((ROOT / "book").glob("*.md")):
        out.append((page.name, page.read_text(encoding="utf-8")))
    return out
