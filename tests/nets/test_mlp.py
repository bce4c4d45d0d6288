import numpy as np
import pytest
from matlab_reference import trainlm_reference
from numpy.testing import assert_allclose, assert_array_equal
from sklearn.base import clone
from sklearn.exceptions import NotFittedError
from sklearn.utils.estimator_checks import parametrize_with_checks

from tricept_nb.nets.mlp import DENSE_SUMMATIONS, MU_FLOOR, DenseLMRegressor, LMRegressor, nguyen_widrow
from tricept_nb.nets.rbf import NewRBRegressor


@parametrize_with_checks([LMRegressor(random_state=0), NewRBRegressor()])
def test_sklearn_compatible(estimator, check):
    check(estimator)


def teacher(x):
    w1 = np.array([[1.5, -0.7], [0.4, 1.1], [-1.2, 0.3]])
    b1 = np.array([0.2, -0.5, 0.1])
    w2 = np.array([[0.8, -1.3, 0.6]])
    return (np.tanh(x @ w1.T + b1) @ w2.T)[:, 0] + 0.3


def test_recovers_a_known_small_network():
    rng = np.random.default_rng(0)
    x = rng.uniform(-1, 1, (400, 2))
    # LM finds local minima from some starts (seeds 0, 1, 3 stop near 1e-3); from this one
    # it reaches the teacher itself.
    m = LMRegressor(hidden_layer_size=3, max_epochs=300, validation_fraction=0.0,
                    random_state=6).fit(x, teacher(x))
    assert m.loss_curve_[-1] < 1e-12
    x_new = rng.uniform(-1, 1, (200, 2))
    assert_allclose(m.predict(x_new), teacher(x_new), atol=1e-4)


def test_mu_schedule_and_monotone_loss():
    rng = np.random.default_rng(2)
    x = rng.uniform(-1, 1, (200, 2))
    m = LMRegressor(hidden_layer_size=4, max_epochs=60, validation_fraction=0.0,
                    random_state=0).fit(x, teacher(x))
    assert np.all(np.diff(m.loss_curve_) <= 0)
    steps = np.log10(m.mu_curve_[1:] / m.mu_curve_[:-1])
    # Each epoch: k ≥ 0 failed tries (×10 each), then one success (×0.1).
    assert_allclose(steps, np.round(steps), atol=1e-9)
    assert steps.min() >= -1
    assert m.mu_curve_[0] == 1e-3
    improved = np.diff(m.loss_curve_) < 0
    assert_allclose(steps[improved] % 1, 0, atol=1e-9)


def test_stopping_rules():
    rng = np.random.default_rng(4)
    x = rng.uniform(-1, 1, (200, 2))
    y = teacher(x)
    fit = lambda **kw: LMRegressor(hidden_layer_size=3, random_state=6, **kw).fit(x, y)  # noqa: E731
    m = fit(max_epochs=5, validation_fraction=0.0)
    assert (m.stop_reason_, m.n_iter_, len(m.loss_curve_)) == ("max_epochs", 5, 6)
    m = fit(goal=1e-2, validation_fraction=0.0)
    assert m.stop_reason_ == "goal" and m.loss_curve_[-1] <= 1e-2 < m.loss_curve_[-2]
    m = fit(min_grad=1e9)
    assert m.stop_reason_ == "min_grad" and m.n_iter_ == 0
    m = fit(min_grad=0.0, max_epochs=3000, validation_fraction=0.0)  # at convergence steps fail
    assert m.stop_reason_ == "mu_max"
    noisy = y + np.random.default_rng(5).normal(0, 0.3, len(y))
    m = LMRegressor(hidden_layer_size=5, max_fail=3, random_state=0).fit(x, noisy)
    assert m.stop_reason_ == "max_fail"
    assert m.best_epoch_ == m.n_iter_ - 3
    assert np.argmin(m.validation_curve_) == m.best_epoch_


def test_deterministic_per_seed_and_clone():
    rng = np.random.default_rng(6)
    x = rng.uniform(-1, 1, (150, 3))
    y = np.column_stack([x[:, 0] * x[:, 1], np.sin(x[:, 2])])
    a = LMRegressor(max_epochs=30, random_state=7).fit(x, y)
    b = clone(a).fit(x, y)
    c = LMRegressor(max_epochs=30, random_state=8).fit(x, y)
    assert_array_equal(a.predict(x), b.predict(x))
    assert not np.array_equal(a.predict(x), c.predict(x))
    assert a.predict(x).shape == (150, 2)
    gen = LMRegressor(max_epochs=5, random_state=np.random.default_rng(7)).fit(x, y)
    assert gen.n_iter_ == 5


