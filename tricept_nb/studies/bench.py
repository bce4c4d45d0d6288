"""Speed measurements: ratios against a baseline timed in the same process.

Wall-clock numbers vary between machines and runs; the ratios are what the book compares.
Each function times with ``time.perf_counter``, best of ``repeat`` runs, BLAS pinned to one
thread (tiny matrices run faster that way on two cores).
"""

from __future__ import annotations

import numpy as np

from ..nets.mlp import DENSE_SUMMATIONS, DenseLMRegressor, LMRegressor
from ..nets.rbf import NewRBRegressor
from ..pipeline.threads import one_blas_thread
from ..pipeline.timing import MAX_REPEAT as _MAX_REPEAT
from ..pipeline.timing import best_time
from ..validation import check_array, check_int, check_real

__all__ = ["lm_vs_scipy", "lm_vs_dense", "lm_vs_gram", "newrb_vs_plain", "LM_GRAM_TARGET"]


def lm_vs_scipy(x: np.ndarray, y: np.ndarray, *, epochs: int = 222, hidden: int = 5, seed: int = 0,
                repeat: int = 3) -> dict:
    """``LMRegressor`` against ``scipy.optimize.least_squares(method="lm")`` on the same network.

    Same data (all rows, no validation split), same Nguyen–Widrow start, same analytic
    Jacobian, same budget: ``epochs`` LM iterations here, ``max_nfev = epochs`` for MINPACK
    (with an analytic Jacobian each of its iterations costs one evaluation).
    """
    x, y = _check_xy(x, y, epochs=(epochs, 1, 10**6), hidden=(hidden, 1, 10**4), seed=(seed, 0, 2**63 - 1),
                     repeat=(repeat, 1, _MAX_REPEAT))
    from scipy.optimize import least_squares

    def ours():
        return LMRegressor(hidden_layer_size=hidden, max_epochs=epochs, validation_fraction=0.0,
                           random_state=seed).fit(x, y)

    t_ours, model = best_time(ours, repeat)
    start = LMRegressor(hidden_layer_size=hidden, max_epochs=0, validation_fraction=0.0,
                        random_state=seed).fit(x, y)
    xn = (x - start.x_min_) * start.x_scale_ - 1.0
    tn = (y - start.y_min_) * start.y_scale_ - 1.0

    def scipy_lm():
        with one_blas_thread():
            return least_squares(
                lambda w: start.errors_and_jacobian(w, xn, tn, False)[0].ravel(),
                start.weights_.copy(), jac=lambda w: start.errors_and_jacobian(w, xn, tn)[1].copy(),
                method="lm", max_nfev=epochs, xtol=1e-15, ftol=1e-15, gtol=1e-15,
            )

    t_scipy, sol = best_time(scipy_lm, repeat)
    return {
        "ours_s": t_ours, "scipy_s": t_scipy, "ratio_scipy_over_ours": t_scipy / t_ours,
        "ours_mse": float(np.mean((model.predict(x) - y) ** 2)),
        "scipy_mse": float(np.mean(sol.fun**2)), "scipy_nfev": int(sol.nfev), "ours_epochs": model.n_iter_,
    }




def _check_xy(x, y, **counts) -> tuple[np.ndarray, np.ndarray]:
    # The data and the integer options shared by the comparisons below.
    x = check_array(x, "x", min_rows=2)
    y = check_array(y, "y", min_rows=2)
    if len(x) != len(y):
        raise ValueError(f"x has {len(x)} rows but y has {len(y)}")
    for name, (value, low, high) in counts.items():
        check_int(value, name, minimum=low, maximum=high)
    return x, y


def _curve_diff(a: np.ndarray, b: np.ndarray) -> float:
    n = min(len(a), len(b))
    return float(np.max(np.abs(a[:n] / b[:n] - 1)))


