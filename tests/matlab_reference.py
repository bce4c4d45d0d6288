"""Independent, literal transcriptions of two MATLAB Neural Network Toolbox
algorithms, for use as test references.  numpy + scipy only; nothing here is
shared with ``tricept_nb``.

Sources followed (public copies of the MathWorks code, as found with the
code-search tool):

* ``newrb`` -> ``designrb`` / ``findLargeColumn`` / ``solvelin2``:
  davidjuliancaldwell/MATLAB_ECoG_code,
  ``Visualization/Miah_2015/recon/nnet/nnet/nnnetwork/newrb.m``
  ($Revision: 1.1.6.13 $ 2011/08/29).  The 2010 copy (``pr_newrb.m``,
  $Revision: 1.1.6.9 $) has the same ``designrb``.
* ``trainlm`` (R2012b and later loop):
  ``trainlm.m`` Copyright 1992-2012, $Revision: 1.1.6.17 $ 2012/04/20
  (``train_network``), and its 2017 refactoring in
  mit-ll/ComplexCascadeNN ``trainlm.m`` / ``trainlm_editedforweightRecord.m``
  (``updateTrainingState`` / ``trainingIteration``; the "%SA" lines there are
  logging, not algorithm).
* ``nnCalcLib.perfsJEJJ`` (perfNorm scaling, ``gradient = 2*sqrt(sum(JE.^2))``):
  ``nnCalcLib.m`` Copyright 2012.

MATLAB keeps samples as COLUMNS; the public functions here take samples as
ROWS and transpose once on entry, so that the body can be read next to the
MATLAB lines it follows (``pm`` = MATLAB ``p``, ``tm`` = MATLAB ``t``).
"""

from __future__ import annotations

import warnings

import numpy as np
import scipy.linalg as sla

__all__ = ["newrb_designrb", "trainlm_reference"]


# ---------------------------------------------------------------------------
# MATLAB primitives
# ---------------------------------------------------------------------------

def _dist(w, p):
    """MATLAB ``dist(W,P)``: W is S x R, P is R x Q -> S x Q Euclidean
    distances, computed from differences: ``sqrt(sum((w(i,:)' - p(:,j)).^2))``
    (not via |x|^2 + |c|^2 - 2 x.c)."""
    w = np.asarray(w, dtype=float)
    p = np.asarray(p, dtype=float)
    z = np.zeros((w.shape[0], p.shape[1]))
    for i in range(w.shape[0]):           # for i=1:S, z(i,:) = sum((w(:,i+copies)-p).^2,1)
        diff = w[i][:, None] - p
        z[i, :] = np.sum(diff * diff, axis=0)
    return np.sqrt(z)


def _radbas(n):
    """MATLAB ``radbas(n) = exp(-n.^2)``."""
    return np.exp(-(n * n))


def _mldivide(a, b):
    """MATLAB ``a \\ b`` for a dense real matrix ``a``.

    * square ``a``: LU with partial pivoting (LAPACK getrf/getrs).
    * rectangular ``a``: QR with column pivoting (LAPACK geqp3) and the BASIC
      solution: ``r`` = number of leading ``|R(i,i)| > tol`` with
      ``tol = max(size(A))*eps(abs(R(1,1)))``;
      ``x(piv(1:r),:) = R(1:r,1:r) \\ (Q(:,1:r)'*b)``, other rows 0.
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    m, n = a.shape
    if m == n:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", sla.LinAlgWarning)   # MATLAB only warns
            return sla.lu_solve(sla.lu_factor(a, check_finite=False), b,
                                check_finite=False)
    q, r, piv = sla.qr(a, pivoting=True, mode="economic", check_finite=False)
    tol = max(m, n) * np.spacing(abs(r[0, 0]))
    rank = 0
    while rank < min(m, n) and abs(r[rank, rank]) > tol:
        rank += 1
    x = np.zeros((n,) + b.shape[1:])
    if rank > 0:
        x[piv[:rank]] = sla.solve_triangular(r[:rank, :rank], q[:, :rank].T @ b,
                                             check_finite=False)
    return x


def _mrdivide(b, a):
    """MATLAB ``b / a`` = ``(a' \\ b')'``."""
    return _mldivide(np.asarray(a).T, np.asarray(b).T).T


# ---------------------------------------------------------------------------
# newrb / designrb
# ---------------------------------------------------------------------------

