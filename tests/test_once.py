import subprocess
import sys

import once
import pytest


@pytest.fixture
def tree(tmp_path, monkeypatch):
    root = tmp_path / "repo"
    root.mkdir()
    subprocess.run(["git", "init", "-q"], cwd=root, check=True)
    (root / "a.py").write_text("x = 1\n")
    (root / ".gitignore").write_text("build/\n")
    monkeypatch.setattr(once, "ROOT", root)
    monkeypatch.setattr(once, "STAMPS", root / "build" / "checks")
    monkeypatch.delenv("RERUN", raising=False)
    return root


def _count(root):
    return len((root / "runs.txt").read_text()) if (root / "runs.txt").exists() else 0


def test_a_check_runs_once_per_set_of_inputs(tree, capsys, monkeypatch):
    log = tree / "runs.txt"
    command = ["--", sys.executable, "-c", f"open({str(log)!r}, 'a').write('x')"]
    assert once.main(["c", *command]) == 0 and _count(tree) == 1
    assert once.main(["c", *command]) == 0 and _count(tree) == 2  # runs.txt is in the tree: changed
    log.unlink()
    (tree / ".gitignore").write_text("build/\nruns.txt\n")
    assert once.main(["c", *command]) == 0 and _count(tree) == 1
    capsys.readouterr()
    assert once.main(["c", *command]) == 0 and _count(tree) == 1
    assert "c: passed before on the same inputs" in capsys.readouterr().out
    # A tracked file, an --input folder's content, or RERUN: run again.
    (tree / "a.py").write_text("x = 2\n")
    assert once.main(["c", *command]) == 0 and _count(tree) == 2
    out = tree / "build" / "html"
    out.mkdir(parents=True)
    (out / "i.html").write_text("<p>1</p>")
    assert once.main(["c", "--input", "build/html", *command]) == 0 and _count(tree) == 3
    assert once.main(["c", "--input", "build/html", *command]) == 0 and _count(tree) == 3
    (out / "i.html").write_text("<p>2</p>")
    assert once.main(["c", "--input", "build/html", *command]) == 0 and _count(tree) == 4
    monkeypatch.setenv("RERUN", "1")
    assert once.main(["c", "--input", "build/html", *command]) == 0 and _count(tree) == 5


def test_a_failed_check_is_not_recorded(tree):
    fail = ["--", sys.executable, "-c", "raise SystemExit(3)"]
    assert once.main(["f", *fail]) == 3
    assert not (tree / "build" / "checks" / "f.sha256").exists()
    assert once.main(["f", *fail]) == 3


def test_usage_errors(tree, capsys):
    assert once.main(["x"]) == 2
    assert once.main(["x", "--bogus", "p", "--", "true"]) == 2
    assert "unknown option '--bogus'" in capsys.readouterr().err
    assert once.main(["x", "--input", "--", "true"]) == 2
