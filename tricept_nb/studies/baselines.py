"""Stronger baselines for the paper's regression problem, on the same split and data.

Every model sees the normalized data of :func:`tricept_nb.studies.experiments.make_split` (inputs and
targets in [0, 1]), trains on the 85 % train + validation rows and is scored on the 15 % test
rows and on random poses of the whole workspace box. Hyperparameters are fixed up front, as
stated in :func:`baseline_models`; none is tuned on the test rows.
"""

from __future__ import annotations

import time

import numpy as np
import pandas as pd
from sklearn.base import BaseEstimator, RegressorMixin
from sklearn.utils.validation import check_is_fitted

from ..nets.base import check_fit_data, check_predict_data
from ..nets.mlp import LMRegressor
from ..nets.rbf import NewRBRegressor
from ..paper.data import make_dataset
from ..paper.printed import N_SAMPLES
from ..paper.workspace import random_workspace_poses
from ..pipeline.threads import one_blas_thread
from ..robot.geometry import check_preset
from ..robot.kinematics import inverse_kinematics
from ..validation import check_choice, check_count, check_int, check_real, check_seed
from .experiments import make_split

__all__ = ["RBFInterpolatorRegressor", "baseline_models", "compare_baselines", "PAPER_NETWORKS", "trajectory_findings",
           "box_verdict"]


#: Kernels of ``scipy.interpolate.RBFInterpolator``.
_KERNELS = ("linear", "thin_plate_spline", "cubic", "quintic", "multiquadric", "inverse_multiquadric",
            "inverse_quadratic", "gaussian")


class RBFInterpolatorRegressor(RegressorMixin, BaseEstimator):
    """``scipy.interpolate.RBFInterpolator`` as an estimator; repeated input rows (the
    trajectory dwells at its waypoints) are merged first, since an interpolant through two
    equal points is singular."""

    def __init__(self, kernel="thin_plate_spline", smoothing=0.0, degree=1):
        self.kernel = kernel
        self.smoothing = smoothing
        self.degree = degree

    def fit(self, X, y):
        from scipy.interpolate import RBFInterpolator

        check_choice(self.kernel, "kernel", _KERNELS)
        check_real(self.smoothing, "smoothing", minimum=0.0)
        check_int(self.degree, "degree", minimum=-1, maximum=10)
        X, y = check_fit_data(self, X, y)
        unique, index = np.unique(X, axis=0, return_index=True)
        self.n_unique_ = len(unique)
        self.interpolator_ = RBFInterpolator(unique, y[index], kernel=self.kernel,
                                             smoothing=self.smoothing, degree=self.degree)
        return self

    def predict(self, X):
        check_is_fitted(self, "interpolator_")
        X = check_predict_data(self, X)
        return self.interpolator_(X)


def baseline_models(seed: int = 0) -> dict[str, object]:
    """The models compared, with their fixed hyperparameters.

    - polynomial regression of degree 2, 3, 4 (least squares on all monomials);
    - kernel ridge, Gaussian kernel γ = 2 on the unit cube, α = 1e-8;
    - ``scipy.interpolate.RBFInterpolator``, thin-plate spline with a linear term, exact;
    - scikit-learn's ``MLPRegressor``, two tanh layers of 20, L-BFGS, 2000 iterations;
    - the paper's 3-5-3 LM network (222 epochs) and 20-neuron newrb network (spread 2).
    """
    seed = check_seed(seed)
    from sklearn.kernel_ridge import KernelRidge
    from sklearn.linear_model import LinearRegression
    from sklearn.neural_network import MLPRegressor
    from sklearn.pipeline import make_pipeline
    from sklearn.preprocessing import PolynomialFeatures

    models = {f"polynomial, degree {k}": make_pipeline(PolynomialFeatures(k), LinearRegression())
              for k in (2, 3, 4)}
    models["kernel ridge (Gaussian)"] = KernelRidge(alpha=1e-8, kernel="rbf", gamma=2.0)
    models["RBFInterpolator (thin plate)"] = RBFInterpolatorRegressor()
    models["MLPRegressor 3-20-20-3 (L-BFGS)"] = MLPRegressor(
        hidden_layer_sizes=(20, 20), activation="tanh", solver="lbfgs", max_iter=2000, tol=1e-14,
        random_state=seed)
    models["paper MLP 3-5-3 (LM)"] = LMRegressor(max_epochs=222, random_state=seed)
    models["paper RBF (newrb, 20)"] = NewRBRegressor(spread=2.0, max_neurons=20)
    return models


