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
