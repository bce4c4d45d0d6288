import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from hypothesis import settings  # noqa: E402

# Deterministic property tests: the same examples on every run, no example database.
settings.register_profile("deterministic", derandomize=True, database=None)
settings.load_profile("deterministic")

from tricept_nb import TriceptGeometry  # noqa: E402
from tricept_nb.paper.printed import C_RANGE, THETA_RANGE  # noqa: E402


@pytest.fixture(params=["paper_fit", "extremes_fit", "machine_size"])
def geometry(request):
    return TriceptGeometry.preset(request.param)


@pytest.fixture
def random_poses():
    rng = np.random.default_rng(20170904)
    n = 500
    return np.column_stack(
        [
            rng.uniform(*THETA_RANGE, n),
            rng.uniform(*THETA_RANGE, n),
            rng.uniform(*C_RANGE, n),
        ]
    )
