import numpy as np
import pandas as pd
import pytest

from tricept_nb import TriceptGeometry
from tricept_nb.studies import sensitivity as se
from tricept_nb.studies.sensitivity import angle_dependence, interpolated_geometries


def test_interpolated_geometries_span_the_presets():
    gs = interpolated_geometries(4)
    assert gs[0] == TriceptGeometry.paper_fit()
    assert gs[-1].a == pytest.approx(TriceptGeometry.machine_size().a)
    assert [g.a for g in gs] == sorted(g.a for g in gs)
    with pytest.raises(ValueError, match="n_points=1"):
        interpolated_geometries(1)


def test_angle_dependence_grows_with_platform():
    small, big = angle_dependence(TriceptGeometry.paper_fit()), angle_dependence(TriceptGeometry.machine_size())
    assert 0 < small < 1.0 < 50.0 < big


def _sweep(mlp_real, rbf_real, rbf_box, angle=(0.02, 60.0)):
    n = len(mlp_real)
    return pd.DataFrame({"a [mm]": np.geomspace(0.5, 500, n), "angle effect [mm]": np.linspace(*angle, n),
                         "MLP real": mlp_real, "RBF real": rbf_real, "MLP normalized": np.geomspace(1e-8, 1e-5, n),
                         "RBF normalized": 1e-6, "MLP box max |error| [mm]": np.geomspace(0.3, 30, n),
                         "RBF box max |error| [mm]": rbf_box})


def test_geometry_findings_on_both_sides():
    from tricept_nb.paper.printed import MLP, RBF

    m, r = MLP["mse_real"], RBF["mse_real"]
    text = se.geometry_findings(_sweep([m, 100 * m, 1e4 * m], [10 * r, 1e3 * r, 1e5 * r], [10.0, 12.0, 15.0]))
    assert "the angle effect grows from 0.02 to 60 mm" in text
    assert "MSE grows by 4.0 orders of magnitude for the MLP and grows by 4.0 for the RBF network" in text
    assert "The bigger the platform" in text and "nothing between them." in text
    assert "arises only for a ≤ 0.5 mm" in text and "does not reach the paper's" in text and "on any of them" in text
    assert text.endswith("barely depend on its orientation.")
    text = se.geometry_findings(_sweep([100 * m, 100 * m, m], [r, 1e3 * r, 0.1 * r], [0.5, 12.0, 15.0], angle=(60, 0.02)))
    assert "the angle effect falls from 60 to 0.02 mm" in text and "falls by 2.0 orders of magnitude for the MLP" in text
    assert "The bigger the platform" not in text and "nothing between them" not in text
    assert "reaches the paper's" in text and "on 2 of them" in text and "orientation" not in text
    assert "only for a = 5e+02 mm" in text
    assert "arises for every one of these platforms" in se.geometry_findings(_sweep([m] * 3, [r] * 3, [1.0] * 3))
    assert "for none of these platforms" in se.geometry_findings(_sweep([100 * m] * 3, [r] * 3, [1.0] * 3))
