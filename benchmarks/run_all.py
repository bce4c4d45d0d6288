"""Fit-time benchmarks of chapters 3 and 4: `make bench`. Prints times and ratios against
baselines timed in the same process."""

import json
import sys

from tricept_nb import TriceptGeometry
from tricept_nb.paper import data
from tricept_nb.studies import bench, experiments


def main() -> int:
    df = data.make_dataset(TriceptGeometry.paper_fit())
    out = {}
    for normalized in (True, False):
        split = experiments.make_split(df, normalized=normalized, seed=0)
        kind = "normalized" if normalized else "real"
        out[f"lm_vs_gram_{kind}"] = bench.lm_vs_gram(split.x_train, split.y_train)
        out[f"lm_vs_dense_{kind}"] = bench.lm_vs_dense(split.x_train, split.y_train)
        out[f"lm_vs_scipy_{kind}"] = bench.lm_vs_scipy(split.x_train, split.y_train)
        out[f"newrb_vs_plain_{kind}"] = bench.newrb_vs_plain(split.x_train, split.y_train,
                                                             spread=2.0 if normalized else 200.0)
    for name, res in out.items():
        print(name, json.dumps({k: (float(f"{v:.4g}") if isinstance(v, float) else v) for k, v in res.items()}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
