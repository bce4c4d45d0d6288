import numpy as np
import pytest
from matlab_reference import newrb_designrb
from numpy.testing import assert_allclose, assert_array_equal
from sklearn.exceptions import NotFittedError

from tricept_nb.nets.rbf import RADBAS_HALF, NewRBRegressor, radbas_design, solve_output_layer


def test_radbas_is_half_at_spread():
    assert np.exp(-RADBAS_HALF**2) == pytest.approx(0.5)
    a = radbas_design(np.array([[0.0, 0.0]]), np.array([[3.0, 4.0], [0.0, 0.0]]), spread=5.0)
    assert_allclose(a, [[0.5, 1.0]])


def test_a_sample_is_at_distance_zero_from_itself():
    x = np.array([[500.0, 0.3, 0.2], [500.0, 0.3, 0.2]])
    assert_array_equal(radbas_design(x, x, spread=200.0), np.ones((2, 2)))


def test_picks_the_sample_whose_neuron_is_the_target():
    x = np.arange(6.0)[:, np.newaxis]
    y = radbas_design(x, x[[2]], spread=0.7)[:, 0]
    m = NewRBRegressor(spread=0.7, goal=1e-20).fit(x, y)
    # designrb tests the goal from the second neuron on, so it takes two.
    assert m.center_indices_[0] == 2 and m.loss_curve_[0] < 1e-28
    assert m.stop_reason_ == "goal" and m.n_iter_ == 2
    assert_allclose(m.predict(x), y, atol=1e-12)


def test_two_bumps_are_found_in_order_of_size():
    x = np.arange(8.0)[:, np.newaxis]
    a = radbas_design(x, x, spread=0.5)
    y = 2.0 * a[:, 5] + a[:, 1]
    m = NewRBRegressor(spread=0.5, max_neurons=2).fit(x, y)
    assert m.center_indices_.tolist() == [5, 1]
    assert m.loss_curve_[-1] < 1e-20
    assert m.coef_.ravel() == pytest.approx([2.0, 1.0], abs=1e-9)


def _well_conditioned(seed=3, n=200):
    rng = np.random.default_rng(seed)
    x = rng.uniform(-1, 1, (n, 3))
    y = np.column_stack([np.sin(2 * x[:, 0]) + x[:, 1] ** 2, np.cos(x[:, 2]), x[:, 0] * x[:, 2]])
    return x, y


@pytest.mark.parametrize("spread", [0.8, 1.5])
def test_default_is_the_toolbox_algorithm(spread):
    # The independent transcription of MATLAB's designrb, 20 neurons: same picks, same MSEs.
    x, y = _well_conditioned()
    m = NewRBRegressor(spread=spread, max_neurons=20).fit(x, y)
    ref = newrb_designrb(x, y, spread=spread, mn=20)
    assert m.center_indices_.tolist() == ref["used"]
    assert_allclose(m.loss_curve_, ref["mse"], rtol=1e-9)
    assert_allclose(m.score_curve_, ref["score"], rtol=1e-8)
    assert_allclose(m.coef_, ref["w2"].T, rtol=1e-6, atol=1e-9)
    assert not any(ref["all_zero"])


def test_options_agree_where_the_design_is_well_conditioned():
    x, y = _well_conditioned(seed=5)
    base = NewRBRegressor(spread=1.0, max_neurons=12).fit(x, y)
    for kwargs in ({"candidates": "distinct"}, {"selection": "stable"}, {"solver": "lstsq"}):
        other = NewRBRegressor(spread=1.0, max_neurons=12, **kwargs).fit(x, y)
        assert other.center_indices_.tolist() == base.center_indices_.tolist(), kwargs
        assert_allclose(other.loss_curve_, base.loss_curve_, rtol=1e-7)


def _dwelling(seed=0):
    # A trajectory that dwells: every input repeated 1–4 times, as the paper's 1 687 distinct
    # poses among 4 095 training rows.
    x, y = _well_conditioned(seed, 60)
    reps = np.random.default_rng(seed).integers(1, 5, len(x))
    return np.repeat(x, reps, axis=0), np.repeat(y, reps, axis=0), int(len(x))


