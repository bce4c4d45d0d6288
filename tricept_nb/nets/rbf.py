"""A radial basis function network grown one neuron at a time, as MATLAB's ``newrb``.

``newrb`` (its inner function ``designrb``, Chen, Cowan & Grant's orthogonal least squares)
takes every training sample as a candidate centre. Each step it scores every remaining
candidate column ``P_j`` of the radbas design — deflated against the neurons chosen so far —
by its squared cosine with each target,

.. math::
    e_{sj} = \\frac{(P_j^T d_s)^2}{(d_s^T d_s)(P_j^T P_j)}, \\qquad
    j^* = \\arg\\max_j \\sum_s e_{sj}^2 \\quad (\\text{NaN} \\to 0,\\ \\text{first maximum}),

adds the winner as a neuron, deflates every remaining candidate against it,
``P ← P − w (wᵀP)/(wᵀw)``, and solves the linear output layer (with bias) ``t / [a1; 1]`` by
MATLAB's rectangular backslash. It stops when the MSE falls below ``goal`` or after
``max_neurons``. The radbas of a neuron is

.. math::
    \\rho(x) = \\exp\\!\\big(-(0.8326\\,\\lVert x - c\\rVert / \\text{spread})^2\\big)

so it is 0.5 at a distance ``spread`` from its centre (Eq. (6) of the paper with
``β = (0.8326/spread)²``). No input scaling: distances mix radians and millimetres as given.

The default of :class:`NewRBRegressor` is that algorithm with no rule the toolbox lacks. Its
results on a near-dependent design are set by rounding, so the alternatives a different
implementation could have made are options: candidates restricted to distinct inputs (what
exact arithmetic gives), a re-orthogonalized selection with a stated dependence tolerance, and
the minimum-norm least squares instead of the basic solution.
"""

from __future__ import annotations

import hashlib

import numpy as np
import scipy.linalg
from numba import njit
from scipy.spatial.distance import cdist
from sklearn.utils.validation import check_is_fitted

from ..pipeline.threads import one_blas_thread
from ..validation import (
    MAX_SAMPLES,
    check_array,
    check_choice,
    check_estimator_params,
    check_int_sequence,
    check_real,
)
from .base import MultiOutputRegressor, check_predict_data

__all__ = ["NewRBRegressor", "radbas_design", "solve_output_layer", "RADBAS_HALF",
           "CANDIDATES", "SELECTIONS", "SOLVERS", "NEWRB_PARAMS"]

#: sqrt(−ln 0.5): radbas(RADBAS_HALF) = 0.5, MATLAB's bias factor 0.8326.
RADBAS_HALF = float(np.sqrt(-np.log(0.5)))
CANDIDATES = ("all", "distinct")
SELECTIONS = ("toolbox", "stable")
SOLVERS = ("qr", "lstsq")

#: Hyperparameters of :class:`~tricept_nb.nets.rbf.NewRBRegressor`, as :data:`~tricept_nb.nets.mlp.LM_PARAMS`.
NEWRB_PARAMS = {
    "spread": "real", "goal": "real", "tol": "real", "max_neurons": ("int", MAX_SAMPLES),
    "group_repeats": "bool", "candidates": "str", "selection": "str", "solver": "str",
}


def radbas_design(X: np.ndarray, centres: np.ndarray, spread: float) -> np.ndarray:
    """Radbas outputs, shape (n_samples, n_centres): ``exp(−(0.8326·‖x − c‖/spread)²)``.

    Distances from differences, as MATLAB's ``dist``: a sample's distance to itself is 0.
    """
    X, centres = check_array(X, "X"), check_array(centres, "centres")
    if X.shape[1] != centres.shape[1]:
        raise ValueError(f"centres have {centres.shape[1]} features but X has {X.shape[1]}")
    spread = check_real(spread, "spread", minimum=0.0, exclusive_minimum=True)
    return _radbas(X, centres, spread)


def _radbas(X: np.ndarray, centres: np.ndarray, spread: float) -> np.ndarray:
    # radbas_design of checked arguments. Each entry is computed on its own, from its sample and
    # its centre alone: the rows of a subset of X get the bits of those rows of the whole.
    return np.exp(-(cdist(X, centres) * (RADBAS_HALF / spread)) ** 2)


