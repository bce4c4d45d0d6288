import numpy as np
import pytest
import sympy as sp

from tricept_nb import TriceptGeometry, inverse_kinematics
from tricept_nb.robot import symbolic
from tricept_nb.robot.symbolic import a, b, c, d, psi, theta


def _numeric(expr, g, pose):
    return float(expr.subs({a: g.a, b: g.b, d: g.d, theta: pose[0], psi: pose[1], c: pose[2]}))


@pytest.mark.parametrize("passive_leg", ["fixed", "rotating"])
def test_derived_closed_forms_equal_numeric_leg_lengths(geometry, random_poses, passive_leg):
    exprs = symbolic.derived_leg_lengths_squared(passive_leg)
    f = sp.lambdify((theta, psi, c, a, b, d), exprs, "numpy")
    x = random_poses
    q_sq = np.column_stack(f(x[:, 0], x[:, 1], x[:, 2], geometry.a, geometry.b, geometry.d))
    q = inverse_kinematics(x, geometry, passive_leg=passive_leg)
    assert np.max(np.abs(np.sqrt(q_sq) - q)) < 1e-9


def test_derived_matrix_rows_match_numeric_joints(random_poses):
    g = TriceptGeometry(100.0, 300.0, 10.0)
    from tricept_nb import joint_positions

    pose = random_poses[0]
    num = joint_positions(pose[np.newaxis], g)[0]
    sym = symbolic.derived_joint_matrix()
    for i in range(3):
        for k in range(3):
            assert _numeric(sym[k, i], g, pose) == pytest.approx(num[i, k], abs=1e-9)


def test_loop_closure_gives_eq_10():
    out = symbolic.leg_length_from_loop_closure()
    assert out["check"] == 0


def test_printed_eq8_has_exactly_one_wrong_entry_and_wrong_sign():
    printed, derived = symbolic.printed_joint_matrix(), symbolic.derived_joint_matrix()
    wrong = [(i, j) for i in range(3) for j in range(3)
             if sp.simplify(printed[i, j] - derived[i, j]) != 0]
    assert wrong == [(2, 1)]
    assert sp.simplify(symbolic.printed_joint_product() - derived) == sp.zeros(2, 3).col_join(
        sp.Matrix([[-2 * c, -2 * c, -2 * c]])
    )


def test_errata_records():
    records = symbolic.errata()
    keys = {(e.equation, e.term) for e in records}
    assert ("(10)", "coefficient of $a c$") in keys
    assert ("(11)", "coefficient of $a c$") in keys
    assert ("(12)", "coefficient of $a c$") in keys
    assert ("(8)", "entry $A_{32}$") in keys
    assert ("(8)", "sign of the c matrix") in keys
    assert ("(1)", "right-hand side") in keys
    assert any(e.term == "meaning of a and b" for e in records)
    assert any(e.term == "passive-leg model" for e in records)
    # (10)–(12) are otherwise right: no other coefficient differs.
    assert sum(e.equation in ("(10)", "(11)", "(12)") for e in records) == 3
    for e in records:
        assert e.printed != e.derived and e.explanation
    table = symbolic.errata_table()
    assert list(table.columns) == ["equation", "term", "printed", "derived", "explanation"]
    assert len(table) == len(records)


def test_printed_eq10_is_wrong_numerically_only_where_theta_nonzero():
    g = TriceptGeometry.extremes_fit()
    printed = symbolic.printed_leg_lengths_squared()[0]
    derived = symbolic.derived_leg_lengths_squared()[0]
    assert _numeric(printed - derived, g, (0.0, 0.3, 500.0)) == pytest.approx(0.0, abs=1e-6)
    assert abs(_numeric(printed - derived, g, (0.3, 0.0, 500.0))) > 1e3


def test_numeric_check_table():
    x = np.array([[0.3, -0.2, 500.0], [-0.4, 0.1, 600.0]])
    t = symbolic.numeric_check(x, {"m": TriceptGeometry.machine_size(), "p": TriceptGeometry.paper_fit()})
    assert list(t["geometry"]) == ["m", "p"]
    assert (t["derived (10)-(12) [mm]"] < 1e-9).all()
    assert t.loc[0, "printed (10)-(12) [mm]"] > 10 > 1 > t.loc[1, "printed (10)-(12) [mm]"]