def test_repeated_rows_are_candidates_only_with_candidates_all():
    x, y, n_distinct = _dwelling()
    all_ = NewRBRegressor(spread=1.0, max_neurons=25).fit(x, y)
    distinct = NewRBRegressor(spread=1.0, max_neurons=25, candidates="distinct").fit(x, y)
    assert all_.n_distinct_ == distinct.n_distinct_ == n_distinct
    assert distinct.repeat_picks_ == 0
    # The stable selection counts a repeat's rounding-noise column as dependent.
    assert NewRBRegressor(spread=1.0, max_neurons=25, selection="stable").fit(x, y).repeat_picks_ == 0
    assert len(set(map(tuple, distinct.centres_))) == distinct.n_iter_
    # Each centre is the first row of its input.
    first = {tuple(r): i for i, r in reversed(list(enumerate(x)))}
    assert all(first[tuple(c)] == i for c, i in zip(distinct.centres_, distinct.center_indices_, strict=True))
    # A repeat pick adds a column equal to one already there: the MSE does not move.
    repeat = [k for k in range(1, all_.n_iter_)
              if any(np.array_equal(all_.centres_[k], c) for c in all_.centres_[:k])]
    assert len(repeat) == all_.repeat_picks_
    for k in repeat:
        assert all_.loss_curve_[k] == pytest.approx(all_.loss_curve_[k - 1], rel=1e-6)


def test_repeated_rows_matter_to_the_toolbox_as_transcribed():
    # The grouped sums of NewRBRegressor are the same arithmetic as the plain transcription:
    # same first pick, and repeats are picked by both (rounding decides which, and when).
    x, y, _ = _dwelling(1)
    m = NewRBRegressor(spread=1.0, max_neurons=15).fit(x, y)
    ref = newrb_designrb(x, y, spread=1.0, mn=15)
    assert m.center_indices_[0] == ref["used"][0]
    assert m.loss_curve_[0] == pytest.approx(ref["mse"][0], rel=1e-10)


def test_deflation_rounds_the_product_before_subtracting():
    # MATLAB's ``P - wj * a``: the product is rounded, then subtracted. A copy of the picked
    # column then deflates to rounding noise, not (as a fused multiply-add gives) to an exact
    # multiple of the picked column, whose score would equal the pick's and win again.
    from tricept_nb.nets import rbf

    rng = np.random.default_rng(3)
    p = rng.uniform(0.1, 1.0, (300, 6))
    p[:, 4] = p[:, 1]
    w = p[:, 1].copy()
    t = rng.normal(size=(300, 2))
    literal = p - np.outer(w, (w @ p) / (w @ w))
    panels = rbf._panelled(p)
    rbf._sweep(panels, w, np.ones(300), t, 6)
    deflated = np.column_stack([rbf._column(panels, j) for j in range(6)])
    assert_allclose(deflated, literal, rtol=0, atol=1e-15)
    # The copy is noise of a few units in the last place: not 0, and not a multiple of w (an
    # exact multiple, w (1 − a) as one rounding gives it, has a cosine with w of 1 to within
    # 1e-15; this one's differs from 1 by about 1e-3).
    copy = deflated[:, 4]
    assert np.any(copy != 0) and np.max(np.abs(copy)) < 1e-14
    assert np.ptp(copy / w) > 0
    cosine = abs(copy @ w) / np.sqrt((copy @ copy) * (w @ w))
    assert cosine < 1 - 1e-6


