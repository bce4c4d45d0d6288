import json
import multiprocessing
import types

import pytest

from tricept_nb.pipeline import provenance


@pytest.fixture
def figures(tmp_path, monkeypatch):
    monkeypatch.setenv("TRICEPT_BUILD", str(tmp_path))
    monkeypatch.setattr(provenance, "commit", lambda: "abc")
    monkeypatch.setattr(provenance, "_CONTEXT", {"notebook": None, "parameters": {}})
    monkeypatch.setattr(provenance, "_RUN", {"pending": {}, "failed": False, "hooked": False,
                                             "staging": None})
    folder = tmp_path / "figures"
    folder.mkdir()
    return folder


def _save(folder, name, data=b"png"):
    path = folder / f"{name}.png"
    provenance.staged_path(path).write_bytes(data)
    return provenance.record(name, path)


def _writer(build, prefix, n):
    import os

    os.environ["TRICEPT_BUILD"] = build
    from pathlib import Path

    from tricept_nb.pipeline import provenance as p

    p.commit = lambda: "abc"
    folder = Path(build) / "figures"
    for i in range(n):
        _save(folder, f"{prefix}{i}", prefix.encode())


def test_concurrent_writers_keep_every_entry(figures):
    ctx = multiprocessing.get_context("fork")
    procs = [ctx.Process(target=_writer, args=(str(figures.parent), p, 15)) for p in ("a", "b")]
    for p in procs:
        p.start()
    for p in procs:
        p.join(60)
    assert [p.exitcode for p in procs] == [0, 0]
    manifest = provenance.read_manifest()
    assert len(manifest) == 30
    assert not list(figures.glob("*.tmp"))


def test_corrupt_manifest_is_set_aside_and_rebuilt(figures):
    _save(figures, "one")
    text = (figures / "manifest.json").read_text()
    (figures / "manifest.json").write_text(text[: len(text) // 2])  # truncated
    with pytest.warns(UserWarning, match="corrupt"):
        _save(figures, "two")
    assert set(provenance.read_manifest()) == {"two"}
    assert (figures / "manifest.json.corrupt").exists()
    (figures / "manifest.json").write_text("[1, 2]")
    with pytest.warns(UserWarning, match="not a JSON object"):
        assert provenance.read_manifest() == {}


def test_manifest_is_strict_json(figures):
    with pytest.raises(ValueError, match=r"parameters\['spread'\]=nan is not finite"):
        provenance.set_context("04_rbf", {"spread": float("nan")})
    with pytest.raises(ValueError, match=r"parameters\['x'\]=\[inf\] is not finite"):
        provenance.set_context("04_rbf", {"x": [float("inf")]})
    with pytest.raises(TypeError, match="not a JSON value"):
        provenance.set_context("04_rbf", {"x": object()})
    with pytest.raises(TypeError, match="must be a dict"):
        provenance.set_context("04_rbf", [("x", 1)])
    provenance.set_context("04_rbf", {"spread": 2.0, "seeds": (0, 1)})
    _save(figures, "fig")
    text = (figures / "manifest.json").read_text()

    def refuse(name):
        raise ValueError(name)

    entry = json.loads(text, parse_constant=refuse)["fig"]
    assert entry["parameters"] == {"spread": 2.0, "seeds": [0, 1]}
    (figures / "manifest.json").write_text('{"fig": {"parameters": {"x": NaN}}}')
    with pytest.warns(UserWarning, match="corrupt"):
        assert provenance.read_manifest() == {}


class _Shell:
    kernel = object()

    def __init__(self):
        self.events = types.SimpleNamespace(register=lambda event, func: None)


def _cell(success):
    return types.SimpleNamespace(success=success)


def test_a_failed_run_writes_neither_figures_nor_manifest(figures, monkeypatch):
    provenance.set_context("03_mlp", {"seed": 0})
    _save(figures, "fig", b"good")
    before = (figures / "manifest.json").read_text()
    monkeypatch.setattr(provenance, "_kernel", lambda: _Shell())
    provenance.set_context("03_mlp", {"seed": 1})
    _save(figures, "fig", b"bad run")
    _save(figures, "other", b"bad run")
    assert (figures / "fig.png").read_bytes() == b"good"  # staged, not yet in place
    provenance._after_cell(_cell(False))
    assert provenance.finish() == 0
    assert (figures / "manifest.json").read_text() == before
    assert (figures / "fig.png").read_bytes() == b"good" and not (figures / "other.png").exists()
    assert not list(figures.glob(".staging-*"))


def test_a_run_that_finishes_commits_its_figures(figures, monkeypatch):
    monkeypatch.setattr(provenance, "_kernel", lambda: _Shell())
    provenance.set_context("03_mlp", {"seed": 1})
    _save(figures, "fig", b"new")
    provenance._after_cell(_cell(True))
    assert not (figures / "fig.png").exists()
    assert provenance.finish() == 1
    assert (figures / "fig.png").read_bytes() == b"new"
    assert provenance.read_manifest()["fig"]["parameters"] == {"seed": 1}
    assert not list(figures.glob(".staging-*"))


def test_a_notebook_run_commits_its_figures_when_the_kernel_exits(tmp_path, monkeypatch):
    import nbformat

    from tricept_nb.pipeline.notebook import run_notebook

    monkeypatch.setenv("TRICEPT_BUILD", str(tmp_path / "build"))
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell(
        "import matplotlib.pyplot as plt\nfrom tricept_nb.pipeline import provenance\n"
        "from tricept_nb.display.figures import save_figure\n"
        "provenance.set_context('x', {'run': 1})\nsaved = save_figure(plt.figure(), 'f')\n"
        "print(saved.exists())")]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nbformat.write(nb, tmp_path / "n.ipynb")
    out = run_notebook(tmp_path / "n.ipynb", tmp_path / "o.ipynb", kernel_name="python3")
    assert out.cells[0].outputs[0]["text"].strip() == "False"  # staged until the run finishes
    figures = tmp_path / "build" / "figures"
    assert (figures / "f.png").exists() and not list(figures.glob(".staging-*"))
    assert json.loads((figures / "manifest.json").read_text())["f"]["parameters"] == {"run": 1}
