"""A network trained on [0, 1]-normalized data as a function of poses in mm, and its one-pose
forms: the scalings and ``mapminmax`` folded into the weights, evaluated as plain numpy products.
"""

from __future__ import annotations

import numpy as np

from ..validation import ParameterTypeError
from .rbf import RADBAS_HALF

__all__ = ["ScaledModel", "mlp_single", "rbf_single", "RBF_FOLDED", "free_variables", "rbf_rounding_bound",
           "check_scaled"]


class ScaledModel:
    """A network trained on [0, 1]-normalized data, wrapped to take poses and return mm.

    Parameters
    ----------
    model : fitted estimator
    x_scaler, y_scaler : fitted ``MinMaxScaler``
    """

    def __init__(self, model, x_scaler, y_scaler):
        self.model, self.x_scaler, self.y_scaler = model, x_scaler, y_scaler

    def predict(self, poses) -> np.ndarray:
        """Leg lengths [mm] for poses (n, 3)."""
        return self.y_scaler.inverse_transform(self.model.predict(self.x_scaler.transform(poses)))


def _affine(scaler) -> tuple[np.ndarray, np.ndarray]:
    return scaler.scale_, scaler.min_  # x' = x * scale + min


def check_scaled(scaled, name: str, kind: type) -> None:
    """Raise unless ``scaled`` is a :class:`ScaledModel` around a fitted ``kind``."""
    from sklearn.utils.validation import check_is_fitted

    if not isinstance(scaled, ScaledModel) or not isinstance(scaled.model, kind):
        raise ParameterTypeError(f"{name}={scaled!r:.80} must be a ScaledModel around a fitted {kind.__name__}")
    check_is_fitted(scaled.model)


def mlp_single(scaled: ScaledModel):
    """One-pose evaluation of a :class:`~tricept_nb.nets.mlp.LMRegressor` as plain numpy products,
    with both scalings and ``mapminmax`` folded into the weights."""
    from .mlp import LMRegressor

    check_scaled(scaled, "scaled", LMRegressor)
    m = scaled.model
    sx, mx = _affine(scaled.x_scaler)
    sy, my = _affine(scaled.y_scaler)
    # pose → [0,1] → [−1,1] (inside the net): x_n = (x*sx + mx − xmin)*xs − 1
    gain = sx * m.x_scale_
    shift = (mx - m.x_min_) * m.x_scale_ - 1.0
    w1 = m.coefs_[0] * gain
    b1 = m.intercepts_[0] + m.coefs_[0] @ shift
    # net output y_n → [0,1]: (y_n + 1)/ys + ymin → mm: (· − my)/sy
    out_gain = 1.0 / (m.y_scale_ * sy)
    w2 = m.coefs_[1] * out_gain[:, np.newaxis]
    b2 = (m.intercepts_[1] + 1.0) * out_gain + (m.y_min_ - my) / sy
    tanh = np.tanh

    def evaluate(pose):
        return w2 @ tanh(w1 @ pose + b1) + b2

    return evaluate


def rbf_single(scaled: ScaledModel):
    """One-pose evaluation of a :class:`~tricept_nb.nets.rbf.NewRBRegressor` in plain numpy."""
    from .rbf import NewRBRegressor

    check_scaled(scaled, "scaled", NewRBRegressor)
    m = scaled.model
    sx, mx = _affine(scaled.x_scaler)
    sy, my = _affine(scaled.y_scaler)
    centres = (m.centres_ - mx) / sx  # back in pose units
    weight = (RADBAS_HALF / m.spread * sx) ** 2
    coef = m.coef_ / sy
    bias = (m.intercept_ - my) / sy
    exp = np.exp

    def evaluate(pose):
        diff = centres - pose
        return exp(-(diff * diff) @ weight) @ coef + bias

    return evaluate


#: The folded parameters :func:`rbf_single`'s function holds, by name.
RBF_FOLDED = ("centres", "weight", "coef", "bias")


def free_variables(func, names) -> tuple:
    """The arrays ``func`` (a function of :func:`mlp_single` or :func:`rbf_single`) holds under
    ``names``, as contiguous float arrays: the folded weights, computed once."""
    cells = dict(zip(func.__code__.co_freevars, (c.cell_contents for c in func.__closure__ or ()), strict=True))
    missing = [n for n in names if n not in cells]
    if missing:  # pragma: no cover - guards a change of mlp_single / rbf_single
        raise RuntimeError(f"{func.__qualname__} no longer holds {missing}")
    return tuple(np.ascontiguousarray(cells[n], dtype=float) for n in names)


def rbf_rounding_bound(folded: tuple, poses: np.ndarray) -> np.ndarray:
    """How far two summation orders of the RBF's output Σ_j act_j·coef_j + bias may differ, per
    pose and output: 2·γ_n·(Σ_j |act_j·coef_j| + |bias|), n terms, γ_n = n·eps/(1 − n·eps).

    ``folded``: :func:`rbf_single`'s parameters (:data:`RBF_FOLDED`). The toolbox's basic
    solution can give large coefficients of opposite signs, whose cancellation leaves fewer
    digits than the outputs' size suggests.
    """
    centres, weight, coef, bias = folded
    poses = np.atleast_2d(poses)
    act = np.exp(-((poses[:, np.newaxis, :] - centres[np.newaxis]) ** 2) @ weight)
    n = len(centres) + 1
    gamma = n * np.finfo(float).eps / (1 - n * np.finfo(float).eps)
    return 2 * gamma * (act @ np.abs(coef) + np.abs(bias))
