import json

import pytest
from notebook_outputs import ROOT, CellClass, differences, load_classes, needed_rtol, sanitizers, split_numbers


def _nb(path, cells):
    path.write_text(json.dumps({"cells": cells, "metadata": {}, "nbformat": 4, "nbformat_minor": 5}))
    return path


def _cell(source, outputs, tags=()):
    return {"cell_type": "code", "source": source, "metadata": {"tags": list(tags)}, "outputs": outputs,
            "execution_count": 1}


def test_a_changed_output_is_caught_and_images_are_not_compared(tmp_path):
    out = lambda text, png: [{"output_type": "stream", "name": "stdout", "text": text},  # noqa: E731
                             {"output_type": "display_data", "metadata": {},
                              "data": {"text/plain": "<Figure size 640x480 with 1 Axes>", "image/png": png}}]
    a = _nb(tmp_path / "a.ipynb", [_cell("print(x)", out("MSE 3.2e-09\n", "AAA"))])
    b = _nb(tmp_path / "b.ipynb", [_cell("print(x)", out("MSE 3.2e-09\n", "BBB"))])
    c = _nb(tmp_path / "c.ipynb", [_cell("print(x)", out("MSE 3.3e-09\n", "AAA"))])
    assert differences(a, b) == []
    (found,) = differences(a, c)
    assert "stdout" in found and "3.3e-09" in found


def test_ignored_cells_sanitizers_and_sources(tmp_path):
    a = _nb(tmp_path / "a.ipynb", [_cell("t()", [{"output_type": "stream", "name": "stdout", "text": "1.2 s"}],
                                         ["nbval-ignore-output"]),
                                   _cell("o", [{"output_type": "stream", "name": "stdout", "text": "at 0x7f01"}])])
    b = _nb(tmp_path / "b.ipynb", [_cell("t()", [{"output_type": "stream", "name": "stdout", "text": "9.9 s"}],
                                         ["nbval-ignore-output"]),
                                   _cell("o", [{"output_type": "stream", "name": "stdout", "text": "at 0x5a33"}])])
    assert differences(a, b, sanitizers()) == []
    c = _nb(tmp_path / "c.ipynb", [_cell("t()", []), _cell("other", [])])
    assert any("source differs" in f for f in differences(a, c))


def test_a_stream_split_over_messages_is_compared_whole(tmp_path):
    stream = lambda *texts: [{"output_type": "stream", "name": "stdout", "text": t} for t in texts]  # noqa: E731
    whole = _nb(tmp_path / "a.ipynb", [_cell("print(x)", stream("a 1\nb 2\n"))])
    split = _nb(tmp_path / "b.ipynb", [_cell("print(x)", stream("a 1\n", "b 2\n"))])
    other = _nb(tmp_path / "c.ipynb", [_cell("print(x)", stream("a 1\n", "b 3\n"))])
    assert differences(whole, split) == []
    (found,) = differences(whole, other)
    assert "b 3" in found


def _stream(text):
    return [{"output_type": "stream", "name": "stdout", "text": text}]


def _pair(tmp_path, committed, executed, cell_id="x1"):
    a = _nb(tmp_path / "nb.ipynb", [dict(_cell("print(x)", _stream(committed)), id=cell_id)])
    (tmp_path / "run").mkdir(exist_ok=True)
    b = _nb(tmp_path / "run" / "nb.ipynb", [dict(_cell("print(x)", _stream(executed)), id=cell_id)])
    return a, b


def test_numbers_are_split_from_words():
    words, numbers = split_numbers("q1 of fig5b: 0.5e-3 mm, \u22122 and 10x at 1.\n  next")
    assert numbers == ["0.5e-3", "\u22122", "1."]
    assert words == ["q1 of fig5b: ", " mm, ", " and 10x at ", " next"]


def test_needed_rtol_allows_the_last_printed_digit():
    assert needed_rtol("0.001949", "0.001950") == 0.0          # one unit in the last digit
    assert needed_rtol("0.001949", "0.001952") == pytest.approx(2e-6 / 0.001952)
    assert needed_rtol("4", "5") == pytest.approx(0.2)           # integers have no print slack
    assert needed_rtol("1.5e-03", "1.5e-03") == 0.0
    assert needed_rtol("nan", "nan") == 0.0


@pytest.mark.parametrize("kind, rtol, executed, ok", [
    ("exact", 0, "MSE 0.001949 after 4 of 20\n", True),
    ("exact", 0, "MSE  0.001949\nafter 4 of 20", True),          # layout only
    ("exact", 0, "MSE 0.001950 after 4 of 20\n", False),
    ("robust", 1e-5, "MSE 0.001950 after 4 of 20\n", True),
    ("robust", 1e-5, "MSE 0.001953 after 4 of 20\n", False),
    ("robust", 1e-2, "MSE 0.001953 after 5 of 20\n", False),     # a count moved: more than 1 %
    ("rounding", 0, "MSE 0.9 after 19 of 20\n", True),
    ("rounding", 0, "MSE 0.001949 after 4 of 20 (not reached)\n", False),
])
def test_each_class_compares_as_declared(tmp_path, kind, rtol, executed, ok):
    a, b = _pair(tmp_path, "MSE 0.001949 after 4 of 20\n", executed)
    classes = {("nb", "x1"): CellClass(kind, rtol, "test")}
    found = differences(a, b, sanitizers(), classes)
    assert (found == []) is ok, found


def test_classes_file_is_checked(tmp_path):
    bad = tmp_path / "c.toml"
    bad.write_text('[nb]\nx1 = { class = "loose", why = "w" }\n')
    with pytest.raises(ValueError, match="class='loose' must be one of"):
        load_classes(bad)
    bad.write_text('[nb]\nx1 = { class = "robust", rtol = 1e-6 }\n')
    with pytest.raises(ValueError, match="say why"):
        load_classes(bad)
    bad.write_text('[nb]\nx1 = { class = "robust", why = "w" }\n')
    with pytest.raises(ValueError, match="rtol"):
        load_classes(bad)


def test_the_declared_classes_name_cells_that_exist():
    for notebook, cell_id in load_classes():
        path = ROOT / "notebooks" / f"{notebook}.ipynb"
        assert path.exists(), f"compare.toml names {notebook}, which is not a chapter"
        ids = {c.get("id") for c in json.loads(path.read_text())["cells"] if c["cell_type"] == "code"}
        assert cell_id in ids, f"compare.toml: {notebook} has no code cell {cell_id!r}"