def _deflated_in_python(p, w, weight, t):
    # designrb's deflation of every column of p against w (None: none) and the statistics of
    # the result, PP_j = Σ_i weight_i P_ij² and (Pᵀd)_js = Σ_i P_ij t_is, in Python floats:
    # every sum over the rows in row order, every product rounded before it is added or
    # subtracted; wᵀw alone is numpy's (pairwise) sum of the products.
    p, weight, t = p.tolist(), weight.tolist(), t.tolist()
    rows, cols, outs = range(len(p)), range(len(p[0])), range(len(t[0]))
    out = [row[:] for row in p]
    if w is not None:
        ww = float(np.sum(w * (np.array(weight) * w)))
        w = w.tolist()
        for j in cols:
            total = 0.0
            for i in rows:
                total += (weight[i] * w[i]) * p[i][j]
            a = total / ww
            for i in rows:
                out[i][j] = p[i][j] - w[i] * a
    pp, pd = [], []
    for j in cols:
        q, d = 0.0, [0.0 for _ in outs]
        for i in rows:
            q += (out[i][j] * out[i][j]) * weight[i]
            for s in outs:
                d[s] += out[i][j] * t[i][s]
        pp.append(q)
        pd.append(d)
    return np.array(out), np.array(pp), np.array(pd)


@pytest.mark.parametrize(("n_rows", "n_out"), [(57, 3), (56, 3), (57, 2), (56, 1)])
def test_the_deflation_is_row_order_sums_of_rounded_operations(n_rows, n_out):
    # The compiled deflation gives, to the bit, the plain loops above: no fused multiply-add
    # and no reassociated sum, on any CPU (two panels, the second partly padding, and a
    # weight per distinct row as a dwelling trajectory gives). Three targets take the rows
    # two at a time, an odd count leaving one; other counts one at a time.
    from tricept_nb.nets import rbf

    rng = np.random.default_rng(11)
    p = rng.uniform(0.0, 1.0, (n_rows, 45))
    p[:, 30] = p[:, 7]
    w = p[:, 7].copy()
    weight = rng.integers(1, 5, n_rows).astype(float)
    t = rng.normal(size=(n_rows, n_out))
    panels = rbf._panelled(p)
    pp, pd_ = rbf._sweep(panels, w, weight, t, 45)
    deflated = np.column_stack([rbf._column(panels, j) for j in range(45)])
    ref_p, ref_pp, ref_pd = _deflated_in_python(p, w, weight, t)
    assert deflated.tobytes() == ref_p.tobytes()
    assert pp.tobytes() == ref_pp.tobytes() and np.ascontiguousarray(pd_).tobytes() == ref_pd.tobytes()
    # Without a column to deflate against: the statistics of p as it is, and p unchanged.
    panels = rbf._panelled(p)
    pp, pd_ = rbf._sweep(panels, None, weight, t, 45)
    _, ref_pp, ref_pd = _deflated_in_python(p, None, weight, t)
    assert pp.tobytes() == ref_pp.tobytes() and np.ascontiguousarray(pd_).tobytes() == ref_pd.tobytes()
    assert np.column_stack([rbf._column(panels, j) for j in range(45)]).tobytes() == p.tobytes()


def test_leaves_the_plateau_on_the_papers_dwelling_data():
    # The paper's real data (spread 200): 1 687 distinct inputs among 4 095 training rows.
    # Which repeats the toolbox picks is decided by rounding, so the test takes several row
    # orders (rounding draws) and asserts what holds in every one: rounded as MATLAB rounds, the
    # MSE leaves the 1.49 mm² plateau of neurons 3-6 and stays off it (with a fused multiply-add
    # it stayed there to neuron 20, picking 11-18 repeats), and few repeats are picked (measured:
    # 1-5 in 8 draws, on CPUs with and without AVX-512). The MSE need not fall at every neuron: a
    # repeat adds a near-dependent column, whose least-squares solution moves in its last bits
    # (measured: up to 2 % up at one step; the 20th neuron's MSE 7e-5 above the 14th's in the
    # rows as given, on an AVX2 CPU, and below it with AVX-512).
    from tricept_nb.paper.data import make_dataset
    from tricept_nb.paper.printed import N_SAMPLES
    from tricept_nb.robot.geometry import TriceptGeometry
    from tricept_nb.studies.experiments import make_split

    split = make_split(make_dataset(TriceptGeometry.paper_fit(), N_SAMPLES), normalized=False, seed=1)
    rng = np.random.default_rng(0)
    for draw in range(4):
        order = np.arange(len(split.x_train)) if draw == 0 else rng.permutation(len(split.x_train))
        m = NewRBRegressor(spread=200.0, max_neurons=20).fit(split.x_train[order], split.y_train[order])
        assert m.n_iter_ == 20 and m.stop_reason_ == "max_neurons"
        assert 1.0 < m.loss_curve_[2], (draw, m.loss_curve_)
        assert np.max(m.loss_curve_[13:]) < 0.01, (draw, m.loss_curve_)
        assert m.repeat_picks_ <= 8, (draw, m.repeat_picks_)


