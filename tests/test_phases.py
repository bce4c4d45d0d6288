"""make test's table of phases (tests/phases.py): the order and times of its rows, and the CPU
line under it."""

from pathlib import Path

from phases import cpu_summary, main, read_cpu, read_phases, table


def _write(folder: Path, name: str, start: float, end: float | None = None) -> None:
    (folder / f"{name}.start").write_text(f"{start}\n")
    if end is not None:
        (folder / f"{name}.end").write_text(f"{end}\n")


def test_phases_are_listed_in_the_order_they_started_with_the_chapters_under_the_notebooks(tmp_path):
    _write(tmp_path, "test", 100.0, 200.0)
    _write(tmp_path, "install", 100.5, 110.0)
    _write(tmp_path, "notebook-04_rbf", 110.0, 180.0)
    _write(tmp_path, "notebook-01_kinematics", 120.0, 125.5)
    _write(tmp_path, "unit", 110.2, 150.0)
    _write(tmp_path, "book", 180.0)  # failed: no end
    lines = table(read_phases(tmp_path)).splitlines()
    labels = [line.rsplit(maxsplit=3)[0] for line in lines[2:]]
    assert labels == ["install (make install)", "notebooks (2)", "  04_rbf", "  01_kinematics", "unit tests",
                      "book (jupyter-book -W)", "make test, in all"]
    rows = {line.rsplit(maxsplit=3)[0].strip(): line.split() for line in lines[2:]}
    assert rows["notebooks (2)"][-3:] == ["10.0", "80.0", "70.0"]
    assert rows["01_kinematics"][-1] == "5.5"
    assert rows["book (jupyter-book -W)"][-2:] == ["-", "unfinished"]


def _stat(folder: Path, name: str, user, system, idle, steal) -> None:
    (folder / name).write_text(f"cpu  {user} 0 {system} {idle} 0 0 0 {steal} 0 0\n")


def test_the_cpu_line_gives_busy_idle_and_stolen_core_seconds(tmp_path, capsys):
    _write(tmp_path, "test", 0.0, 10.0)
    _stat(tmp_path, "test.cpu.start", 1000, 100, 5000, 50)
    _stat(tmp_path, "test.cpu.end", 2500, 200, 5200, 250)  # +16 s busy, +2 idle, +2 stolen at 100 Hz
    start, end = read_cpu(tmp_path / "test.cpu.start"), read_cpu(tmp_path / "test.cpu.end")
    assert end["steal"] - start["steal"] == 200
    assert cpu_summary(start, end) == ("CPU while it ran (all cores): 16 core-s busy, 2 idle, 2 stolen by the host "
                                       "(10 % of the cores' time)")
    assert main([str(tmp_path)]) == 0
    assert "stolen by the host" in capsys.readouterr().out


def test_no_cpu_line_without_both_counters(tmp_path, capsys):
    _write(tmp_path, "test", 0.0, 10.0)
    _stat(tmp_path, "test.cpu.start", 1, 1, 1, 1)
    (tmp_path / "test.cpu.end").write_text("not a stat line\n")
    assert read_cpu(tmp_path / "test.cpu.end") is None and read_cpu(tmp_path / "missing") is None
    main([str(tmp_path)])
    out = capsys.readouterr().out
    assert "make test, in all" in out and "CPU while it ran" not in out
