"""A one-hidden-layer perceptron trained by Levenberg–Marquardt, as MATLAB's ``trainlm``.

Section 4 of the paper trains a 3-5-3 network (``feedforwardnet`` with ``trainlm``) for 222
epochs. :class:`LMRegressor` is that network as a scikit-learn estimator: Nguyen–Widrow
initialization, MATLAB's μ schedule and stopping rules, a validation split drawn like
``dividerand`` for the ``max_fail`` rule, and ``mapminmax`` of inputs and targets to [−1, 1]
inside the network, as ``feedforwardnet`` does by default.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg
from sklearn.utils.validation import check_is_fitted

from ..pipeline.threads import one_blas_thread
from ..validation import ParameterTypeError, check_choice, check_count, check_estimator_params
from .base import MultiOutputRegressor, check_predict_data

__all__ = ["LMRegressor", "nguyen_widrow", "JACOBIAN_SCALINGS", "MU_FLOOR", "LM_PARAMS",
           "DenseLMRegressor", "DENSE_SUMMATIONS"]

JACOBIAN_SCALINGS = ("mean", "sum")

_ACTIVATIONS = ("tansig", "logsig")


#: Hyperparameters of :class:`~tricept_nb.nets.mlp.LMRegressor` by kind: ``("int", cap)`` an
#: integer up to ``cap``, ``"real"`` a finite real, ``"bool"``, ``"str"``, ``"random_state"``.
#: Ranges are the estimator's own checks; these refuse the wrong kinds (strings, bools, NaN,
#: complex) and sizes that would not fit in memory, before any range is compared.
LM_PARAMS = {
    "hidden_layer_size": ("int", 10_000), "max_epochs": ("int", 10_000_000), "max_fail": ("int", 10_000_000),
    "goal": "real", "min_grad": "real", "mu": "real", "mu_dec": "real", "mu_inc": "real", "mu_max": "real",
    "validation_fraction": "real", "normalize": "bool", "random_state": "random_state", "activation": "str",
    "jacobian_scaling": "str",
}


def _activate(z: np.ndarray, kind: str, derivative: bool = True) -> tuple[np.ndarray, np.ndarray | None]:
    # Eq. (3) tanh and Eq. (4) logistic, with their derivatives (None without ``derivative``).
    h = np.tanh(z) if kind == "tansig" else 1.0 / (1.0 + np.exp(-z))
    return h, (_derivative(h, kind) if derivative else None)


def _derivative(h: np.ndarray, kind: str) -> np.ndarray:
    # The transfer function's derivative from its output.
    return 1.0 - h * h if kind == "tansig" else h * (1.0 - h)


def nguyen_widrow(n_hidden: int, n_inputs: int, rng: np.random.Generator,
                  activation: str = "tansig") -> tuple[np.ndarray, np.ndarray]:
    """Nguyen–Widrow initial weights and biases of a hidden layer, as MATLAB's ``initnw``.

    For inputs scaled to [−1, 1]: random unit-length weight rows of magnitude
    ``0.7 · H^(1/R)``, biases spread evenly over ``[−magnitude, magnitude]`` with the sign of
    the first weight, then scaled to the transfer function's active input range ([−2, 2] for
    tansig, [−4, 4] for logsig).

    Returns
    -------
    W : ndarray, shape (n_hidden, n_inputs)
    b : ndarray, shape (n_hidden,)
    """
    n_hidden = check_count(n_hidden, "n_hidden", maximum=LM_PARAMS["hidden_layer_size"][1])
    n_inputs = check_count(n_inputs, "n_inputs", maximum=100_000)
    if not isinstance(rng, np.random.Generator):
        raise ParameterTypeError(f"rng={rng!r} must be a numpy.random.Generator")
    check_choice(activation, "activation", _ACTIVATIONS)
    magnitude = 0.7 * n_hidden ** (1.0 / n_inputs)
    direction = rng.uniform(-1.0, 1.0, (n_hidden, n_inputs))
    norms = np.linalg.norm(direction, axis=1, keepdims=True)
    direction = direction / np.where(norms == 0, 1.0, norms)
    w = magnitude * direction
    if n_hidden > 1:
        b = magnitude * np.linspace(-1.0, 1.0, n_hidden) * np.sign(w[:, 0])
    else:
        b = np.zeros(1)
    half_range = 2.0 if activation == "tansig" else 4.0
    return half_range * w, half_range * b


class LMRegressor(MultiOutputRegressor):
    """One hidden layer (tansig or logsig), linear output, trained by Levenberg–Marquardt.

    Each epoch solves

    .. math::
        \\Delta w = -(J^T J + \\mu I)^{-1} J^T e

    for the errors ``e`` (in target units) and their Jacobian ``J``; a step that lowers the
    training MSE (and that MATLAB's backslash would solve without a singular-matrix warning)
    is kept and μ is multiplied by ``mu_dec`` (not below 1e-20), otherwise μ is multiplied
    by ``mu_inc`` and the step retried, up to ``mu_max`` (MATLAB ``trainlm``). ``JᵀJ`` and
    ``Jᵀe`` are accumulated from the network's structure without forming ``J``.

    Parameters
    ----------
    hidden_layer_size : int, default 5
        Neurons in the hidden layer (the paper: 5).
    activation : {"tansig", "logsig"}, default "tansig"
        Eq. (3) or Eq. (4) of the paper.
    max_epochs : int, default 1000
        ``epochs`` (the paper stops at 222).
    goal : float, default 0.0
        Stop when the training MSE is at or below ``goal``.
    min_grad : float, default 1e-7
        Stop when the gradient ``2‖Jᵀe‖`` (scaled as ``jacobian_scaling`` says) falls below it.
    mu, mu_dec, mu_inc, mu_max : float
        Initial damping and its schedule (1e-3, 0.1, 10, 1e10 as MATLAB).
    max_fail : int, default 6
        Stop after the validation MSE rose above its best this many epochs since that best
        (an equal value does not count, as ``nntraining.validation``); the weights of the
        best validation epoch are kept.
    validation_fraction : float, default 0.15 / 0.85
        Share of the samples given to ``fit`` held out for ``max_fail``. The default is
        dividerand's 15 % of a data set whose 15 % test part was set aside before ``fit``.
        0 disables validation stopping.
    normalize : bool, default True
        Map inputs and targets to [−1, 1] with ``mapminmax`` inside the network (MATLAB's
        default ``processFcns``); ``False`` maps nothing (Nguyen–Widrow then spreads the
        neurons over the inputs' own range, as ``initnw``). The MSE is always reported in
        target units.
    jacobian_scaling : {"mean", "sum"}, default "mean"
        ``"mean"``: ``JᵀJ`` and ``Jᵀe`` divided by the number of errors, as the toolbox does
        from R2012b on for the ``mse`` performance (``nnCalcLib.perfsJEJJ`` with ``perfNorm``)
        — what a MATLAB of the paper's time (2016–2017) ran. ``"sum"``: raw sums, as the
        releases before R2012b and the textbook update. The same μ then damps
        ``n_errors`` times less.
    random_state : int, numpy Generator or None
        Seeds the initial weights and the validation split.

    Attributes
    ----------
    coefs_ : list of ndarray
        ``[W1 (hidden, inputs), W2 (outputs, hidden)]`` acting on normalized data.
    intercepts_ : list of ndarray
    loss_curve_ : ndarray
        Training MSE at epochs 0 … ``n_iter_``.
    validation_curve_ : ndarray
        Validation MSE at the same epochs (empty without validation).
    mu_curve_ : ndarray
        μ at the start of each epoch.
    weights_ : ndarray
        The kept weights as one vector (W1, b1, W2, b2), the argument of
        :meth:`errors_and_jacobian`.
    x_min_, x_scale_, y_min_, y_scale_ : ndarray
        ``mapminmax`` of inputs and targets: ``xn = (X - x_min_) * x_scale_ - 1`` (the identity
        without ``normalize``).
    gradient_curve_ : ndarray
        ``‖2 Jᵀe‖`` at each epoch.
    n_iter_ : int
        Epochs run.
    best_epoch_ : int
        Epoch whose weights were kept.
    stop_reason_ : str
        Which rule stopped training.
    """

    def __init__(self, hidden_layer_size=5, activation="tansig", max_epochs=1000, goal=0.0,
                 min_grad=1e-7, mu=1e-3, mu_dec=0.1, mu_inc=10.0, mu_max=1e10, max_fail=6,
                 validation_fraction=0.15 / 0.85, normalize=True, jacobian_scaling="mean",
                 random_state=None):
        self.hidden_layer_size = hidden_layer_size
        self.activation = activation
        self.max_epochs = max_epochs
        self.goal = goal
        self.min_grad = min_grad
        self.mu = mu
        self.mu_dec = mu_dec
        self.mu_inc = mu_inc
        self.mu_max = mu_max
        self.max_fail = max_fail
        self.validation_fraction = validation_fraction
        self.normalize = normalize
        self.jacobian_scaling = jacobian_scaling
        self.random_state = random_state

    # -- helpers ---------------------------------------------------------------------------
    def _check_params(self) -> None:
        check_estimator_params(self, LM_PARAMS)

        def integer(name, low):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < low:
                raise ValueError(f"{name}={v!r} must be an integer >= {low}")

        integer("hidden_layer_size", 1)
        integer("max_epochs", 0)
        integer("max_fail", 1)
        if self.jacobian_scaling not in JACOBIAN_SCALINGS:
            raise ValueError(f"jacobian_scaling={self.jacobian_scaling!r} must be one of {JACOBIAN_SCALINGS}")
        if self.activation not in _ACTIVATIONS:
            raise ValueError(f"activation={self.activation!r} must be one of {_ACTIVATIONS}")
        if not 0.0 <= self.validation_fraction < 1.0:
            raise ValueError(f"validation_fraction={self.validation_fraction!r} must be in [0, 1)")
        for name in ("mu", "mu_max", "mu_inc"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name}={getattr(self, name)!r} must be > 0")
        if not 0 < self.mu_dec < 1 < self.mu_inc:
            raise ValueError(f"need 0 < mu_dec < 1 < mu_inc, got {self.mu_dec!r}, {self.mu_inc!r}")
        if self.goal < 0 or self.min_grad < 0:
            raise ValueError(f"goal={self.goal!r} and min_grad={self.min_grad!r} must be >= 0")

    @staticmethod
    def _minmax(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        lo, hi = a.min(axis=0), a.max(axis=0)
        span = np.where(hi > lo, hi - lo, 1.0)
        # mapminmax: y = 2 (x − min)/(max − min) − 1; constant columns pass through as −1.
        return lo, 2.0 / span

    def _unpack(self, w: np.ndarray):
        h, r, s = self.hidden_layer_size, self.n_features_in_, self._n_out
        i = 0
        w1 = w[i:i + h * r].reshape(h, r)
        i += h * r
        b1 = w[i:i + h]
        i += h
        w2 = w[i:i + s * h].reshape(s, h)
        i += s * h
        return w1, b1, w2, w[i:i + s]

    def _forward(self, w, xn, xn_t=None, derivative=True):
        # The layers act on samples along the last axis (long inner loops); the outputs are
        # returned as (n, ·) views. ``xn_t``: ``xn.T`` as a contiguous array, if at hand;
        # without ``derivative`` the hidden derivative is None (the normal equations form it).
        w1, b1, w2, b2 = self._unpack(w)
        hidden_t, dhidden_t = _activate(w1 @ (xn.T if xn_t is None else xn_t) + b1[:, np.newaxis], self.activation,
                                        derivative)
        return hidden_t.T, (None if dhidden_t is None else dhidden_t.T), (w2 @ hidden_t + b2[:, np.newaxis]).T

    def errors_and_jacobian(self, w, xn, tn, need_jacobian=True, forward=None):
        """The errors (n, s) in target units at weights ``w`` and their dense Jacobian
        (n·s, n_par), or ``None`` without ``need_jacobian``; ``xn``, ``tn``: inputs and targets
        already mapped by ``mapminmax`` (``(X - x_min_) * x_scale_ - 1``). The plain
        construction: the baseline of the benchmarks and the check of the normal equations.
        ``forward``: the forward pass at ``w``, when it was computed already.
        """
        hidden, dhidden, yn = forward if forward is not None else self._forward(w, xn)
        scale = 1.0 / self.y_scale_  # d(target units)/d(normalized output)
        err = (yn - tn) * scale
        if not need_jacobian:
            return err, None
        if dhidden is None:
            dhidden = _derivative(hidden, self.activation)
        _, _, w2, _ = self._unpack(w)
        n, r = xn.shape
        h, s = self.hidden_layer_size, self._n_out
        jac = np.zeros((n, s, h * r + h + s * h + s))
        # back[n, s, j]: d(output s)/d(hidden pre-activation j), in target units.
        back = dhidden[:, np.newaxis, :] * (w2 * scale[:, np.newaxis])[np.newaxis]
        jac[:, :, : h * r] = (back[:, :, :, np.newaxis] * xn[:, np.newaxis, np.newaxis, :]).reshape(n, s, h * r)
        jac[:, :, h * r: h * r + h] = back
        for k in range(s):
            start = h * r + h + k * h
            jac[:, k, start: start + h] = hidden * scale[k]
            jac[:, k, h * r + h + s * h + k] = scale[k]
        return err, jac.reshape(n * s, -1)

    def _layout(self, r: int) -> dict:
        # Positions in w of the hidden parameters ordered (neuron j, input i; i = r the bias)
        # and of each output's parameters (hidden weights, then the bias), as index grids.
        h, s = self.hidden_layer_size, self._n_out
        hid = np.empty((h, r + 1), dtype=int)
        hid[:, :r] = np.arange(h * r).reshape(h, r)
        hid[:, r] = h * r + np.arange(h)
        hid = hid.ravel()
        out = np.empty((s, h + 1), dtype=int)
        out[:, :h] = h * r + h + np.arange(s * h).reshape(s, h)
        out[:, h] = h * r + h + s * h + np.arange(s)
        return {"hid": hid, "out": out, "neuron": np.repeat(np.arange(h), r + 1),
                "hh": np.ix_(hid, hid), "oo": [np.ix_(o, o) for o in out],
                "ho": [np.ix_(hid, o) for o in out], "oh": [np.ix_(o, hid) for o in out]}

    def _normal_equations(self, w, xt, tn, layout, forward=None):
        """Errors, ``JᵀJ`` and ``Jᵀe`` without forming ``J``.

        Output ``k``'s weights touch only its own errors, with derivative ``scale_k·[h, 1]``;
        a hidden weight ``(j, i)`` touches every output through
        ``scale_k W2[k, j] h'_j x̃_i``. So, with ``Z[n, (j, i)] = h'_nj x̃_ni`` and
        ``C = W2ᵀ diag(scale²) W2``, the hidden block is ``(ZᵀZ) ∘ C[j, j']``, output ``k``'s
        block ``scale_k² H̃ᵀH̃``, and the cross terms ``scale_k² W2[k, j] (ZᵀH̃)``. Outputs do
        not couple to each other.
        """
        _, _, w2, _ = self._unpack(w)
        n, h = len(xt), self.hidden_layer_size
        # Samples along the last axis: Zᵀ[(j, i), n] is built with long inner loops and its
        # Gram matrix by one product (xt's transpose is the same every epoch, kept in layout).
        xt_t = layout.get("xt_t")
        if xt_t is None or xt_t.shape[1] != n:
            xt_t = np.ascontiguousarray(xt.T)
        hidden, dhidden, yn = forward if forward is not None else self._forward(w, xt[:, :-1], xt_t[:-1])
        if dhidden is None:
            dhidden = _derivative(hidden.T, self.activation).T
        scale = 1.0 / self.y_scale_
        err = (yn - tn) * scale
        ht_t = np.empty((h + 1, n))
        ht_t[:h], ht_t[h] = hidden.T, 1.0
        z_t = (np.ascontiguousarray(dhidden.T)[:, np.newaxis, :] * xt_t[np.newaxis, :, :]).reshape(-1, n)
        zh, hh = z_t @ ht_t.T, ht_t @ ht_t.T
        neuron = layout["neuron"]
        c = (w2.T * scale**2) @ w2
        jj = np.zeros((w.size, w.size))
        jj[layout["hh"]] = (z_t @ z_t.T) * c[neuron][:, neuron]
        je = np.empty(w.size)
        je[layout["hid"]] = ((dhidden * ((err * scale) @ w2)).T @ xt).ravel()
        he = ht_t @ err  # (h + 1, s)
        for k, sk in enumerate(scale):
            jj[layout["oo"][k]] = sk**2 * hh
            cross = (sk**2 * w2[k, neuron])[:, np.newaxis] * zh
            jj[layout["ho"][k]] = cross
            jj[layout["oh"][k]] = cross.T
            je[layout["out"][k]] = sk * he[:, k]
        return err, jj, je

    # -- estimator API ---------------------------------------------------------------------
    def fit(self, X, y):
        """Train on ``X`` (n_samples, n_features) and ``y`` (n_samples,) or (n_samples, n_outputs)."""
        self._check_params()
        X, y2 = self._validate_fit_data(X, y)
        self._n_out = y2.shape[1]
        rng = np.random.default_rng(self.random_state)
        if self.normalize:
            self.x_min_, self.x_scale_ = self._minmax(X)
            self.y_min_, self.y_scale_ = self._minmax(y2)
        else:  # the identity: (x + 1)·1 − 1
            self.x_min_, self.x_scale_ = np.full(X.shape[1], -1.0), np.ones(X.shape[1])
            self.y_min_, self.y_scale_ = np.full(self._n_out, -1.0), np.ones(self._n_out)
        xn = (X - self.x_min_) * self.x_scale_ - 1.0
        tn = (y2 - self.y_min_) * self.y_scale_ - 1.0
        n_val = int(round(self.validation_fraction * len(X)))
        if n_val >= len(X):
            n_val = 0
        order = rng.permutation(len(X))
        val, train = order[:n_val], order[n_val:]
        w1, b1 = nguyen_widrow(self.hidden_layer_size, X.shape[1], rng, self.activation)
        if not self.normalize:
            # initnw places the neurons for inputs in [−1, 1]; for raw inputs it maps that
            # range onto the inputs' own: x̂ = g·x + o with g = 2/(max − min), o = 1 − g·max.
            lo, hi = X.min(axis=0), X.max(axis=0)
            gain = 2.0 / np.where(hi > lo, hi - lo, 2.0)
            b1 = b1 + w1 @ (1.0 - gain * hi)
            w1 = w1 * gain
        w2 = rng.uniform(-1.0, 1.0, (self._n_out, self.hidden_layer_size))
        b2 = rng.uniform(-1.0, 1.0, self._n_out)
        w = np.concatenate([w1.ravel(), b1, w2.ravel(), b2])
        with one_blas_thread():
            self._train(w, xn[train], tn[train], xn[val], tn[val])
        return self

    #: Form the dense Jacobian instead of the structured normal equations (benchmarks only).
    _dense_jacobian = False

    def _system(self, w, xt, tt, layout, forward=None):
        # (errors, JᵀJ, Jᵀe), with J and e in target units; ``forward``: the network's forward
        # pass at ``w`` on these rows, when the step's test computed it already.
        if self._dense_jacobian:
            err, jac = self.errors_and_jacobian(w, xt[:, :-1], tt, forward=forward)
            return err, jac.T @ jac, jac.T @ err.ravel()
        return self._normal_equations(w, xt, tt, layout, forward)

    def _perf(self, w, x, t, x_t=None) -> float:
        return self._perf_and_forward(w, x, t, x_t)[0]

    def _perf_and_forward(self, w, x, t, x_t=None) -> tuple[float, tuple]:
        forward = self._forward(w, x, x_t, derivative=False)
        err = self.errors_and_jacobian(w, x, t, False, forward)[0]
        return float(np.mean(err**2)), forward

    def _train(self, w, x_train, tt, xv, tv) -> None:
        # MATLAB trainlm (R2012b on): stopping tests in this order at the top of each epoch,
        # then μ raised until a step lowers the MSE without a singular-matrix warning.
        xt = np.hstack([x_train, np.ones((len(x_train), 1))])
        layout = self._layout(x_train.shape[1])
        layout["xt_t"] = np.ascontiguousarray(xt.T)
        xv_t = np.ascontiguousarray(xv.T)
        n_err = tt.size
        per_error = 1.0 / n_err if self.jacobian_scaling == "mean" else 1.0
        mu = float(self.mu)
        losses, vlosses, mus, grads, path = [], [], [], [], []
        best_w, best_v, best_epoch, fails = w.copy(), np.inf, 0, 0
        has_val = len(xv) > 0
        err, jj, je = self._system(w, xt, tt, layout)
        jj, je = jj * per_error, je * per_error
        perf = float(np.mean(err**2))
        stop = None
        epoch = 0
        while True:
            grad = 2.0 * float(np.sqrt(je @ je))
            losses.append(perf)
            path.append(w)
            mus.append(mu)
            grads.append(grad)
            if has_val:
                vperf = self._perf(w, xv, tv, xv_t)
                vlosses.append(vperf)
                # nntraining.validation: a better validation MSE resets the count, only a
                # strictly worse one raises it.
                if vperf < best_v:
                    best_v, best_w, best_epoch, fails = vperf, w.copy(), epoch, 0
                elif vperf > best_v:
                    fails += 1
            else:
                best_w, best_epoch = w.copy(), epoch
            if perf <= self.goal:
                stop = "goal"
            elif epoch >= self.max_epochs:
                stop = "max_epochs"
            elif grad <= self.min_grad:
                stop = "min_grad"
            elif mu >= self.mu_max:
                stop = "mu_max"
            elif has_val and fails >= self.max_fail:
                stop = "max_fail"
            if stop:
                break
            forward = None
            while mu <= self.mu_max:
                step = _solve_damped(jj, mu, je)
                if step is not None:
                    w_new = w - step
                    perf_new, forward = self._perf_and_forward(w_new, x_train, tt, layout["xt_t"][:-1])
                    if perf_new < perf:
                        w = w_new
                        mu = max(mu * self.mu_dec, MU_FLOOR)
                        break
                forward = None
                mu *= self.mu_inc
            epoch += 1
            # The accepted step's forward pass is the next epoch's (the same rows and weights).
            err, jj, je = self._system(w, xt, tt, layout, forward)
            jj, je = jj * per_error, je * per_error
            perf = float(np.mean(err**2))
        if not has_val:
            best_w = w
        w1, b1, w2, b2 = self._unpack(best_w)
        self.coefs_ = [w1.copy(), w2.copy()]
        self.intercepts_ = [b1.copy(), b2.copy()]
        self.weights_ = best_w
        self.loss_curve_ = np.array(losses)
        self.validation_curve_ = np.array(vlosses)
        self.mu_curve_ = np.array(mus)
        self.gradient_curve_ = np.array(grads)
        self._path = np.array(path)
        self.n_iter_ = epoch
        self.best_epoch_ = best_epoch
        self.stop_reason_ = stop

    def predict(self, X):
        """Network outputs for ``X``, in target units."""
        check_is_fitted(self, "coefs_")
        X = check_predict_data(self, X)
        xn = (X - self.x_min_) * self.x_scale_ - 1.0
        yn = self._forward(self.weights_, xn)[2]
        y = (yn + 1.0) / self.y_scale_ + self.y_min_
        return self._output(y)

    def staged_predict(self, X):
        """Outputs for ``X`` of the network at each epoch 0 … ``n_iter_`` (a generator)."""
        check_is_fitted(self, "coefs_")
        X = check_predict_data(self, X)
        xn = (X - self.x_min_) * self.x_scale_ - 1.0
        for w in self._path:
            yield self._output((self._forward(w, xn)[2] + 1.0) / self.y_scale_ + self.y_min_)


#: trainlm keeps μ at or above this after a decrease (``mu = max(mu*mu_dec, 1e-20)``).
MU_FLOOR = 1e-20


class DenseLMRegressor(LMRegressor):
    """:class:`LMRegressor` forming the dense (n·s) × n_par Jacobian and JᵀJ by a matrix
    product: the plain construction, the reference the benchmarks and tests hold the
    structured normal equations against (:func:`tricept_nb.studies.bench.lm_vs_dense`)."""

    _dense_jacobian = True
    #: The order of the sums over the Jacobian's rows: "blas" (one matrix product), "reversed"
    #: (the rows in reverse), "halves" (two products added), "einsum" (numpy's own loops).
    summation = "blas"

    def _system(self, w, xt, tt, layout, forward=None):
        if self.summation == "blas":
            return super()._system(w, xt, tt, layout, forward)
        err, jac = self.errors_and_jacobian(w, xt[:, :-1], tt, forward=forward)
        e = err.ravel()
        if self.summation == "reversed":
            jac, e = jac[::-1], e[::-1]
        elif self.summation == "halves":
            k = len(jac) // 2
            return err, jac[:k].T @ jac[:k] + jac[k:].T @ jac[k:], jac[:k].T @ e[:k] + jac[k:].T @ e[k:]
        elif self.summation == "einsum":
            return err, np.einsum("ni,nj->ij", jac, jac), np.einsum("ni,n->i", jac, e)
        return err, jac.T @ jac, jac.T @ e


#: The other summation orders of :class:`DenseLMRegressor`, for its own rounding spread.
DENSE_SUMMATIONS = ("reversed", "halves", "einsum")


def _solve_damped(jj: np.ndarray, mu: float, je: np.ndarray) -> np.ndarray | None:
    """``(JᵀJ + μI)⁻¹ Jᵀe`` by Cholesky, or ``None`` where MATLAB's backslash would warn.

    trainlm rejects a step when ``\\`` warns (singular, or reciprocal condition below eps):
    here when the Cholesky factorization fails or LAPACK's condition estimate is below eps.
    """
    a = jj + mu * np.eye(len(je))
    c, info = scipy.linalg.lapack.dpotrf(a, lower=False, clean=True)
    if info != 0:
        return None
    rcond, info = scipy.linalg.lapack.dpocon(c, np.abs(a).sum(axis=0).max())
    if info != 0 or not rcond >= np.finfo(float).eps:
        return None
    x, info = scipy.linalg.lapack.dpotrs(c, je, lower=False)
    return x if info == 0 else None

