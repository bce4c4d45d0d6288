"""Serial against parallel sweeps: chapter 7's geometry sweep through tricept_nb.studies.sweeps, run
serially, on two loky processes and on a two-worker Dask LocalCluster, in one process.

``python benchmarks/sweeps.py [n_points] [n_seeds]`` prints a markdown table of wall times (with
the workers' start-up) and checks that every run gives the serial frame value for value.
"""

import sys
import time

import pandas as pd
from distributed import Client, LocalCluster

from tricept_nb.studies.sensitivity import geometry_sweep


def main(n_points: int = 7, n_seeds: int = 3) -> int:
    args = (n_points, tuple(range(n_seeds)), 5000)
    rows, reference = [], None
    for label, n_jobs, backend in (("serial", 1, None), ("joblib loky, 2 processes", 2, "loky"),
                                   ("Dask LocalCluster, 2 workers", -1, "dask")):
        start = time.perf_counter()
        if backend == "dask":
            with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster, Client(cluster):
                table = geometry_sweep(*args, n_jobs=n_jobs, backend=backend)
        else:
            table = geometry_sweep(*args, n_jobs=n_jobs, backend=backend)
        seconds = time.perf_counter() - start
        reference = table if reference is None else reference
        pd.testing.assert_frame_equal(table, reference, check_exact=True)
        rows.append((label, seconds))
    tasks = n_points * 2 * 2 * n_seeds
    print(f"geometry sweep: {n_points} geometries x 2 networks x 2 kinds of data x {n_seeds} seeds = {tasks} trainings")
    print("| run | wall time [s] | vs serial | identical to serial |\n| --- | --- | --- | --- |")
    for label, seconds in rows:
        print(f"| {label} | {seconds:.1f} | {seconds / rows[0][1]:.2f} | yes |")
    return 0


if __name__ == "__main__":
    sys.exit(main(*(int(a) for a in sys.argv[1:])))