# Rows of the box predicted at once. Kernel ridge's ``predict`` forms the whole kernel matrix of
# the rows against the 3 372 training rows: for the 20 000 poses of the box 540 MB, passed over
# six times (1.4-1.8 s); in blocks of 2 000 rows each block's stays near the cache (0.3-0.45 s). Every
# model's prediction of a row depends on that row alone, and each block's entries are computed
# as the whole matrix's are: the same bits (tests/studies/test_baselines.py).
_PREDICT_BLOCK = 2000


def _predict_by_blocks(model, X: np.ndarray) -> np.ndarray:
    # model.predict(X), _PREDICT_BLOCK rows at a time.
    return np.concatenate([model.predict(X[i:i + _PREDICT_BLOCK]) for i in range(0, len(X), _PREDICT_BLOCK)])


def compare_baselines(geometry_preset: str, seed: int = 0, n_box: int = 20000,
                      training: str = "trajectory") -> pd.DataFrame:
    """Test MSE (normalized units), max errors [mm] on the test rows and over the workspace box,
    and fit / predict times [s] of every model of :func:`baseline_models`.

    ``training="trajectory"`` uses the paper's data set; ``"box"`` the same number of poses
    drawn uniformly from the workspace box (another seed than the box used for scoring).
    """
    if not isinstance(training, str) or training not in ("trajectory", "box"):
        raise ValueError(f"training={training!r} must be 'trajectory' or 'box'")
    geometry = check_preset(geometry_preset)
    seed = check_seed(seed)
    n_box = check_count(n_box, "n_box")
    poses = random_workspace_poses(N_SAMPLES, seed + 1000) if training == "box" else None
    split = make_split(make_dataset(geometry, poses=poses), normalized=True, seed=seed)
    box = random_workspace_poses(n_box, seed)
    box_exact = inverse_kinematics(box, geometry)
    box_in = split.x_scaler.transform(box)
    rows = []
    for name, model in baseline_models(seed).items():
        with one_blas_thread():
            start = time.perf_counter()
            model.fit(split.x_train, split.y_train)
            fit_s = time.perf_counter() - start
            start = time.perf_counter()
            pred = model.predict(split.x_test)
            predict_s = time.perf_counter() - start
            box_pred = split.y_scaler.inverse_transform(_predict_by_blocks(model, box_in))
        err = split.y_test - pred
        rows.append({
            "model": name, "test MSE": float(np.mean(err**2)),
            "max |error| test [mm]": float(np.max(np.abs(err * split.mm_per_unit))),
            "max |error| box [mm]": float(np.max(np.abs(box_pred - box_exact))),
            "fit [s]": fit_s, f"predict {len(split.x_test)} [s]": predict_s,
        })
    return pd.DataFrame(rows)


#: The paper's two networks, as :func:`baseline_models` names them.
PAPER_NETWORKS = ("paper MLP 3-5-3 (LM)", "paper RBF (newrb, 20)")


def _by_model(table: pd.DataFrame) -> pd.DataFrame:
    return table.set_index("model")


