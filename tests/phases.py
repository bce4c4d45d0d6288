"""The table of phases that ``make test`` prints at its end: what ran, when, and how long.

Usage: ``python tests/phases.py [FOLDER]`` (default ``build/phases``).

The Makefile's recipes write, for each phase NAME, ``NAME.start`` and ``NAME.end`` into FOLDER,
each holding the wall-clock time in seconds (``date +%s.%N``); ``make test`` empties the folder
when it starts. A phase with a start but no end failed or was cut short. The table lists the
phases in the order they started, with their start and end in seconds from the first start, so
a slow step, and which steps ran beside which, shows itself. Standard library only: it runs in
a few tens of milliseconds and changes nothing.

Where the Makefile could read ``/proc/stat`` (Linux), FOLDER also holds ``test.cpu.start`` and
``test.cpu.end``, the machine's CPU counters when make test started and ended, and a line under
the table gives the core-seconds between them: busy, idle, and stolen (the time a virtual
machine's host gave its cores to other machines). A run that is slow with much stolen time, or
with the same work taking more busy time than before, was slowed by the machine, not by a step.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

#: Labels of the phases the Makefile records; any other name is shown as it is.
LABELS = {
    "test": "make test, in all",
    "install": "install (make install)",
    "unit": "unit tests",
    "wheel": "wheel test",
    "outputs": "outputs comparison",
    "readme": "readme check",
    "book": "book (jupyter-book -W)",
    "book-checks": "book checks (HTML)",
    "browser": "browser check (book)",
    "lab": "lab check (JupyterLab)",
}
NOTEBOOK = "notebook-"
TOTAL = "test"


def _read(path: Path) -> float | None:
    try:
        return float(path.read_text().strip())
    except (OSError, ValueError):
        return None


def read_phases(folder: Path) -> dict[str, tuple[float, float | None]]:
    """name → (start, end or None), for every phase in ``folder`` that has a start."""
    phases = {}
    for start_file in folder.glob("*.start"):
        name = start_file.name[: -len(".start")]
        start = _read(start_file)
        if start is not None:
            phases[name] = (start, _read(folder / f"{name}.end"))
    return phases


def table(phases: dict[str, tuple[float, float | None]]) -> str:
    """The phases as a text table, in the order they started; the notebooks on one line (from
    the first start to the last end), each chapter indented below it; make test as a whole last."""
    if not phases:
        return ""
    chapters = sorted(((t, n[len(NOTEBOOK):]) for n, t in phases.items() if n.startswith(NOTEBOOK)))
    steps = sorted((t, LABELS.get(n, n)) for n, t in phases.items() if not n.startswith(NOTEBOOK) and n != TOTAL)
    if chapters:
        ends = [end for (_, end), _ in chapters]
        span = (chapters[0][0][0], None if None in ends else max(ends))
        steps = sorted([*steps, (span, f"notebooks ({len(chapters)})")])
    t0 = min(start for start, _ in phases.values())
    rows = []
    for times, label in steps:
        rows.append((label, times))
        if label.startswith("notebooks ("):
            rows += [("  " + name, t) for t, name in chapters]
    if TOTAL in phases:
        rows.append((LABELS[TOTAL], phases[TOTAL]))
    header = ("phase", "from s", "to s", "wall s")
    cells = [header] + [(label, f"{start - t0:.1f}", "-" if end is None else f"{end - t0:.1f}",
                         "unfinished" if end is None else f"{end - start:.1f}") for label, (start, end) in rows]
    width = [max(len(c[i]) for c in cells) for i in range(4)]
    lines = ["  ".join([c[0].ljust(width[0])] + [v.rjust(w) for v, w in zip(c[1:], width[1:], strict=True)])
             for c in cells]
    lines.insert(1, "-" * len(lines[0]))
    return "\n".join(lines)


#: Fields of /proc/stat's ``cpu`` line, in its order (USER_HZ ticks).
CPU_FIELDS = ("user", "nice", "system", "idle", "iowait", "irq", "softirq", "steal")


def read_cpu(path: Path) -> dict[str, int] | None:
    """The counters of a saved ``/proc/stat`` ``cpu`` line, or None if there is none."""
    try:
        parts = path.read_text().split()
    except OSError:
        return None
    if len(parts) < 1 + len(CPU_FIELDS) or parts[0] != "cpu":
        return None
    try:
        return dict(zip(CPU_FIELDS, map(int, parts[1:1 + len(CPU_FIELDS)]), strict=True))
    except ValueError:
        return None


def cpu_summary(start: dict[str, int], end: dict[str, int], hz: float = 100.0) -> str:
    """Core-seconds busy, idle and stolen from ``start`` to ``end`` (``read_cpu``'s counters, in
    ticks of ``1/hz`` s)."""
    d = {k: (end[k] - start[k]) / hz for k in CPU_FIELDS}
    busy = d["user"] + d["nice"] + d["system"] + d["irq"] + d["softirq"]
    idle = d["idle"] + d["iowait"]
    total = busy + idle + d["steal"]
    if total <= 0:
        return ""
    return (f"CPU while it ran (all cores): {busy:.0f} core-s busy, {idle:.0f} idle, {d['steal']:.0f} stolen by "
            f"the host ({100 * d['steal'] / total:.0f} % of the cores' time)")


def main(argv: list[str]) -> int:
    folder = Path(argv[0]) if argv else Path(__file__).resolve().parents[1] / "build" / "phases"
    text = table(read_phases(folder))
    if text:
        print("make test: its phases (wall-clock seconds)")
        print(text)
        start, end = read_cpu(folder / "test.cpu.start"), read_cpu(folder / "test.cpu.end")
        if start and end:
            hz = os.sysconf("SC_CLK_TCK") if hasattr(os, "sysconf") else 100
            line = cpu_summary(start, end, float(hz))
            if line:
                print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
