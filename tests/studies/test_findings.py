"""The generated verdicts of chapters 3 and 5, fed results on both sides of each threshold."""

import numpy as np
import pandas as pd

from tricept_nb.studies import findings


def test_error_distribution_verdict_on_both_sides():
    claims = pd.DataFrame({"verdict": ["differs", "differs", "reproduced"]})
    centred = {"(a) MLP": np.array([-1.0, 1.0, -0.5, 0.5])}
    text = findings.error_distribution_verdict(claims, centred)
    assert "The errors are centred on zero, as the paper says;" in text
    assert "1 of the 3 error-level claims holds on these data and 2 do not" in text
    text = findings.error_distribution_verdict(claims.assign(verdict="differs"), {"(b) RBF": np.array([1.0, 1.2, 0.9])})
    assert "Not every run's errors are centred on zero" in text and "(b) RBF not" in text
    assert "None of the 3 error-level claims holds" in text
    assert "Every one of the 3 error-level claims holds" in findings.error_distribution_verdict(
        claims.assign(verdict="reproduced"), centred)


def test_mlp_seed_verdict_on_both_sides():
    scalings = pd.DataFrame({"jacobian_scaling": ["mean", "mean", "sum"], "data": ["normalized", "real", "real"],
                             "paper MSE": [1e-8, 1e-3, 1e-3], "train 5 %": [5e-9, 2e-3, 1e-6],
                             "train 95 %": [2e-8, 5e-3, 5e-3], "paper lies": ["inside", "below", "inside"],
                             "verdict": ["reproduced", "differs", "not testable"]})
    comparison = pd.DataFrame({"train MSE (median)": [1.0, 2.0], "test MSE (median)": [1.1, 2.0]})
    text = findings.mlp_seed_verdict(scalings, 5, 38, 4095, comparison)
    assert ("- Normalized data, scaling mean: training MSE 5–95 % 5e-09 – 2e-08 over 5 seeds; the paper's 1e-08 "
            "lies inside or at the edge of that band: **reproduced**.") in text
    assert "the paper's 0.001 lies below that band: **differs**." in text
    assert "lies inside or at the edge of that band: **not testable** (the band spans more than a factor 10)." in text
    assert "no overfitting with 38 weights and 4095 rows of training and validation data" in text
    comparison["test MSE (median)"] = [3.0, 2.0]
    text = findings.mlp_seed_verdict(scalings.iloc[:1], 1, 38, 4095, comparison)
    assert "over 1 seed;" in text and "no overfitting" not in text and "by up to 3 times" in text


def test_dense_agreement_finding_on_both_sides_of_the_rounding_factor():
    from tricept_nb.studies.findings import ROUNDING_FACTOR, dense_agreement_finding

    def dense(ratio):
        return {"normalized": {"curve_rel_diff": ratio * 3e-10, "dense_spread": 3e-10},
                "real": {"curve_rel_diff": 1e-10, "dense_spread": 2e-9}}

    inside = dense_agreement_finding(dense(0.99 * ROUNDING_FACTOR))
    assert "agrees with the dense one to rounding" in inside and "more than rounding" not in inside
    # A curve 1.5x the dense spread (as on one machine) and one 0.3x (another) read the same.
    assert dense_agreement_finding(dense(1.5)).split(". ")[-1] == dense_agreement_finding(dense(0.3)).split(". ")[-1]
    outside = dense_agreement_finding(dense(1.01 * ROUNDING_FACTOR))
    assert "more than rounding explains" in outside and "agrees" not in outside
    assert "3.0e-10 (normalized) and 2.0e-09 (real)" in outside
