import numpy as np
import pytest

from tricept_nb import TriceptGeometry
from tricept_nb.paper import reconstruction as rec
from tricept_nb.paper.trajectory import paper_trajectory


def test_printed_extremes():
    assert rec.printed_extremes().tolist() == [470.2868, 664.9327, 470.2886, 664.9422]


def test_extremes_fit_preset_meets_table1_within_0_01_mm():
    res = rec.leg_length_extremes(TriceptGeometry.extremes_fit()) - rec.printed_extremes()
    assert np.abs(res).max() < 0.0011


def test_paper_fit_preset_extremes_and_means():
    res = rec.leg_length_extremes(TriceptGeometry.paper_fit()) - rec.printed_extremes()
    assert np.abs(res).max() < 0.025
    fit = rec.GeometryFit(TriceptGeometry.paper_fit(), res, 1)
    t = rec.candidates_table([fit], paper_trajectory().poses)
    assert abs(t["Δ mean q1 [mm]"].iloc[0]) < 0.01
    assert abs(t["Δ var q1 [mm²]"].iloc[0]) < 1.0


def test_extremes_are_extremes_of_a_dense_scan():
    g = TriceptGeometry.extremes_fit()
    ext = rec.leg_length_extremes(g, grid=11)
    th = np.linspace(-0.5027, 0.5027, 61)
    x = np.array(np.meshgrid(th, th, np.linspace(426, 634, 9), indexing="ij")).reshape(3, -1).T
    q = rec.leg_lengths(x, g)
    assert ext[0] <= q[:, 0].min() + 1e-9 and ext[1] >= q[:, 0].max() - 1e-9
    assert ext[2] <= q[:, 1].min() + 1e-9 and ext[3] >= q[:, 1].max() - 1e-9


def test_fit_recovers_a_known_solution_from_a_nearby_start():
    fits = rec.fit_geometry(starts=[[30.0, 480.0, -30.0]])
    assert len(fits) == 1
    g = fits[0].geometry
    assert (g.a, g.b, g.d) == pytest.approx((32.9338, 486.4123, -35.1339), abs=2e-3)
    assert fits[0].max_residual < 0.0011


def test_printed_equations_differ_from_derived_and_bad_name():
    g = TriceptGeometry.extremes_fit()
    x = np.array([[0.3, 0.1, 500.0]])
    assert np.abs(rec.leg_lengths(x, g, equations="printed") - rec.leg_lengths(x, g)).max() > 1.0
    with pytest.raises(ValueError, match="equations='typed'"):
        rec.leg_lengths(x, g, equations="typed")


def test_singularity_report():
    rep = rec.singularity_report(TriceptGeometry.extremes_fit())
    assert rep["crosses_zero"] and rep["c_level"] == pytest.approx(486.4123 * 35.1339 / 32.9338)
    rep = rec.singularity_report(TriceptGeometry.machine_size())
    assert not rep["crosses_zero"] and rep["c_level"] is None


def test_coarse_fit_finds_the_solutions_of_polishing_every_start():
    # Starts that end at two different solutions. Over START_GRID both routes find the same
    # four solutions (chapter 2); a single start in the small-platform valley may end at either
    # of its two near-equal solutions depending on the route, so the starts here are outside it
    # or, like the second, end at the same one by both.
    starts = [[30.0, 480.0, -30.0], [25.0, 300.0, 100.0]]
    fast = sorted(rec.fit_geometry(starts=starts), key=lambda f: f.geometry.a)
    full = sorted(rec.fit_geometry(starts=starts, coarse=False), key=lambda f: f.geometry.a)
    assert len(fast) == len(full) == 2
    for f, g in zip(fast, full, strict=True):
        assert (f.geometry.a, f.geometry.b, f.geometry.d) == pytest.approx(
            (g.geometry.a, g.geometry.b, g.geometry.d), abs=2e-4)
        np.testing.assert_allclose(f.residuals, g.residuals, atol=1e-5)
    assert sum(f.n_starts for f in fast) == sum(f.n_starts for f in full) == len(starts)
    with pytest.raises(TypeError, match="coarse=1"):
        rec.fit_geometry(starts=starts[:1], coarse=1)


def test_median_bound_paper_fit_rules_out_the_printed_medians():
    t = rec.median_bound(TriceptGeometry.paper_fit(), grid=21, offsets=5)
    assert (t["min dq/dc"] > 0.9).all()
    np.testing.assert_allclose(t["bound [mm]"], [566.2448, 566.2064, 566.2064], atol=2e-3)
    assert not t["reachable"].any()
    np.testing.assert_allclose(t["printed − bound [mm]"], rec.printed_medians() - t["bound [mm]"])


def test_median_bound_is_a_lower_bound_of_a_trajectory_with_that_c_median():
    # The chapters' trajectory has c's median at 530: its leg medians lie above the bound.
    g = TriceptGeometry.extremes_fit()
    poses = paper_trajectory().poses
    assert np.median(poses[:, 2]) == 530.0
    q = rec.leg_lengths(poses, g)
    t = rec.median_bound(g, grid=21, offsets=5)
    assert (np.median(q, axis=0) >= t["bound [mm]"].to_numpy() - 1e-9).all()
    assert t["reachable"].all()


def test_median_bound_bad_input():
    with pytest.raises(ValueError, match="c_median"):
        rec.median_bound(TriceptGeometry.paper_fit(), c_median=700.0)
    with pytest.raises(ValueError, match="offsets"):
        rec.median_bound(TriceptGeometry.paper_fit(), offsets=0)


def test_table1_residuals_every_cell():
    t = rec.table1_residuals(paper_trajectory().poses, TriceptGeometry.paper_fit())
    assert len(t) == 30 and set(t["row"]) == {"theta", "psi", "c", "q1", "q2", "q3"}
    cell = t.set_index(["row", "statistic"])
    assert cell.loc[("c", "median"), "residual"] == 0.0
    assert cell.loc[("q1", "median"), "residual"] == pytest.approx(0.4203, abs=1e-3)
    assert cell.loc[("q1", "variance"), "printed"] == pytest.approx(2686.8)
    np.testing.assert_allclose(t["in precisions"], t["residual"] / t["precision"])


def test_median_bound_finding_both_sides():
    import pandas as pd

    def table(bound):
        printed = rec.printed_medians()
        return pd.DataFrame({"bound [mm]": bound, "printed − bound [mm]": printed - bound,
                             "reachable": ~(printed < bound)})

    above = rec.median_bound_finding({"A": table(np.array([566.2, 566.2, 566.2]))})
    assert "no trajectory in the box" in above and "does not rule" not in above
    below = rec.median_bound_finding({"B": table(np.array([560.0, 560.0, 560.0]))})
    assert "no trajectory" not in below and "does not rule them out under B" in below
    none = rec.median_bound_finding({"C": table(np.array([np.nan] * 3))})
    assert "no bound" in none
    with pytest.raises(ValueError, match="bounds"):
        rec.median_bound_finding({})
