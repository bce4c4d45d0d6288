"""The words a verdict may use and the one rule that chooses among them, defined once.

The reproduction report, the landing page and every chapter take their verdicts from here, so
the same claim cannot be "does not hold" in one place and "differs" in another. What qualifies
a verdict (by how much, under which choice) goes beside it, not in it.

Every verdict is chosen by :func:`judge` from the *evidence* of its row, a dict whose
``"kind"`` says what was compared (:data:`KINDS`); :data:`RULE` states the rule in words for
the report page. The paper reports one run of each experiment, so a printed outcome of a run
is judged against the distribution of ours: it is *reproduced* when one run of ours could
plausibly have printed it — a number inside the 5–95 % band of our runs, a yes/no outcome
seen in at least 5 % of them — and the band is narrow enough to say so (at most a factor
:data:`MAX_BAND_RATIO` wide; a wider band cannot tell the paper's value from one a hundred
times larger, and the row is *not testable*).
"""

from __future__ import annotations

import math

import numpy as np

from ..validation import ParameterTypeError, check_real, check_real_sequence

__all__ = ["REPRODUCED", "DIFFERS", "WRONG", "NOT_TESTABLE", "USED", "MATCHED", "VERDICTS", "KINDS", "RULE",
           "BAND", "MAX_BAND_RATIO", "check_verdict", "claim_verdict", "band_side", "band_verdict", "judge",
           "side_phrase"]

#: What the paper prints or claims, and this companion computes the same (within the printed
#: precision, or as a plausible draw of its runs: :data:`RULE`).
REPRODUCED = "reproduced"
#: This companion computes something else; the printed value may still hold for the paper's
#: unpublished data, geometry or software.
DIFFERS = "differs"
#: Contradicted by mathematics or by the paper itself, whatever its data.
WRONG = "cannot be right as printed"
#: Nothing to compute (a scheme, an unstated quantity), or our runs spread too widely to tell.
NOT_TESTABLE = "not testable"
#: A definition or a setting of the paper, used as printed: there is nothing it could fail.
USED = "used as stated"
#: A printed value the reconstruction was fitted to: it agrees by construction, not as a test.
MATCHED = "matched by construction"

#: Every verdict word, with what it means.
VERDICTS = {
    REPRODUCED: "this companion computes what the paper prints or claims",
    DIFFERS: "this companion computes something else; the paper's unpublished inputs may explain it",
    WRONG: "contradicted by mathematics or by the paper itself",
    NOT_TESTABLE: "nothing to compute, or our runs spread too widely to tell",
    USED: "a definition or setting of the paper, used as printed",
    MATCHED: "a printed value the reconstruction was fitted to",
}

#: The quantiles of the band a printed value of one run is held against, and the least share of
#: our runs a printed yes/no outcome must be seen in.
BAND = (0.05, 0.95)
#: The widest band (its upper quantile over its lower) that can still reproduce a number.
MAX_BAND_RATIO = 10.0

#: What a row's evidence may be, by its ``"kind"``, with the keys it needs.
KINDS = {
    "definition": (),
    "fitted": (),
    "erratum": (),
    "untestable": (),
    "claim": ("holds",),
    "value": ("printed", "ours", "tolerance"),
    "band": ("printed", "runs"),
    "share": ("holds",),
}

#: The rule of :func:`judge`, in words (the report page shows it).
RULE = (
    f"A definition or setting of the paper is *{USED}*; a printed value the reconstruction was "
    f"fitted to is *{MATCHED}*; one that mathematics or the paper itself contradicts *{WRONG}*; "
    f"a quantity with nothing to compute *{NOT_TESTABLE}*. A number fixed by the computation "
    f"(a table cell, a sample count) is *{REPRODUCED}* when ours agrees within the printed "
    f"precision, else it *{DIFFERS}*. The paper reports one run of each experiment, so a number "
    f"a run prints (an MSE) is held against the band from the {BAND[0] * 100:g} % to the {BAND[1] * 100:g} % "
    f"quantile of our runs (seeds, trainlm's two scalings, row orders): *{REPRODUCED}* when it lies "
    f"inside (or at its edge) and the band spans at most a factor {MAX_BAND_RATIO:g}, *{NOT_TESTABLE}* "
    f"when it lies inside a wider band (our runs cannot tell it from a value {MAX_BAND_RATIO:g} "
    f"times larger), *{DIFFERS}* outside. A yes/no outcome of a run (a plateau, a breakpoint, a "
    f"share of errors below a level) is *{REPRODUCED}* when at least {BAND[0] * 100:g} % of our runs show "
    f"it — the same margin — else it *{DIFFERS}*. A claim about the method (speed, accuracy) is "
    f"*{REPRODUCED}* when our measurement bears it out, else it *{DIFFERS}*."
)


def check_verdict(word: str) -> str:
    """``word`` if it is one of :data:`VERDICTS`, else a ValueError naming the allowed words."""
    if not isinstance(word, str) or word not in VERDICTS:
        raise ValueError(f"verdict={word!r} must be one of {tuple(VERDICTS)}")
    return word


