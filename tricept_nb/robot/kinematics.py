"""Inverse and forward kinematics of the Tricept, vectorized over poses.

A pose is ``(θ, ψ, c)``: the rotation ``R = R_y(θ) R_x(ψ)`` of the moving platform [rad] and
the passive leg's length ``c`` [mm]. The leg lengths ``q_i = |A_i − B_i|`` follow from the
joint positions of Eq. (8) and (9) of the paper.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..validation import check_array, check_bool, check_count, check_numbers, check_real
from .geometry import TriceptGeometry, check_geometry, check_passive_leg

__all__ = [
    "ANGLE_LIMIT",
    "ForwardKinematicsResult",
    "check_poses",
    "check_leg_lengths",
    "correctly_rounded_cos_sin",
    "rotation_from_angles",
    "joint_positions",
    "inverse_kinematics",
    "passive_leg_gap",
    "jacobian",
    "forward_kinematics",
]

#: Tilt angles must lie strictly inside ±π/2 rad: at π/2 the platform stands on edge.
ANGLE_LIMIT = math.pi / 2

_NAMES = ("theta", "psi", "c")
#: Up to this many poses are checked in plain Python, where numpy's reductions cost more.
_FEW = 8


#: Column names a DataFrame of poses may carry (matched by name, in any order).
_POSE_ALIASES = (("theta_rad", "psi_rad", "c_mm"),)
_LEG_NAMES = ("q1", "q2", "q3")
_LEG_ALIASES = (("q1_mm", "q2_mm", "q3_mm"),)


def _as_rows(x, name: str, columns: tuple[str, str, str], aliases=()) -> np.ndarray:
    return check_array(x, name, ncols=3, columns=columns, aliases=aliases, allow_single=True)


def check_poses(poses, name: str = "poses") -> np.ndarray:
    """Validate poses and return them as a float array of shape (n_samples, 3).

    Parameters
    ----------
    poses : array-like, shape (n_samples, 3) or (3,)
        Columns θ [rad], ψ [rad], c [mm]. A DataFrame is read by column name
        (``theta, psi, c`` or ``theta_rad, psi_rad, c_mm``), never by position.
    name : str
        The parameter's name in error messages.

    Raises
    ------
    ValueError
        On a wrong shape, a NaN or infinity, ``|θ|`` or ``|ψ|`` ≥ π/2, or ``c`` ≤ 0; the
        message names the row, the value and the allowed range.
    """
    arr = _as_rows(poses, name, _NAMES, _POSE_ALIASES)
    if arr.shape[0] <= _FEW and all(abs(t) < ANGLE_LIMIT and abs(p) < ANGLE_LIMIT and c > 0 for t, p, c in arr.tolist()):
        return arr  # a few poses, all valid (Newton and the geometry fit check one at a time)
    for col in (0, 1):
        out = np.abs(arr[:, col]) >= ANGLE_LIMIT
        if out.any():
            row = int(np.flatnonzero(out)[0])
            raise ValueError(
                f"{name}[{row}] has {_NAMES[col]} = {arr[row, col]} rad, outside the allowed range "
                f"(-{ANGLE_LIMIT:.6f}, {ANGLE_LIMIT:.6f})"
            )
    out = arr[:, 2] <= 0
    if out.any():
        row = int(np.flatnonzero(out)[0])
        raise ValueError(f"{name}[{row}] has c = {arr[row, 2]} mm; the passive leg needs c > 0")
    return arr


def check_leg_lengths(q, geometry: TriceptGeometry) -> np.ndarray:
    """Validate leg lengths and return them as a float array of shape (n_samples, 3).

    Two necessary conditions for a reachable triple: every ``q_i > 0``, and
    ``|q_i − q_j| ≤ a + b`` (the legs' ends are ``a`` apart on the platform and ``b`` on the
    base, so by the triangle inequality two legs differ by at most ``a + b``).

    Raises
    ------
    ValueError
        On a wrong shape, a non-finite value, or a triple that violates either condition.
    """
    geometry = check_geometry(geometry)
    arr = _as_rows(q, "q", _LEG_NAMES, _LEG_ALIASES)
    bad = arr <= 0
    if bad.any():
        row, col = np.argwhere(bad)[0]
        raise ValueError(f"q[{row}, {col}] = {arr[row, col]} mm; leg lengths must be > 0")
    spread = arr.max(axis=1) - arr.min(axis=1)
    limit = geometry.a + geometry.b
    bad = spread > limit
    if bad.any():
        row = int(np.flatnonzero(bad)[0])
        raise ValueError(
            f"q[{row}] = {arr[row].tolist()} mm: legs differ by {spread[row]:.6g} mm, but no pose "
            f"of this geometry makes them differ by more than a + b = {limit:.6g} mm"
        )
    return arr


def rotation_from_angles(theta, psi) -> np.ndarray:
    """Rotation of the moving platform, ``R = R_y(θ) R_x(ψ)``, as in Eq. (8).

    .. math::
        R = \\begin{bmatrix} Cθ & SψSθ & CψSθ \\\\ 0 & Cψ & -Sψ \\\\ -Sθ & CθSψ & CθCψ
        \\end{bmatrix}

    Parameters
    ----------
    theta, psi : array-like, shape (n_samples,)
        Angles [rad].

    Returns
    -------
    R : ndarray, shape (n_samples, 3, 3)
    """
    return _rotation(*_angles(theta, psi))


def _angles(theta, psi) -> tuple[np.ndarray, np.ndarray]:
    theta = check_numbers(theta, "theta")
    psi = check_numbers(psi, "psi")
    for name, x in (("theta", theta), ("psi", psi)):
        if x.ndim > 1:
            raise ValueError(f"{name} must be a number or of shape (n_samples,), got shape {x.shape}")
    try:
        theta, psi = np.broadcast_arrays(theta, psi)
    except ValueError:
        raise ValueError(f"theta of shape {theta.shape} and psi of shape {psi.shape} do not broadcast") from None
    return theta, psi


def correctly_rounded_cos_sin(x) -> tuple[np.ndarray, np.ndarray]:
    """``cos x`` and ``sin x``, each the float64 nearest the exact value, on every machine.

    ``np.cos`` and ``np.sin`` call the C library (or a vector library) of the machine, whose
    results differ in the last bit between CPUs (FMA or not) and libraries. Here each distinct
    value of ``x`` is evaluated with mpmath at 200 bits and rounded once to float64: pure
    integer arithmetic, the same on every machine, and correctly rounded (the hardest float64
    argument known for sin or cos needs fewer than 130 bits to round correctly).

    Parameters
    ----------
    x : array-like
        Angles [rad].

    Returns
    -------
    cos, sin : ndarray, of the shape of ``x``
    """
    import mpmath

    x = check_numbers(x, "x")
    values, inverse = np.unique(x, return_inverse=True)
    cos = np.empty(values.shape)
    sin = np.empty(values.shape)
    with mpmath.workprec(_TRIG_BITS):
        for k, v in enumerate(values.tolist()):
            c, s = mpmath.cos_sin(mpmath.mpf(v))
            cos[k], sin[k] = float(c), float(s)
    return cos[inverse].reshape(x.shape), sin[inverse].reshape(x.shape)


#: Working precision of :func:`correctly_rounded_cos_sin` [bits].
_TRIG_BITS = 200


def _cos_sin(x: np.ndarray, reproducible: bool) -> tuple[np.ndarray, np.ndarray]:
    return correctly_rounded_cos_sin(x) if reproducible else (np.cos(x), np.sin(x))


def _rotation(theta: np.ndarray, psi: np.ndarray, reproducible: bool = False) -> np.ndarray:
    (ct, st), (cp, sp) = _cos_sin(theta, reproducible), _cos_sin(psi, reproducible)
    return _matrices(ct.shape, ct, sp * st, cp * st, 0.0, cp, -sp, -st, ct * sp, ct * cp)


def _matrices(shape: tuple, *entries) -> np.ndarray:
    # 3 × 3 matrices from their nine entries, row by row (arrays of ``shape``, or 0.0), written
    # into one array: Newton and the geometry fit call this for one pose at a time, where
    # nested np.stack calls cost four times as much. Each entry is stored as computed.
    out = np.empty((*shape, 9))
    for k in range(9):
        out[..., k] = entries[k]
    return out.reshape(*shape, 3, 3)


def _rotation_derivatives(theta, psi) -> tuple[np.ndarray, np.ndarray]:
    ct, st, cp, sp = np.cos(theta), np.sin(theta), np.cos(psi), np.sin(psi)
    d_theta = _matrices(ct.shape, -st, sp * ct, cp * ct, 0.0, 0.0, 0.0, -ct, -st * sp, -st * cp)
    d_psi = _matrices(ct.shape, 0.0, cp * st, -sp * st, 0.0, -sp, -cp, 0.0, ct * cp, -ct * sp)
    return d_theta, d_psi


def _local_points(c: np.ndarray, geometry: TriceptGeometry, passive_leg: str) -> np.ndarray:
    # Joint i in the moving frame, measured from the rotation centre O (rotating leg) or C
    # (fixed leg): shape (n, 3 joints, 3 coordinates).
    offset = geometry.d + (c if passive_leg == "rotating" else 0.0)
    local = np.empty((c.shape[0], 3, 3))
    local[:] = geometry.platform_points()
    local[:, :, 2] += np.reshape(offset, (-1, 1))
    return local


def joint_positions(
    poses, geometry: TriceptGeometry, *, passive_leg: str = "fixed"
) -> np.ndarray:
    """Positions of the spherical joints A_i in the base frame, Eq. (8) of the paper, corrected.

    .. math::
        A_i = R(θ, ψ)\\,(a_i + d\\,e_z) + c\\,e_z \\quad\\text{(fixed, Eq. (8))}, \\qquad
        A_i = R(θ, ψ)\\,(a_i + (c + d)\\,e_z) \\quad\\text{(rotating)}

    Parameters
    ----------
    poses : array-like, shape (n_samples, 3)
        θ [rad], ψ [rad], c [mm].
    geometry : TriceptGeometry
    passive_leg : {"fixed", "rotating"}
        ``"fixed"`` is the paper's model, ``"rotating"`` that of its Figure 1.

    Returns
    -------
    A : ndarray, shape (n_samples, 3, 3)
        ``A[n, i]`` is joint ``i`` of sample ``n`` [mm].
    """
    check_passive_leg(passive_leg)
    return _joint_positions(check_poses(poses), check_geometry(geometry), passive_leg)


def _joint_positions(x: np.ndarray, geometry: TriceptGeometry, passive_leg: str,
                     reproducible: bool = False) -> np.ndarray:
    # joint_positions of checked arguments (Newton calls it many times). R·a as three
    # elementwise products summed in a fixed order: einsum and BLAS choose their order (and
    # fused multiply-adds) by CPU, elementwise IEEE operations round the same everywhere.
    rot = _rotation(x[:, 0], x[:, 1], reproducible)
    local = _local_points(x[:, 2], geometry, passive_leg)
    r, a = rot[:, np.newaxis, :, :], local[:, :, np.newaxis, :]
    points = (r[..., 0] * a[..., 0] + r[..., 1] * a[..., 1]) + r[..., 2] * a[..., 2]
    if passive_leg == "fixed":
        points[:, :, 2] += x[:, 2:3]
    return points


def inverse_kinematics(
    poses, geometry: TriceptGeometry, *, passive_leg: str = "fixed", reproducible: bool = False
) -> np.ndarray:
    """Actuator lengths for given poses: ``q_i = |A_i − B_i|``, Eqs. (8)–(12), corrected.

    .. math::
        q_i = \\lVert A_i(θ, ψ, c) - B_i \\rVert, \\quad i = 1, 2, 3

    Parameters
    ----------
    poses : array-like, shape (n_samples, 3) or (3,)
        θ [rad], ψ [rad], c [mm].
    geometry : TriceptGeometry
    passive_leg : {"fixed", "rotating"}
    reproducible : bool
        If True, cos and sin are correctly rounded (:func:`correctly_rounded_cos_sin`, about
        0.1 ms a distinct angle), and every other step is an IEEE operation in a fixed order:
        the result is the same bits on every machine. The data set is computed so.

    Returns
    -------
    q : ndarray, shape (n_samples, 3) (or (3,) for a single pose)
        Leg lengths q1, q2, q3 [mm].

    Raises
    ------
    ValueError
        On poses that :func:`check_poses` rejects.
    """
    check_passive_leg(passive_leg)
    reproducible = check_bool(reproducible, "reproducible")
    x = check_poses(poses)
    q = _inverse(x, check_geometry(geometry), passive_leg, reproducible)
    return q[0] if np.ndim(poses) == 1 and x.shape[0] == 1 else q


def _inverse(x: np.ndarray, geometry: TriceptGeometry, passive_leg: str, reproducible: bool = False) -> np.ndarray:
    diff = _joint_positions(x, geometry, passive_leg, reproducible) - geometry.base_points()
    return np.sqrt((diff[..., 0] * diff[..., 0] + diff[..., 1] * diff[..., 1]) + diff[..., 2] * diff[..., 2])


def passive_leg_gap(poses, geometry: TriceptGeometry, *, small_tilt: float = 0.05) -> dict:
    """How far the two passive-leg models' leg lengths differ over ``poses``: the largest and
    the median ``|q(rotating) − q(fixed)|`` [mm], and the largest over the poses whose tilt
    ``hypot(θ, ψ)`` is below ``small_tilt`` rad (None when no pose is, with ``n_small`` 0).

    Returns
    -------
    dict
        ``max``, ``median``, ``small_tilt``, ``small_max`` (float or None), ``n_small``.
    """
    poses = check_poses(poses)
    geometry = check_geometry(geometry)
    small_tilt = check_real(small_tilt, "small_tilt", minimum=0.0, exclusive_minimum=True)
    gap = np.abs(inverse_kinematics(poses, geometry, passive_leg="rotating") - inverse_kinematics(poses, geometry))
    small = np.hypot(poses[:, 0], poses[:, 1]) < small_tilt
    return {"max": float(gap.max()), "median": float(np.median(gap)), "small_tilt": small_tilt,
            "small_max": float(gap[small].max()) if small.any() else None, "n_small": int(small.sum())}


def jacobian(poses, geometry: TriceptGeometry, *, passive_leg: str = "fixed") -> np.ndarray:
    """Analytic Jacobian ``∂q/∂(θ, ψ, c)`` of the inverse kinematics.

    .. math::
        \\frac{∂q_i}{∂x_k} = \\frac{(A_i - B_i)^T}{q_i}\\,\\frac{∂A_i}{∂x_k}

    Parameters
    ----------
    poses : array-like, shape (n_samples, 3)
    geometry : TriceptGeometry
    passive_leg : {"fixed", "rotating"}

    Returns
    -------
    J : ndarray, shape (n_samples, 3, 3)
        ``J[n, i, k] = ∂q_i/∂x_k``; columns in mm/rad, mm/rad, mm/mm.
    """
    check_passive_leg(passive_leg)
    return _jacobian(check_poses(poses), check_geometry(geometry), passive_leg)


def _jacobian(x: np.ndarray, geometry: TriceptGeometry, passive_leg: str) -> np.ndarray:
    rot = _rotation(x[:, 0], x[:, 1])
    d_theta, d_psi = _rotation_derivatives(x[:, 0], x[:, 1])
    local = _local_points(x[:, 2], geometry, passive_leg)
    points = np.einsum("njk,nik->nij", rot, local)
    if passive_leg == "fixed":
        points[:, :, 2] += x[:, 2:3]
        d_c = np.broadcast_to(np.array([0.0, 0.0, 1.0]), (x.shape[0], 3, 3))
    else:
        d_c = np.broadcast_to(rot[:, np.newaxis, :, 2], (x.shape[0], 3, 3))
    diff = points - geometry.base_points()
    q = np.sqrt(np.einsum("nij,nij->ni", diff, diff))
    derivs = np.stack(
        [
            np.einsum("njk,nik->nij", d_theta, local),
            np.einsum("njk,nik->nij", d_psi, local),
            d_c,
        ],
        axis=-1,
    )  # (n, joint i, coordinate j, variable k)
    return np.einsum("nij,nijk->nik", diff, derivs) / q[:, :, np.newaxis]


#: How many halvings of the Newton step :func:`_backtrack` tries at once, in turn, when the full
#: step fails (then all the rest at once): most samples take the full step or one halving, and a
#: sample near a singularity may need all 40, where one evaluation of the leg lengths per halving
#: made most of the cost of its forward kinematics.
_HALVINGS_AT_ONCE = (3, 8)


def _valid(poses: np.ndarray) -> np.ndarray:
    # Poses inside the region Newton keeps to: |θ|, |ψ| < π/2 and c > 0 (over the last axis).
    return ~((np.abs(poses[..., :2]) >= ANGLE_LIMIT).any(axis=-1) | (poses[..., 2] <= 0))


def _backtrack(x, step, err_norm, target, geometry, passive_leg, halvings: int = 40):
    # Halve each sample's Newton step until the pose is valid and the error norm drops: the
    # first of x − step, x − step/2, …, x − step/2^(halvings−1) that is, else x (not moved).
    # After the full step, the halvings are tried several at once (_HALVINGS_AT_ONCE), each
    # sample's candidates as rows of one evaluation: every row's leg lengths are computed on
    # their own, and each step is halved as one halving at a time halves it, so the accepted
    # pose and its residual are the bits that trying one halving at a time gives
    # (tests/robot/test_kinematics.py checks it against such a loop).
    # The full step alone first, without the set-up of a batch of halvings: a one-pose step that
    # takes it costs 91 µs so, 158 µs as the first batch of one.
    trial = x - step
    n = x.shape[0]
    accepted = np.zeros(n, dtype=bool)
    res = np.full(n, np.inf)
    check = _valid(trial)
    if check.any():
        e = _inverse(trial[check], geometry, passive_leg) - target[check]
        better = np.linalg.norm(e, axis=1) < err_norm[check]
        rows = np.flatnonzero(check)[better]
        accepted[rows] = True
        res[rows] = np.max(np.abs(e[better]), axis=1)
    if accepted.all():
        return trial, res, accepted
    todo = np.flatnonzero(~accepted)
    trial[todo] = x[todo]  # stuck, unless a halving below is accepted
    scaled = step[todo] * 0.5  # step / 2^k of the samples still to do
    k, chunk = 1, 0
    while k < halvings and todo.size:
        m = halvings - k if chunk >= len(_HALVINGS_AT_ONCE) else min(_HALVINGS_AT_ONCE[chunk], halvings - k)
        chunk += 1
        steps = np.empty((m, todo.size, 3))
        steps[0] = scaled
        for j in range(1, m):
            steps[j] = steps[j - 1] * 0.5
        candidates = x[todo] - steps  # (halvings, samples, 3)
        valid = _valid(candidates)
        better = np.zeros(valid.shape, dtype=bool)
        worst = np.full(valid.shape, np.inf)
        if valid.any():
            e = _inverse(candidates[valid], geometry, passive_leg) - np.broadcast_to(target[todo], steps.shape)[valid]
            better[valid] = np.linalg.norm(e, axis=1) < np.broadcast_to(err_norm[todo], valid.shape)[valid]
            worst[valid] = np.max(np.abs(e), axis=1)
        hit = better.any(axis=0)
        first = np.argmax(better, axis=0)[hit]
        rows = todo[hit]
        trial[rows] = candidates[first, hit]
        res[rows] = worst[first, hit]
        accepted[rows] = True
        scaled = steps[-1, ~hit] * 0.5
        todo = todo[~hit]
        k += m
    if todo.size:  # stuck: not moved
        e = _inverse(x[todo], geometry, passive_leg) - target[todo]
        res[todo] = np.max(np.abs(e), axis=1)
    return trial, res, accepted


@dataclass(frozen=True)
class ForwardKinematicsResult:
    """Output of :func:`forward_kinematics`.

    Attributes
    ----------
    poses : ndarray, shape (n_samples, 3)
        θ [rad], ψ [rad], c [mm] at the last iterate.
    converged : ndarray of bool, shape (n_samples,)
        Whether ``max_i |q_i(pose) − q_i| ≤ tol`` was reached within ``max_iter``.
    n_iter : ndarray of int, shape (n_samples,)
        Newton steps taken per sample.
    residual : ndarray, shape (n_samples,)
        Final ``max_i |q_i(pose) − q_i|`` [mm].
    """

    poses: np.ndarray
    converged: np.ndarray
    n_iter: np.ndarray
    residual: np.ndarray


def forward_kinematics(
    q,
    geometry: TriceptGeometry,
    *,
    passive_leg: str = "fixed",
    initial=None,
    tol: float = 1e-10,
    max_iter: int = 50,
) -> ForwardKinematicsResult:
    """Poses for given leg lengths by vectorized Newton iteration on the analytic Jacobian.

    The Tricept has no closed-form forward kinematics; each sample is solved by

    .. math::
        x_{k+1} = x_k - J(x_k)^{-1}\\,(q(x_k) - q^\\star)

    with each step halved until the pose stays valid (|θ|, |ψ| < π/2, c > 0) and the leg-length
    error decreases (backtracking), so a far start does not overshoot into another branch.

    Parameters
    ----------
    q : array-like, shape (n_samples, 3)
        Target leg lengths [mm], checked by :func:`check_leg_lengths`.
    geometry : TriceptGeometry
    passive_leg : {"fixed", "rotating"}
    initial : array-like, shape (n_samples, 3) or (3,), optional
        Starting poses (a controller passes the previous pose). By default θ = ψ = 0 and the
        ``c`` whose untilted leg length equals the mean of the three targets; samples that do
        not converge from there are retried from θ, ψ = ±0.25 rad. Where a singularity
        crosses the workspace, two poses share the same leg lengths and the start decides
        which one is returned.
    tol : float
        Convergence tolerance on the leg lengths [mm].
    max_iter : int
        Newton steps at most.

    Returns
    -------
    ForwardKinematicsResult
    """
    check_passive_leg(passive_leg)
    target = check_leg_lengths(q, geometry)
    tol = check_real(tol, "tol", minimum=0.0, exclusive_minimum=True)
    max_iter = check_count(max_iter, "max_iter", maximum=100_000)
    n = target.shape[0]
    if initial is not None:
        start = check_poses(initial, "initial")
        if start.shape[0] not in (1, n):
            raise ValueError(f"initial has {start.shape[0]} rows; it needs 1 or {n} (one per row of q)")
        x0 = np.array(np.broadcast_to(start, (n, 3)), dtype=float)
        return _newton(target, x0, geometry, passive_leg, tol, max_iter)
    mean = target.mean(axis=1)
    height = np.sqrt(np.maximum(mean**2 - (geometry.b - geometry.a) ** 2 / 3.0, 1e-6))
    c0 = np.maximum(height - geometry.d, 1e-3)
    result = None
    for theta0, psi0 in _STARTS:
        x0 = np.column_stack([np.full(n, theta0), np.full(n, psi0), c0])
        if result is None:
            result = _newton(target, x0, geometry, passive_leg, tol, max_iter)
            continue
        retry = ~result.converged
        if not retry.any():
            break
        again = _newton(target[retry], x0[retry], geometry, passive_leg, tol, max_iter)
        for field in ("poses", "converged", "n_iter", "residual"):
            getattr(result, field)[retry] = getattr(again, field)
    return result


#: Starting tilts tried in turn by :func:`forward_kinematics` for samples not yet converged.
_STARTS = ((0.0, 0.0), (0.25, 0.25), (-0.25, 0.25), (0.25, -0.25), (-0.25, -0.25))


def _newton(target, x, geometry, passive_leg, tol, max_iter) -> ForwardKinematicsResult:
    n_iter = np.zeros(target.shape[0], dtype=int)
    residual = np.max(np.abs(_inverse(x, geometry, passive_leg) - target), 1)
    active = residual > tol
    for _ in range(max_iter):
        if not active.any():
            break
        idx = np.flatnonzero(active)
        xa = x[idx]
        err = _inverse(xa, geometry, passive_leg) - target[idx]
        jac = _jacobian(xa, geometry, passive_leg)
        ok = np.abs(np.linalg.det(jac)) > 1e-300
        step = np.zeros_like(xa)
        step[ok] = np.linalg.solve(jac[ok], err[ok][:, :, np.newaxis])[:, :, 0]
        err_norm = np.linalg.norm(err, axis=1)
        trial, res, moved = _backtrack(xa, step, err_norm, target[idx], geometry, passive_leg)
        x[idx] = trial
        n_iter[idx] += 1
        residual[idx] = res
        active[idx] = (res > tol) & ok & moved
    return ForwardKinematicsResult(
        poses=x, converged=residual <= tol, n_iter=n_iter, residual=residual
    )