def test_no_normalization_maps_nothing():
    rng = np.random.default_rng(8)
    x = rng.uniform(-3, 5, (200, 2))
    y = teacher(x / 4)
    m = LMRegressor(activation="logsig", normalize=False, max_epochs=100, random_state=0).fit(x, y)
    (w1, w2), (b1, b2) = m.coefs_, m.intercepts_
    by_hand = (1 / (1 + np.exp(-(x @ w1.T + b1)))) @ w2.T + b2
    assert_allclose(m.predict(x), by_hand[:, 0], rtol=1e-12)
    assert m.loss_curve_[-1] < 1e-3 * m.loss_curve_[0]
    # initnw spreads the neurons over the raw inputs' range: pre-activations at the range's
    # ends are those Nguyen–Widrow gives at ±1.
    start = LMRegressor(activation="logsig", normalize=False, max_epochs=0, random_state=0).fit(x, y)
    rng = np.random.default_rng(0)
    rng.permutation(len(x))  # fit draws the validation split first
    w_nw, b_nw = nguyen_widrow(5, 2, rng, "logsig")
    lo, hi = x.min(axis=0), x.max(axis=0)
    assert_allclose(start.coefs_[0] @ hi + start.intercepts_[0], w_nw.sum(axis=1) + b_nw, rtol=1e-12)
    assert_allclose(start.coefs_[0] @ lo + start.intercepts_[0], -w_nw.sum(axis=1) + b_nw, rtol=1e-12)


def _small_problem():
    rng = np.random.default_rng(11)
    x = rng.uniform(-1, 1, (150, 3))
    y = np.column_stack([np.sin(2 * x[:, 0]) * x[:, 1], np.cos(x[:, 2] + x[:, 0]), x[:, 1] ** 2])
    return x, y


@pytest.mark.parametrize("scaling", ["mean", "sum"])
def test_follows_an_independent_trainlm(scaling):
    # Same start, no mapping, no validation: the per-epoch MSE and μ of the independent
    # transcription of MATLAB's trainlm (tests/matlab_reference.py).
    x, y = _small_problem()
    kwargs = dict(hidden_layer_size=4, normalize=False, validation_fraction=0.0, random_state=3,
                  jacobian_scaling=scaling)
    w0 = LMRegressor(max_epochs=0, **kwargs).fit(x, y).weights_
    m = LMRegressor(max_epochs=40, **kwargs).fit(x, y)
    ref = trainlm_reference(x, y, w0, 4, epochs=40, scaling=scaling)
    assert_allclose(m.loss_curve_, ref["perf"], rtol=1e-7)
    assert_allclose(m.mu_curve_, ref["mu"], rtol=1e-12)
    assert_allclose(m.gradient_curve_, ref["gradient"], rtol=1e-6)


def test_mean_scaling_is_sum_scaling_with_mu_times_the_error_count():
    # (JᵀJ/N + μI)⁻¹ Jᵀe/N = (JᵀJ + NμI)⁻¹ Jᵀe: the versions differ only in how hard μ damps.
    x, y = _small_problem()
    n = y.size
    common = dict(hidden_layer_size=4, max_epochs=30, validation_fraction=0.0, random_state=1, min_grad=0.0)
    mean = LMRegressor(jacobian_scaling="mean", **common).fit(x, y)
    total = LMRegressor(jacobian_scaling="sum", mu=1e-3 * n, mu_max=1e10 * n, **common).fit(x, y)
    assert_allclose(mean.loss_curve_, total.loss_curve_, rtol=1e-8)
    assert_allclose(mean.mu_curve_ * n, total.mu_curve_, rtol=1e-12)
    assert_allclose(mean.gradient_curve_ * n, total.gradient_curve_, rtol=1e-8)
    plain = LMRegressor(jacobian_scaling="sum", **common).fit(x, y)
    assert not np.allclose(plain.loss_curve_, mean.loss_curve_)


def test_structured_normal_equations_equal_the_dense_jacobian():
    x, y = _small_problem()
    m = LMRegressor(hidden_layer_size=4, max_epochs=0, random_state=2).fit(x, y)
    xt = np.hstack([x, np.ones((len(x), 1))])
    err, jj, je = m._normal_equations(m.weights_, xt, y, m._layout(3))
    err_d, jac = m.errors_and_jacobian(m.weights_, x, y)
    assert_allclose(err, err_d)
    assert_allclose(jj, jac.T @ jac, rtol=1e-12, atol=1e-12 * np.abs(jj).max())
    assert_allclose(je, jac.T @ err_d.ravel(), rtol=1e-12, atol=1e-12 * np.abs(je).max())

    class Dense(LMRegressor):
        _dense_jacobian = True

    a = LMRegressor(hidden_layer_size=4, max_epochs=60, random_state=2).fit(x, y)
    b = Dense(hidden_layer_size=4, max_epochs=60, random_state=2).fit(x, y)
    assert_allclose(a.loss_curve_, b.loss_curve_, rtol=1e-9)
    assert_array_equal(a.mu_curve_, b.mu_curve_)


