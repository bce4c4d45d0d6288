"""Poses drawn from the paper's workspace box (Section 4: θ, ψ within ±0.5 rad, c 500–560 mm)."""

from __future__ import annotations

import numpy as np

from ..validation import check_count, check_random_state
from .printed import WORKSPACE

__all__ = ["random_workspace_poses"]


def random_workspace_poses(n: int, seed: int = 0) -> np.ndarray:
    """``n`` poses drawn uniformly from the paper's workspace box."""
    n = check_count(n, "n")
    rng = np.random.default_rng(check_random_state(seed, "seed"))
    return np.column_stack([rng.uniform(*WORKSPACE[k], n) for k in ("theta", "psi", "c")])
