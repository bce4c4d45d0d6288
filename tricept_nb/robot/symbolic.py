"""Symbolic derivation of the paper's kinematics, Eqs. (1)–(2) and (8)–(12), and its errata.

Everything here is exact sympy. The printed forms are transcribed exactly as the paper
prints them (``printed_*``); the derived forms follow from the loop closure (``derived_*``);
:func:`errata` compares the two term by term.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from functools import lru_cache

import sympy as sp

__all__ = [
    "theta",
    "psi",
    "a",
    "b",
    "c",
    "d",
    "rotation",
    "platform_matrix",
    "base_matrix",
    "printed_joint_matrix",
    "printed_joint_product",
    "derived_joint_matrix",
    "derived_joint_matrix_rotating",
    "printed_leg_lengths_squared",
    "derived_leg_lengths_squared",
    "leg_length_from_loop_closure",
    "Erratum",
    "errata",
    "errata_table",
    "errata_markdown",
    "numeric_check",
    "latex_terms",
    "latex_equations",
]

theta, psi = sp.symbols("theta psi", real=True)
a, b, c, d = sp.symbols("a b c d", positive=True)
_s3 = sp.sqrt(3)
_Ct, _St, _Cp, _Sp = sp.cos(theta), sp.sin(theta), sp.cos(psi), sp.sin(psi)


def rotation() -> sp.Matrix:
    """``R = R_y(θ) R_x(ψ)``, the rotation matrix printed in Eq. (8)."""
    ry = sp.Matrix([[_Ct, 0, _St], [0, 1, 0], [-_St, 0, _Ct]])
    rx = sp.Matrix([[1, 0, 0], [0, _Cp, -_Sp], [0, _Sp, _Cp]])
    return ry * rx


def platform_matrix() -> sp.Matrix:
    """Second factor of Eq. (8): columns ``a_i + d e_z`` in the moving frame."""
    return sp.Matrix(
        [
            [a / _s3, -a / (2 * _s3), -a / (2 * _s3)],
            [0, a / 2, -a / 2],
            [d, d, d],
        ]
    )


def base_matrix() -> sp.Matrix:
    """Eq. (9): columns are the universal joints ``B_i`` in the base frame."""
    return sp.Matrix(
        [
            [b / _s3, -b / (2 * _s3), -b / (2 * _s3)],
            [0, b / 2, -b / 2],
            [0, 0, 0],
        ]
    )


def _c_matrix() -> sp.Matrix:
    return sp.Matrix([[0, 0, 0], [0, 0, 0], [c, c, c]])


def printed_joint_product() -> sp.Matrix:
    """The left-hand side of Eq. (8) as printed: ``R · P − C`` (note the minus sign)."""
    return rotation() * platform_matrix() - _c_matrix()


def printed_joint_matrix() -> sp.Matrix:
    """The right-hand side of Eq. (8), transcribed entry by entry as printed."""
    return sp.Matrix(
        [
            [
                a / _s3 * _Ct + d * _Cp * _St,
                -a / (2 * _s3) * _Ct + a / 2 * _Sp * _St + d * _Cp * _St,
                -a / (2 * _s3) * _Ct - a / 2 * _Sp * _St + d * _Cp * _St,
            ],
            [-d * _Sp, a / 2 * _Cp - d * _Sp, -a / 2 * _Cp - d * _Sp],
            [
                -a / _s3 * _St + d * _Ct * _Cp + c,
                a / _s3 * _St + a / 2 * _Ct * _Cp + d * _Ct * _Cp + c,
                a / (2 * _s3) * _St - a / 2 * _Ct * _Sp + d * _Ct * _Cp + c,
            ],
        ]
    )


def derived_joint_matrix() -> sp.Matrix:
    """Eq. (8) derived: ``A = R (a_i + d e_z) + c e_z``, passive leg along the fixed z axis."""
    return rotation() * platform_matrix() + _c_matrix()


def derived_joint_matrix_rotating() -> sp.Matrix:
    """Eq. (8) for the mechanism of Figure 1: ``A = R (a_i + (c + d) e_z)``.

    The passive leg is fixed to the platform and turns with it, so ``c`` is rotated too.
    """
    return rotation() * (platform_matrix() + _c_matrix())


def printed_leg_lengths_squared() -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """Eqs. (10), (11), (12) transcribed as printed (the "+ …" marks a line break only)."""
    common = a**2 / 3 + b**2 / 3 + c**2 + d**2
    q1 = common - sp.Rational(2, 3) * a * b * _Ct + 2 * c * d * _Ct * _Cp - 2 * b * d / _s3 * _Cp * _St
    q2 = (
        common
        - sp.Rational(1, 2) * a * b * (_Ct / 3 - _Sp * _St / _s3 + _Cp)
        + b * d * (_Cp * _St / _s3 + _Sp)
        + 2 * c * d * _Ct * _Cp
        - a * c * (_St / _s3 + _Ct * _Sp)
    )
    q3 = (
        common
        - sp.Rational(1, 2) * a * b * (_Ct / 3 + _Sp * _St / _s3 + _Cp)
        + b * d * (_Cp * _St / _s3 - _Sp)
        + 2 * c * d * _Ct * _Cp
        - a * c * (_St / _s3 - _Ct * _Sp)
    )
    return q1, q2, q3


def _simplify_trig(expr: sp.Expr) -> sp.Expr:
    expr = sp.expand(expr)
    expr = expr.subs({_Sp**2: 1 - _Cp**2, _St**2: 1 - _Ct**2})
    return sp.expand(expr)


def derived_leg_lengths_squared(passive_leg: str = "fixed") -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """``q_i² = |A_i − B_i|²`` from the derived joint matrix, simplified: Eqs. (10)–(12)."""
    from .geometry import check_passive_leg

    return _derived_leg_lengths_squared(check_passive_leg(passive_leg))


@lru_cache(maxsize=2)
def _derived_leg_lengths_squared(passive_leg: str) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    joints = derived_joint_matrix() if passive_leg == "fixed" else derived_joint_matrix_rotating()
    diff = joints - base_matrix()
    return tuple(
        _simplify_trig(sum(diff[k, i] ** 2 for k in range(3))) for i in range(3)
    )  # type: ignore[return-value]


def leg_length_from_loop_closure() -> dict[str, sp.Expr]:
    """Eq. (1) → (2) for leg 1, in components, with (1) read as ``l_i n_{l_i}``.

    The loop ``c + R(a_i + d) = b_i + l_i n_{l_i}`` gives ``l_i n_{l_i} = v`` with
    ``v = c + R(a_i + d) − b_i``. Dotting with the unit vector ``n_{l_i} = v/|v|`` gives Eq. (2),
    ``l_i = n_{l_i}^T v = |v|``, hence ``l_i² = v^T v``: this is how (10)–(12) follow.

    Returns
    -------
    dict
        ``"v"``: the vector ``v`` of leg 1; ``"l_squared"``: ``v^T v``; ``"check"``: its
        difference from :func:`derived_leg_lengths_squared` (zero).
    """
    c_vec = sp.Matrix([0, 0, c])
    v = c_vec + rotation() * platform_matrix()[:, 0] - base_matrix()[:, 0]
    l_sq = _simplify_trig((v.T * v)[0])
    return {"v": v, "l_squared": l_sq, "check": sp.simplify(l_sq - derived_leg_lengths_squared()[0])}


@dataclass(frozen=True)
class Erratum:
    """One discrepancy between what the paper prints and what the derivation gives.

    Attributes
    ----------
    equation : str
        Where it is, e.g. ``"(10)"`` or ``"text after (8)"``.
    term : str
        The entry or the monomial in (a, b, c, d) concerned.
    printed : str
        What the paper prints (LaTeX).
    derived : str
        What the derivation gives (LaTeX).
    explanation : str
        One line on the cause.
    """

    equation: str
    term: str
    printed: str
    derived: str
    explanation: str


_MONOMIAL_NOTES = {
    ("(10)", "a c"): "the cross term 2 c e_z·R a_1 is dropped: q1 is wrong wherever θ ≠ 0",
    ("(11)", "a c"): "sign flipped: 2 c e_z·R a_2 = +ac(Sθ/√3 + CθSψ)",
    ("(12)", "a c"): "sign flipped: 2 c e_z·R a_3 = +ac(Sθ/√3 − CθSψ)",
}


def _monomial_key(monomial: sp.Expr) -> str:
    return " ".join(str(s) for s in sorted(monomial.free_symbols, key=str)) if monomial != 1 else "1"


def _by_monomial(expr: sp.Expr) -> dict[sp.Expr, sp.Expr]:
    poly = sp.Poly(sp.expand(expr), a, b, c, d)
    return {
        sp.Mul(*[s**k for s, k in zip((a, b, c, d), powers, strict=True)]): coef
        for powers, coef in poly.terms()
    }


def _compare_polynomials(eq: str, printed: sp.Expr, derived: sp.Expr) -> list[Erratum]:
    p_terms = _by_monomial(_simplify_trig(printed))
    d_terms = _by_monomial(derived)
    out = []
    for mono in sorted(set(p_terms) | set(d_terms), key=sp.default_sort_key):
        pc = sp.simplify(p_terms.get(mono, 0))
        dc = sp.simplify(d_terms.get(mono, 0))
        if sp.simplify(sp.expand_trig(pc - dc)) == 0:
            continue
        key = _monomial_key(mono)
        if pc == 0:
            why = f"the {sp.latex(mono)} term is missing from the printed equation"
        elif dc == 0:
            why = f"the printed {sp.latex(mono)} term does not arise from |A_i - B_i|^2"
        else:
            why = f"the coefficient of {sp.latex(mono)} differs from |A_i - B_i|^2"
        why = _MONOMIAL_NOTES.get((eq, key), why)
        out.append(
            Erratum(eq, f"coefficient of ${sp.latex(mono)}$", f"${sp.latex(pc)}$",
                    f"${sp.latex(dc)}$", why)
        )
    return out


@lru_cache(maxsize=1)
def _errata() -> tuple[Erratum, ...]:
    # The derivation takes about 1.3 s of sympy (measured: errata() 1.98 s in a fresh process,
    # 0.64 s from the cache); chapter 1, the report and the README check each need it: it runs
    # once per version of the package, through the computation cache.
    from ..pipeline.cache import cached

    return cached(_derived_errata)


def _derived_errata() -> tuple[Erratum, ...]:
    records: list[Erratum] = []
    records.append(
        Erratum(
            "(1)",
            "right-hand side",
            r"$b_i n_{b_i} + l_i + n_{l_i}$",
            r"$b_i n_{b_i} + l_i\, n_{l_i}$",
            "a length plus a unit vector; Eq. (2) only follows from the product l_i n_{l_i}",
        )
    )
    product, printed, derived = printed_joint_product(), printed_joint_matrix(), derived_joint_matrix()
    if sp.simplify(product - printed) != sp.zeros(3, 3):
        records.append(
            Erratum(
                "(8)",
                "sign of the c matrix",
                r"$R\,P - [0;0;c]$",
                r"$R\,P + [0;0;c]$",
                "the printed product subtracts c, yet its printed result adds it (A_z grows with c)",
            )
        )
    for i in range(3):
        for j in range(3):
            diff = sp.simplify(printed[i, j] - derived[i, j])
            if diff != 0:
                records.append(
                    Erratum(
                        "(8)",
                        f"entry $A_{{{i + 1}{j + 1}}}$",
                        f"${sp.latex(printed[i, j])}$",
                        f"${sp.latex(sp.expand(derived[i, j]))}$",
                        "does not equal row 3 of R times column "
                        f"{j + 1} of the platform matrix, plus c",
                    )
                )
    for eq, pr, de in zip(
        ("(10)", "(11)", "(12)"), printed_leg_lengths_squared(), derived_leg_lengths_squared(),
        strict=True,
    ):
        records.extend(_compare_polynomials(eq, pr, de))
    side = sp.sqrt(sum((platform_matrix()[k, 0] - platform_matrix()[k, 1]) ** 2 for k in range(2)))
    radius = sp.sqrt(sum(platform_matrix()[k, 0] ** 2 for k in range(2)))
    records.append(
        Erratum(
            "text after (8) and (9)",
            "meaning of a and b",
            "a, b: radii of the moving and base platforms",
            f"joint spacing ${sp.latex(sp.simplify(side))}$, radius ${sp.latex(radius)}$",
            "the joints of (8)–(9) are a (b) apart and a/√3 (b/√3) from the centre: side lengths",
        )
    )
    records.append(
        Erratum(
            "(8) vs Figure 1",
            "passive-leg model",
            r"$A_i = R(a_i + d\,e_z) + c\,e_z$",
            r"$A_i = R(a_i + (c + d)\,e_z)$",
            "in Figure 1 the passive leg is fixed to the platform and turns with it; (8) keeps c vertical",
        )
    )
    return tuple(records)


def errata() -> list[Erratum]:
    """Every discrepancy the derivation finds between the printed and derived equations.

    Returns
    -------
    list of Erratum
        One record per discrepancy: Eq. (1) as typeset, the sign in (8), each wrong entry of
        (8), each wrong coefficient (per monomial in a, b, c, d) of (10)–(12), the meaning of
        a and b, and the passive-leg model of (8) vs Figure 1.
    """
    return list(_errata())


def errata_markdown() -> str:
    """:func:`errata` as a Markdown list (math in ``$…$``), for display in the book.

    One item per erratum, printed form beside derived form: a list, not a table, because the
    printed and derived entries of (8) are too long to sit side by side in a column.
    """
    return "".join(
        f"- **{e.equation}, {e.term}.** Printed {e.printed}; derived {e.derived}. "
        f"{e.explanation[:1].upper()}{e.explanation[1:]}.\n"
        for e in errata()
    )


def errata_table():
    """:func:`errata` as a pandas DataFrame, one row per erratum."""
    import pandas as pd

    return pd.DataFrame([asdict(e) for e in errata()])


def numeric_check(poses, geometries: dict):
    """Largest leg-length error [mm] of the derived and the printed (10)–(12) against
    ``|A_i − B_i|`` over ``poses``, and the largest gap between the two passive-leg models,
    one row per geometry.

    Parameters
    ----------
    poses : array-like, shape (n_samples, 3)
    geometries : dict of name → TriceptGeometry
    """
    import numpy as np
    import pandas as pd

    from ..validation import ParameterTypeError
    from .geometry import check_geometry
    from .kinematics import check_poses, inverse_kinematics

    x = check_poses(poses)
    if not isinstance(geometries, dict) or not geometries:
        raise ParameterTypeError(f"geometries={geometries!r:.80} must be a non-empty dict of name: TriceptGeometry")
    for name, g in geometries.items():
        check_geometry(g, f"geometries[{name!r}]")
    args = (theta, psi, c, a, b, d)
    derived_f = sp.lambdify(args, derived_leg_lengths_squared(), "numpy")
    printed_f = sp.lambdify(args, printed_leg_lengths_squared(), "numpy")
    rows = []
    for name, g in geometries.items():
        values = (x[:, 0], x[:, 1], x[:, 2], g.a, g.b, g.d)
        exact = inverse_kinematics(x, g)
        derived_q = np.sqrt(np.column_stack(np.broadcast_arrays(*derived_f(*values))))
        with np.errstate(invalid="ignore"):
            printed_q = np.sqrt(np.column_stack(np.broadcast_arrays(*printed_f(*values))))
        rotating = inverse_kinematics(x, g, passive_leg="rotating")
        rows.append({
            "geometry": name, "a [mm]": g.a,
            "derived (10)-(12) [mm]": float(np.abs(derived_q - exact).max()),
            "printed (10)-(12) [mm]": float(np.nanmax(np.abs(printed_q - exact))),
            "Figure 1 leg vs Eq. (8) leg [mm]": float(np.abs(rotating - exact).max()),
        })
    return pd.DataFrame(rows)


def latex_terms(expr: sp.Expr, per_line: int) -> list[str]:
    """The terms of the sum ``expr`` in LaTeX, in sympy's printing order, ``per_line`` to a line.

    Lines after the first start with their sign, so that they read as continuations.
    """
    from ..validation import ParameterTypeError, check_count

    if not isinstance(expr, sp.Basic):
        raise ParameterTypeError(f"expr={expr!r} must be a sympy expression")
    check_count(per_line, "per_line", maximum=1000)
    pieces = []
    for k, term in enumerate(sp.Add(expr).as_ordered_terms()):
        text = sp.latex(term)
        if k:
            text = f"- {text[1:].lstrip()}" if text.startswith("-") else f"+ {text}"
        pieces.append(text)
    return [" ".join(pieces[i:i + per_line]) for i in range(0, len(pieces), per_line)]


def latex_equations(rows, tag: str | int | None = None) -> str:
    r"""Display LaTeX for equations ``lhs = rhs``, aligned at ``=``, numbered ``tag``.

    Parameters
    ----------
    rows : sequence of (str, rhs)
        Each ``rhs`` is a sympy expression, a LaTeX string, or a list of them: the lines of one
        long right-hand side (see :func:`latex_terms`).
    tag : str or int, optional
        The paper's equation number, typeset at the right.

    Notes
    -----
    Lines, and the rows of sympy's matrices, are separated by ``\cr`` rather than ``\\``:
    Sphinx wraps display math that contains ``\\`` in a ``split`` environment, inside which
    MathJax refuses ``\tag`` and prints an error instead of the equation.
    """
    def tex(x) -> str:
        return (x if isinstance(x, str) else sp.latex(x)).replace("\\\\", r"\cr ")

    from ..validation import ParameterTypeError

    if not isinstance(rows, (list, tuple)) or not rows or not all(
            isinstance(r, (list, tuple)) and len(r) == 2 and isinstance(r[0], str) for r in rows):
        raise ParameterTypeError(f"rows={rows!r:.80} must be a non-empty list of (lhs str, rhs) pairs")
    if tag is not None and (isinstance(tag, bool) or not isinstance(tag, (str, int))):
        raise ParameterTypeError(f"tag={tag!r} must be a str, an int or None")

    lines = []
    for lhs, rhs in rows:
        parts = [tex(p) for p in (rhs if isinstance(rhs, (list, tuple)) else [rhs])]
        lines.append(f"{lhs} &= {parts[0]}")
        lines.extend(rf"&\quad {p}" for p in parts[1:])
    body = r"\begin{aligned}" + r" \cr ".join(lines) + r"\end{aligned}"
    return body + (rf" \tag{{{tag}}}" if tag is not None else "")
