"""No result typed by hand in the book's prose: every number comes from code (glue)."""

import pytest
from prose_numbers import ALLOWED, hand_typed_numbers, sources


def test_a_planted_number_is_caught():
    planted = "The MLP reaches an MSE of 3.2e-9, some 40 % below the paper, in 17 s."
    assert hand_typed_numbers(planted) == ["3.2e-9", "40 %", "17"]


def test_what_may_stay_typed():
    text = ("Equations (10)–(12) and (8), Figure 5b, Figures 5–7, 7(a)–(b), Table 1, Section 4.4, "
            "chapters 3, 4 and 6; the paper's 4818 samples, 222 epochs and 8.8e-5; a glued "
            "{glue:text}`mse:.3g`; math $q_1 = 2$; code `max_neurons=20`; a [link](https://doi.org/1);"
            " the 3-5-3 network, radbas 0.8326.")
    assert hand_typed_numbers(text) == []
    assert all(reason for reason in ALLOWED.values())


def test_references_keep_their_bibliography():
    entry = "S. Chen, C. Cowan, P. Grant, IEEE Trans. Neural Networks 2(2), 302–309, 1991."
    assert hand_typed_numbers(entry, bibliography=True) == []
    assert hand_typed_numbers(entry) != []


@pytest.mark.parametrize("where, markdown", sources(), ids=[w for w, _ in sources()])
def test_no_hand_typed_result(where, markdown):
    found = hand_typed_numbers(markdown, bibliography=where == "references.md")
    assert not found, f"{where}: numbers typed by hand (glue them, or allow-list them with a reason): {found}"
