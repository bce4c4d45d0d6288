import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from tricept_nb import PRESETS, TriceptGeometry


def test_fields_are_floats_and_frozen():
    g = TriceptGeometry(100, 200, 5)
    assert (g.a, g.b, g.d) == (100.0, 200.0, 5.0)
    with pytest.raises(AttributeError):
        g.a = 1.0


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"a": 0, "b": 1, "d": 0}, "a=0.0 mm must be > 0"),
        ({"a": 1, "b": -2, "d": 0}, "b=-2.0 mm must be > 0"),
        ({"a": float("nan"), "b": 1, "d": 0}, "a=nan must be finite"),
        ({"a": 1, "b": 1, "d": float("inf")}, "d=inf must be finite"),
        ({"a": "1", "b": 1, "d": 0}, "a='1' must be a real number"),
        ({"a": True, "b": 1, "d": 0}, "a=True must be a real number"),
    ],
)
def test_bad_dimensions_raise(kwargs, match):
    with pytest.raises(ValueError, match=match):
        TriceptGeometry(**kwargs)


def test_triangles_are_equilateral_with_side_a_and_b():
    g = TriceptGeometry(120.0, 300.0, 0.0)
    for pts, side in ((g.platform_points(), g.a), (g.base_points(), g.b)):
        dists = [np.linalg.norm(pts[i] - pts[j]) for i, j in ((0, 1), (1, 2), (0, 2))]
        assert_allclose(dists, side, rtol=1e-15)
        assert_allclose(np.linalg.norm(pts, axis=1), side / math.sqrt(3), rtol=1e-15)
        assert_allclose(pts.sum(axis=0), 0.0, atol=1e-12)
    assert g.moving_radius == pytest.approx(120 / math.sqrt(3))
    assert g.base_radius == pytest.approx(300 / math.sqrt(3))


def test_presets():
    assert set(PRESETS) == {"paper_fit", "extremes_fit", "machine_size"}
    assert TriceptGeometry.preset("paper_fit") == TriceptGeometry.paper_fit()
    ms = TriceptGeometry.machine_size()
    assert ms.moving_radius == pytest.approx(150.0) and ms.base_radius == pytest.approx(300.0)
    with pytest.raises(ValueError, match="unknown geometry preset 'nope'"):
        TriceptGeometry.preset("nope")