def lm_vs_dense(x: np.ndarray, y: np.ndarray, *, epochs: int = 222, hidden: int = 5, seed: int = 0,
                repeat: int = 3, jacobian_scaling: str = "mean") -> dict:
    """``LMRegressor`` (normal equations from the network's structure) against the same
    estimator forming the dense Jacobian, same data, start and validation split.

    ``curve_rel_diff`` is the largest relative difference of the per-epoch training MSE;
    ``same_mu`` whether μ took the same value at every epoch. ``dense_spread`` is what rounding
    alone gives: the largest such difference between the dense form and itself with its sums
    over the Jacobian's rows taken in another order (rows reversed, two halves, numpy's einsum;
    each in ``dense_spread_by``), from the same start.
    """
    x, y = _check_xy(x, y, epochs=(epochs, 1, 10**6), hidden=(hidden, 1, 10**4), seed=(seed, 0, 2**63 - 1),
                     repeat=(repeat, 1, _MAX_REPEAT))
    kwargs = dict(hidden_layer_size=hidden, max_epochs=epochs, random_state=seed,
                  jacobian_scaling=jacobian_scaling)
    t_ours, ours = best_time(lambda: LMRegressor(**kwargs).fit(x, y), repeat)
    t_dense, dense = best_time(lambda: DenseLMRegressor(**kwargs).fit(x, y), repeat)
    n = min(len(ours.loss_curve_), len(dense.loss_curve_))
    spread = {}
    for order in DENSE_SUMMATIONS:
        other = DenseLMRegressor(**kwargs)
        other.summation = order
        spread[order] = _curve_diff(other.fit(x, y).loss_curve_, dense.loss_curve_)
    return {
        "ours_s": t_ours, "dense_s": t_dense, "ratio_dense_over_ours": t_dense / t_ours,
        "epochs": int(ours.n_iter_), "dense_epochs": int(dense.n_iter_),
        "curve_rel_diff": _curve_diff(ours.loss_curve_, dense.loss_curve_),
        "same_mu": bool(np.array_equal(ours.mu_curve_[:n], dense.mu_curve_[:n])),
        "dense_spread": max(spread.values()), "dense_spread_by": spread,
    }


#: The most ``LMRegressor``'s fit may take, in units of forming the dense ``JᵀJ`` once per epoch.
LM_GRAM_TARGET = 1.5


def lm_vs_gram(x: np.ndarray, y: np.ndarray, *, epochs: int = 222, hidden: int = 5, seed: int = 0,
               repeat: int = 5) -> dict:
    """``LMRegressor``'s whole fit of ``epochs`` epochs against one matrix product per epoch:
    the dense ``JᵀJ`` formed ``epochs`` times from a Jacobian already at hand.

    The product is the floor of any LM that forms the dense normal equations; the fit also
    runs the forward passes, the validation, the damped solves and every rejected step.
    ``ratio_fit_over_gram`` is held against :data:`LM_GRAM_TARGET`. The Jacobian has as many
    rows as the fit trains on (the samples less the validation share), at the start weights.
    """
    x, y = _check_xy(x, y, epochs=(epochs, 1, 10**6), hidden=(hidden, 1, 10**4), seed=(seed, 0, 2**63 - 1),
                     repeat=(repeat, 1, _MAX_REPEAT))
    kwargs = dict(hidden_layer_size=hidden, max_epochs=epochs, random_state=seed)
    t_fit, model = best_time(lambda: LMRegressor(**kwargs).fit(x, y), repeat)
    start = LMRegressor(**{**kwargs, "max_epochs": 0}).fit(x, y)
    n_train = len(x) - int(round(start.validation_fraction * len(x)))
    xn = (x[:n_train] - start.x_min_) * start.x_scale_ - 1.0
    tn = (y[:n_train].reshape(n_train, -1) - start.y_min_) * start.y_scale_ - 1.0
    _, jac = start.errors_and_jacobian(start.weights_, xn, tn)

    def gram():
        with one_blas_thread():
            for _ in range(epochs):
                jac.T @ jac

    t_gram, _ = best_time(gram, repeat)
    return {"fit_s": t_fit, "gram_s": t_gram, "ratio_fit_over_gram": t_fit / t_gram,
            "target": LM_GRAM_TARGET, "within_target": bool(t_fit / t_gram <= LM_GRAM_TARGET),
            "epochs": int(model.n_iter_), "jacobian_shape": list(jac.shape)}


def newrb_vs_plain(x: np.ndarray, y: np.ndarray, *, spread: float, neurons: int = 20,
                   repeat: int = 3) -> dict:
    """``NewRBRegressor`` (sums over repeated inputs grouped) against the same algorithm with
    every training row its own row and candidate (``group_repeats=False``), timed once.

    Where inputs repeat the two round differently, and on a near-dependent design rounding
    decides the picks: ``same_picks`` counts the agreeing leading picks.
    """
    x, y = _check_xy(x, y, neurons=(neurons, 1, 10**5), repeat=(repeat, 1, _MAX_REPEAT))
    spread = check_real(spread, "spread", minimum=0.0, exclusive_minimum=True)
    t_ours, model = best_time(lambda: NewRBRegressor(spread=spread, max_neurons=neurons).fit(x, y), repeat)
    t_plain, plain = best_time(
        lambda: NewRBRegressor(spread=spread, max_neurons=neurons, group_repeats=False).fit(x, y), 1)
    ours, other = model.center_indices_.tolist(), plain.center_indices_.tolist()
    agree = next((k for k, (p, q) in enumerate(zip(ours, other, strict=False)) if p != q), min(len(ours), len(other)))
    return {
        "ours_s": t_ours, "plain_s": t_plain, "ratio_plain_over_ours": t_plain / t_ours,
        "same_picks": agree, "n_distinct": model.n_distinct_, "n_rows": len(x),
        "ours_mse": float(model.loss_curve_[-1]), "plain_mse": float(plain.loss_curve_[-1]),
    }