def claim_verdict(holds: bool) -> str:
    """The verdict on a claim that was checked: :data:`REPRODUCED` if it holds, else
    :data:`DIFFERS`."""
    if not isinstance(holds, bool):
        raise TypeError(f"holds={holds!r} must be a bool")
    return REPRODUCED if holds else DIFFERS


def band_side(printed: float, runs, quantiles=BAND) -> str:
    """Where ``printed`` lies against ``runs``: ``"inside"`` the band of the two quantiles,
    ``"below"`` or ``"above"`` it; ``"at the edge"`` of it when the two halves of ``runs`` (its
    even and odd positions) put it on different sides than the whole does.

    Parameters
    ----------
    printed : float
    runs : array-like, shape (n_runs,)
        At least 4 runs.
    quantiles : (float, float)
    """
    printed = check_real(printed, "printed")
    values = np.asarray(check_real_sequence(runs, "runs"))
    if values.size < 4:
        raise ValueError(f"runs has {values.size} values: at least 4 are needed to split it in halves")
    lo, hi = check_real_sequence(quantiles, "quantiles", length=2, minimum=0.0, maximum=1.0)
    if not lo < hi:
        raise ValueError(f"quantiles={quantiles!r} must be increasing")

    def side(v):
        q_lo, q_hi = np.quantile(v, [lo, hi])
        return "below" if printed < q_lo else ("above" if printed > q_hi else "inside")

    sides = {side(values), side(values[0::2]), side(values[1::2])}
    return sides.pop() if len(sides) == 1 else "at the edge"


def side_phrase(side: str) -> str:
    """How a sentence or table says where a printed number lies against a band: ``"inside"``
    and ``"at the edge"`` read alike (``"inside or at the edge of"``), as their verdict is the
    same and which of the two a value near a quantile gets is the machine's rounding draw."""
    if side not in ("inside", "at the edge", "below", "above"):
        raise ValueError(f"side={side!r} must be 'inside', 'at the edge', 'below' or 'above'")
    return "inside or at the edge of" if side in ("inside", "at the edge") else side


def band_verdict(side: str, lo: float, hi: float) -> str:
    """The verdict on a printed number that lies on ``side`` (:func:`band_side`) of the band
    ``[lo, hi]`` of our runs: :data:`RULE`."""
    if side not in ("inside", "at the edge", "below", "above"):
        raise ValueError(f"side={side!r} must be 'inside', 'at the edge', 'below' or 'above'")
    lo, hi = check_real(lo, "lo"), check_real(hi, "hi")
    if side in ("below", "above"):
        return DIFFERS
    narrow = lo > 0 and hi / lo <= MAX_BAND_RATIO or lo == hi
    return REPRODUCED if narrow else NOT_TESTABLE


def judge(evidence: dict) -> str:
    """The verdict of one row, from its evidence, by :data:`RULE`.

    Parameters
    ----------
    evidence : dict
        ``{"kind": k, ...}`` with ``k`` one of :data:`KINDS` and the keys that kind needs:
        ``holds`` a bool (``"claim"``) or a sequence of bools, one per run (``"share"``);
        ``printed``, ``ours`` and ``tolerance`` numbers (``"value"``); ``printed`` and ``runs``,
        the values of our runs (``"band"``).
    """
    if not isinstance(evidence, dict) or evidence.get("kind") not in KINDS:
        raise ParameterTypeError(f"evidence={evidence!r:.120} must be a dict with a 'kind' among {tuple(KINDS)}")
    kind = evidence["kind"]
    missing = [k for k in KINDS[kind] if k not in evidence]
    if missing:
        raise ValueError(f"evidence of kind {kind!r} lacks {missing}")
    if kind in ("definition", "fitted", "erratum", "untestable"):
        return {"definition": USED, "fitted": MATCHED, "erratum": WRONG, "untestable": NOT_TESTABLE}[kind]
    if kind == "claim":
        if not isinstance(evidence["holds"], bool):
            raise ParameterTypeError(f"evidence holds={evidence['holds']!r} must be a bool")
        return claim_verdict(evidence["holds"])
    if kind == "value":
        printed = check_real(evidence["printed"], "evidence printed")
        ours = check_real(evidence["ours"], "evidence ours")
        tolerance = check_real(evidence["tolerance"], "evidence tolerance", minimum=0.0)
        return REPRODUCED if math.isclose(ours, printed, rel_tol=0.0, abs_tol=tolerance) else DIFFERS
    if kind == "band":
        runs = check_real_sequence(evidence["runs"], "evidence runs")
        lo, hi = np.quantile(runs, BAND)
        return band_verdict(band_side(evidence["printed"], runs), float(lo), float(hi))
    holds = evidence["holds"]
    if isinstance(holds, (str, bytes)) or not hasattr(holds, "__len__") or not len(holds):
        raise ParameterTypeError(f"evidence holds={holds!r:.80} must be a non-empty sequence of bools, one per run")
    if not all(isinstance(h, (bool, np.bool_)) for h in holds):
        raise ParameterTypeError(f"evidence holds={holds!r:.80} must hold bools only")
    return REPRODUCED if float(np.mean(holds)) >= BAND[0] else DIFFERS
