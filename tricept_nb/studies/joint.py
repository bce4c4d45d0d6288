"""The joint reconstruction: geometry (a, b, d) and stroke sample counts fitted together to Table 1.

The paper prints neither its trajectory nor its dimensions. A member of the reconstruction is a
geometry and the ``1 + 5·len(STROKES)`` sample counts of the stroke family
(:func:`tricept_nb.paper.trajectory.stroke_trajectory`), non-negative and summing to 4818. It is
fitted to every cell of Table 1 that :func:`~tricept_nb.paper.trajectory.printed_table_flags` does
not flag (:func:`fit_cells`), each residual in units of its printed precision (half a unit of its
last digit).

Counts are whole numbers and medians and extremes are piecewise constant in them, so no gradient
method suits them. :func:`fit_member` is a seeded greedy search: from a start, it moves ``s``
samples from one segment to another (a random batch of pairs each step, the best kept if it
lowers the objective), with ``s`` halving from 512 to 1 when a step finds nothing; between the
sizes it polishes the geometry (``least_squares`` with the counts fixed). The objective is the
sum of a soft-L1 loss of the residuals in precisions (quadratic within one precision, linear
beyond), so that a cell no member can reach does not drown the others.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import pandas as pd

from ..paper.printed import C_RANGE, N_SAMPLES, PSI_RANGE, TABLE_ROWS, THETA_RANGE
from ..paper.reconstruction import TABLE1_CELLS, fit_geometry, median_bound
from ..paper.trajectory import (
    HOME,
    STROKE_SEGMENTS,
    STROKES,
    chapters_stroke_counts,
    minimum_jerk,
    printed_table_flags,
    stroke_trajectory,
    whole_counts,
)
from ..robot.geometry import TriceptGeometry, check_geometry, check_passive_leg
from ..robot.kinematics import inverse_kinematics
from ..validation import ParameterTypeError, check_count, check_random_state, check_real

__all__ = [
    "N_COUNTS",
    "SIZES",
    "fit_cells",
    "member_statistics",
    "member_residuals",
    "fit_member",
    "joint_study",
    "best_members",
    "residuals_table",
    "member_set",
    "set_spread",
    "unreached_cells",
    "joint_finding",
]

#: Sample counts of a member: the home dwell, then five per stroke.
N_COUNTS = 1 + len(STROKE_SEGMENTS) * len(STROKES)

#: Step sizes of the count search, in samples, largest first.
SIZES = (256, 64, 16, 4, 1)

_COLUMN = {row: k for k, row in enumerate(TABLE_ROWS)}


def fit_cells() -> list[tuple[str, str, float, float]]:
    """The cells of Table 1 the joint fit uses: ``(row, statistic, value, precision)`` for every
    cell of :data:`~tricept_nb.paper.reconstruction.TABLE1_CELLS` that
    :func:`~tricept_nb.paper.trajectory.printed_table_flags` does not flag as a misprint."""
    flags = printed_table_flags()
    flagged = {(r, s) for t, r, s in flags[["table", "row", "statistic"]].itertuples(index=False) if t == "1"}
    return [(row, stat, value, precision) for row, stat, value, precision, _ in TABLE1_CELLS
            if (row, stat) not in flagged]


def _check_counts(counts, total: int = N_SAMPLES) -> np.ndarray:
    arr = np.asarray(counts)
    if arr.shape != (N_COUNTS,):
        raise ValueError(f"counts must have {N_COUNTS} entries (home dwell, then 5 per stroke), got shape {arr.shape}")
    if not np.issubdtype(arr.dtype, np.number) or not np.array_equal(arr, np.round(arr)):
        raise ValueError("counts must be whole numbers of samples")
    arr = arr.astype(int)
    if arr.min() < 0:
        raise ValueError(f"counts must be >= 0, got {arr.min()}")
    if arr.sum() != total:
        raise ValueError(f"counts must sum to {total}, got {arr.sum()}")
    return arr


@lru_cache(maxsize=None)
def _profile(n: int) -> np.ndarray:
    # The minimum-jerk blend at τ = 1/n, …, 1, as stroke_segments samples a move.
    return minimum_jerk(np.arange(1, n + 1) / n)


@lru_cache(maxsize=None)
def _pieces() -> tuple:
    # Per segment: ("dwell", pose) or ("move", start, end), in stroke_segments order.
    half = np.array([THETA_RANGE[1], PSI_RANGE[1], (C_RANGE[1] - C_RANGE[0]) / 2])
    home = np.array(HOME)
    out = [("dwell", home)]
    for name in STROKES:
        end = home + np.array(STROKES[name], dtype=float) * half
        opposite = 2 * home - end
        out += [("move", home, end), ("dwell", end), ("move", end, opposite), ("dwell", opposite),
                ("move", opposite, home)]
    return tuple(out)


class _Member:
    # Fast statistics of a member: each segment's poses and leg lengths are cached per count, so
    # that moving samples between two segments recomputes only those two.

    def __init__(self, geometry: TriceptGeometry, passive_leg: str, cells):
        self.passive_leg = passive_leg
        self.cells = cells
        self.rows = np.array([_COLUMN[r] for r, _, _, _ in cells])
        self.stats = [s for _, s, _, _ in cells]
        self.values = np.array([v for _, _, v, _ in cells])
        self.precisions = np.array([p for _, _, _, p in cells])
        self.set_geometry(geometry)

    def set_geometry(self, geometry: TriceptGeometry) -> None:
        self.geometry = geometry
        self._cache: dict = {}

    def segment(self, k: int, n: int) -> np.ndarray:
        key = (k, n)
        hit = self._cache.get(key)
        if hit is None:
            piece = _pieces()[k]
            if n == 0:
                poses = np.empty((0, 3))
            elif piece[0] == "dwell":
                poses = np.repeat(piece[1][np.newaxis], n, axis=0)
            else:
                poses = piece[1] + _profile(n)[:, np.newaxis] * (piece[2] - piece[1])
            if piece[0] == "dwell" and n:
                q = inverse_kinematics(poses[:1], self.geometry, passive_leg=self.passive_leg)
                q = np.repeat(q.reshape(1, 3), n, axis=0)
            else:
                q = inverse_kinematics(poses, self.geometry, passive_leg=self.passive_leg) if n else np.empty((0, 3))
            hit = np.hstack([poses, q.reshape(-1, 3)])
            self._cache[key] = hit
        return hit

    def data(self, counts) -> np.ndarray:
        return np.vstack([self.segment(k, int(n)) for k, n in enumerate(counts)])

    def table(self, counts) -> dict:
        x = self.data(counts)
        n = len(x)
        part = np.partition(x, [n // 2 - 1, n // 2], axis=0)
        median = part[n // 2] if n % 2 else 0.5 * (part[n // 2 - 1] + part[n // 2])
        return {"min": x.min(axis=0), "max": x.max(axis=0), "mean": x.mean(axis=0), "median": median,
                "variance": x.var(axis=0, ddof=1)}

    def z(self, counts) -> np.ndarray:
        t = self.table(counts)
        ours = np.array([t[s][r] for s, r in zip(self.stats, self.rows, strict=True)])
        return (ours - self.values) / self.precisions


def _loss(z: np.ndarray) -> float:
    return float(np.sum(2 * (np.sqrt(1 + z * z) - 1)))


def member_statistics(counts, geometry: TriceptGeometry, *, passive_leg: str = "fixed") -> pd.DataFrame:
    """Table 1 of a member (the statistics of :func:`~tricept_nb.paper.trajectory.statistics_table`)."""
    from ..paper.trajectory import statistics_table
    from ..robot.kinematics import inverse_kinematics as ik

    counts = _check_counts(counts)
    geometry = check_geometry(geometry)
    check_passive_leg(passive_leg)
    poses = stroke_trajectory(counts).poses
    return statistics_table(np.hstack([poses, ik(poses, geometry, passive_leg=passive_leg)]))


def member_residuals(counts, geometry: TriceptGeometry, *, passive_leg: str = "fixed") -> pd.DataFrame:
    """Every Table 1 cell of a member against the printed one, in precisions, and whether the
    joint fit uses it (``fitted``)."""
    from ..paper.reconstruction import table1_residuals

    counts = _check_counts(counts)
    geometry = check_geometry(geometry)
    out = table1_residuals(stroke_trajectory(counts).poses, geometry, passive_leg=passive_leg)
    used = {(r, s) for r, s, _, _ in fit_cells()}
    out["fitted"] = [(r, s) in used for r, s in zip(out["row"], out["statistic"], strict=True)]
    return out


def _polish(member: _Member, counts: np.ndarray) -> None:
    from scipy.optimize import least_squares

    g0 = member.geometry

    def residual(p):
        member.set_geometry(TriceptGeometry(max(p[0], 1e-6), max(p[1], 1e-6), p[2]))
        return member.z(counts)

    start = np.array([g0.a, g0.b, g0.d])
    f0 = _loss(residual(start))
    sol = least_squares(residual, start, loss="soft_l1", f_scale=1.0, bounds=(start - 2.0, start + 2.0),
                        x_scale=0.01, max_nfev=60)
    better = _loss(residual(sol.x)) < f0
    member.set_geometry(TriceptGeometry(max(sol.x[0], 1e-6), max(sol.x[1], 1e-6), sol.x[2]) if better else g0)


def fit_member(geometry: TriceptGeometry, counts=None, *, seed: int = 0, candidates: int = 8,
               passive_leg: str = "fixed", polish: bool = True, max_steps: int = 20) -> dict:
    """One member fitted from a start: the greedy count search with geometry polishing.

    Each step, for the current size ``s`` (:data:`SIZES`), takes ``s`` samples from every segment
    that has them and gives ``s`` to every segment, one at a time; the sum of the two changes of
    the residuals predicts every transfer (from, to), and the ``candidates`` best predicted are
    evaluated exactly; the best is kept if it lowers the objective, else (or after ``max_steps``
    steps) the next size is taken. After the
    count search the geometry is polished within 2 mm of its start, and the counts searched once
    more at the smallest sizes.

    Parameters
    ----------
    geometry : TriceptGeometry
        The start geometry (a solution of :func:`~tricept_nb.paper.reconstruction.fit_geometry`).
    counts : array-like of int, optional
        The start counts (:data:`N_COUNTS`, summing to 4818); by default a seeded draw,
        ``whole_counts`` of a flat Dirichlet.
    seed : int
        Seeds the start draw and breaks ties among the candidates.

    Returns
    -------
    dict
        ``geometry``, ``counts`` (ndarray of int), ``loss`` (the objective), ``steps``.
    """
    geometry = check_geometry(geometry)
    check_passive_leg(passive_leg)
    seed = check_random_state(seed, "seed")
    candidates = check_count(candidates, "candidates", minimum=1, maximum=N_COUNTS**2)
    max_steps = check_count(max_steps, "max_steps", minimum=1, maximum=100_000)
    if not isinstance(polish, bool):
        raise ParameterTypeError(f"polish={polish!r} must be True or False")
    rng = np.random.default_rng(seed)
    counts = (whole_counts(rng.dirichlet(np.ones(N_COUNTS))) if counts is None else _check_counts(counts)).copy()
    member = _Member(geometry, passive_leg, fit_cells())
    steps = _search(member, counts, SIZES, candidates, rng, max_steps)
    if polish:
        _polish(member, counts)
        steps += _search(member, counts, SIZES[-2:], candidates, rng, max_steps)
    return {"geometry": member.geometry, "counts": counts, "loss": _loss(member.z(counts)), "steps": steps}


def _search(member: _Member, counts: np.ndarray, sizes, candidates: int, rng, max_steps: int) -> int:
    # The greedy transfer search of fit_member, in place on ``counts``; returns the steps taken.
    z0 = member.z(counts)
    best = _loss(z0)
    steps = 0
    for size in sizes:
        for _ in range(max_steps):
            steps += 1
            minus = np.full((N_COUNTS, len(z0)), np.nan)
            plus = np.empty((N_COUNTS, len(z0)))
            for k in range(N_COUNTS):
                counts[k] += size
                plus[k] = member.z(counts) - z0
                counts[k] -= 2 * size
                if counts[k] >= 0:
                    minus[k] = member.z(counts) - z0
                counts[k] += size
            predicted = z0 + minus[:, np.newaxis, :] + plus[np.newaxis, :, :]
            score = np.sum(2 * (np.sqrt(1 + predicted**2) - 1), axis=2)
            score[np.arange(N_COUNTS), np.arange(N_COUNTS)] = np.nan
            score = np.where(np.isnan(score), np.inf, score + 1e-9 * rng.random(score.shape))
            order = np.argsort(score, axis=None)[:candidates]
            found, value = None, best
            for flat in order:
                i, j = divmod(int(flat), N_COUNTS)
                if not np.isfinite(score[i, j]):
                    break
                counts[i] -= size
                counts[j] += size
                f = _loss(member.z(counts))
                counts[i] += size
                counts[j] -= size
                if f < value:
                    found, value = (i, j), f
            if found is None:
                break
            counts[found[0]] -= size
            counts[found[1]] += size
            best = value
            z0 = member.z(counts)
    return steps


def _solutions(passive_leg: str) -> list[TriceptGeometry]:
    return [f.geometry for f in fit_geometry(passive_leg=passive_leg)]


def joint_study(*, seeds: int = 2, candidates: int = 8, max_steps: int = 20, passive_leg: str = "fixed",
                progress: bool = True) -> dict:
    """The joint reconstruction from every geometry solution of Table 1's extremes, several starts
    each: seed 0 starts at the chapters' counts, the others at seeded random counts.

    Returns
    -------
    dict
        ``"members"``: DataFrame, one row a fitted member (``solution`` — the geometry solution it
        started from, ``seed``, ``a``, ``b``, ``d``, ``loss``, ``steps``, ``counts``, ``worst |z|``
        over the fitted cells); ``"residuals"``: every Table 1 cell of every member
        (:func:`member_residuals` with ``solution`` and ``seed``); ``"bounds"``: the
        :func:`~tricept_nb.paper.reconstruction.median_bound` table of each solution;
        ``"solutions"``: their labels and geometries.
    """
    seeds = check_count(seeds, "seeds", minimum=1, maximum=100)
    candidates = check_count(candidates, "candidates", minimum=1, maximum=N_COUNTS**2)
    max_steps = check_count(max_steps, "max_steps", minimum=1, maximum=100_000)
    check_passive_leg(passive_leg)
    solutions = _solutions(passive_leg)
    labels = [f"({g.a:.4g}, {g.b:.4g}, {g.d:.4g})" for g in solutions]
    jobs = [(label, g, s) for label, g in zip(labels, solutions, strict=True) for s in range(seeds)]
    iterator = jobs
    if progress:
        from tqdm.auto import tqdm

        iterator = tqdm(jobs, desc="joint fit", leave=False)
    rows, residuals = [], []
    for label, g, s in iterator:
        start = chapters_stroke_counts() if s == 0 else None
        fit = fit_member(g, start, seed=s, candidates=candidates, max_steps=max_steps, passive_leg=passive_leg)
        res = member_residuals(fit["counts"], fit["geometry"], passive_leg=passive_leg)
        res.insert(0, "seed", s)
        res.insert(0, "solution", label)
        residuals.append(res)
        fitted = res[res["fitted"]]
        rows.append({"solution": label, "seed": s, "a": fit["geometry"].a, "b": fit["geometry"].b,
                     "d": fit["geometry"].d, "loss": fit["loss"], "steps": fit["steps"],
                     "worst |z|": float(fitted["in precisions"].abs().max()), "counts": fit["counts"]})
    bounds = {label: median_bound(g, passive_leg=passive_leg) for label, g in zip(labels, solutions, strict=True)}
    return {"members": pd.DataFrame(rows), "residuals": pd.concat(residuals, ignore_index=True), "bounds": bounds,
            "solutions": dict(zip(labels, solutions, strict=True))}


def _check_study(study) -> dict:
    if not isinstance(study, dict) or not {"members", "residuals", "bounds"} <= set(study):
        raise ParameterTypeError(f"study={study!r:.80} must be a dict as joint_study returns")
    return study


def best_members(study: dict) -> pd.DataFrame:
    """The best member (lowest objective) per geometry solution."""
    m = _check_study(study)["members"]
    return m.loc[m.groupby("solution", sort=False)["loss"].idxmin()].reset_index(drop=True)


def residuals_table(study: dict) -> pd.DataFrame:
    """Every Table 1 cell's residual in precisions for the best member of each solution: one row
    a cell, one column a solution; ``fitted`` says whether the fit used the cell."""
    study = _check_study(study)
    best = best_members(study)
    res = study["residuals"]
    cols = {}
    for _, b in best.iterrows():
        sub = res[(res.solution == b.solution) & (res.seed == b.seed)]
        cols[b.solution] = sub["in precisions"].to_numpy()
    first = res[(res.solution == best.solution[0]) & (res.seed == best.seed[0])]
    out = first[["row", "statistic", "printed", "precision", "fitted"]].reset_index(drop=True)
    for k, v in cols.items():
        out[k] = v
    return out


def member_set(study: dict, tolerance: float) -> pd.DataFrame:
    """The members whose fitted cells are all within ``tolerance`` printed precisions."""
    study = _check_study(study)
    tolerance = check_real(tolerance, "tolerance", minimum=0.0, exclusive_minimum=True)
    m = study["members"]
    return m[m["worst |z|"] <= tolerance].reset_index(drop=True)


def set_spread(members: pd.DataFrame) -> pd.DataFrame:
    """Spread of a set of members: min and max of a, b, d and of the shares of the samples in
    dwells and in the home dwell, per geometry solution."""
    if not isinstance(members, pd.DataFrame) or "counts" not in members:
        raise ParameterTypeError("members must be a DataFrame as member_set returns")
    dwell = np.array([k == 0 or STROKE_SEGMENTS[(k - 1) % 5].startswith("dwell") for k in range(N_COUNTS)])
    m = members.assign(**{"dwell share": [float(c[dwell].sum() / c.sum()) for c in members["counts"]],
                          "home share": [float(c[0] / c.sum()) for c in members["counts"]]})
    cols = ["a", "b", "d", "dwell share", "home share", "worst |z|"]
    g = m.groupby("solution", sort=False)[cols]
    out = g.min().add_suffix(" min").join(g.max().add_suffix(" max"))
    out.insert(0, "members", m.groupby("solution", sort=False).size())
    return out.reset_index()


def unreached_cells(study: dict, tolerance: float) -> pd.DataFrame:
    """Per solution, the fitted cells no member of the study brings within ``tolerance``
    precisions, with the smallest |residual| seen and, for a leg median, the median bound."""
    study = _check_study(study)
    tolerance = check_real(tolerance, "tolerance", minimum=0.0, exclusive_minimum=True)
    res = study["residuals"]
    res = res[res["fitted"]]
    rows = []
    for (sol, row, stat), grp in res.groupby(["solution", "row", "statistic"], sort=False):
        closest = float(grp["in precisions"].abs().min())
        if closest <= tolerance:
            continue
        bound = np.nan
        if stat == "median" and row in ("q1", "q2", "q3"):
            t = study["bounds"][sol].set_index("leg")
            bound = float(t.loc[row, "bound [mm]"])
        printed = float(grp["printed"].iloc[0])
        rows.append({"solution": sol, "row": row, "statistic": stat, "printed": printed,
                     "closest |z|": closest, "bound [mm]": bound,
                     "proven": bool(np.isfinite(bound) and printed < bound)})
    return pd.DataFrame(rows, columns=["solution", "row", "statistic", "printed", "closest |z|", "bound [mm]",
                                       "proven"])


def joint_finding(study: dict, tolerance: float) -> str:
    """The joint fit's finding, the words chosen by the numbers: how many members fit within
    ``tolerance`` precisions, per solution, and which cells no member reaches and why."""
    study = _check_study(study)
    tolerance = check_real(tolerance, "tolerance", minimum=0.0, exclusive_minimum=True)
    m = study["members"]
    inside = member_set(study, tolerance)
    miss = unreached_cells(study, tolerance)
    n_cells = len(fit_cells())
    parts = [f"Of {len(m)} fitted members ({m.solution.nunique()} geometry solutions × "
             f"{m.seed.nunique()} starts), {len(inside) if len(inside) else 'none'} bring all {n_cells} fitted cells "
             f"within {tolerance:g} printed precisions."]
    for sol in m.solution.unique():
        sub = miss[miss.solution == sol]
        if sub.empty:
            parts.append(f"Under {sol} every fitted cell is reached by some member.")
            continue
        proven = sub[sub.proven]
        open_ = sub[~sub.proven]
        words = []
        if len(proven):
            words.append(", ".join(f"{r.row} {r.statistic}" for r in proven.itertuples())
                         + " (below the median bound, " + ", ".join(f"{b:.4f}" for b in proven["bound [mm]"])
                         + " mm: no trajectory in the box reaches them)")
        if len(open_):
            words.append(", ".join(f"{r['row']} {r['statistic']} (closest {r['closest |z|']:.3g} precisions)"
                                   for _, r in open_.iterrows()) + " (not reached by the search; no bound rules "
                                                                  "them out)")
        parts.append(f"Under {sol} no member reaches " + "; ".join(words) + ".")
    return " ".join(parts)
