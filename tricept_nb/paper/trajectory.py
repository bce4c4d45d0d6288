"""The 4818-sample input trajectory and the statistics of Tables 1 and 2 of the paper.

The paper trains on poses along "a specific trajectory" it does not describe. The trajectory
here is a robot program: point-to-point moves between waypoints of the workspace box, each a
minimum-jerk profile (zero velocity and acceleration at both ends), with dwells at the
waypoints. The waypoints are fixed (home, the box's extremes and its diagonals); the number
of samples each move and dwell takes is fitted once, by :func:`fit_durations`, to the *input*
statistics of Table 1 (means and variances of θ, ψ, c). Nothing is fitted to the leg lengths.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..validation import (
    ParameterTypeError,
    check_array,
    check_count,
    check_dataframe,
    check_numbers,
    check_real,
    check_real_sequence,
)
from .printed import C_RANGE, N_SAMPLES, PSI_RANGE, TABLE1, TABLE2, TABLE_COLUMNS, TABLE_ROWS, THETA_RANGE

__all__ = [
    "HOME",
    "WAYPOINTS",
    "DURATIONS",
    "minimum_jerk",
    "correctly_rounded_cube",
    "Trajectory",
    "paper_trajectory",
    "fit_durations",
    "statistics_table",
    "normalized_statistics_table",
    "compare_tables",
    "minmax_scaler",
    "mapminmax",
    "printed_table_flags",
    "STROKES",
    "STROKE_SEGMENTS",
    "stroke_segments",
    "stroke_trajectory",
    "whole_counts",
    "chapters_stroke_counts",
]

_T = THETA_RANGE[1]
_LO, _HI = C_RANGE
#: Home pose: the centre of the box (Table 1's medians are 0, 0 and 530 mm).
HOME = (0.0, 0.0, (_LO + _HI) / 2)

#: Waypoints visited in order (θ [rad], ψ [rad], c [mm]): a c stroke, a θ stroke, a ψ
#: stroke, and two diagonals of the box, each returning home.
WAYPOINTS = np.array(
    [
        HOME,
        (0.0, 0.0, _HI), (0.0, 0.0, _LO), HOME,
        (_T, 0.0, HOME[2]), (-_T, 0.0, HOME[2]), HOME,
        (0.0, PSI_RANGE[1], HOME[2]), (0.0, PSI_RANGE[0], HOME[2]), HOME,
        (_T, PSI_RANGE[1], _HI), (-_T, PSI_RANGE[0], _LO), HOME,
        (_T, PSI_RANGE[0], _LO), (-_T, PSI_RANGE[1], _HI), HOME,
    ]
)

#: Samples per segment, alternating dwell at waypoint k and move k → k+1, ending with the
#: dwell at the last waypoint: 2·16 − 1 = 31 segments, 4818 samples. The output of
#: :func:`fit_durations` (rounded to whole samples), frozen here so the data set does not
#: depend on an optimizer's version; a test checks the fit still gives it.
DURATIONS = np.array(
    [279, 219, 188, 238, 400, 315, 279, 111, 74, 96, 74, 114, 279, 171, 116, 111,
     73, 108, 279, 98, 62, 75, 51, 82, 279, 80, 51, 75, 62, 100, 279]
)


#: The columns of :func:`tricept_nb.paper.data.make_dataset` that hold Table 1's rows, in order.
_DATASET_COLUMNS = ("theta_rad", "psi_rad", "c_mm", "q1_mm", "q2_mm", "q3_mm")


def minimum_jerk(tau):
    """Minimum-jerk blend ``s(τ) = 10τ³ − 15τ⁴ + 6τ⁵`` on [0, 1]: s(0)=0, s(1)=1, and zero
    velocity and acceleration at both ends.

    Evaluated as ``τ³ · (10 − 15τ + 6τ²)`` with ``τ³`` correctly rounded
    (:func:`correctly_rounded_cube`) and every other step an IEEE operation: the same bits on
    every machine. (``tau**3`` in numpy calls ``pow``, which some CPUs route to a vector library
    that is not correctly rounded.)
    """
    tau = check_numbers(tau, "tau")
    if tau.size and (tau.min() < 0 or tau.max() > 1):
        raise ValueError(f"tau must lie in [0, 1], got values in [{tau.min()}, {tau.max()}]")
    return correctly_rounded_cube(tau) * (10 - 15 * tau + 6 * (tau * tau))


#: The largest |x| whose cube is a finite float64.
_CUBE_MAX = 5.6e102


def correctly_rounded_cube(x) -> np.ndarray:
    """``x³``, each element the float64 nearest the exact cube, on every machine.

    The cube of a float64 is exact in integers: ``m³ · 2^(3e)`` for ``x = m · 2^e``. Python's
    conversion of the exact fraction to float rounds once, to nearest.

    Parameters
    ----------
    x : array-like of float

    Returns
    -------
    ndarray of float64, the shape of ``x``

    Raises
    ------
    ValueError
        For a value that is not a finite real number, or whose cube overflows.
    """
    from fractions import Fraction

    x = check_numbers(x, "x")
    too_large = np.abs(x) > _CUBE_MAX
    if too_large.any():
        raise ValueError(f"x = {x[too_large].flat[0]!r}: its cube overflows float64 (|x| must be at most {_CUBE_MAX:.4g})")
    values, inverse = np.unique(x, return_inverse=True)
    cubes = np.array([float(Fraction(v) ** 3) for v in values.tolist()], dtype=float)
    return cubes[inverse].reshape(x.shape)


def _segments(waypoints: np.ndarray, durations, fine: int | None = None):
    # Yield the samples of each segment; `fine` samples a segment on a fixed grid for the
    # continuous relaxation used by the fit.
    n_way = len(waypoints)
    for k in range(2 * n_way - 1):
        n = durations[k]
        way = waypoints[k // 2]
        if k % 2 == 0:
            yield np.repeat(way[np.newaxis], fine or int(n), axis=0)
        else:
            nxt = waypoints[k // 2 + 1]
            m = fine or int(n)
            tau = np.arange(1, m + 1) / m
            yield way + minimum_jerk(tau)[:, np.newaxis] * (nxt - way)


@dataclass(frozen=True)
class Trajectory:
    """Poses along the trajectory and where each segment starts.

    Attributes
    ----------
    poses : ndarray, shape (n_samples, 3)
        θ [rad], ψ [rad], c [mm].
    segment_starts : ndarray of int
        Index of the first sample of each dwell / move segment.
    """

    poses: np.ndarray
    segment_starts: np.ndarray


def paper_trajectory(n_samples: int = N_SAMPLES) -> Trajectory:
    """The reconstructed trajectory, ``n_samples`` poses (4818 as in the paper).

    For another ``n_samples`` the fitted durations are scaled and rounded (largest
    remainder), so the shape of the path and its statistics stay the same.

    Raises
    ------
    ValueError
        If ``n_samples`` is not an integer ≥ 2·len(WAYPOINTS) − 1 (one sample a segment).
    """
    n_samples = _check_n_samples(n_samples)
    counts = _scaled_counts(DURATIONS, n_samples)
    pieces = list(_segments(WAYPOINTS, counts))
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    return Trajectory(poses=np.vstack(pieces), segment_starts=starts)


def _check_n_samples(n_samples) -> int:
    # At least one sample per segment (2·16 − 1 = 31), at most MAX_SAMPLES.
    return check_count(n_samples, "n_samples", minimum=2 * len(WAYPOINTS) - 1)


def _scaled_counts(durations: np.ndarray, total: int) -> np.ndarray:
    # Each segment keeps at least one sample, so ``total`` must cover them all (else no
    # rounding can reach it and the loop below would never end).
    if total < len(durations):
        raise ValueError(f"n_samples={total} must be >= {len(durations)} (one per segment)")
    raw = np.asarray(durations, dtype=float) * total / np.sum(durations)
    counts = np.maximum(np.floor(raw).astype(int), 1)
    short = total - counts.sum()
    order = np.argsort(-(raw - np.floor(raw)), kind="stable")
    k = 0
    while short != 0:
        i = order[k % len(order)]
        if short > 0:
            counts[i] += 1
            short -= 1
        elif counts[i] > 1:
            counts[i] -= 1
            short += 1
        k += 1
    return counts


def _input_targets() -> np.ndarray:
    # Means from Table 1; variances of θ, ψ from Table 2 (Table 1 prints them as 0) scaled
    # back by the range; variance of c from Table 1.
    span = THETA_RANGE[1] - THETA_RANGE[0]
    return np.array(
        [
            TABLE1["theta"]["mean"], TABLE2["theta"]["variance"] * span**2,
            TABLE1["psi"]["mean"], TABLE2["psi"]["variance"] * span**2,
            TABLE1["c"]["mean"], TABLE1["c"]["variance"],
        ]
    )


def _input_stats(poses: np.ndarray, weights=None) -> np.ndarray:
    mean = np.average(poses, axis=0, weights=weights)
    var = np.average((poses - mean) ** 2, axis=0, weights=weights)
    return np.array([mean[0], var[0], mean[1], var[1], mean[2], var[2]])


def fit_durations(n_samples: int = N_SAMPLES, regularization: float = 0.05, rounds: int = 4) -> np.ndarray:
    """Fit the samples per segment to Table 1's input means and variances.

    A continuous relaxation: each segment is sampled on a fixed fine grid and weighted by its
    duration; ``scipy.optimize.least_squares`` matches the six statistics (scaled by their
    printed size) with a small pull of the log-durations towards equal durations, which makes
    the solution unique. The relaxation differs from the sampled path by the rounding of the
    counts; ``rounds`` fixed-point passes move the targets by that difference. Deterministic.

    Returns
    -------
    durations : ndarray, shape (31,)
        Real-valued samples per segment, summing to ``n_samples``.
    """
    n_samples = _check_n_samples(n_samples)
    regularization = check_real(regularization, "regularization", minimum=0.0)
    rounds = check_count(rounds, "rounds", maximum=100)
    from scipy.optimize import least_squares

    target = _input_targets()
    scale = np.array([0.01, target[1], 0.01, target[3], 1.0, target[5]])
    n_seg = 2 * len(WAYPOINTS) - 1
    fine = list(_segments(WAYPOINTS, np.ones(n_seg), fine=64))
    stacked = np.vstack(fine)

    def relaxed(logd):
        d = np.exp(logd)
        weights = np.concatenate([np.full(len(p), w / len(p)) for p, w in zip(fine, d, strict=True)])
        return _input_stats(stacked, weights)

    aim, logd = target.copy(), np.zeros(n_seg)
    for _ in range(rounds):
        sol = least_squares(
            lambda x, aim=aim: np.concatenate([(relaxed(x) - aim) / scale, regularization * (x - x.mean())]),
            logd, xtol=1e-14, ftol=1e-14, gtol=1e-14,
        )
        logd = sol.x
        d = np.exp(logd) * n_samples / np.exp(logd).sum()
        counts = _scaled_counts(d, n_samples)
        sampled = _input_stats(np.vstack(list(_segments(WAYPOINTS, counts))))
        aim = aim - (sampled - target)
    return d


def statistics_table(data: np.ndarray, names=TABLE_ROWS) -> pd.DataFrame:
    """Min, max, mean, median and variance of each column, as in Table 1.

    The variance is the sample variance (``ddof=1``), as MATLAB's ``var``.

    Parameters
    ----------
    data : array-like, shape (n_samples, n_columns)
        At least two rows (a variance needs two).
    names : sequence of str, length n_columns
    """
    data, names = _check_table_data(data, names)
    return pd.DataFrame(
        {
            "min": data.min(axis=0),
            "max": data.max(axis=0),
            "mean": data.mean(axis=0),
            "median": np.median(data, axis=0),
            "variance": data.var(axis=0, ddof=1),
        },
        index=list(names),
    )[list(TABLE_COLUMNS)]


def _check_table_data(data, names) -> tuple[np.ndarray, list[str]]:
    if isinstance(names, str) or not all(isinstance(n, str) for n in names):
        raise ParameterTypeError(f"names={names!r} must be a sequence of str")
    names = list(names)
    # A DataFrame is read by column name: ``names``, or the data set's columns for Table 1's rows.
    aliases = [_DATASET_COLUMNS] if tuple(names) == tuple(TABLE_ROWS) else []
    data = check_array(data, "data", min_rows=2, columns=names, aliases=aliases)
    if len(names) != data.shape[1]:
        raise ValueError(f"names has {len(names)} entries but data has {data.shape[1]} columns")
    return data, names


def minmax_scaler(data: np.ndarray, feature_range=(0.0, 1.0)):
    """A fitted scikit-learn ``MinMaxScaler`` for ``data`` (the paper's [0, 1] mapping)."""
    from sklearn.preprocessing import MinMaxScaler

    lo, hi = check_real_sequence(feature_range, "feature_range", length=2)
    if not lo < hi:
        raise ValueError(f"feature_range={feature_range!r} must be (low, high) with low < high")
    return MinMaxScaler(feature_range=(lo, hi)).fit(check_array(data, "data"))


def mapminmax(data: np.ndarray):
    """MATLAB's ``mapminmax`` (to [−1, 1], per column) as a fitted ``MinMaxScaler``."""
    return minmax_scaler(data, (-1.0, 1.0))


def normalized_statistics_table(data: np.ndarray, names=TABLE_ROWS) -> pd.DataFrame:
    """Table 2: the statistics after mapping each column to [0, 1] with ``MinMaxScaler``."""
    data, names = _check_table_data(data, names)
    return statistics_table(minmax_scaler(data).transform(data), names)


def compare_tables(ours: pd.DataFrame, printed: dict) -> pd.DataFrame:
    """Printed vs regenerated, cell by cell: columns (statistic, printed / ours / difference).

    A printed cell that is not a number (e.g. ``"26.86.7"``) gives a NaN difference.

    Parameters
    ----------
    ours : DataFrame
        As :func:`statistics_table` returns: one row per variable, the columns of the tables.
    printed : dict
        ``printed[row][column]`` for every row of ``ours``, as :data:`tricept_nb.paper.printed.TABLE1`.
    """
    ours = check_dataframe(ours, "ours", TABLE_COLUMNS)
    if not isinstance(printed, dict):
        raise ParameterTypeError(f"printed={printed!r} must be a dict of rows, as paper.TABLE1")
    missing = [(row, col) for row in ours.index for col in TABLE_COLUMNS
               if not isinstance(printed.get(row), dict) or col not in printed[row]]
    if missing:
        raise ValueError(f"printed lacks the cells {missing[:3]} (row, statistic) of ours")
    frames = {}
    for col in TABLE_COLUMNS:
        pr = pd.Series({row: printed[row][col] for row in ours.index})
        num = pd.to_numeric(pr, errors="coerce")
        frames[col] = pd.DataFrame(
            {"printed": pr, "ours": ours[col], "difference": ours[col] - num}
        )
    return pd.concat(frames, axis=1)



def printed_table_flags(tolerance: float = 2e-3) -> pd.DataFrame:
    """Every entry of the printed Tables 1 and 2 that cannot be right, with the reason.

    Two kinds of check: cells that are not numbers or contradict their own row (typos), and
    Table 2 cells that contradict Table 1 — a [0, 1] normalization maps mean and median to
    ``(x − min)/(max − min)`` and the variance to ``var/(max − min)²``, so Table 2 follows
    from Table 1. A Table 2 cell is flagged when it is more than ``tolerance`` from what
    Table 1 implies (beyond the rounding of both).

    Returns
    -------
    DataFrame
        Columns ``table, row, statistic, printed, implied, reason``.
    """
    tolerance = check_real(tolerance, "tolerance", minimum=0.0, exclusive_minimum=True)
    flags = [
        ("1", "q2", "max", "6649422", 664.9422,
         "not a leg length: the decimal point is lost; q3's max and the mirror symmetry ψ → −ψ give 664.9422"),
        ("1", "q3", "variance", "26.86.7", 2686.7,
         "two decimal points; read as 2686.7 mm², like q1 and q2 (2.6868, 2.6869 in thousands)"),
    ]
    for row in ("q1", "q2"):
        flags.append(("1", row, "variance", str(TABLE1[row]["variance"]), TABLE1[row]["variance"] * 1e3,
                      "a leg spanning 194.6 mm cannot have variance 2.69 mm²; the digits read as 2686.8 mm²"
                      " (thousands), as the regenerated data confirm"))
    span = THETA_RANGE[1] - THETA_RANGE[0]
    for row in ("theta", "psi"):
        flags.append(("1", row, "variance", "0", TABLE2[row]["variance"] * span**2,
                      "an angle sweeping ±0.5027 rad has no zero variance; Table 2's value implies this"))
    readable = {row: dict(TABLE1[row]) for row in TABLE_ROWS}
    readable["q2"]["max"] = 664.9422
    for _, row, stat, _, value, _ in flags:
        if stat == "variance":
            readable[row]["variance"] = value
    for row in TABLE_ROWS:
        lo, hi = readable[row]["min"], readable[row]["max"]
        implied = {
            "mean": (readable[row]["mean"] - lo) / (hi - lo),
            "median": (readable[row]["median"] - lo) / (hi - lo),
            "variance": readable[row]["variance"] / (hi - lo) ** 2,
        }
        for stat, value in implied.items():
            if abs(TABLE2[row][stat] - value) > tolerance:
                flags.append(("2", row, stat, str(TABLE2[row][stat]), round(value, 4),
                              f"contradicts Table 1: normalizing its {stat} gives {value:.4f}"))
    return pd.DataFrame(flags, columns=["table", "row", "statistic", "printed", "implied", "reason"])


#: The strokes of the reconstruction family: each runs home → end → opposite end → home
#: through the centre of the box, along an axis (c, θ, ψ), a diagonal of a face (θψ, θc, ψc)
#: or a diagonal of the box. The value is the first end's offset from home, in units of the
#: box's half ranges (θ, ψ, c).
STROKES = {
    "c": (0, 0, 1), "theta": (1, 0, 0), "psi": (0, 1, 0),
    "theta+psi": (1, 1, 0), "theta-psi": (1, -1, 0),
    "theta+c": (1, 0, 1), "theta-c": (1, 0, -1), "psi+c": (0, 1, 1), "psi-c": (0, 1, -1),
    "box +++": (1, 1, 1), "box +-+": (1, -1, 1), "box ++-": (1, 1, -1), "box +--": (1, -1, -1),
}

#: The five free counts of each stroke, in order: the move out, the dwell at the first end, the
#: move across, the dwell at the opposite end, the move home. With one dwell at home first, a
#: member of the family is ``1 + 5·len(STROKES)`` non-negative sample counts.
STROKE_SEGMENTS = ("out", "dwell +", "across", "dwell −", "home")


def _stroke_ends(name: str) -> tuple[np.ndarray, np.ndarray]:
    half = np.array([_T, PSI_RANGE[1], (_HI - _LO) / 2])
    end = np.array(HOME) + np.array(STROKES[name], dtype=float) * half
    return end, 2 * np.array(HOME) - end


def stroke_segments(counts, fine: int | None = None) -> list[np.ndarray]:
    """The poses of each segment of the stroke family, for ``1 + 5·len(STROKES)`` counts.

    Segment 0 is the dwell at home; then, per stroke of :data:`STROKES`, the segments of
    :data:`STROKE_SEGMENTS`. A move of ``n`` samples is the minimum-jerk profile at
    ``τ = 1/n, …, 1``; a dwell repeats its pose. ``fine``: sample every move on that many
    points and every dwell on one, whatever the counts (the continuous relaxation of a fit);
    ``counts`` are then only checked.

    Raises
    ------
    ValueError
        If ``counts`` has the wrong length or a count is negative (or, without ``fine``, not whole).
    """
    n_seg = 1 + len(STROKE_SEGMENTS) * len(STROKES)
    counts = check_numbers(counts, "counts")
    if counts.shape != (n_seg,):
        raise ValueError(f"counts must have {n_seg} entries (home dwell, then 5 per stroke), got shape {counts.shape}")
    if counts.min() < 0:
        raise ValueError(f"counts must be >= 0, got {counts.min()!r}")
    if fine is None and not np.array_equal(counts, np.round(counts)):
        raise ValueError("counts must be whole numbers of samples")
    home = np.array(HOME)
    out = [np.repeat(home[np.newaxis], 1 if fine else int(counts[0]), axis=0)]
    for k, name in enumerate(STROKES):
        end, opposite = _stroke_ends(name)
        path = ((home, end), end, (end, opposite), opposite, (opposite, home))
        for j, piece in enumerate(path):
            n = fine or int(counts[1 + 5 * k + j])
            if isinstance(piece, tuple):
                if fine and j in (0, 2, 4):
                    n = fine * (2 if j == 2 else 1)
                if n == 0:
                    out.append(np.empty((0, 3)))
                    continue
                tau = np.arange(1, n + 1) / n
                out.append(piece[0] + minimum_jerk(tau)[:, np.newaxis] * (piece[1] - piece[0]))
            else:
                out.append(np.repeat(piece[np.newaxis], 1 if fine else n, axis=0))
    return out


def stroke_trajectory(counts) -> Trajectory:
    """A member of the stroke family: whole sample counts (see :func:`stroke_segments`)."""
    pieces = stroke_segments(counts)
    sizes = np.array([len(p) for p in pieces])
    return Trajectory(poses=np.vstack(pieces), segment_starts=np.concatenate([[0], np.cumsum(sizes)[:-1]]))


def whole_counts(counts, total: int = N_SAMPLES) -> np.ndarray:
    """Non-negative real counts scaled to sum to ``total`` and rounded by largest remainder
    (a zero stays zero)."""
    counts = check_numbers(counts, "counts")
    total = check_count(total, "total")
    if counts.ndim != 1 or counts.min() < 0 or not counts.sum() > 0:
        raise ValueError("counts must be a 1-D array of values >= 0 with a positive sum")
    raw = counts * total / counts.sum()
    whole = np.floor(raw).astype(int)
    order = np.argsort(-(raw - whole), kind="stable")
    whole[order[: total - whole.sum()]] += 1
    return whole


def chapters_stroke_counts() -> np.ndarray:
    """The chapters' trajectory (:func:`paper_trajectory`) as a member of the stroke family.

    Its five strokes (c, θ, ψ and two box diagonals) are strokes of :data:`STROKES`, its six
    home dwells add up to the family's one (the order of the samples changes, none of their
    statistics). The second diagonal runs from (θ, ψ, c) = (+, −, −) to (−, +, +): the family's
    ``"box +--"`` stroke with the three counts of its moves as they are.
    """
    d = DURATIONS
    counts = np.zeros(1 + 5 * len(STROKES), dtype=int)
    counts[0] = d[0::6].sum()  # the six home dwells (segments 0, 6, 12, …, 30)
    names = list(STROKES)
    for j, name in enumerate(("c", "theta", "psi", "box +++", "box +--")):
        k = 1 + 5 * names.index(name)
        # move out, dwell, move across, dwell, move home: segments 6j+1 … 6j+5
        counts[k: k + 5] = d[6 * j + 1: 6 * j + 6]
    return counts