def solve_output_layer(a: np.ndarray, t: np.ndarray, solver: str = "qr"
                       ) -> tuple[np.ndarray, np.ndarray, int]:
    """Output weights and bias with ``[a, 1] @ [W; b] ≈ t`` in least squares.

    ``solver="qr"`` is MATLAB's rectangular backslash (``solvelin2``: ``t / [a1; ones]``):
    QR with column pivoting, rank ``r`` = number of ``|R_ii| > max(m, n)·eps(|R_11|)``, and the
    basic solution (the ``n − r`` trailing pivoted coefficients set to 0). ``solver="lstsq"``
    is the minimum-norm solution by SVD (``numpy.linalg.lstsq``).

    Parameters
    ----------
    a : ndarray, shape (n_samples, n_neurons)
    t : ndarray, shape (n_samples, n_outputs)

    Returns
    -------
    coef : ndarray, shape (n_neurons, n_outputs)
    intercept : ndarray, shape (n_outputs,)
    rank : int
        The numerical rank the solver found for ``[a, 1]``.
    """
    a, t = check_array(a, "a"), check_array(t, "t")
    if len(a) != len(t):
        raise ValueError(f"a has {len(a)} rows but t has {len(t)}")
    check_choice(solver, "solver", SOLVERS)
    design = np.hstack([a, np.ones((a.shape[0], 1))])
    if solver == "lstsq":
        coef, _, rank, _ = np.linalg.lstsq(design, t, rcond=None)
        return coef[:-1], coef[-1], int(rank)
    q, r, piv = scipy.linalg.qr(design, mode="economic", pivoting=True)
    diag = np.abs(np.diag(r))
    rank = int(np.sum(diag > max(design.shape) * np.spacing(diag[0])))
    coef = np.zeros((design.shape[1], t.shape[1]))
    coef[piv[:rank]] = scipy.linalg.solve_triangular(r[:rank, :rank], q[:, :rank].T @ t)
    return coef[:-1], coef[-1], rank


