"""The committed notebooks against the ones ``make notebooks`` just executed, cell by cell.

nbval executes every notebook a second time to compare it with its committed outputs; this
compares the committed outputs with those of the run ``make notebooks`` already made, with
nbval's grouping: every code cell's outputs by kind (each stream, each MIME type), images
excepted, after the sanitizer patterns of ``notebooks/sanitize.cfg``; cells tagged
``nbval-ignore-output`` (or starting ``# NBVAL_IGNORE_OUTPUT``) are not compared, cells tagged
``nbval-skip`` neither. ``make nbval`` still runs nbval itself.

Unlike nbval, numbers are compared as numbers. Each output is split into its words (everything
that is not a number, whitespace runs taken as one space) and its numbers; the words must be
equal, and the numbers are compared by the class that ``notebooks/compare.toml`` declares for
the cell (by notebook and cell id):

- ``exact`` (the default): every number as printed, character for character;
- ``robust``: within ``rtol`` of each other, relative, plus half a unit in the last printed
  digit of each (a value that moved by 1e-9 may still print one digit apart); integers (no
  decimal point, no exponent) within ``rtol`` only, so counts stay exact;
- ``rounding``: the numbers are one draw of what rounding decides (newrb, L-BFGS): not
  compared, only the words (and so every verdict and sentence around them).

``tests/variants.py`` measures the spread of every cell under other machines' numerics and
says which class and ``rtol`` each needs.
"""

from __future__ import annotations

import json
import math
import re
import tomllib
from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CLASSES_FILE = ROOT / "notebooks" / "compare.toml"
CLASSES = ("exact", "robust", "rounding")
SKIPPED_KEYS = {"metadata", "traceback", "prompt_number", "output_type", "name", "execution_count",
                "image/png", "image/jpeg", "image/svg+xml"}


def sanitizers(path: Path = ROOT / "notebooks" / "sanitize.cfg") -> list[tuple[str, str]]:
    """(regex, replacement) pairs of an nbval sanitizer file."""
    pairs, regex = [], None
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.startswith("regex:"):
            regex = line[len("regex:"):].strip()
        elif line.startswith("replace:") and regex is not None:
            pairs.append((regex, line[len("replace:"):].strip()))
            regex = None
    return pairs


def _text(value) -> str:
    return "".join(value) if isinstance(value, list) else value


def _ignored(cell) -> bool:
    tags = set(cell.get("metadata", {}).get("tags", []))
    source = _text(cell.get("source", "")).lstrip()
    return bool(tags & {"nbval-ignore-output", "nbval-skip"}) or source.startswith("# NBVAL_IGNORE_OUTPUT")


def _flatten(outputs, patterns) -> dict:
    out = defaultdict(list)

    def clean(s):
        if not isinstance(s, str):
            return s
        for regex, replace in patterns:
            s = re.sub(regex, replace, s)
        return s

    streams = defaultdict(str)
    for o in outputs:
        if o["output_type"] == "stream":
            # The kernel may send one print's text in one message or in several (timing):
            # the text of each stream is compared whole, as nbval coalesces streams.
            streams[o["name"]] += _text(o["text"])
            continue
        for key, value in o.items():
            if key == "data":
                for mime, v in value.items():
                    if mime not in SKIPPED_KEYS:
                        out[mime].append(clean(_text(v) if isinstance(v, (list, str)) else json.dumps(v, sort_keys=True)))
            elif key not in SKIPPED_KEYS:
                out[key].append(clean(json.dumps(value, sort_keys=True) if not isinstance(value, str) else value))
    for name, text in streams.items():
        out[name].append(clean(text))
    return dict(out)


#: A number as printed: sign, digits with an optional decimal point, optional exponent; not a
#: part of a word ("q1", "fig5b", "0x7f") or of a longer number.
_NUMBER = re.compile(r"(?<![\w.])[-+\u2212]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+\u2212]?\d+)?(?!\w)")


def split_numbers(text: str) -> tuple[list[str], list[str]]:
    """The words (the text between numbers, each whitespace run as one space) and the numbers."""
    words, numbers, pos = [], [], 0
    for m in _NUMBER.finditer(text):
        words.append(re.sub(r"\s+", " ", text[pos:m.start()]))
        numbers.append(m.group(0))
        pos = m.end()
    words.append(re.sub(r"\s+", " ", text[pos:]).rstrip())
    words[0] = words[0].lstrip()
    return words, numbers


def _value(token: str) -> float:
    return float(token.replace("\u2212", "-"))


def _half_unit(token: str) -> float:
    # Half a unit in the last printed digit; 0 for an integer.
    mantissa, _, exponent = token.replace("\u2212", "-").lower().partition("e")
    if "." not in mantissa and not exponent:
        return 0.0
    decimals = len(mantissa.split(".", 1)[1]) if "." in mantissa else 0
    return 0.5 * 10.0 ** (int(exponent or 0) - decimals)


def needed_rtol(a: str, b: str) -> float:
    """The smallest ``rtol`` under which the printed numbers ``a`` and ``b`` agree as the
    ``robust`` class compares them (0 when they are equal within their printed precision)."""
    if a == b:
        return 0.0
    va, vb = _value(a), _value(b)
    if math.isnan(va) or math.isnan(vb) or math.isinf(va) or math.isinf(vb):
        return math.inf
    excess = abs(va - vb) - _half_unit(a) - _half_unit(b)
    if excess <= 0:
        return 0.0
    scale = max(abs(va), abs(vb))
    return math.inf if scale == 0 else excess / scale


