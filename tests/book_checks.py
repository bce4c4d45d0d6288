"""Checks on the built book (run by `make test` after `jupyter-book build -W`)."""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
HTML = ROOT / "book" / "_build" / "html"
PAGES = sorted(HTML.rglob("*.html"))
REMOTE = re.compile(
    r"<(?:script|link|img|iframe|source|video|audio)\b[^>]*\b(?:src|href)=\"(?:https?:)?//", re.I
)


def test_book_was_built():
    assert (HTML / "index.html").exists()
    assert (HTML / "chapters" / "01_kinematics.html").exists()


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(HTML)))
def test_pages_load_nothing_from_the_web(page):
    # Links (<a href>) to the paper's doi are fine; resources that load are not. The thebe
    # URL constant that sphinx-thebe writes is only fetched on a launch button, which the
    # book does not have.
    html = page.read_text(encoding="utf-8")
    assert not REMOTE.findall(html), REMOTE.findall(html)
    assert "@import url(http" not in html


def test_math_is_typeset_from_a_local_mathjax():
    html = (HTML / "chapters" / "01_kinematics.html").read_text(encoding="utf-8")
    assert re.search(r'<script[^>]+src="\.\./_static/mathjax/tex-chtml\.js', html)
    assert (HTML / "_static" / "mathjax" / "output" / "chtml" / "fonts" / "woff-v2").is_dir()
    assert "\\tag{10}" in html and "\\tag{8}" in html


def test_figures_are_embedded():
    html = (HTML / "chapters" / "01_kinematics.html").read_text(encoding="utf-8")
    images = re.findall(r'<img[^>]+src="(\.\./_images/[^"]+\.png)"', html)
    assert images
    for src in images:
        assert (HTML / "chapters" / src).resolve().exists()


@pytest.mark.parametrize("page", sorted((HTML / "chapters").glob("*.html")), ids=lambda p: p.name)
def test_every_figure_is_described_and_captioned_with_its_download_link(page):
    # Without a browser too: each image of a chapter says what it shows (not its file name) and
    # sits in a figure whose caption links its file (tests/browser_check.py checks it rendered).
    html = page.read_text(encoding="utf-8")
    for figure in re.findall(r"<img\b[^>]*>(?:(?!<img\b).)*", html, flags=re.S):
        tag = figure[:figure.index(">") + 1]
        alt = re.search(r'\balt="([^"]*)"', tag)
        assert alt and alt[1].strip() and not re.search(r"\.(png|jpe?g|svg)$|_images/", alt[1]), tag[:200]
        # The caption follows its image (after the whole player, for the animation).
        caption = re.search(r"<figcaption>(?:(?!</figcaption>).)*</figcaption>", figure, flags=re.S)
        assert caption and "_downloads/" in caption[0], f"{tag[:120]}: no caption with a download link"


def test_intro_opens_with_the_verdicts():
    html = (HTML / "intro.html").read_text(encoding="utf-8")
    glance = html.index("The verdict at a glance")
    assert glance < html.index("What the paper claims")
    assert re.search(r'class="[^"]*sd-badge[^"]*"[^>]*>reproduced<', html)
    assert 'href="chapters/15_report.html"' in html


@pytest.mark.parametrize("page", sorted((HTML / "chapters").glob("*.html")), ids=lambda p: p.name)
def test_chapters_offer_their_notebook_and_hide_no_test_marker(page):
    html = page.read_text(encoding="utf-8")
    assert f"_sources/chapters/{page.stem}.ipynb" in html
    assert "NBVAL_" not in html


def test_the_api_reference_documents_the_package():
    html = (HTML / "api.html").read_text(encoding="utf-8")
    for name in ("tricept_nb.robot.kinematics.inverse_kinematics", "tricept_nb.robot.geometry.TriceptGeometry",
                 "tricept_nb.display.tables.markdown_table"):
        assert f'id="{name}"' in html, name
    # Every public module of the package has its section (its module anchor).
    package = ROOT / "tricept_nb"
    for path in sorted(package.rglob("*.py")):
        parts = path.relative_to(ROOT).with_suffix("").parts
        if path.name == "__init__.py" or any(part.startswith("_") for part in parts):
            continue
        module = ".".join(parts)
        assert f'id="module-{module}"' in html, f"the API page leaves out {module}"


def test_the_data_set_and_figures_can_be_downloaded():
    html = (HTML / "chapters" / "02_data.html").read_text(encoding="utf-8")
    assert re.search(r'href="\.\./_downloads/[^"]+/tricept_paper_fit_fixed_4818_seed0\.csv"', html)
    assert re.search(r'href="\.\./_downloads/[^"]+/fig4_input_distribution\.png"', html)