def _find_large_column(m):
    """MATLAB ``findLargeColumn``::

        replace = find(isnan(m)); m(replace) = zeros(size(replace));
        m = sum(m .^ 2,1);
        i = find(m == max(m)); i = i(1);

    Returns (0-based index, its column score, whether every score was 0)."""
    m = np.array(m, dtype=float)
    m[np.isnan(m)] = 0.0
    m = np.sum(m ** 2, axis=0)
    i = int(np.flatnonzero(m == np.max(m))[0])
    return i, float(m[i]), bool(np.max(m) == 0.0)


def _solvelin2(p, t):
    """MATLAB ``solvelin2`` (two outputs)::

        [pr,pc] = size(p);
        x = t/[p; ones(1,pc)];
        w = x(:,1:pr); b = x(:,pr+1);
    """
    pr, pc = p.shape
    x = _mrdivide(t, np.vstack([p, np.ones((1, pc))]))
    return x[:, :pr], x[:, pr]


def newrb_designrb(p, t, goal=0.0, spread=1.0, mn=None):
    """Literal transcription of ``designrb(p,t,eg,sp,mn,df)`` from MATLAB's
    ``newrb.m`` (display/plot code omitted).

    p : (Q, R) inputs, one sample per ROW (MATLAB: R x Q).
    t : (Q, S) targets, one sample per ROW (MATLAB: S x Q).
    mn: maximum number of neurons (None -> Q; ``if (mn > Q), mn = Q; end``).

    MATLAB line by line::

        [r,q] = size(p); [s2,q] = size(t);
        b = sqrt(-log(.5))/sp;
        P = radbas(dist(p',p)*b);           % Q x Q, column j = neuron at p(:,j)
        PP = sum(P.*P)'; d = t'; dd = sum(d.*d)';
        e = ((P' * d)' .^ 2) ./ (dd * PP');
        pick = findLargeColumn(e);
        used = []; left = 1:q;
        W = P(:,pick); P(:,pick) = []; PP(pick,:) = []; e(:,pick) = [];
        used = [used left(pick)]; left(pick) = [];
        w1 = p(:,used)'; a1 = radbas(dist(w1,p)*b);
        [w2,b2] = solvelin2(a1,t); a2 = w2*a1 + b2*ones(1,q); MSE = mse(t-a2);
        iterations = min(mn,q);
        for k = 2:iterations
          wj = W(:,k-1);
          a = wj' * P / (wj'*wj);
          P = P - wj * a;                    % deflate every remaining column
          PP = sum(P.*P)'; e = ((P' * d)' .^ 2) ./ (dd * PP');
          pick = findLargeColumn(e);
          W = [W, P(:,pick)]; P(:,pick) = []; PP(pick,:) = []; e(:,pick) = [];
          used = [used left(pick)]; left(pick) = [];
          w1 = p(:,used)'; a1 = radbas(dist(w1,p)*b);
          [w2,b2] = solvelin2(a1,t); a2 = w2*a1 + b2*ones(1,q); MSE = mse(t-a2);
          if (MSE < eg), break, end
        end

    NOTE (literal): MATLAB checks ``MSE < eg`` only inside the ``k = 2:...``
    loop, so the first neuron never stops the design by itself (with mn >= 2 a
    second neuron is always added).  NaN/Inf arising from 0/0 are propagated
    exactly as MATLAB would (NaN scores become 0 in findLargeColumn; an all-zero
    score row still picks the first remaining column).

    Returns dict: used (0-based original row indices, in pick order), mse (per
    neuron count 1..k), w2 (S, k), b2 (S,), score (findLargeColumn value of each
    pick), all_zero (per step), mse0 (``mse(t-repmat(mean(t,2),1,q))``, MATLAB's
    tr.perf(1)), b (first-layer bias value), w1 (k, R) centres.
    """
    pm = np.asarray(p, dtype=float).T          # MATLAB p: R x Q
    tm = np.asarray(t, dtype=float)
    if tm.ndim == 1:
        tm = tm[:, None]
    tm = tm.T                                   # MATLAB t: S x Q
    q = pm.shape[1]
    if mn is None or mn > q:
        mn = q
    b = np.sqrt(-np.log(0.5)) / spread

    with np.errstate(divide="ignore", invalid="ignore"):
        P = _radbas(_dist(pm.T, pm) * b)
        PP = np.sum(P * P, axis=0)
        d = tm.T
        dd = np.sum(d * d, axis=0)
        e = ((P.T @ d).T ** 2) / np.outer(dd, PP)

        pick, score, allz = _find_large_column(e)
        used, left = [], list(range(q))
        W = [P[:, pick].copy()]
        P = np.delete(P, pick, axis=1)
        used.append(left.pop(pick))
        scores, all_zero = [score], [allz]

        def output_layer():
            w1 = pm[:, used].T
            a1 = _radbas(_dist(w1, pm) * b)
            w2, b2 = _solvelin2(a1, tm)
            a2 = w2 @ a1 + b2[:, None] @ np.ones((1, q))
            err = tm - a2
            return w1, w2, b2, float(np.mean(err * err))   # mse(t-a2)

        w1, w2, b2, MSE = output_layer()
        mses = [MSE]
        mse0 = float(np.mean((tm - tm.mean(axis=1, keepdims=True)) ** 2))

        for k in range(2, min(mn, q) + 1):
            wj = W[k - 2]                                  # W(:,k-1)
            a = (wj @ P) / (wj @ wj)                       # wj'*P/(wj'*wj)
            P = P - np.outer(wj, a)                        # P - wj*a
            PP = np.sum(P * P, axis=0)
            e = ((P.T @ d).T ** 2) / np.outer(dd, PP)
            pick, score, allz = _find_large_column(e)
            W.append(P[:, pick].copy())
            P = np.delete(P, pick, axis=1)
            used.append(left.pop(pick))
            scores.append(score)
            all_zero.append(allz)
            w1, w2, b2, MSE = output_layer()
            mses.append(MSE)
            if MSE < goal:
                break

    return {"used": used, "mse": mses, "w2": w2, "b2": b2, "score": scores,
            "all_zero": all_zero, "mse0": mse0, "b": float(b), "w1": w1}