def trajectory_findings(tables: dict, geometries) -> str:
    """Chapter 8's findings on the models trained on the trajectory, each sentence chosen by
    the scores it states.

    Parameters
    ----------
    tables : dict of (str, str) to DataFrame
        :func:`compare_baselines` per ``(geometry, training)``; the ``"trajectory"`` ones are read.
    geometries : sequence of str
    """
    from ..text import word_list

    lines, poly_wins, plate_wins = [], [], []
    for g in geometries:
        t = _by_model(tables[(g, "trajectory")])
        net = t.loc[list(PAPER_NETWORKS), "test MSE"].min()
        poly = t.loc["polynomial, degree 4", "test MSE"]
        plate = t.loc["RBFInterpolator (thin plate)", "test MSE"]
        decades = float(np.log10(net / poly))
        poly_wins.append(decades > 0)
        plate_wins.append(plate < poly)
        box = t["max |error| box [mm]"]
        lines.append(f"- **{g}**: on the test rows the degree-4 polynomial's MSE is {abs(decades):.1f} decades "
                     f"{'below' if decades > 0 else 'above'} the better network's; over the box the models trained on "
                     f"the trajectory miss by {box.min():.2g} – {box.max():.3g} mm.")
    where = "" if all(poly_wins) or not any(poly_wins) else " on " + word_list(
        [g for g, w in zip(geometries, poly_wins, strict=True) if w])
    if any(poly_wins):
        claim = (f"a polynomial of degree 4 (a least-squares fit of $35$ coefficients per leg, every monomial of degree "
                 f"up to four in three variables, in milliseconds) is more accurate than either network{where}, by "
                 "the decades above, and the exact thin-plate interpolant "
                 + ("more so still." if all(plate_wins) else "not everywhere more so."))
    else:
        claim = ("the better network is more accurate than a polynomial of degree 4 (a least-squares fit of $35$ "
                 "coefficients per leg), by the decades above.")
    paragraph = ("On the test rows — which lie on the same trajectory as the training rows — " + claim
                 + " Over the whole workspace the picture turns: the trajectory is a star of single-axis strokes and "
                 "two diagonals, and away from it every model extrapolates, with the largest errors the lines above "
                 "give. The paper's test split, drawn from the same trajectory, cannot see any of this.")
    return "\n".join(lines) + "\n\n" + paragraph


def box_verdict(tables: dict, geometries) -> str:
    """Chapter 8's verdict: whether the paper's networks are the best tool when every model is
    trained on random poses of the box, by the largest error over the box.

    Parameters are those of :func:`trajectory_findings`; the ``"box"`` tables are read.
    """
    from ..paper.verdicts import claim_verdict
    from ..text import word_list

    lines, nets_best = [], []
    for g in geometries:
        box = _by_model(tables[(g, "box")])["max |error| box [mm]"]
        others = box.drop(list(PAPER_NETWORKS))
        best, net = others.idxmin(), box[list(PAPER_NETWORKS)].idxmin()
        decades = float(np.log10(box[net] / others.min()))
        nets_best.append(decades <= 0)
        head = f"- **{g}**, trained on random poses of the box: "
        lines.append(head + (f"{best} misses by at most {others.min():.2g} mm over the box, the better network by "
                             f"{box[net]:.2g} mm ({decades:.1f} decades)." if decades > 0 else
                             f"the better network ({net}) misses by at most {box[net]:.2g} mm over the box, the best "
                             f"other model ({best}) by {others.min():.2g} mm ({-decades:.1f} decades)."))
    if not any(nets_best):
        claim = "The paper's networks are not the best tool."
    elif all(nets_best):
        claim = "The paper's networks are the best of these tools."
    else:
        claim = ("The paper's networks are the best tool only on "
                 + word_list([g for g, b in zip(geometries, nets_best, strict=True) if b]) + ".")
    return (f"**Verdict: {claim_verdict(all(nets_best))}.** {claim}\n\n" + "\n".join(lines)
            + "\n\nThe exact closed form needs no fitting at all. The larger lesson is the data: a trajectory is not "
              "a training set for a workspace.")