def test_stable_selection_refuses_dependent_candidates():
    # Ten distinct inputs and a huge spread: every column ≈ 1, the design is near-dependent.
    x = np.linspace(0.0, 1.0, 10)[:, np.newaxis]
    y = np.sin(3 * x[:, 0])
    m = NewRBRegressor(spread=1e4, max_neurons=10, selection="stable", tol=1e-6).fit(x, y)
    assert m.stop_reason_ == "no_candidate"
    assert m.n_iter_ < 10
    assert np.all(np.isfinite(m.predict(x)))


def test_stops_when_every_candidate_is_a_centre():
    # Two distinct inputs, the rest repeats, candidates restricted to distinct inputs: after
    # both, nothing is left, and the estimator says so.
    x = np.repeat([[0.0], [1.0]], 5, axis=0)
    y = x[:, 0] ** 2
    m = NewRBRegressor(spread=1.0, max_neurons=10, candidates="distinct").fit(x, y)
    assert m.n_iter_ == 2 and m.stop_reason_ == "exhausted"


def test_all_zero_targets_are_refused():
    with pytest.raises(ValueError, match="all scores are 0"):
        NewRBRegressor().fit(np.arange(5.0)[:, np.newaxis], np.zeros(5))


def test_qr_solver_is_the_basic_solution():
    # Duplicate columns: the basic solution puts the weight on one of them, the minimum-norm
    # solution splits it; both fit exactly.
    a = np.column_stack([np.linspace(0, 1, 6), np.linspace(0, 1, 6)])
    t = (3.0 * a[:, 0] + 1.0)[:, np.newaxis]
    coef, b, rank = solve_output_layer(a, t, "qr")
    assert rank == 2 and np.count_nonzero(np.abs(coef) > 1e-12) == 1
    assert_allclose(a @ coef + b, t, atol=1e-12)
    coef, b, rank = solve_output_layer(a, t, "lstsq")
    assert rank == 2
    assert_allclose(coef.ravel(), [1.5, 1.5], atol=1e-10)


def test_deterministic_and_multioutput_shapes():
    x, y = _well_conditioned(1, 80)
    a = NewRBRegressor(spread=1.0, max_neurons=10).fit(x, y)
    b = NewRBRegressor(spread=1.0, max_neurons=10).fit(x, y)
    assert_array_equal(a.predict(x), b.predict(x))
    assert a.predict(x).shape == (80, 3) and a.coef_.shape == (10, 3)


@pytest.mark.parametrize(
    "kwargs, match",
    [({"spread": 0}, "spread=0 must be"), ({"spread": np.nan}, "spread=nan"),
     ({"max_neurons": 0}, "max_neurons=0"), ({"goal": -1}, "goal=-1"),
     ({"candidates": "some"}, "candidates='some'"), ({"selection": "x"}, "selection='x'"),
     ({"solver": "svd"}, "solver='svd'"), ({"tol": 0}, "tol=0")],
)
def test_bad_parameters(kwargs, match):
    with pytest.raises(ValueError, match=match):
        NewRBRegressor(**kwargs).fit(np.zeros((5, 2)), np.zeros(5))


def test_predict_before_fit():
    with pytest.raises(NotFittedError):
        NewRBRegressor().predict(np.zeros((2, 3)))


