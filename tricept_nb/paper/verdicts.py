"""The words a verdict may use, defined once: the reproduction report and every chapter take
them from here, so the same claim cannot be "does not hold" in one place and "differs" in
another. What qualifies a verdict (by how much, under which choice) goes beside it, not in it.
"""

from __future__ import annotations

__all__ = ["REPRODUCED", "DIFFERS", "WRONG", "NOT_TESTABLE", "VERDICTS", "check_verdict", "claim_verdict"]

#: What the paper prints or claims, and this companion computes the same (within the stated
#: tolerance, or inside the range its numerical choices give).
REPRODUCED = "reproduced"
#: This companion computes something else; the printed value may still hold for the paper's
#: unpublished data, geometry or software.
DIFFERS = "differs"
#: Contradicted by mathematics or by the paper itself, whatever its data.
WRONG = "cannot be right as printed"
#: Nothing to compute: a scheme, a definition without a number, an unstated quantity.
NOT_TESTABLE = "not testable"

#: Every verdict word, with what it means.
VERDICTS = {
    REPRODUCED: "this companion computes what the paper prints or claims",
    DIFFERS: "this companion computes something else; the paper's unpublished inputs may explain it",
    WRONG: "contradicted by mathematics or by the paper itself",
    NOT_TESTABLE: "nothing to compute",
}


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
