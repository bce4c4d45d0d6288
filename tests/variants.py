"""The chapters under other machines' numerics: what each compared cell's outputs do there.

Usage (``make variants``; ``.ci/run`` runs one variant)::

    python tests/variants.py [--variants NAME,...] [--notebooks 03,04,...] [--compare-only] [--check]

Each variant is a set of environment variables that makes this machine round as another CPU
would (:data:`VARIANTS`): another OpenBLAS kernel, numpy's dispatch without AVX-512 or without
AVX2/FMA, glibc's libm without FMA. For each, every chapter (or those named) is executed with
papermill into ``build/variants/NAME/`` with a build folder of its own (``TRICEPT_BUILD``: its own
computation cache, figures and data; the cache key also holds the numerics, so nothing computed
under another variant is reused), two at a time, the report last. Then each executed chapter is
compared with the committed one as ``make test`` compares (``tests/notebook_outputs.py``), and
for every cell the tool records whether its words are equal and the smallest relative tolerance
its numbers need. It prints one line per cell whose numbers moved, writes
``build/variants/spread.json`` and ``build/variants/spread.md``, and with ``--check`` exits 1 when a
cell fails its declared class in ``notebooks/compare.toml``.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from notebook_outputs import ROOT, compare_notebooks  # noqa: E402

#: name → the environment that emulates another machine on this one.
VARIANTS = {
    # This machine as it is, in a build folder of its own (a reference run beside the others).
    "baseline": {},
    "openblas-prescott": {"OPENBLAS_CORETYPE": "Prescott"},
    "openblas-sandybridge": {"OPENBLAS_CORETYPE": "Sandybridge"},
    "openblas-haswell": {"OPENBLAS_CORETYPE": "Haswell"},
    # numpy 2.4 groups AVX2/FMA3 under X86_V3 and AVX-512 under X86_V4 (+ ICL, SPR).
    "numpy-avx2": {"NPY_DISABLE_CPU_FEATURES": "X86_V4 AVX512_ICL AVX512_SPR"},
    "numpy-x86-v2": {"NPY_DISABLE_CPU_FEATURES": "X86_V3 X86_V4 AVX512_ICL AVX512_SPR"},
    "libm-no-fma": {"GLIBC_TUNABLES": "glibc.cpu.hwcaps=-AVX2,-FMA"},
    # An AVX2 machine without AVX-512, as OpenBLAS and numpy see one (the kernel OpenBLAS picks there).
    "avx2-machine": {"NPY_DISABLE_CPU_FEATURES": "X86_V4 AVX512_ICL AVX512_SPR", "OPENBLAS_CORETYPE": "Haswell"},
}
OUT = ROOT / "build" / "variants"
REPORT = "15_report"


def _run(variant: str, notebook: Path, timeout: int) -> tuple[str, float, str]:
    folder = OUT / variant
    (folder / "notebooks").mkdir(parents=True, exist_ok=True)
    env = {**os.environ, "TRICEPT_BUILD": str(folder), "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1",
           "MKL_NUM_THREADS": "1", **VARIANTS[variant]}
    t0 = time.perf_counter()
    output = folder / "notebooks" / notebook.name
    proc = subprocess.run([sys.executable, "-m", "tricept_nb.pipeline.run", str(notebook), str(output),
                           "-k", "python3", "--timeout", str(timeout), "--skip-unchanged"],
                          env=env, cwd=ROOT, capture_output=True, text=True)
    err = "" if proc.returncode == 0 else (proc.stdout + proc.stderr).strip().splitlines()[-1:]
    return notebook.stem, time.perf_counter() - t0, "; ".join(err) if err else ""


def execute(variant: str, notebooks: list[Path], jobs: int, timeout: int) -> list[str]:
    """Execute ``notebooks`` under ``variant``, the report after the others; the errors."""
    first = [n for n in notebooks if n.stem != REPORT]
    last = [n for n in notebooks if n.stem == REPORT]
    errors = []
    for group in (first, last):
        with ThreadPoolExecutor(jobs) as pool:
            for stem, seconds, err in pool.map(lambda n: _run(variant, n, timeout), group):
                print(f"  {variant}: {stem} {seconds:.0f} s" + (f"  FAILED: {err}" if err else ""), flush=True)
                if err:
                    errors.append(f"{variant}: {stem}: {err}")
    return errors


def spreads(variants: list[str], notebooks: list[Path], against: Path | None = None) -> list[dict]:
    """One row per compared cell and variant: class, words equal, the tolerance its numbers need.
    Compared with the committed chapters, or with the executed ones in ``against``."""
    rows = []
    for variant in variants:
        for nb in notebooks:
            executed = OUT / variant / "notebooks" / nb.name
            reference = nb if against is None else against / nb.name
            if not executed.exists() or not reference.exists():
                continue
            try:
                cells = compare_notebooks(reference, executed)
            except ValueError as exc:
                rows.append({"variant": variant, "notebook": nb.stem, "cell": "-", "class": "-", "rtol": 0.0,
                             "words_equal": False, "rtol_needed": math.inf, "ok": False, "detail": str(exc)})
                continue
            for c in cells:
                rows.append({"variant": variant, "notebook": nb.stem, "cell": c.cell_id, "class": c.cls.kind,
                             "rtol": c.cls.rtol, "words_equal": c.words_equal, "rtol_needed": c.rtol_needed,
                             "ok": c.ok, "detail": c.detail})
    return rows


def summary(rows: list[dict]) -> str:
    """Markdown: each cell whose outputs moved under some variant, with the worst over variants."""
    cells: dict[tuple[str, str], list[dict]] = {}
    for r in rows:
        cells.setdefault((r["notebook"], r["cell"]), []).append(r)
    lines = ["| notebook | cell | class | declared rtol | needed rtol (max) | words equal | variants that moved | ok |",
             "|---|---|---|---:|---:|---|---|---|"]
    for (nb, cell), rs in sorted(cells.items()):
        moved = [r["variant"] for r in rs if r["rtol_needed"] > 0 or not r["words_equal"]]
        if not moved:
            continue
        worst = max(r["rtol_needed"] for r in rs)
        lines.append(f"| {nb} | {cell} | {rs[0]['class']} | {rs[0]['rtol']:.1g} | {worst:.2g} | "
                     f"{'yes' if all(r['words_equal'] for r in rs) else 'NO'} | {', '.join(moved)} | "
                     f"{'yes' if all(r['ok'] for r in rs) else 'NO'} |")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--variants", default=",".join(v for v in VARIANTS if v != "baseline"),
                        help=f"comma-separated, of {', '.join(VARIANTS)}")
    parser.add_argument("--notebooks", default="", help="chapter numbers or stems, comma-separated (default: all)")
    parser.add_argument("--compare-only", action="store_true", help="compare the runs already in build/variants")
    parser.add_argument("--check", action="store_true", help="exit 1 when a cell fails its declared class")
    parser.add_argument("--against", type=Path, default=None,
                        help="compare with the executed chapters in this folder instead of the committed ones")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--timeout", type=int, default=900)
    args = parser.parse_args(argv)
    variants = [v for v in args.variants.split(",") if v]
    unknown = [v for v in variants if v not in VARIANTS]
    if unknown:
        parser.error(f"unknown variant(s) {unknown}: choose from {list(VARIANTS)}")
    notebooks = sorted((ROOT / "notebooks").glob("*.ipynb"))
    if args.notebooks:
        wanted = [w.strip() for w in args.notebooks.split(",") if w.strip()]
        chosen = [n for n in notebooks if any(n.stem == w or n.stem.split("_")[0] == w for w in wanted)]
        missing = [w for w in wanted if not any(n.stem == w or n.stem.split("_")[0] == w for n in chosen)]
        if missing:
            parser.error(f"no chapter {missing}: choose from {[n.stem for n in notebooks]}")
        notebooks = chosen
    errors = []
    if not args.compare_only:
        for variant in variants:
            print(f"variant {variant}: {VARIANTS[variant]}", flush=True)
            errors += execute(variant, notebooks, args.jobs, args.timeout)
    rows = spreads(variants, notebooks, args.against)
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "spread.json").write_text(json.dumps(rows, indent=1, default=str), encoding="utf-8")
    text = summary(rows)
    (OUT / "spread.md").write_text(text, encoding="utf-8")
    print(text)
    failed = [r for r in rows if not r["ok"]]
    for r in failed:
        print(f"FAILED {r['variant']}: {r['notebook']} cell {r['cell']} ({r['class']}): {r['detail']}")
    for e in errors:
        print(f"ERROR {e}")
    if args.check and (failed or errors):
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
