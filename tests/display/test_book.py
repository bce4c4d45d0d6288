import numpy as np
import pandas as pd
import pytest

from tricept_nb import text
from tricept_nb.display import tables as book
from tricept_nb.paper.printed import TABLE1


@pytest.mark.parametrize("value, printed", [(470.2868, "470.2868"), (6649422.0, "6649422"), (-6e-4, "-6e-4"),
                                            (0.0, "0"), (426.0, "426"), (1.6e-9, "1.6e-9"), ("26.86.7", "26.86.7")])
def test_as_printed_writes_the_papers_numbers_as_printed(value, printed):
    assert text.as_printed(value) == printed


def test_markdown_table_has_no_index_one_format_per_column_and_dashes_for_missing():
    t = pd.DataFrame({"name": ["a", "b|c"], "x [mm]": [1.23456, np.nan], "n": [3, 40], "tiny": [1e-12, 2.0]},
                     index=[7, 8])
    md = book.markdown_table(t, {"x [mm]": ".2f"}).splitlines()
    assert md[0] == "| name | x [mm] | n | tiny |"
    assert md[1] == "|---|---:|---:|---:|"
    assert md[2] == "| a | 1.23 | 3 | 1.00e-12 |"
    assert md[3] == "| b\\|c | — | 40 | 2.00e+00 |"


def test_fixed_never_prints_negative_zero():
    assert text.fixed(4)(-1e-12) == "0.0000"
    assert text.fixed(2, sign=True)(-0.004) == "+0.00"


def test_statistics_beside_printed_is_one_row_per_cell():
    ours = pd.DataFrame({s: [float(TABLE1[r][s]) if r != "q3" or s != "variance" else 2684.3 for r in TABLE1]
                         for s in ("min", "max", "mean", "median", "variance")}, index=list(TABLE1))
    t = book.statistics_beside_printed(ours, TABLE1, {"c": "mm"})
    assert len(t) == 30 and list(t.columns) == ["quantity", "statistic", "printed", "ours", "ours − printed"]
    assert t.loc[10, "quantity"] == "c" and t.loc[14, "statistic"] == "variance [mm²]"
    assert np.isnan(t.iloc[-1]["ours − printed"]) and t.iloc[-1]["printed"] == "26.86.7"


def test_download_links_are_relative_to_the_chapters(tmp_path):
    assert book.download_links([tmp_path / "d.csv"]).startswith("Download: {download}`d.csv <")
    with pytest.raises(ValueError, match="labels"):
        book.download_links([tmp_path / "d.csv"], ["a", "b"])


def test_word_list_reads_as_prose():
    assert text.word_list(["a"]) == "a"
    assert text.word_list(["a", "b"]) == "a and b"
    assert text.word_list(["a", "b", "c"], "or") == "a, b or c"
    with pytest.raises(ValueError, match="at least one"):
        text.word_list([])


def test_rounding_level_prints_residuals_of_a_few_ulps_as_a_bound():
    from tricept_nb.text import rounding_level

    fmt = rounding_level(".3g")
    assert fmt(2.27e-13) == fmt(1.14e-13) == "< 1e-09"
    assert fmt(0.2639) == "0.264" and fmt(-3e-9) == "-3e-09"
    with pytest.raises(ValueError, match="floor"):
        rounding_level(".3g", floor=0)


def _captured(monkeypatch):
    shown = []
    monkeypatch.setattr("IPython.display.display", lambda obj, raw=False: shown.append((obj, raw)))
    return shown


def test_show_figure_describes_the_figure_and_captions_it_with_its_download_link(monkeypatch, tmp_path):
    import matplotlib.pyplot as plt

    shown = _captured(monkeypatch)
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    book.show_figure(fig, tmp_path / "f.png", alt="A line\n rising.", caption="**Figure 5(a)** of the paper.")
    (image, raw), (caption, _) = shown
    # The description is the image's text form (the book makes it the alt text), one line.
    assert raw and image["text/plain"] == "A line rising." and len(image["image/png"]) > 100
    assert caption.data.startswith("**Figure 5(a)** of the paper. Download: {download}`f.png <")
    assert not plt.fignum_exists(fig.number)
    with pytest.raises(TypeError, match="caption"):
        book.show_figure(plt.figure(), tmp_path / "f.png", caption=" ")


def test_a_saved_figure_is_shown_as_the_file_it_was_saved_to(monkeypatch, tmp_path):
    import base64
    import io

    import matplotlib.pyplot as plt
    import numpy as np
    from IPython.core.pylabtools import print_figure
    from PIL import Image

    from tricept_nb.display.figures import save_figure, saved_png

    monkeypatch.setenv("TRICEPT_BUILD", str(tmp_path))
    shown = _captured(monkeypatch)
    fig, ax = plt.subplots(figsize=(4, 3), dpi=150)
    ax.plot([0, 1], [0, 1])
    ax.set_title("a title the crop must keep")
    inline = print_figure(fig, "png")  # what the inline backend would show, drawn apart
    path = save_figure(fig, "f")
    assert saved_png(fig, path) == path.read_bytes() and saved_png(fig, tmp_path / "other.png") is None
    book.show_figure(fig, path, alt="A line.")
    (image, _), _ = shown
    assert base64.b64decode(image["image/png"]) == path.read_bytes()
    pixels = [np.asarray(Image.open(io.BytesIO(data))) for data in (path.read_bytes(), inline)]
    assert pixels[0].shape == pixels[1].shape == (pixels[1].shape[0], pixels[1].shape[1], 4)
    assert np.array_equal(*pixels)
    # A figure that was not saved to the path is drawn, as before.
    other, ax = plt.subplots()
    ax.plot([1, 0])
    book.show_figure(other, path, alt="Another line.")
    assert base64.b64decode(shown[-2][0]["image/png"]) != path.read_bytes()
    with pytest.raises(TypeError, match="matplotlib Figure"):
        saved_png("fig", path)


def test_show_player_gives_the_players_image_its_alt_text(monkeypatch, tmp_path):
    from tricept_nb.display import animation

    shown = _captured(monkeypatch)
    page = '<div class="animation"><img id="_anim_imgabc"></div><script></script>'
    animation.show_player(page, tmp_path / "m.html", alt='Legs "moving"', caption="No counterpart.")
    (player, raw), (caption, _) = shown
    assert raw and player["text/plain"] == 'Legs "moving"'
    assert '<img alt="Legs &quot;moving&quot;" id="_anim_imgabc">' in player["text/html"]
    assert caption.data.startswith("No counterpart. Download: {download}`m.html <")
    with pytest.raises(TypeError, match="player"):
        animation.show_player("<p>no player</p>", tmp_path / "m.html", alt="a", caption="b")
