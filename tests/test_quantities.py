"""One value per quantity: a quantity that several chapters state comes from one computation.

Each entry of :data:`QUANTITIES` names a quantity, what it is measured over, and where the
executed chapters state it (a notebook and a pattern whose group is the number). Every page
that states the same quantity over the same thing must print the same number, to the coarser
of the two printed precisions. Where two chapters compute different things (other poses, other
seeds), their entries name different ``over``s, and the pages say so.
"""

import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
NUMBER = r"([0-9]+(?:\.[0-9]+)?(?:e[+-]?[0-9]+)?)"

QUANTITIES = [
    ("largest |error| of the paper's MLP over the box, paper_fit", "10^6 poses (chapter 6's speed study)", {
        "06_speed": rf"\| MLP 3-5-3 \| {NUMBER} \|\n",
        "13_compiled_speed": rf"\| MLP 3-5-3 \| {NUMBER} \| [0-9.]+ \|\n",
        "15_report": rf"over the workspace box: MLP 3-5-3 {NUMBER} mm",
    }),
    ("largest |error| of the paper's RBF over the box, paper_fit", "10^6 poses (chapter 6's speed study)", {
        "06_speed": rf"\| RBF 20 neurons \| {NUMBER} \|\n",
        "13_compiled_speed": rf"\| RBF 20 neurons \| {NUMBER} \| [0-9.]+ \|\n",
        "15_report": rf"RBF 20 neurons {NUMBER} mm",
    }),
    ("rows a network of the paper trains on (training and validation)", "dividerand, seed 0", {
        "03_mlp": rf"{NUMBER} rows of training and validation data",
        "04_rbf": rf"training rows {NUMBER}, distinct inputs",
    }),
]


def chapter_text(stem: str) -> str:
    """Everything a chapter shows: its Markdown and its outputs, as text."""
    nb = json.loads((ROOT / "notebooks" / f"{stem}.ipynb").read_text(encoding="utf-8"))
    parts = []
    for cell in nb["cells"]:
        if cell["cell_type"] == "markdown":
            parts.append("".join(cell["source"]))
        for output in cell.get("outputs", []):
            data = output.get("data", {})
            for key in ("text/markdown", "text/plain"):
                if key in data:
                    parts.append("".join(data[key]))
            if "text" in output:
                parts.append("".join(output["text"]))
    return "\n".join(p.replace("\\|", "|") for p in parts)


def _decimals(token: str) -> float:
    # Half a unit in the last printed digit.
    mantissa, _, exponent = token.partition("e")
    digits = len(mantissa.partition(".")[2])
    return 0.5 * 10.0 ** (-digits + (int(exponent) if exponent else 0))


def disagreements(texts: dict[str, str]) -> list[str]:
    """Each quantity of :data:`QUANTITIES` that two pages of ``texts`` (stem → text) state with
    different numbers, or that a page no longer states where it should."""
    out = []
    for name, over, pages in QUANTITIES:
        found = {}
        for stem, pattern in pages.items():
            m = re.search(pattern, texts[stem])
            if m is None:
                out.append(f"{stem} no longer states {name} ({over})")
            else:
                found[stem] = m.group(1)
        for a, b in ((a, b) for i, a in enumerate(found) for b in list(found)[i + 1:]):
            x, y = float(found[a]), float(found[b])
            if abs(x - y) > max(_decimals(found[a]), _decimals(found[b])):
                out.append(f"{name} ({over}): {found[a]} in {a}, {found[b]} in {b}")
    return out


def _texts():
    return {stem: chapter_text(stem) for _, _, pages in QUANTITIES for stem in pages}


def test_every_quantity_has_one_value_across_the_chapters():
    assert disagreements(_texts()) == []


def test_a_planted_disagreement_is_found():
    texts = _texts()
    texts["15_report"] = re.sub(r"(over the workspace box: MLP 3-5-3 )[0-9.]+", r"\g<1>0.5", texts["15_report"])
    found = disagreements(texts)
    assert any("MLP over the box" in f and "0.5 in 15_report" in f for f in found), found
    texts["04_rbf"] = texts["04_rbf"].replace("training rows", "rows")
    assert any("04_rbf no longer states" in f for f in disagreements(texts))


@pytest.mark.parametrize(("token", "half"), [("0.36", 0.005), ("8.60e+00", 0.005), ("4095", 0.5), ("3.6e-01", 0.005)])
def test_printed_precision(token, half):
    assert _decimals(token) == pytest.approx(half)