@dataclass(frozen=True)
class CellClass:
    """How one cell's numbers are compared: ``kind`` one of :data:`CLASSES`, ``rtol`` for robust."""

    kind: str = "exact"
    rtol: float = 0.0
    why: str = ""


def load_classes(path: Path = CLASSES_FILE) -> dict[tuple[str, str], CellClass]:
    """(notebook stem, cell id) → :class:`CellClass`, from ``notebooks/compare.toml``."""
    if not path.exists():
        return {}
    table = tomllib.loads(path.read_text(encoding="utf-8"))
    out = {}
    for notebook, cells in table.items():
        if not isinstance(cells, dict):
            raise ValueError(f"{path.name}: [{notebook}] must be a table of cell id = {{class = ...}}")
        for cell_id, spec in cells.items():
            kind = spec.get("class")
            if kind not in CLASSES:
                raise ValueError(f"{path.name}: {notebook}.{cell_id}: class={kind!r} must be one of {CLASSES}")
            rtol = float(spec.get("rtol", 0.0))
            if kind == "robust" and not 0 < rtol < 1e3:
                raise ValueError(f"{path.name}: {notebook}.{cell_id}: a robust cell needs 0 < rtol < 1000, got {rtol}")
            if not spec.get("why"):
                raise ValueError(f"{path.name}: {notebook}.{cell_id}: say why the cell is {kind} (why = ...)")
            out[(notebook, cell_id)] = CellClass(kind, rtol, spec["why"])
    return out


@dataclass(frozen=True)
class CellComparison:
    """One code cell's outputs, committed against executed."""

    index: int
    cell_id: str
    cls: CellClass
    words_equal: bool
    rtol_needed: float
    ok: bool
    detail: str


def _compare(fa: dict, fb: dict, cls: CellClass) -> tuple[bool, float, str]:
    # (words equal, rtol the numbers need, what differs first beyond the class; "" if nothing)
    keys = sorted(set(fa) | set(fb))
    needed, first = 0.0, ""
    for key in keys:
        ta, tb = fa.get(key), fb.get(key)
        if ta is None or tb is None or len(ta) != len(tb):
            return False, math.inf, f"{key}: committed {str(ta)[:300]!r} vs executed {str(tb)[:300]!r}"
        for x, y in zip(ta, tb, strict=True):
            if not isinstance(x, str) or not isinstance(y, str):
                if x != y:
                    return False, math.inf, f"{key}: committed {x!r} vs executed {y!r}"
                continue
            (wa, na), (wb, nb) = split_numbers(x), split_numbers(y)
            if wa != wb:
                at = next((k for k, (p, q) in enumerate(zip(wa, wb, strict=False)) if p != q), min(len(wa), len(wb)))
                return False, math.inf, (f"{key}: the words differ: committed {wa[at:at + 2]!r} vs executed "
                                         f"{wb[at:at + 2]!r} in {y[:200]!r}")
            for p, q in zip(na, nb, strict=True):
                if p == q:
                    continue
                r = needed_rtol(p, q)
                if r > needed:
                    needed = r
                if not first and (cls.kind == "exact" or (cls.kind == "robust" and r > cls.rtol)):
                    # An exact cell's numbers must print the same; a robust one's within rtol.
                    first = f"{key}: committed {p} vs executed {q} (relative {r:.2g}) in {y[:200]!r}"
    return True, needed, first


def compare_notebooks(committed: Path, executed: Path, patterns=None, classes=None) -> list[CellComparison]:
    """Every compared code cell of ``committed`` against ``executed`` (see the module docstring).

    Raises
    ------
    ValueError
        If the two do not have the same code cells with the same sources.
    """
    patterns = sanitizers() if patterns is None else patterns
    classes = load_classes() if classes is None else classes
    ref = json.loads(committed.read_text(encoding="utf-8"))["cells"]
    new = json.loads(executed.read_text(encoding="utf-8"))["cells"]
    code_ref = [c for c in ref if c["cell_type"] == "code"]
    code_new = [c for c in new if c["cell_type"] == "code"]
    if len(code_ref) != len(code_new):
        raise ValueError(f"{len(code_ref)} code cells committed, {len(code_new)} executed")
    out = []
    for k, (a, b) in enumerate(zip(code_ref, code_new, strict=True)):
        if _text(a["source"]) != _text(b["source"]):
            raise ValueError(f"code cell {k}: the source differs (re-execute and commit the notebook)")
        if _ignored(a):
            continue
        cell_id = a.get("id", str(k))
        cls = classes.get((committed.stem, cell_id), CellClass())
        fa, fb = _flatten(a.get("outputs", []), patterns), _flatten(b.get("outputs", []), patterns)
        if fa == fb:
            out.append(CellComparison(k, cell_id, cls, True, 0.0, True, ""))
            continue
        words, needed, detail = _compare(fa, fb, cls)
        ok = words and not detail
        out.append(CellComparison(k, cell_id, cls, words, needed, ok, detail))
    return out


def differences(committed: Path, executed: Path, patterns=None, classes=None) -> list[str]:
    """What differs between the two notebooks' outputs beyond each cell's class, one message per
    cell (empty: none)."""
    try:
        cells = compare_notebooks(committed, executed, patterns, classes)
    except ValueError as exc:
        return [str(exc)]
    return [f"code cell {c.index} (id {c.cell_id}, {c.cls.kind}"
            + (f", rtol {c.cls.rtol:g}" if c.cls.kind == "robust" else "") + f"): {c.detail}"
            for c in cells if not c.ok]
