import pytest

from tricept_nb.report import readme


def test_replace_block_rewrites_only_between_the_markers():
    text = f"# x\n\n## Headline results\n\n{readme.BEGIN}\n- old\n{readme.END}\n\n## After\nkept\n"
    new = readme.replace_block(text, "- new\n")
    assert new == f"# x\n\n## Headline results\n\n{readme.BEGIN}\n- new\n{readme.END}\n\n## After\nkept\n"
    with pytest.raises(ValueError, match="no generated block"):
        readme.replace_block("# x\n", "- new\n")


def test_check_fails_on_a_stale_readme(tmp_path, monkeypatch, capsys):
    path = tmp_path / "README.md"
    path.write_text(f"{readme.BEGIN}\n- MLP 6.7e-9, typed by hand\n{readme.END}\n", encoding="utf-8")
    monkeypatch.setattr(readme, "headline_markdown", lambda results=None: "- MLP 3.2e-9, from the results\n")
    assert readme.main(["--check", "--readme", str(path)]) == 1
    assert "stale" in capsys.readouterr().err
    assert readme.main(["--readme", str(path)]) == 0
    assert "3.2e-9, from the results" in path.read_text(encoding="utf-8")
    assert readme.main(["--check", "--readme", str(path)]) == 0


def test_the_committed_readme_has_the_block():
    text = readme.README.read_text(encoding="utf-8")
    assert text.count(readme.BEGIN) == 1 and text.count(readme.END) == 1


def test_check_compares_words_and_tolerates_a_machine_s_numbers(tmp_path, monkeypatch):
    from tricept_nb.report import readme

    monkeypatch.setattr(readme, "headline_markdown", lambda: "- **Networks** RBF 2.1e-08 – 5.6e-05 (paper 8.87e-10, below).\n")
    path = tmp_path / "README.md"
    body = "intro\n\n" + readme.BEGIN + "\n- **Networks** RBF {} – 5.6e-05 (paper 8.87e-10, {}).\n" + readme.END + "\n"
    path.write_text(body.format("2.3e-08", "below"), encoding="utf-8")
    assert readme.main(["--check", "--readme", str(path)]) == 0
    path.write_text(body.format("2.1e-08", "inside"), encoding="utf-8")
    assert readme.main(["--check", "--readme", str(path)]) == 1
