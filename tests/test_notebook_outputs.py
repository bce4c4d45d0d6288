import json

from notebook_outputs import differences, sanitizers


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