# ---------------------------------------------------------------------------
# trainlm
# ---------------------------------------------------------------------------

def _unpack(w, R, H, S):
    """w = [W1 row-major (H x R), b1 (H), W2 row-major (S x H), b2 (S)]."""
    W1 = w[:H * R].reshape(H, R)
    b1 = w[H * R:H * R + H]
    W2 = w[H * R + H:H * R + H + S * H].reshape(S, H)
    b2 = w[H * R + H + S * H:H * R + H + S * H + S]
    return W1, b1, W2, b2


def _outputs(w, x, R, H, S):
    """y = W2*tanh(W1*x + b1) + b2 for every row of x -> (N, S), and the hidden
    activations z (N, H)."""
    W1, b1, W2, b2 = _unpack(w, R, H, S)
    z = np.tanh(x @ W1.T + b1)
    return z @ W2.T + b2, z


def _error_jacobian(w, x, R, H, S):
    """Analytic Jacobian of the ERRORS E = T - Y w.r.t. w, written out per
    sample and per output: rows ordered like MATLAB's E(:) (output index
    fastest), shape (N*S, len(w)).  dE/dw = -dY/dw."""
    W1, b1, W2, b2 = _unpack(w, R, H, S)
    N = x.shape[0]
    J = np.zeros((N * S, w.size))
    oW1, ob1, oW2, ob2 = 0, H * R, H * R + H, H * R + H + S * H
    for n in range(N):
        z = np.tanh(W1 @ x[n] + b1)
        dz = 1.0 - z * z                       # tansig derivative
        for s in range(S):
            row = n * S + s
            for h in range(H):
                g = W2[s, h] * dz[h]           # dy_s / d(net_h)
                J[row, oW1 + h * R:oW1 + (h + 1) * R] = -g * x[n]  # dy_s/dW1(h,:)
                J[row, ob1 + h] = -g                          # dy_s/db1(h)
                J[row, oW2 + s * H + h] = -z[h]               # dy_s/dW2(s,h)
            J[row, ob2 + s] = -1.0                            # dy_s/db2(s)
    return J


def _perfs_je_jj(w, x, t, R, H, S, scaling):
    """``[perf,vperf,tperf,je,jj,gradient] = calcLib.perfsJEJJ(calcNet)`` with
    no validation/test data and mse performance:

        JE = J'*E(:), JJ = J'*J   (J = Jacobian of the errors)
        if perfNorm: Ne = max(1,trainN); JE = JE/Ne; JJ = JJ/Ne; perf = perf/Ne
        gradient = 2*sqrt(sum(JE.^2));

    ``perf`` is returned as the MSE in both scalings (see trainlm_reference)."""
    y, _ = _outputs(w, x, R, H, S)
    E = (t - y).reshape(-1)                  # row n*S+s  <->  E(s,n)
    J = _error_jacobian(w, x, R, H, S)
    je = J.T @ E
    jj = J.T @ J
    Ne = max(1, E.size)
    if scaling == "mean":
        je = je / Ne
        jj = jj / Ne
    elif scaling != "sum":
        raise ValueError("scaling must be 'mean' or 'sum'")
    perf = float(E @ E) / Ne
    gradient = 2.0 * np.sqrt(np.sum(je ** 2))
    return perf, je, jj, float(gradient)


