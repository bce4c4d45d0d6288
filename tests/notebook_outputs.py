"""The committed notebooks against the ones ``make notebooks`` just executed, cell by cell.

nbval executes every notebook a second time to compare it with its committed outputs; this
compares the committed outputs with those of the run ``make notebooks`` already made, with the
same rules: every code cell's outputs, grouped by kind (each stream, each MIME type), images
excepted, after the sanitizer patterns of ``notebooks/sanitize.cfg``; cells tagged
``nbval-ignore-output`` (or starting ``# NBVAL_IGNORE_OUTPUT``) are not compared, cells tagged
``nbval-skip`` neither. ``make nbval`` still runs nbval itself.
"""

from __future__ import annotations

import json
import re
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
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


def differences(committed: Path, executed: Path, patterns=None) -> list[str]:
    """What differs between the two notebooks' outputs, one message per cell (empty: none)."""
    patterns = sanitizers() if patterns is None else patterns
    ref = json.loads(committed.read_text(encoding="utf-8"))["cells"]
    new = json.loads(executed.read_text(encoding="utf-8"))["cells"]
    code_ref = [c for c in ref if c["cell_type"] == "code"]
    code_new = [c for c in new if c["cell_type"] == "code"]
    if len(code_ref) != len(code_new):
        return [f"{len(code_ref)} code cells committed, {len(code_new)} executed"]
    found = []
    # The executed copy carries papermill's injected-parameters cell only when parameters were given.
    for k, (a, b) in enumerate(zip(code_ref, code_new, strict=True)):
        if _text(a["source"]) != _text(b["source"]):
            found.append(f"code cell {k}: the source differs (re-execute and commit the notebook)")
            continue
        if _ignored(a):
            continue
        fa, fb = _flatten(a.get("outputs", []), patterns), _flatten(b.get("outputs", []), patterns)
        if fa != fb:
            keys = sorted(set(fa) | set(fb))
            diff = [key for key in keys if fa.get(key) != fb.get(key)]
            detail = "; ".join(f"{key}: committed {str(fa.get(key))[:300]!r} vs executed {str(fb.get(key))[:300]!r}"
                               for key in diff[:2])
            found.append(f"code cell {k}: outputs differ in {diff}: {detail}")
    return found