class NewRBRegressor(MultiOutputRegressor):
    """RBF network grown by orthogonal least squares, as MATLAB's ``newrb``.

    Parameters
    ----------
    spread : float, default 1.0
        Distance at which a neuron's output falls to 0.5 (MATLAB's meaning; default 1).
    goal : float, default 0.0
        Stop when the training MSE is below ``goal`` (MATLAB: ``MSE < goal``, tested from
        the second neuron on).
    max_neurons : int, default 20
        The paper: at most 20.
    candidates : {"all", "distinct"}, default "all"
        ``"all"``: every training row is a candidate centre, repeated inputs included, as
        ``newrb``. In floating point a repeat's deflated column is rounding noise whose
        normalized score can rival the best one, so repeats get picked and add nothing.
        ``"distinct"``: only the first row of each distinct input — what exact arithmetic
        gives, where a repeat's deflated column is exactly 0 (score NaN → 0).
    selection : {"toolbox", "stable"}, default "toolbox"
        ``"toolbox"``: classical deflation ``P ← P − w (wᵀP)/(wᵀw)`` and the score above, no
        tolerance. ``"stable"``: each new direction is re-orthogonalized against all chosen
        ones (twice Gram–Schmidt) and normalized, and a candidate whose deflated norm is at
        most ``tol`` times its original norm counts as dependent (score 0).
    solver : {"qr", "lstsq"}, default "qr"
        Output layer: MATLAB's backslash (pivoted QR, basic solution) or minimum-norm SVD
        least squares; see :func:`solve_output_layer`.
    tol : float, default 1e-12
        Relative dependence tolerance of ``selection="stable"`` (unused by the toolbox).
    group_repeats : bool, default True
        Sum over the rows of a repeated input once, weighted by its count (fewer operations;
        the same algorithm, rounded differently). ``False`` treats every row separately, as
        a plain transcription does — slower where the inputs repeat.
    solve_at : sequence of int or None, default None
        Neuron counts after which the output layer is solved. ``None``: after every neuron, as
        ``designrb`` does to test its goal. A sequence (only with ``goal=0``, which no MSE can
        fall below) solves it only there and at the last count: the picks do not depend on the
        output layer, so the networks at those counts are the same to the bit, for the cost of
        a few least-squares solves instead of one per neuron. ``loss_curve_`` is then NaN and
        ``rank_curve_`` −1 at the other counts, and :meth:`staged_predict` yields None there.

    Attributes
    ----------
    centres_ : ndarray, shape (n_neurons, n_features)
        The training samples picked as centres, in order.
    center_indices_ : ndarray of int
        Their row numbers in the training data.
    coef_ : ndarray, shape (n_neurons, n_outputs)
    intercept_ : ndarray, shape (n_outputs,)
    loss_curve_ : ndarray, shape (n_neurons,)
        Training MSE after each neuron.
    score_curve_ : ndarray, shape (n_neurons,)
        The winning ``Σ_s e_sj²`` of each pick.
    rank_curve_ : ndarray of int
        Rank of the output-layer design ``[a1, 1]`` after each neuron, as the solver found it.
    repeat_picks_ : int
        Picks whose input equals an earlier centre's (they add nothing).
    n_distinct_ : int
        Distinct inputs among the training rows.
    n_iter_ : int
        Neurons used.
    stop_reason_ : str
        ``"goal"``, ``"max_neurons"``, ``"exhausted"`` (every candidate is a centre) or
        ``"no_candidate"``: every remaining score is 0, nothing left adds anything. MATLAB
        would then take the first remaining column; this estimator stops instead.
    """

    def __init__(self, spread=1.0, goal=0.0, max_neurons=20, candidates="all",
                 selection="toolbox", solver="qr", tol=1e-12, group_repeats=True, solve_at=None):
        self.spread = spread
        self.goal = goal
        self.max_neurons = max_neurons
        self.candidates = candidates
        self.selection = selection
        self.solver = solver
        self.tol = tol
        self.group_repeats = group_repeats
        self.solve_at = solve_at

    def _check_params(self) -> None:
        check_estimator_params(self, NEWRB_PARAMS)

        def positive(name, strict):
            # Kind and finiteness are checked above; here only the sign.
            v = getattr(self, name)
            if not (v > 0 if strict else v >= 0):
                raise ValueError(f"{name}={v!r} must be a finite number {'>' if strict else '>='} 0")

        positive("spread", True)
        positive("goal", False)
        positive("tol", True)
        mn = self.max_neurons
        if isinstance(mn, (bool, np.bool_)) or not isinstance(mn, (int, np.integer)) or mn < 1:
            raise ValueError(f"max_neurons={mn!r} must be an integer >= 1")
        if not isinstance(self.group_repeats, (bool, np.bool_)):
            raise ValueError(f"group_repeats={self.group_repeats!r} must be True or False")
        for name, allowed in (("candidates", CANDIDATES), ("selection", SELECTIONS), ("solver", SOLVERS)):
            if getattr(self, name) not in allowed:
                raise ValueError(f"{name}={getattr(self, name)!r} must be one of {allowed}")
        if self.solve_at is not None:
            check_int_sequence(self.solve_at, "solve_at", minimum=1)
            if self.goal > 0:
                raise ValueError(f"solve_at={self.solve_at!r} needs goal=0: a goal of {self.goal!r} is tested "
                                 "on the MSE after every neuron")

    def fit(self, X, y):
        """Grow the network on ``X`` (n_samples, n_features) and ``y``."""
        self._check_params()
        X, t = self._validate_fit_data(X, y)
        with one_blas_thread():
            self._grow(X, t)
        return self

    def _grow(self, X: np.ndarray, t: np.ndarray) -> None:
        # Repeated inputs (the paper's trajectory dwells) give identical rows of the candidate
        # matrix P, and deflation keeps them identical: every sum over rows is a sum over
        # distinct inputs weighted by their count (the same arithmetic, fewer operations).
        # Identical candidate columns are one column with a count: when it is picked, its
        # remaining copies stay in place and are deflated against it, as in the toolbox, where
        # the copies are separate columns holding the same numbers.
        _, first, inverse = np.unique(X, axis=0, return_index=True, return_inverse=True)
        inverse = inverse.ravel()
        self.n_distinct_ = int(len(first))
        firsts = np.sort(first)  # each distinct input's first row, in row order
        if self.group_repeats:
            rows, members = X[firsts], np.argsort(np.argsort(first))[inverse]
        else:  # every row its own row and column, as a plain transcription
            rows, members = X, np.arange(len(X))
        weight = np.bincount(members).astype(float)
        if self.candidates == "all":
            copies = weight.copy()
        else:
            copies = np.zeros(len(rows))
            copies[members[firsts]] = 1.0
        taken = np.zeros(len(rows), dtype=int)
        t_sum = np.zeros((len(rows), t.shape[1]))
        np.add.at(t_sum, members, t)
        p, pp, pd_ = _candidates(rows, self.spread, weight, t_sum)
        norms2 = pp.copy()  # |A_j|², for the stable tolerance
        dd = np.sum(t * t, axis=0)
        stable = self.selection == "stable"
        basis = np.empty((len(rows), 0))
        design = np.empty((len(X), 0))
        used: list[int] = []
        losses, scores, ranks, path = [], [], [], []
        stop = "max_neurons"
        n_steps = min(self.max_neurons, int(copies.sum()))
        solve_at = None if self.solve_at is None else set(self.solve_at)
        for step in range(n_steps):
            with np.errstate(divide="ignore", invalid="ignore"):
                e = pd_**2 / (pp[:, np.newaxis] * dd[np.newaxis, :])
            if stable:
                e[pp <= self.tol**2 * norms2] = 0.0
            score = np.sum(np.nan_to_num(e, nan=0.0) ** 2, axis=1)
            score[copies == 0] = -np.inf
            pick = int(np.argmax(score))
            if not score[pick] > 0:
                stop = "no_candidate"
                break
            copies[pick] -= 1
            w = _column(p, pick)
            if stable:
                for _ in range(2):
                    w -= basis @ (basis.T @ (weight * w))
                w /= np.sqrt(weight @ (w * w))
                basis = np.hstack([basis, w[:, np.newaxis]])
            # The candidate's training row: for a copy, the next row holding the same input.
            taken[pick] += 1
            used.append(int(np.flatnonzero(members == pick)[taken[pick] - 1]))
            scores.append(float(score[pick]))
            # The new neuron's column only, at the distinct rows, then at every row from its
            # distinct row: each entry of the design is computed on its own, so appending it
            # gives the matrix radbas_design(X, X[used]) gives, bit for bit.
            design = np.hstack([design, _radbas(rows, X[used[-1:]], self.spread)[members]])
            if solve_at is None or len(used) in solve_at or step == n_steps - 1:
                solved = _solved(design, t, self.solver)
            else:
                solved = None
            path.append(None if solved is None else solved[:2])
            losses.append(solved[3] if solved else np.nan)
            ranks.append(solved[2] if solved else -1)
            # designrb tests the goal from the second neuron on.
            if len(used) > 1 and losses[-1] < self.goal:
                stop = "goal"
                break
            if not copies.any():
                stop = "exhausted"
                break
            # The remaining candidates deflated against the new neuron, for the next pick (none
            # after the last).
            if step < n_steps - 1:
                pp, pd_ = _sweep(p, w, weight, t_sum, len(rows))
        if not used:
            raise ValueError("no candidate centre explains any of the targets (all scores are 0): "
                             "are the targets all zero?")
        if path[-1] is None:  # stopped early (exhausted, or nothing left to add): solve the last count
            coef, intercept, ranks[-1], losses[-1] = _solved(design, t, self.solver)
            path[-1] = (coef, intercept)
        self.center_indices_ = np.array(used)
        self.centres_ = X[used].copy()
        self.coef_, self.intercept_ = path[-1]
        self.loss_curve_ = np.array(losses)
        self.score_curve_ = np.array(scores)
        self.rank_curve_ = np.array(ranks)
        self._path = path
        self.repeat_picks_ = int(len(used) - np.unique(inverse[self.center_indices_]).size)
        self.n_iter_ = len(used)
        self.stop_reason_ = stop

    def predict(self, X):
        """Network outputs for ``X``."""
        check_is_fitted(self, "coef_")
        X = check_predict_data(self, X)
        y = radbas_design(X, self.centres_, self.spread) @ self.coef_ + self.intercept_
        return self._output(y)

    def staged_predict(self, X):
        """Outputs for ``X`` of the network after each neuron, as it was grown (a generator; None
        at a count whose output layer was not solved, see ``solve_at``)."""
        check_is_fitted(self, "coef_")
        X = check_predict_data(self, X)
        a = radbas_design(X, self.centres_, self.spread)
        for k, solved in enumerate(self._path, start=1):
            yield None if solved is None else self._output(a[:, :k] @ solved[0] + solved[1])


