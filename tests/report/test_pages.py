"""The report page, its headline table and the landing page say the same (one set of rows)."""

import importlib.util
import json
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
REPORT = ROOT / "notebooks" / "15_report.ipynb"


def _ext():
    spec = importlib.util.spec_from_file_location("verdict_summary", ROOT / "book" / "_ext" / "verdict_summary.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_headline_the_count_line_and_the_report_agree():
    ext = _ext()
    assert len(ext.headline_rows(REPORT)) >= 10
    assert ext.disagreements(REPORT) == []


def test_a_planted_disagreement_is_found(tmp_path):
    ext = _ext()
    nb = json.loads(REPORT.read_text(encoding="utf-8"))
    for cell in nb["cells"]:
        for output in cell.get("outputs", []):
            text = output.get("data", {}).get("text/markdown")
            if text and "".join(text).startswith(ext.HEADLINE_HEADER):
                body = "".join(text)
                first = next(line for line in body.splitlines()[2:] if "{bdg-" in line)
                planted = first.replace("`differs`", "`reproduced`") if "`differs`" in first else \
                    first.rsplit("{bdg-", 1)[0] + "{bdg-warning}`differs` |"
                output["data"]["text/markdown"] = body.replace(first, planted)
            if output.get("name") == "stdout":
                output["text"] = "".join(output["text"]).replace(" rows: ", " rows: 1", 1) if " rows: " in "".join(
                    output["text"]) else output["text"]
    copy = tmp_path / "15_report.ipynb"
    copy.write_text(json.dumps(nb), encoding="utf-8")
    found = ext.disagreements(copy)
    assert any("headline row" in f for f in found), found
    assert any("count line says" in f for f in found), found


def test_every_chapter_is_in_the_book_once_in_order():
    import re

    toc = (ROOT / "book" / "_toc.yml").read_text()
    listed = re.findall(r"file: chapters/(\S+)", toc)
    chapters = sorted(p.stem for p in (ROOT / "notebooks").glob("*.ipynb"))
    assert sorted(listed) == chapters and len(set(listed)) == len(listed)
    # Numbered in book order: the files' numbers rise down the table of contents.
    assert [int(name[:2]) for name in listed] == sorted(int(name[:2]) for name in listed)