def _designrb_in_high_precision(x, y, spread, neurons, digits=60):
    # The toolbox's selection (classical deflation, squared-cosine score, NaN → 0, first
    # maximum) in 60-digit arithmetic: the limit the rounding choices approximate. A column
    # deflated below 1e-30 is zero to those digits (a repeat's is about 1e-60).
    import mpmath as mp

    mp.mp.dps = digits
    n = len(x)
    b = mp.sqrt(-mp.log(mp.mpf("0.5"))) / spread
    cols = [[mp.exp(-(mp.sqrt(sum((mp.mpf(float(x[i, k])) - mp.mpf(float(x[j, k]))) ** 2 for k in range(x.shape[1])))
                       * b) ** 2) for i in range(n)] for j in range(n)]
    d = [[mp.mpf(float(v)) for v in y[:, s]] for s in range(y.shape[1])]
    dd = [sum(v * v for v in ds) for ds in d]
    left, used = list(range(n)), []
    for _ in range(neurons):
        best, pick = mp.mpf(-1), None
        for j in left:
            pp = sum(v * v for v in cols[j])
            score = mp.mpf(0)
            for s, ds in enumerate(d):
                pd_ = sum(a * c for a, c in zip(cols[j], ds, strict=True))
                score += (pd_**2 / (dd[s] * pp)) ** 2 if pp > mp.mpf(10) ** (-digits // 2) else 0
            if score > best:
                best, pick = score, j
        w = cols[pick]
        ww = sum(v * v for v in w)
        used.append(pick)
        left.remove(pick)
        for j in left:
            a = sum(p * q for p, q in zip(w, cols[j], strict=True)) / ww
            cols[j] = [p - q * a for p, q in zip(cols[j], w, strict=True)]
    return used


def test_distinct_candidates_are_what_exact_arithmetic_picks():
    # Exactly, a repeat of a chosen input deflates to zero and is never picked: the toolbox
    # in high precision picks what candidates="distinct" picks in floating point.
    x, y, _ = _dwelling(2)
    x, y = x[:30], y[:30]
    exact = _designrb_in_high_precision(x, y, spread=1.0, neurons=5)
    assert len({tuple(x[i]) for i in exact}) == len(exact)  # no repeats
    distinct = NewRBRegressor(spread=1.0, max_neurons=5, candidates="distinct").fit(x, y)
    first = {tuple(r): i for i, r in reversed(list(enumerate(x)))}
    assert distinct.center_indices_.tolist() == [first[tuple(x[i])] for i in exact]


def _fitted_bits(m) -> tuple:
    return (m.center_indices_.tobytes(), m.loss_curve_.tobytes(), m.score_curve_.tobytes(),
            m.rank_curve_.tobytes(), m.coef_.tobytes(), m.intercept_.tobytes(),
            b"".join(c.tobytes() + i.tobytes() for c, i in m._path))


@pytest.mark.parametrize("selection", ["toolbox", "stable"])
def test_the_panel_width_changes_no_bit(selection, monkeypatch):
    # Dwelling data, where rounding decides the picks: 150 distinct candidates, so the last
    # panel of every width is partly padding. Every width the candidate matrix may be held in
    # gives the same picks, scores, MSEs and output layers, to the bit.
    from tricept_nb.nets import rbf

    x, y = _well_conditioned(5, 150)
    reps = np.random.default_rng(5).integers(1, 4, len(x))
    x, y = np.repeat(x, reps, axis=0), np.repeat(y, reps, axis=0)
    bits = {}
    for width in (8, 16, 32, 64):
        monkeypatch.setattr(rbf, "_PANEL", width)
        bits[width] = _fitted_bits(NewRBRegressor(spread=1.0, max_neurons=40, selection=selection).fit(x, y))
    assert len(set(bits.values())) == 1


def test_the_candidate_matrix_is_built_panel_by_panel_as_the_whole_design():
    # Each panel's radbas is computed on its own centres: the bits of the whole design, panelled
    # (a row count that leaves the last panel partly padding with zeros).
    from tricept_nb.nets import rbf

    x, _ = _well_conditioned(6, 2 * rbf._PANEL + 7)
    whole = rbf._panelled(radbas_design(x, x, 0.7))
    assert rbf._panelled_radbas(x, 0.7).tobytes() == whole.tobytes()


def test_the_output_layer_is_solved_on_the_whole_design():
    # The design grows by one column per neuron: after k neurons it is radbas_design of the k
    # centres, to the bit, and so are the output layer and the MSE solved on it.
    x, y, _ = _dwelling(4)
    m = NewRBRegressor(spread=1.0, max_neurons=12).fit(x, y)
    for k, (coef, intercept) in enumerate(m._path, start=1):
        design = radbas_design(x, m.centres_[:k], 1.0)
        c, b, _ = solve_output_layer(design, y)
        assert c.tobytes() == coef.tobytes() and b.tobytes() == intercept.tobytes()
        assert np.mean((y - (design @ c + b)) ** 2) == m.loss_curve_[k - 1]


def test_a_fit_after_another_on_the_same_rows_is_a_fresh_fit_to_the_bit():
    # The candidate matrix of the last fit is reused, copied, by the next fit on the same rows
    # and spread (the variants of one data set): what it gives must be what a fresh build gives,
    # even after the first fit deflated its own copy in place.
    from tricept_nb.nets import rbf

    x, y, _ = _dwelling(2)
    NewRBRegressor(spread=1.0, max_neurons=12).fit(x, y)
    reused = _fitted_bits(NewRBRegressor(spread=1.0, max_neurons=12, selection="stable").fit(x, y))
    again = _fitted_bits(NewRBRegressor(spread=1.0, max_neurons=12, selection="stable").fit(x, y))
    rbf._LAST_CANDIDATES.clear()
    fresh = _fitted_bits(NewRBRegressor(spread=1.0, max_neurons=12, selection="stable").fit(x, y))
    assert reused == again == fresh
    # Another spread is another matrix.
    other = _fitted_bits(NewRBRegressor(spread=0.5, max_neurons=12, selection="stable").fit(x, y))
    assert other != fresh


@pytest.mark.parametrize("selection", ["toolbox", "stable"])
def test_solving_at_some_counts_gives_those_networks_to_the_bit(selection):
    # The picks never read the output layer: solved only at 3 and 9 neurons (and the last),
    # the networks there are those of a fit that solves after every neuron, bit for bit.
    x, y, _ = _dwelling(3)
    every = NewRBRegressor(spread=1.0, max_neurons=12, selection=selection).fit(x, y)
    some = NewRBRegressor(spread=1.0, max_neurons=12, selection=selection, solve_at=(3, 9)).fit(x, y)
    assert some.center_indices_.tolist() == every.center_indices_.tolist()
    assert some.score_curve_.tobytes() == every.score_curve_.tobytes()
    solved = [k for k in range(1, 13) if not np.isnan(some.loss_curve_[k - 1])]
    assert solved == [3, 9, 12]
    assert [r for r in some.rank_curve_ if r >= 0] == [every.rank_curve_[k - 1] for k in solved]
    for k in solved:
        assert some.loss_curve_[k - 1] == every.loss_curve_[k - 1]
    assert some.coef_.tobytes() == every.coef_.tobytes() and some.intercept_.tobytes() == every.intercept_.tobytes()
    staged = list(some.staged_predict(x))
    full = list(every.staged_predict(x))
    assert [k for k, p in enumerate(staged, start=1) if p is not None] == solved
    for k in solved:
        assert staged[k - 1].tobytes() == full[k - 1].tobytes()
    assert some.predict(x).tobytes() == every.predict(x).tobytes()


def test_a_growth_that_stops_early_still_solves_its_last_network():
    # Two distinct inputs: the growth runs out of candidates after two neurons; the network it
    # ends with is solved even though solve_at names a later count only.
    x = np.array([[0.0, 0.0], [1.0, 0.0]])
    y = np.array([[1.0], [2.0]])
    m = NewRBRegressor(spread=1.0, max_neurons=5, candidates="distinct", solve_at=(5,)).fit(x, y)
    assert m.n_iter_ == 2 and not np.isnan(m.loss_curve_[-1])
    assert_allclose(m.predict(x), y, atol=1e-9)


def test_solve_at_needs_a_zero_goal():
    x, y, _ = _dwelling(1)
    with pytest.raises(ValueError, match=r"solve_at=\(3,\) needs goal=0"):
        NewRBRegressor(goal=1e-3, solve_at=(3,)).fit(x, y)
