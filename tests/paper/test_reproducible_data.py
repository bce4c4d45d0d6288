"""The data set is the same bits on every machine, and its values are the exact ones rounded.

The machine-independence is checked two ways: the SHA-256 of the written CSV is a constant
(``data.PAPER_FIT_SHA256``), also in subprocesses that switch numpy's CPU dispatch, OpenBLAS's
kernel and glibc's libm variant (knobs that emulate another CPU on this one); and each step
that is not an IEEE basic operation is correctly rounded, checked against references of their
own (the decimal module, mpmath at another precision through another function, the paper's
equations written out at 200 bits).
"""

import decimal
import math
import os
import subprocess
import sys
from pathlib import Path

import mpmath
import numpy as np
import pytest

import tricept_nb as tn
from tricept_nb.paper import data
from tricept_nb.paper.trajectory import correctly_rounded_cube, paper_trajectory
from tricept_nb.robot.kinematics import correctly_rounded_cos_sin

ROOT = Path(__file__).resolve().parents[2]

_HASH = (
    "import tempfile, tricept_nb as tn\n"
    "from tricept_nb.paper import data\n"
    "print(data.write_dataset(data.make_dataset(tn.TriceptGeometry.preset('paper_fit')), tempfile.mktemp()))\n"
)

#: Knobs that make this machine compute as another CPU would (numpy's dispatch: no AVX-512, no
#: AVX2/FMA; OpenBLAS's kernel; glibc's libm without FMA).
VARIANTS = {
    "numpy without AVX-512": {"NPY_DISABLE_CPU_FEATURES": "X86_V4 AVX512_ICL AVX512_SPR"},
    "numpy without AVX2, FMA; OpenBLAS Prescott; libm without FMA": {
        "NPY_DISABLE_CPU_FEATURES": "X86_V3 X86_V4 AVX512_ICL AVX512_SPR", "OPENBLAS_CORETYPE": "Prescott",
        "GLIBC_TUNABLES": "glibc.cpu.hwcaps=-AVX2,-FMA"},
}


def test_the_data_set_is_the_pinned_bits(tmp_path):
    df = data.make_dataset(tn.TriceptGeometry.preset("paper_fit"))
    assert data.write_dataset(df, tmp_path / "d.csv") == data.PAPER_FIT_SHA256


@pytest.mark.parametrize("variant", VARIANTS, ids=list(VARIANTS))
def test_the_same_bits_under_another_cpu_s_numerics(variant):
    env = {**os.environ, **VARIANTS[variant]}
    out = subprocess.run([sys.executable, "-c", _HASH], env=env, cwd=ROOT, capture_output=True, text=True,
                         check=True).stdout.split()
    assert out[-1] == data.PAPER_FIT_SHA256


def _ulp(x: float) -> float:
    return math.ulp(x)


def test_cos_sin_are_correctly_rounded():
    # Every distinct angle of the data set, and some hard ones: each result is within half an ulp
    # of mpmath's sin and cos at 400 bits (and no other float64 is nearer).
    poses = paper_trajectory().poses
    angles = np.unique(np.concatenate([poses[:, 0], poses[:, 1], [1e-300, 0.5, 1.0, 2.0, -0.7853981633974483]]))
    cos, sin = correctly_rounded_cos_sin(angles)
    with mpmath.workprec(400):
        for x, c, s in zip(angles.tolist(), cos.tolist(), sin.tolist(), strict=True):
            for got, exact in ((c, mpmath.cos(x)), (s, mpmath.sin(x))):
                assert abs(mpmath.mpf(got) - exact) <= mpmath.mpf(_ulp(got)) / 2, (x, got)


def test_the_cube_is_correctly_rounded():
    rng = np.random.default_rng(7)
    x = np.concatenate([rng.random(2000), np.arange(1, 400) / 399, [0.0, 1.0, 5e-324]])
    got = correctly_rounded_cube(x)
    ctx = decimal.Context(prec=1200)
    for v, y in zip(x.tolist(), got.tolist(), strict=True):
        exact = ctx.power(decimal.Decimal(v), 3)
        assert abs(ctx.subtract(decimal.Decimal(y), exact)) <= ctx.divide(decimal.Decimal(_ulp(y)), 2), v


def test_numpy_s_own_cube_is_what_the_cube_replaces():
    # On CPUs where numpy's pow is correctly rounded the two agree; the cube never differs by more
    # than one ulp from it anywhere (a guard against a wrong formula, not a test of numpy).
    x = np.arange(1, 4001) / 4000
    assert np.max(np.abs(correctly_rounded_cube(x) - x**3) / np.spacing(x**3)) <= 1


def _leg_lengths_exact(theta, psi, c, a, b, d):
    # Eqs. (8)-(9) of the paper, fixed passive leg, written out at 200 bits:
    # A_i = R_y(θ) R_x(ψ) (a_i + d e_z) + c e_z, B_i the base triangle, q_i = |A_i - B_i|.
    with mpmath.workprec(200):
        th, ps = mpmath.mpf(theta), mpmath.mpf(psi)
        ry = mpmath.matrix([[mpmath.cos(th), 0, mpmath.sin(th)], [0, 1, 0], [-mpmath.sin(th), 0, mpmath.cos(th)]])
        rx = mpmath.matrix([[1, 0, 0], [0, mpmath.cos(ps), -mpmath.sin(ps)], [0, mpmath.sin(ps), mpmath.cos(ps)]])
        rot = ry * rx
        r3 = mpmath.sqrt(3)
        out = []
        for k in range(3):
            ang = 2 * mpmath.pi * k / 3
            ai = mpmath.matrix([mpmath.mpf(a) / r3 * mpmath.cos(ang), mpmath.mpf(a) / r3 * mpmath.sin(ang), d])
            bi = mpmath.matrix([mpmath.mpf(b) / r3 * mpmath.cos(ang), mpmath.mpf(b) / r3 * mpmath.sin(ang), 0])
            diff = rot * ai + mpmath.matrix([0, 0, c]) - bi
            out.append(mpmath.norm(diff))
        return out


def test_leg_lengths_are_the_exact_ones_within_a_few_ulps():
    g = tn.TriceptGeometry.preset("paper_fit")
    df = data.make_dataset(g)
    rows = df.iloc[::37]
    worst = 0.0
    for r in rows.itertuples():
        exact = _leg_lengths_exact(r.theta_rad, r.psi_rad, r.c_mm, g.a, g.b, g.d)
        for got, ex in zip((r.q1_mm, r.q2_mm, r.q3_mm), exact, strict=True):
            worst = max(worst, float(abs(mpmath.mpf(got) - ex)) / _ulp(got))
    # Measured: at most 1.02 ulp (each q is about a dozen rounded operations from its pose).
    assert worst <= 4, worst


def test_the_digest_sentence_says_whether_it_is_the_pinned_data_set():
    assert "the pinned data set of the chapters" in data.digest_sentence(data.PAPER_FIT_SHA256)
    other = data.digest_sentence("0" * 64)
    assert other.startswith("SHA-256 `" + "0" * 64 + "`: not the pinned data set")
    with pytest.raises(ValueError, match="64 hex digits"):
        data.digest_sentence("abc")