def _train_perf(w, x, t, R, H, S):
    """``perf2 = calcLib.trainPerf(calcNet2)``: MSE of the trial weights."""
    y, _ = _outputs(w, x, R, H, S)
    e = t - y
    return float(np.mean(e * e))


def _lm_solve(jj, je, mu):
    """``dWB = -(jj+ii*mu) \\ je`` with MATLAB's singular-matrix check::

        lastwarn('MATLAB:nothing','MATLAB:nothing'); ...
        dWB = -(jj+ii*mu) \\ je;
        flag_inv = isequal(msgid1,'MATLAB:nothing');

    The matrix is symmetric with a positive diagonal, so MATLAB's backslash
    tries Cholesky first (falling back to a general factorisation); it warns
    when the reciprocal condition estimate is below eps.  scipy.linalg.solve
    raises LinAlgWarning under the same LAPACK (po/ge)con test."""
    a = jj + np.eye(jj.shape[0]) * mu
    with warnings.catch_warnings():
        warnings.simplefilter("error", sla.LinAlgWarning)
        for kind in ("pos", "gen"):
            try:
                return -sla.solve(a, je, assume_a=kind), True
            except sla.LinAlgWarning:
                return np.full(je.shape, np.nan), False
            except np.linalg.LinAlgError:
                continue
    return np.full(je.shape, np.nan), False


def trainlm_reference(x, t, w0, hidden, epochs=1000, goal=0, min_grad=1e-7,
                      mu=1e-3, mu_dec=0.1, mu_inc=10, mu_max=1e10,
                      scaling="mean"):
    """Literal transcription of MATLAB's ``trainlm`` training loop (R2012b+:
    ``train_network`` / ``updateTrainingState`` + ``trainingIteration``) for
    y = W2*tanh(W1*x + b1) + b2 with no validation/test set, no time limit and
    no user stop.

    x: (N, R) inputs, t: (N, S) targets (already normalised), w0: parameter
    vector [W1 row-major (hidden x R), b1, W2 row-major (S x hidden), b2].

    MATLAB::

        [perf,vperf,tperf,je,jj,gradient] = calcLib.perfsJEJJ(calcNet);
        ii = sparse(1:lengthWB,1:lengthWB,ones(1,lengthWB)); mu = param.mu;
        for epoch = 0:param.epochs
          if (perf <= param.goal), stop
          elseif (epoch == param.epochs), stop
          elseif (gradient <= param.min_grad), stop
          elseif (mu >= param.mu_max), stop
          end
          tr = tr_update(tr,[epoch ... perf ... mu gradient ...]);
          if stop, break, end
          while true
            if (mu > param.mu_max), break; end
            dWB = -(jj+ii*mu) \\ je;  flag_inv = <no singular warning>;
            WB2 = WB + dWB;
            perf2 = calcLib.trainPerf(setwb(calcNet,WB2));
            if (perf2 < perf) && flag_inv
              WB = WB2; mu = max(mu*param.mu_dec,1e-20); break
            end
            mu = mu * param.mu_inc;
          end
          [perf,vperf,tperf,je,jj,gradient] = calcLib.perfsJEJJ(calcNet);
        end

    scaling="mean": JE and JJ divided by the number of errors N*S (perfNorm);
    "sum": not divided.  ``perf`` is recorded as the MSE in both cases (the
    acceptance test perf2 < perf does not depend on the scaling).  On a stop
    MATLAB returns ``best.net``; without validation data every accepted step
    strictly lowers perf, so the best network is the current one.

    Returns dict: perf, mu, gradient (lists, one entry per recorded epoch,
    starting at epoch 0), w (final parameter vector), stop (reason), epochs
    (last epoch index recorded).
    """
    x = np.asarray(x, dtype=float)
    t = np.asarray(t, dtype=float)
    if t.ndim == 1:
        t = t[:, None]
    R, S, H = x.shape[1], t.shape[1], int(hidden)
    WB = np.array(w0, dtype=float).copy()
    if WB.size != H * R + H + S * H + S:
        raise ValueError("w0 has the wrong length")

    perf, je, jj, gradient = _perfs_je_jj(WB, x, t, R, H, S, scaling)
    rec = {"perf": [], "mu": [], "gradient": []}
    stop = None
    for epoch in range(0, epochs + 1):
        if perf <= goal:
            stop = "Performance goal met."
        elif epoch == epochs:
            stop = "Maximum epoch reached."
        elif gradient <= min_grad:
            stop = "Minimum gradient reached."
        elif mu >= mu_max:
            stop = "Maximum MU reached."
        rec["perf"].append(perf)
        rec["mu"].append(mu)
        rec["gradient"].append(gradient)
        if stop is not None:
            break

        while True:
            if mu > mu_max:
                break
            dWB, flag_inv = _lm_solve(jj, je, mu)
            WB2 = WB + dWB
            perf2 = _train_perf(WB2, x, t, R, H, S) if flag_inv else np.inf
            if perf2 < perf and flag_inv:
                WB = WB2
                mu = max(mu * mu_dec, 1e-20)
                break
            mu = mu * mu_inc

        perf, je, jj, gradient = _perfs_je_jj(WB, x, t, R, H, S, scaling)

    return {"perf": rec["perf"], "mu": rec["mu"], "gradient": rec["gradient"],
            "w": WB, "stop": stop, "epochs": epoch}


