"""The one verdict rule: every kind of evidence on both sides of its thresholds."""

import numpy as np
import pytest

from tricept_nb.paper import verdicts as v


def test_kinds_without_a_measurement_map_to_their_own_words():
    assert v.judge({"kind": "definition"}) == v.USED
    assert v.judge({"kind": "fitted"}) == v.MATCHED
    assert v.judge({"kind": "erratum"}) == v.WRONG
    assert v.judge({"kind": "untestable"}) == v.NOT_TESTABLE
    assert v.judge({"kind": "claim", "holds": True}) == v.REPRODUCED
    assert v.judge({"kind": "claim", "holds": False}) == v.DIFFERS


def test_a_value_is_reproduced_within_its_tolerance_only():
    assert v.judge({"kind": "value", "printed": 530.0, "ours": 530.04, "tolerance": 0.05}) == v.REPRODUCED
    assert v.judge({"kind": "value", "printed": 530.0, "ours": 530.06, "tolerance": 0.05}) == v.DIFFERS
    assert v.judge({"kind": "value", "printed": 4818, "ours": 4818, "tolerance": 0}) == v.REPRODUCED


def test_a_printed_number_against_the_band_of_our_runs():
    narrow = np.linspace(1.0, 3.0, 40)  # 5–95 %: 1.1 – 2.9, a factor 2.6
    assert v.judge({"kind": "band", "printed": 2.0, "runs": narrow}) == v.REPRODUCED
    assert v.judge({"kind": "band", "printed": 0.5, "runs": narrow}) == v.DIFFERS
    assert v.judge({"kind": "band", "printed": 3.5, "runs": narrow}) == v.DIFFERS
    wide = np.geomspace(1e-3, 1.0, 40)  # 5–95 %: a factor of about 500
    assert v.judge({"kind": "band", "printed": 0.03, "runs": wide}) == v.NOT_TESTABLE
    assert v.judge({"kind": "band", "printed": 1e-4, "runs": wide}) == v.DIFFERS
    # The width cap itself: a band of exactly ten reproduces, a wider one cannot.
    assert v.band_verdict("inside", 1.0, 10.0) == v.REPRODUCED
    assert v.band_verdict("inside", 1.0, 10.5) == v.NOT_TESTABLE
    assert v.band_verdict("at the edge", 2.0, 3.0) == v.REPRODUCED
    assert v.band_verdict("below", 2.0, 3.0) == v.DIFFERS


def test_a_yes_no_outcome_needs_five_percent_of_the_runs():
    assert v.judge({"kind": "share", "holds": [True] + [False] * 19}) == v.REPRODUCED  # 5 %
    assert v.judge({"kind": "share", "holds": [True] + [False] * 20}) == v.DIFFERS  # 4.8 %
    assert v.judge({"kind": "share", "holds": [False] * 5}) == v.DIFFERS
    assert v.judge({"kind": "share", "holds": np.array([True, True])}) == v.REPRODUCED


def test_the_band_side_of_a_value_near_a_quantile_is_at_the_edge():
    runs = np.arange(100.0)
    assert v.band_side(50.0, runs) == "inside"
    assert v.band_side(-1.0, runs) == "below" and v.band_side(200.0, runs) == "above"
    # 94.07: above the 95 % quantile of all runs (94.05) and of the even ones (93.1), not of
    # the odd ones (94.1).
    assert v.band_side(94.07, runs) == "at the edge"


@pytest.mark.parametrize(("evidence", "match"), [
    ({"kind": "guess"}, "must be a dict with a 'kind'"),
    ("reproduced", "must be a dict"),
    ({"kind": "band", "printed": 1.0}, r"lacks \['runs'\]"),
    ({"kind": "share", "holds": []}, "non-empty sequence of bools"),
    ({"kind": "share", "holds": [1, 0]}, "bools only"),
    ({"kind": "value", "printed": 1.0, "ours": float("nan"), "tolerance": 0.1}, "evidence ours=nan must be finite"),
    ({"kind": "band", "printed": 1.0, "runs": [1.0, 2.0]}, "at least 4"),
])
def test_bad_evidence_is_refused_by_name(evidence, match):
    with pytest.raises(ValueError, match=match):
        v.judge(evidence)


def test_the_rule_is_stated_with_its_numbers():
    assert "5 % to the 95 % quantile" in v.RULE and f"a factor {v.MAX_BAND_RATIO:g}" in v.RULE
    for word in v.VERDICTS:
        assert f"*{word}*" in v.RULE


def test_inside_and_at_the_edge_read_alike():
    # Their verdict is the same, and which of the two a value near a quantile gets is rounding's.
    assert v.side_phrase("inside") == v.side_phrase("at the edge") == "inside or at the edge of"
    assert v.side_phrase("below") == "below" and v.side_phrase("above") == "above"
    with pytest.raises(ValueError, match="side='near'"):
        v.side_phrase("near")