def test_mu_never_falls_below_the_floor():
    x, y = _small_problem()
    m = LMRegressor(hidden_layer_size=4, max_epochs=20, mu=1e-19, validation_fraction=0.0,
                    random_state=0).fit(x, y)
    assert m.mu_curve_.min() == MU_FLOOR
    assert np.all(m.mu_curve_ >= MU_FLOOR)


def test_max_fail_counts_strict_rises_only():
    noisy_x, y = _small_problem()
    y = y + np.random.default_rng(0).normal(0, 0.3, y.shape)
    m = LMRegressor(hidden_layer_size=8, max_fail=4, random_state=0).fit(noisy_x, y)
    assert m.stop_reason_ == "max_fail"
    best, fails = np.inf, 0
    for epoch, v in enumerate(m.validation_curve_):  # noqa: B007 (the stopping epoch)
        if v < best:
            best, fails = v, 0
        elif v > best:
            fails += 1
        if fails >= 4:
            break
    assert epoch == m.n_iter_


def test_nguyen_widrow():
    w, b = nguyen_widrow(5, 3, np.random.default_rng(0))
    assert w.shape == (5, 3) and b.shape == (5,)
    assert_allclose(np.linalg.norm(w, axis=1), 2 * 0.7 * 5 ** (1 / 3))
    assert_allclose(np.abs(b), 2 * 0.7 * 5 ** (1 / 3) * np.abs(np.linspace(-1, 1, 5)))


@pytest.mark.parametrize(
    "kwargs, match",
    [({"hidden_layer_size": 0}, "hidden_layer_size=0"), ({"activation": "relu"}, "activation='relu'"),
     ({"validation_fraction": 1.0}, "validation_fraction=1.0"), ({"mu_dec": 2.0}, "mu_dec"),
     ({"max_epochs": -1}, "max_epochs=-1"), ({"goal": -1.0}, "goal=-1.0"),
     ({"jacobian_scaling": "median"}, "jacobian_scaling='median'")],
)
def test_bad_parameters(kwargs, match):
    with pytest.raises(ValueError, match=match):
        LMRegressor(**kwargs).fit(np.zeros((10, 2)), np.zeros(10))


def test_predict_before_fit():
    with pytest.raises(NotFittedError):
        LMRegressor().predict(np.zeros((2, 3)))


def test_dense_summation_orders_are_the_same_normal_equations():
    # The dense form's rounding spread (bench.lm_vs_dense) takes the same sums in other orders:
    # each gives JᵀJ and Jᵀe equal to the matrix product's to rounding, not another system.
    from tricept_nb.studies import bench

    x, y = _small_problem()
    m = DenseLMRegressor(hidden_layer_size=4, max_epochs=0, random_state=2).fit(x, y)
    xt = np.hstack([x, np.ones((len(x), 1))])
    _, jj, je = m._system(m.weights_, xt, y, m._layout(3))
    for order in DENSE_SUMMATIONS:
        m.summation = order
        _, jj_o, je_o = m._system(m.weights_, xt, y, m._layout(3))
        assert_allclose(jj_o, jj, rtol=1e-12, atol=1e-13 * np.abs(jj).max())
        assert_allclose(je_o, je, rtol=1e-12, atol=1e-13 * np.abs(je).max())
    r = bench.lm_vs_dense(x, y, epochs=30, hidden=4, repeat=1)
    assert set(r["dense_spread_by"]) == set(DENSE_SUMMATIONS)
    assert r["dense_spread"] == max(r["dense_spread_by"].values()) < 1e-6


def test_the_gram_baseline_has_the_fits_rows_and_parameters():
    # bench.lm_vs_gram times JᵀJ of a Jacobian as large as the fit's: its training rows (the
    # samples less the validation share) times the outputs, by the network's parameters.
    from tricept_nb.studies import bench

    x, y = _small_problem()
    r = bench.lm_vs_gram(x, y, epochs=20, hidden=4, repeat=1)
    n_train = len(x) - round(LMRegressor().validation_fraction * len(x))
    s = y.shape[1] if y.ndim == 2 else 1
    assert r["jacobian_shape"] == [n_train * s, 4 * x.shape[1] + 4 + s * 4 + s]
    assert r["ratio_fit_over_gram"] == pytest.approx(r["fit_s"] / r["gram_s"])
    assert r["within_target"] == (r["ratio_fit_over_gram"] <= bench.LM_GRAM_TARGET)
    assert 1 <= r["epochs"] <= 20
