"""Sentences that conclude, generated from the results they state, for chapters whose module
holds the computation but not the prose (chapters 3 and 5).

Each function takes results and returns Markdown; where the result is on one side of a
threshold the words are one sentence, on the other side another, so a re-execution on another
machine cannot print a claim beside numbers that contradict it.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..paper.verdicts import MAX_BAND_RATIO, NOT_TESTABLE, REPRODUCED, side_phrase
from ..text import word_list

__all__ = ["ROUNDING_FACTOR", "dense_agreement_finding", "error_distribution_verdict", "mlp_seed_verdict"]

#: How far beyond the dense form's own rounding spread the structured LM form may lie and still
#: count as agreeing "to rounding". Both numbers are decided by rounding (on two machines they
#: were 6.1e-10 vs 8.2e-10 and 1.1e-10 vs 3e-10): the sentence compares their orders of
#: magnitude, which a programming error (a wrong term moves the curve by 1e-3 or more) would change
#: and rounding does not.
ROUNDING_FACTOR = 10.0


def error_distribution_verdict(fractions: pd.DataFrame, errors: dict, *, centred: float = 0.1) -> str:
    """Chapter 5's verdict on Figure 7 and Section 4.4.

    Parameters
    ----------
    fractions : DataFrame
        :func:`tricept_nb.studies.experiments.fractions_table`: one row per claim, with ``verdict``.
    errors : dict of str to array-like
        Per run shown in Figure 7, its test errors.
    centred : float
        A run's errors are centred on zero where ``|mean| <= centred * std``.
    """
    off = [name for name, e in errors.items() if abs(np.mean(e)) > centred * np.std(e)]
    text = ["**Verdict.**"]
    text.append("The errors are centred on zero, as the paper says;" if not off else
                f"Not every run's errors are centred on zero, as the paper says they are ({word_list(off)} not);")
    text.append("whether they are \"like the normal distribution\" depends on the run (the MLP's are often "
                "multi-modal; the RBF's follow from which candidates rounding let `newrb` pick — "
                "{ref}`chapter 4 <rbf-repeated-rows>`).")
    n = len(fractions)
    held = int((fractions["verdict"] == REPRODUCED).sum())
    if held == n:
        text.append(f"Every one of the {n} error-level claims holds on these data.")
    elif held == 0:
        text.append(f"None of the {n} error-level claims holds on these data (the table).")
    else:
        text.append(f"{held} of the {n} error-level claims hold{'s' if held == 1 else ''} on these data and "
                    f"{n - held} do{'es' if n - held == 1 else ''} not (the table).")
    text.append("The levels themselves mix units: 1e-5 of a normalized leg is 2 µm, 1e-2 of a real one is 10 µm.")
    return " ".join(text)


def mlp_seed_verdict(scalings: pd.DataFrame, n_seeds: int, n_weights: int, n_train: int, comparison: pd.DataFrame,
                     *, overfit: float = 2.0) -> str:
    """Chapter 3's verdict: where the paper's MSE lies against the band of our training MSEs,
    per data kind and damping scaling, with the report's verdict; and whether the test error
    matches the training error.

    Parameters
    ----------
    scalings : DataFrame
        :func:`tricept_nb.studies.experiments.scaling_table`.
    n_seeds, n_weights, n_train : int
        The seeds run, the network's weights, the rows it trains on (training and validation).
    comparison : DataFrame
        :func:`tricept_nb.studies.experiments.comparison_table` (``train MSE (median)`` and
        ``test MSE (median)``): the test error matches the training error where their ratio is
        at most ``overfit``.
    """
    lines = []
    for r in scalings.to_dict("records"):
        where = side_phrase(r["paper lies"]) if r["paper lies"] in ("inside", "at the edge", "below", "above") \
            else r["paper lies"]
        lines.append(f"- {r['data'].capitalize()} data, scaling {r['jacobian_scaling']}: training MSE 5–95 % "
                     f"{r['train 5 %']:.2g} – {r['train 95 %']:.2g} over {n_seeds} seed{'s' if n_seeds != 1 else ''}; "
                     f"the paper's {r['paper MSE']:g} lies {where} that band: **{r['verdict']}**"
                     + (f" (the band spans more than a factor {MAX_BAND_RATIO:g})." if r["verdict"] == NOT_TESTABLE
                        else "."))
    ratio = (comparison["test MSE (median)"] / comparison["train MSE (median)"]).max()
    rows = f"{n_train} rows of training and validation data (dividerand's 70 % and 15 %)"
    fit = ("The test error matches the training error (medians over the seeds): there is no overfitting with "
           f"{n_weights} weights and {rows}." if ratio <= overfit else
           f"The test error exceeds the training error by up to {ratio:.2g} times (medians over the seeds): "
           f"{n_weights} weights overfit {rows}.")
    return ("\n".join(lines) + "\n\n" + fit + " The spread over seeds comes from LM landing in different local minima; "
            "the paper reports one run. Chapter 7 shows how this agreement rests on the near-point platform, by "
            "training the same network on other geometries.")


def dense_agreement_finding(dense: dict) -> str:
    """Chapter 3's finding on the structured LM form against the dense JᵀJ, as Markdown.

    Parameters
    ----------
    dense : dict of str to dict
        Per kind of data (``"normalized"``, ``"real"``), :func:`tricept_nb.studies.bench.lm_vs_dense`'s
        ``curve_rel_diff`` (largest relative difference of the per-epoch MSE) and
        ``dense_spread`` (the dense form's own spread over summation orders).
    """
    within = all(d["curve_rel_diff"] <= ROUNDING_FACTOR * d["dense_spread"] for d in dense.values())
    diff = " and ".join(f"{d['curve_rel_diff']:.1e} ({k})" for k, d in dense.items())
    spread = " and ".join(f"{d['dense_spread']:.1e} ({k})" for k, d in dense.items())
    text = (f"The per-epoch MSE of the structured form differs from the dense form's by at most {diff}. "
            "Rounding alone moves the dense form by as much: with its sums over the Jacobian's rows taken in "
            "another order (the rows reversed, two halves added, numpy's `einsum`), from the same start, its "
            f"curve moves by up to {spread}. ")
    factor = f"{ROUNDING_FACTOR:g}"
    if within:
        return text + (f"The structured form agrees with the dense one to rounding: its difference is within "
                       f"{factor} times the dense form's own spread (both numbers are themselves decided by "
                       "rounding and change from machine to machine; their orders of magnitude do not).")
    return text + (f"The structured form differs from the dense one by more than {factor} times the dense "
                   "form's own spread: more than rounding explains.")
