"""What the network estimators share: multi-output targets, validated the scikit-learn way."""

from __future__ import annotations

import numpy as np
from sklearn.base import BaseEstimator, RegressorMixin
from sklearn.utils.validation import validate_data

from ..validation import MAX_SAMPLES, check_array, check_numbers

__all__ = ["MultiOutputRegressor", "check_fit_data", "check_predict_data"]


def check_fit_data(estimator, X, y, *, min_rows: int = 2) -> tuple[np.ndarray, np.ndarray]:
    """``X`` (n, n_features) and ``y`` (n,) or (n, n_outputs) as float arrays, validated for
    ``estimator.fit``, which then knows ``n_features_in_``.

    Before scikit-learn's checks, which would convert numeric strings and booleans silently,
    both must hold real numbers: :class:`~tricept_nb.validation.ParameterTypeError` otherwise.
    Then ``ValueError`` for NaN or infinity, a wrong shape, fewer than ``min_rows`` or more
    than :data:`~tricept_nb.validation.MAX_SAMPLES` rows, or ``X`` and ``y`` of different
    lengths; each message names ``X`` or ``y``.
    """
    X = check_array(X, "X", min_rows=min_rows)
    if y is None:
        raise ValueError(f"{type(estimator).__name__} requires y to be passed, but the target y is None")
    y = check_numbers(y, "y")
    if y.ndim not in (1, 2) or (y.ndim == 2 and y.shape[1] < 1):
        raise ValueError(f"y must have shape (n_samples,) or (n_samples, n_outputs), got {y.shape}")
    if len(y) != len(X):
        raise ValueError(f"X has {len(X)} rows but y has {len(y)}")
    if len(X) > MAX_SAMPLES:
        raise ValueError(f"X has {len(X)} rows; at most {MAX_SAMPLES} are allowed")
    return validate_data(estimator, X, y, multi_output=True, y_numeric=True, dtype=np.float64)


def check_predict_data(estimator, X) -> np.ndarray:
    """``X`` as a float array for ``estimator.predict`` (real numbers, finite, as many
    features as in ``fit``)."""
    X = check_array(X, "X", min_rows=1)
    # Finite already checked, with the entry named; scikit-learn checks the feature count.
    return validate_data(estimator, X, reset=False, dtype=np.float64, ensure_all_finite=False)


class MultiOutputRegressor(RegressorMixin, BaseEstimator):
    """Base of :class:`~tricept_nb.nets.mlp.LMRegressor` and :class:`~tricept_nb.nets.rbf.NewRBRegressor`:
    ``y`` may be (n_samples,) or (n_samples, n_outputs); ``predict`` returns the same shape."""

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.target_tags.multi_output = True
        return tags

    def _validate_fit_data(self, X, y) -> tuple[np.ndarray, np.ndarray]:
        # Validated X and y as a 2-D target; remembers whether predictions should be 1-D.
        X, y = check_fit_data(self, X, y)
        self._y_1d = y.ndim == 1
        return X, (y.reshape(-1, 1) if self._y_1d else y)

    def _output(self, y: np.ndarray) -> np.ndarray:
        return y[:, 0] if self._y_1d else y