#: Candidate columns per panel of the candidate matrix P, which is held as panels of this many
#: columns, each panel row-major and contiguous (for 1 687 rows, 430 kB: in a core's L2 cache
#: while the deflation passes over it twice), so that the compiled loops run along a row of a
#: panel in vector registers. Each column's sums run over the rows in row order whatever the
#: width, so the width changes no bit (tests/nets/test_rbf.py checks it).
_PANEL = 32


def _solved(design: np.ndarray, t: np.ndarray, solver: str) -> tuple[np.ndarray, np.ndarray, int, float]:
    # The output layer on the design so far, its rank and its training MSE.
    coef, intercept, rank = solve_output_layer(design, t, solver)
    return coef, intercept, rank, float(np.mean((t - (design @ coef + intercept)) ** 2))


#: The last candidate matrix built (its key, P, PP and Pᵀd), for a fit on the same rows with the
#: same spread right after (the variants of one data set): copied, not recomputed, to the bit.
_LAST_CANDIDATES: list = []


def _candidates(rows: np.ndarray, spread: float, weight: np.ndarray, t_sum: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    # The radbas design of every candidate centre at every distinct row, panelled
    # (:func:`_panelled`), and its column statistics, as a fresh copy.
    key = hashlib.sha256(b"".join(np.ascontiguousarray(a).tobytes() for a in (rows, weight, t_sum))
                         + repr((rows.shape, t_sum.shape, float(spread), _PANEL)).encode()).digest()
    if not _LAST_CANDIDATES or _LAST_CANDIDATES[0] != key:
        p = _panelled_radbas(rows, spread)
        _LAST_CANDIDATES[:] = [key, p, *_sweep(p, None, weight, t_sum, len(rows))]
    _, p, pp, pd_ = _LAST_CANDIDATES
    return p.copy(), pp.copy(), pd_.copy()


def _panelled(p: np.ndarray) -> np.ndarray:
    # (n_rows, n) -> (n_panels, n_rows, _PANEL): column j is column j % _PANEL of panel
    # j // _PANEL; the last panel is padded with zero columns (their statistics are cut off).
    n_rows, n = p.shape
    n_panels = -(-n // _PANEL)
    padded = np.zeros((n_rows, n_panels * _PANEL))
    padded[:, :n] = p
    return np.ascontiguousarray(padded.reshape(n_rows, n_panels, _PANEL).transpose(1, 0, 2))


def _panelled_radbas(rows: np.ndarray, spread: float) -> np.ndarray:
    # _panelled(radbas_design(rows, rows, spread)), one panel at a time: a panel's columns are
    # the radbas of its candidate centres at every row, each entry computed as the whole
    # matrix computes it (the same bits), without the whole matrix and its two copies (for
    # chapter 9's 4 818 rows, 186 MB each).
    n_rows = len(rows)
    n_panels = -(-n_rows // _PANEL)
    p = np.zeros((n_panels, n_rows, _PANEL))
    for k in range(n_panels):
        centres = rows[k * _PANEL:(k + 1) * _PANEL]
        p[k, :, :len(centres)] = _radbas(rows, centres, spread)
    return p


def _column(p: np.ndarray, j: int) -> np.ndarray:
    # Column j of the panelled matrix, contiguous.
    return p[j // _PANEL, :, j % _PANEL].copy()


def _sweep(p: np.ndarray, w: np.ndarray | None, weight: np.ndarray, t_sum: np.ndarray, n_columns: int
           ) -> tuple[np.ndarray, np.ndarray]:
    # designrb's deflation P ← P − w (wᵀP)/(wᵀw) of the panelled P against w, in place (w None:
    # no deflation), and from the same pass the statistics of its first n_columns columns,
    # PP_j = Σ_i weight_i P_ij² and (Pᵀd)_js = Σ_i P_ij t_is over all rows, from the distinct
    # rows. The sums over the rows run in row order, one rounded operation at a time, in
    # compiled loops (_sweep_loops); wᵀw is numpy's pairwise sum. No BLAS, no fused multiply-add,
    # no reassociation: the bits depend on the rows and their order, not on the BLAS kernel or
    # the CPU's vector units.
    # - wᵀw and wᵀP_j are summed in two different orders, as MATLAB's ``wj'*wj`` and ``wj'*P``
    #   are two BLAS routines: a copy of the picked column deflates to rounding noise (a_j is 1
    #   only to within rounding), not to an exact 0, as in the toolbox as run.
    # - MATLAB's ``P - wj * a`` forms the product, rounded, then subtracts; so do the loops. A
    #   fused multiply-add (BLAS dger) rounds once instead: a copy of the picked column then
    #   deflates to an exact multiple of it, keeps its score and is picked again and again.
    n_panels, n_rows, width = p.shape
    n_out = t_sum.shape[1]
    pp, pd_ = np.empty(n_panels * width), np.empty((n_panels, n_out, width))
    weight = np.ascontiguousarray(weight, dtype=float)
    deflate = w is not None
    w = np.ascontiguousarray(w if deflate else np.zeros(n_rows), dtype=float)
    ww = float(np.sum(w * (weight * w))) if deflate else 1.0
    _sweep_loops(p, w, ww, deflate, weight, np.ascontiguousarray(t_sum, dtype=float), pp, pd_,
                 np.empty(n_panels * width))
    return pp[:n_columns], pd_.transpose(0, 2, 1).reshape(-1, n_out)[:n_columns]


# Compiled by numba at its first call; the machine code is cached beside this module.
@njit(cache=True, nogil=True, boundscheck=False)
def _sweep_loops(p, w, ww, deflate, weight, t, pp, pd_, a):  # pragma: no cover - runs compiled
    # Per panel k: a_j = (Σ_i weight_i w_i P_ij) / ww for its columns, then
    # row by row P_ij ← P_ij − w_i a_j and the sums of PP_j (into pp) and (Pᵀd)_js (into
    # pd_[k, s]). Without deflate, a is 0 and w is 0: P_ij − 0 is P_ij.
    # For three targets (the leg lengths, or a pose), the rows are taken two at a time into
    # accumulators of the panel's width, each sum still growing by row i, then row i + 1: half
    # the loads and stores of the accumulators, the same operations in the same order.
    n_panels, n_rows, width = p.shape
    n_out = t.shape[1]
    ak = np.empty(width)
    qk = np.empty(width)
    d0, d1, d2 = np.empty(width), np.empty(width), np.empty(width)
    dk = np.empty((n_out, width))
    for k in range(n_panels):
        panel = p[k]
        ak[:] = 0.0
        if deflate:
            for i in range(n_rows):
                m = weight[i] * w[i]
                row = panel[i]
                for j in range(width):
                    ak[j] += m * row[j]
            for j in range(width):
                ak[j] /= ww
        qk[:] = 0.0
        if n_out == 3:
            d0[:] = 0.0
            d1[:] = 0.0
            d2[:] = 0.0
            i = 0
            while i + 1 < n_rows:
                r0, r1 = panel[i], panel[i + 1]
                w0, w1, g0, g1 = w[i], w[i + 1], weight[i], weight[i + 1]
                a0, a1, a2 = t[i, 0], t[i, 1], t[i, 2]
                b0, b1, b2 = t[i + 1, 0], t[i + 1, 1], t[i + 1, 2]
                for j in range(width):
                    x = ak[j]
                    v = r0[j] - w0 * x
                    u = r1[j] - w1 * x
                    r0[j] = v
                    r1[j] = u
                    qk[j] = (qk[j] + (v * v) * g0) + (u * u) * g1
                    d0[j] = (d0[j] + v * a0) + u * b0
                    d1[j] = (d1[j] + v * a1) + u * b1
                    d2[j] = (d2[j] + v * a2) + u * b2
                i += 2
            if i < n_rows:
                r0, w0, g0 = panel[i], w[i], weight[i]
                a0, a1, a2 = t[i, 0], t[i, 1], t[i, 2]
                for j in range(width):
                    v = r0[j] - w0 * ak[j]
                    r0[j] = v
                    qk[j] += (v * v) * g0
                    d0[j] += v * a0
                    d1[j] += v * a1
                    d2[j] += v * a2
            dk[0], dk[1], dk[2] = d0, d1, d2
        else:
            dk[:, :] = 0.0
            for i in range(n_rows):
                row = panel[i]
                wi = w[i]
                g = weight[i]
                for j in range(width):
                    v = row[j] - wi * ak[j]
                    row[j] = v
                    qk[j] += (v * v) * g
                for s in range(n_out):
                    u = t[i, s]
                    ds = dk[s]
                    for j in range(width):
                        ds[j] += row[j] * u
        a[k * width:(k + 1) * width] = ak
        pp[k * width:(k + 1) * width] = qk
        pd_[k] = dk
