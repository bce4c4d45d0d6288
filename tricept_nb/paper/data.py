"""The data set of the paper: poses along the trajectory, their leg lengths, and the split.

The paper stores "two 3-column matrixes, each containing 4818 samples" (inputs θ, ψ, c;
targets q1, q2, q3) and trains with MATLAB's default random division (``dividerand``,
70/15/15). :func:`make_dataset` builds the same, with the split drawn from a seeded generator.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
import pandas as pd

from ..robot.geometry import TriceptGeometry, check_geometry, check_passive_leg
from ..robot.kinematics import check_poses, inverse_kinematics
from ..validation import (
    ParameterTypeError,
    check_choice,
    check_count,
    check_dataframe,
    check_path,
    check_random_state,
    check_real_sequence,
)
from .printed import N_SAMPLES
from .trajectory import paper_trajectory

__all__ = [
    "PAPER_FIT_SHA256",
    "INPUT_COLUMNS",
    "TARGET_COLUMNS",
    "dividerand",
    "make_dataset",
    "write_dataset",
    "digest_sentence",
    "read_dataset",
    "split_arrays",
]

#: SHA-256 of ``write_dataset(make_dataset(TriceptGeometry.paper_fit()), path)``: the data set
#: of the chapters, the same bits on every machine (``tests/test_reproducible_data.py``).
PAPER_FIT_SHA256 = "5f0821a8a685dd3b5127953bb9f10320c55f66b66c505405694c82eae2edd31d"

INPUT_COLUMNS = ("theta_rad", "psi_rad", "c_mm")
TARGET_COLUMNS = ("q1_mm", "q2_mm", "q3_mm")
SPLITS = ("train", "val", "test")
_COLUMNS = (*INPUT_COLUMNS, *TARGET_COLUMNS, "split")


def dividerand(n: int, random_state=None, ratios=(0.70, 0.15, 0.15)) -> np.ndarray:
    """MATLAB's ``dividerand``: label each of ``n`` samples 'train', 'val' or 'test'.

    As MATLAB does, the validation and test counts are ``round(ratio·n)`` and the training
    set takes the rest; a random permutation assigns them.

    Parameters
    ----------
    n : int
    random_state : int, numpy Generator or None
    ratios : (float, float, float)
        Fractions for train, validation, test; must be ≥ 0 and sum to 1.

    Returns
    -------
    labels : ndarray of str, shape (n,)
    """
    n = check_count(n, "n")
    random_state = check_random_state(random_state)
    ratios = np.array(check_real_sequence(ratios, "ratios", length=3, minimum=0.0))
    if not np.isclose(ratios.sum(), 1.0):
        raise ValueError(f"ratios={tuple(ratios)} must be three fractions >= 0 that sum to 1")
    rng = np.random.default_rng(random_state)
    n_val, n_test = int(round(ratios[1] * n)), int(round(ratios[2] * n))
    labels = np.empty(n, dtype=object)
    order = rng.permutation(n)
    labels[order[: n - n_val - n_test]] = "train"
    labels[order[n - n_val - n_test: n - n_test]] = "val"
    labels[order[n - n_test:]] = "test"
    return labels.astype(str)


def make_dataset(geometry: TriceptGeometry, n_samples: int = N_SAMPLES, seed: int = 0,
                 *, passive_leg: str = "fixed", poses=None) -> pd.DataFrame:
    """Poses along the reconstructed trajectory, their leg lengths, and a dividerand split.

    ``poses`` (n, 3), if given, replaces the trajectory (``n_samples`` is then ignored).

    Returns
    -------
    DataFrame
        Columns ``theta_rad, psi_rad, c_mm, q1_mm, q2_mm, q3_mm, split``; one row a sample, in
        trajectory order.
    """
    geometry = check_geometry(geometry)
    check_passive_leg(passive_leg)
    seed = check_random_state(seed, "seed")
    poses = paper_trajectory(n_samples).poses if poses is None else check_poses(poses)
    # Correctly rounded trigonometry and a fixed order of IEEE operations: the data set is
    # the same bits on every machine (its SHA-256 is pinned in the tests).
    q = inverse_kinematics(poses, geometry, passive_leg=passive_leg, reproducible=True)
    df = pd.DataFrame(np.hstack([poses, q]), columns=[*INPUT_COLUMNS, *TARGET_COLUMNS])
    df["split"] = dividerand(len(df), seed)
    return df


def write_dataset(df: pd.DataFrame, path: str | Path) -> str:
    """Write the data set as CSV (header with units, full precision); return its SHA-256."""
    df = check_dataframe(df, "df", _COLUMNS)[list(_COLUMNS)]
    path = check_path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    df.to_csv(path, index=False, float_format="%.17g", lineterminator="\n")
    return hashlib.sha256(path.read_bytes()).hexdigest()


def digest_sentence(digest: str) -> str:
    """What a data set's SHA-256 says: whether it is the pinned data set of the chapters
    (:data:`PAPER_FIT_SHA256`), and why its bits are the same on every machine."""
    if not isinstance(digest, str) or len(digest) != 64:
        raise ValueError(f"digest={digest!r:.80} must be a SHA-256 as 64 hex digits")
    why = ("the trajectory and the kinematics round every step either correctly (τ³, cos and sin from exact "
           "or 200-bit arithmetic) or as one IEEE operation in a fixed order, so no CPU feature, vector "
           "library or C library changes a bit")
    if digest == PAPER_FIT_SHA256:
        return (f"SHA-256 `{digest}`: the pinned data set of the chapters (`data.PAPER_FIT_SHA256`, checked by "
                f"the tests also under other CPUs' numerics), the same bits on every machine: {why}.")
    return (f"SHA-256 `{digest}`: not the pinned data set (other parameters than the chapters'), but computed "
            f"the same way, the same bits on every machine: {why}.")


def read_dataset(path: str | Path) -> pd.DataFrame:
    """Read a CSV written by :func:`write_dataset`, checking its columns."""
    path = check_path(path)
    if not path.is_file():
        raise ValueError(f"path={str(path)!r} is not a file")
    try:
        df = pd.read_csv(path)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise ValueError(f"path={str(path)!r} is not a data set CSV: {exc}") from None
    expected = list(_COLUMNS)
    if list(df.columns) != expected:
        raise ValueError(f"path={str(path)!r} has columns {list(df.columns)}, expected {expected}")
    return df


def split_arrays(df: pd.DataFrame, split: str | tuple[str, ...]) -> tuple[np.ndarray, np.ndarray]:
    """Inputs (n, 3) and targets (n, 3) of the rows whose split is in ``split``."""
    df = check_dataframe(df, "df", _COLUMNS)
    names = (split,) if isinstance(split, str) else split
    if not isinstance(names, (tuple, list)) or not names:
        raise ParameterTypeError(f"split={split!r} must be one of {SPLITS} or a tuple of them")
    for name in names:
        check_choice(name, "split", SPLITS)
    rows = df["split"].isin(names).to_numpy()
    return df.loc[rows, list(INPUT_COLUMNS)].to_numpy(), df.loc[rows, list(TARGET_COLUMNS)].to_numpy()