# ---------------------------------------------------------------------------
# self-check
# ---------------------------------------------------------------------------

if __name__ == "__main__":
    import time

    rng = np.random.default_rng(0)

    # 1. target = exactly one radbas neuron centred on row 7 -> picked first,
    #    MSE ~ 0 with one neuron.
    p = rng.uniform(-2, 2, size=(30, 2))
    bb = np.sqrt(-np.log(0.5)) / 1.0
    t = 3.0 * _radbas(np.linalg.norm(p - p[7], axis=1) * bb)[:, None]
    out = newrb_designrb(p, t, goal=1e-20, spread=1.0, mn=5)
    assert out["used"][0] == 7, out["used"]
    assert out["mse"][0] < 1e-20, out["mse"]
    assert abs(out["w2"][0, 0] - 3.0) < 1e-8 or len(out["used"]) > 1
    print("rbf single neuron: used", out["used"], "mse", out["mse"])

    # 2. zero targets: every score NaN -> 0, MATLAB picks the first remaining.
    out = newrb_designrb(p[:6], np.zeros((6, 1)), mn=4)
    assert out["used"] == [0, 1, 2, 3] and all(out["all_zero"]), out
    print("rbf all-zero scores: used", out["used"])

    # 3. basic solution equals lstsq for a full-rank overdetermined system.
    A = rng.normal(size=(40, 6))
    B = rng.normal(size=(40, 2))
    assert np.allclose(_mldivide(A, B), np.linalg.lstsq(A, B, rcond=None)[0])

    # 4. speed: Q = 200, 20 neurons.
    p = rng.uniform(-1, 1, size=(200, 3))
    t = np.column_stack([np.sin(3 * p[:, 0]) * p[:, 1], np.cos(2 * p[:, 2])])
    t0 = time.perf_counter()
    out = newrb_designrb(p, t, spread=0.8, mn=20)
    dt = time.perf_counter() - t0
    assert len(out["used"]) == 20 and len(set(out["used"])) == 20
    assert out["mse"][-1] < out["mse"][0] < out["mse0"]
    print(f"rbf Q=200, 20 neurons: {dt:.3f} s, mse {out['mse'][0]:.4g} -> "
          f"{out['mse'][-1]:.4g}")

    # 5. analytic Jacobian vs central differences (check only).
    H, R, S = 4, 3, 2
    w = rng.normal(scale=0.5, size=H * R + H + S * H + S)
    xs = rng.normal(size=(5, R))
    J = _error_jacobian(w, xs, R, H, S)
    Jn = np.zeros_like(J)
    for i in range(w.size):
        dw = np.zeros_like(w)
        dw[i] = 1e-6
        Jn[:, i] = -((_outputs(w + dw, xs, R, H, S)[0]
                      - _outputs(w - dw, xs, R, H, S)[0]) / 2e-6).reshape(-1)
    assert np.max(np.abs(J - Jn)) < 1e-7

    # 6. LM on 200 rows x 50 epochs lowers the MSE, monotonically.
    H = 6
    w0 = rng.normal(scale=0.5, size=H * R + H + S * H + S)
    for scaling in ("mean", "sum"):
        t0 = time.perf_counter()
        res = trainlm_reference(p, t, w0, H, epochs=50, scaling=scaling)
        dt = time.perf_counter() - t0
        pf = np.array(res["perf"])
        assert pf[-1] < 0.1 * pf[0] and np.all(np.diff(pf) <= 0), pf
        print(f"trainlm ({scaling}) 200x50: {dt:.3f} s, perf {pf[0]:.4g} -> "
              f"{pf[-1]:.4g}, stop: {res['stop']}")
    print("self-check OK")
