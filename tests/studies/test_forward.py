import numpy as np
import pandas as pd
from numpy.testing import assert_allclose

from tricept_nb import TriceptGeometry
from tricept_nb.paper.workspace import random_workspace_poses
from tricept_nb.studies.forward import (
    newton_summary,
    pose_errors,
    singularity_bins,
    surrogate_table,
    train_surrogates,
)


def test_pose_errors():
    e = pose_errors([[0.1, 0.0, 500.0]], [[0.0, 0.05, 498.0]])
    assert_allclose(e, [[0.1, 2.0]])


def test_newton_summary_machine_size():
    g = TriceptGeometry.machine_size()
    s = newton_summary(g, random_workspace_poses(100, 1), n_single=5)
    assert s["converged"] == 1.0 and s["same pose"] == 1.0 and s["other assembly mode"] == 0.0
    assert s["max iterations"] <= 6 and s["max angle error, same pose [rad]"] < 1e-9


def test_extremes_fit_shows_other_modes_near_singularity():
    g = TriceptGeometry.extremes_fit()
    bins = singularity_bins(g, random_workspace_poses(500, 2), n_bins=4)
    assert bins["samples"].sum() >= 500
    assert bins["other pose"].iloc[0] > bins["other pose"].iloc[-1]


def test_surrogates_as_starting_guess():
    g = TriceptGeometry.machine_size()
    surrogates = train_surrogates(g, n_train=400, hidden=8, neurons=30)
    table = surrogate_table(g, random_workspace_poses(100, 3), surrogates)
    newton = table.iloc[0]
    warm = table[table["method"].str.startswith("Newton from")]
    assert (warm["median iterations"] < newton["median iterations"]).all()
    assert (warm["same pose"] == 1.0).all()


def _fk(default=(1.0, 0.0, 4, 5), started_median=2, alone=(2.4e-3, 0.23), det=(1e3, 1e4), other_bins=(0.5, 0.0)):
    conv, other, median, most = default
    rows = [{"method": "Newton, default start", "converged": conv, "other assembly mode": other,
             "median iterations": median, "max iterations": most, "max angle error, same pose [rad]": 7e-13,
             "max c error, same pose [mm]": 5e-11},
            {"method": "MLP 3-20-3 (LM) alone", "converged": np.nan, "other assembly mode": np.nan,
             "median iterations": np.nan, "max iterations": np.nan, "max angle error, same pose [rad]": alone[0],
             "max c error, same pose [mm]": alone[1]},
            {"method": "Newton from MLP 3-20-3 (LM)", "converged": conv, "other assembly mode": other,
             "median iterations": started_median, "max iterations": most, "max angle error, same pose [rad]": 7e-13,
             "max c error, same pose [mm]": 3e-11}]
    sing = pd.DataFrame({"|det J| from": [det[0], det[0] * 2], "to": [det[0] * 2, det[1]], "converged": [1.0, 1.0],
                         "other pose": list(other_bins)})
    return {"surrogates": pd.DataFrame(rows), "singularity": sing}


def test_fk_findings_on_both_sides():
    from tricept_nb.studies.forward import fk_findings

    studies = {"machine_size": _fk(), "extremes_fit": _fk(default=(0.995, 0.219, 7, 50), alone=(0.69, 13.7)),
               "paper_fit": _fk(det=(0.1, 0.2))}
    text = fk_findings(studies)
    assert "in at most 5 iterations (median 4), to rounding, with 0 % in another assembly mode" in text
    assert "— useless as an answer at machining accuracy — but as a starting guess they take Newton's median from 4 to 2" in text
    assert "22 % of the samples converge to another pose" in text and "the closer the true pose" in text
    assert "times smaller than the machine-size platform's" in text and "could not hold its orientation" in text
    assert text.endswith("blind to assembly modes.") and "earns its place only as Newton's starting guess" in text
    studies = {"machine_size": _fk(started_median=4, alone=(1e-6, 0.005)),
               "extremes_fit": _fk(default=(1.0, 0.0, 7, 50), other_bins=(0.0, 0.0)), "paper_fit": _fk(det=(2e3, 2e4))}
    text = fk_findings(studies)
    assert "useless" not in text and "do not lower Newton's median of 4 iterations" in text
    assert "none of them to another assembly mode" in text
    assert "times the machine-size platform's" in text and "orientation" not in text
    assert "does not earn its place here" in text
