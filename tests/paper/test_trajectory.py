import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from tricept_nb import TriceptGeometry
from tricept_nb.paper import data
from tricept_nb.paper import trajectory as tr
from tricept_nb.paper.printed import C_RANGE, N_SAMPLES, TABLE1, THETA_RANGE


def test_trajectory_count_ranges_and_determinism():
    t = tr.paper_trajectory()
    assert t.poses.shape == (N_SAMPLES, 3)
    assert t.poses[:, 0].min() == THETA_RANGE[0] and t.poses[:, 0].max() == THETA_RANGE[1]
    assert t.poses[:, 1].min() == THETA_RANGE[0] and t.poses[:, 1].max() == THETA_RANGE[1]
    assert t.poses[:, 2].min() == C_RANGE[0] and t.poses[:, 2].max() == C_RANGE[1]
    assert_array_equal(t.poses, tr.paper_trajectory().poses)
    assert len(t.segment_starts) == 2 * len(tr.WAYPOINTS) - 1


def test_trajectory_is_smooth():
    x = tr.paper_trajectory().poses
    step = np.abs(np.diff(x, axis=0))
    # No jumps: the largest step is a small fraction of the range.
    assert step[:, 0].max() < 0.05 and step[:, 2].max() < 10.0
    # Minimum-jerk blends start and end at rest.
    assert tr.minimum_jerk(0.0) == 0.0 and tr.minimum_jerk(1.0) == 1.0
    h = 1e-6
    assert abs(tr.minimum_jerk(h) / h) < 1e-9 and abs((1 - tr.minimum_jerk(1 - h)) / h) < 1e-9


def test_input_statistics_close_to_table1():
    stats = tr.statistics_table(tr.paper_trajectory().poses, ["theta", "psi", "c"])
    assert stats.loc["theta", "median"] == 0.0 and stats.loc["psi", "median"] == 0.0
    assert stats.loc["c", "median"] == 530.0
    assert abs(stats.loc["theta", "mean"] - TABLE1["theta"]["mean"]) < 5e-4
    assert abs(stats.loc["psi", "mean"] - TABLE1["psi"]["mean"]) < 5e-4
    assert abs(stats.loc["c", "mean"] - TABLE1["c"]["mean"]) < 0.1
    assert abs(stats.loc["c", "variance"] / TABLE1["c"]["variance"] - 1) < 0.002


def test_frozen_durations_are_the_fit():
    fitted = tr._scaled_counts(tr.fit_durations(), N_SAMPLES)
    assert_array_equal(fitted, tr.DURATIONS)


def test_other_sample_counts_and_bad_counts():
    t = tr.paper_trajectory(1000)
    assert t.poses.shape == (1000, 3)
    with pytest.raises(ValueError, match=r"n_samples=0 is outside the allowed range \[31, "):
        tr.paper_trajectory(0)
    with pytest.raises(ValueError, match="n_samples=2.5"):
        tr.paper_trajectory(2.5)


def test_statistics_and_normalization():
    x = np.array([[0.0, 10.0], [1.0, 20.0], [3.0, 40.0]])
    t = tr.statistics_table(x, ["u", "v"])
    assert t.loc["u"].tolist() == pytest.approx([0.0, 3.0, 4 / 3, 1.0, np.var([0, 1, 3], ddof=1)])
    n = tr.normalized_statistics_table(x, ["u", "v"])
    assert n["min"].tolist() == [0.0, 0.0] and n["max"].tolist() == [1.0, 1.0]
    assert n.loc["u", "mean"] == pytest.approx(4 / 9)
    assert_allclose(tr.mapminmax(x).transform(x)[:, 0], [-1.0, -1 / 3, 1.0])


def test_compare_tables_handles_unreadable_cells():
    ours = tr.statistics_table(np.ones((3, 6)) * np.arange(6))
    cmp = tr.compare_tables(ours, TABLE1)
    assert np.isnan(cmp.loc["q3", ("variance", "difference")])
    assert cmp.loc["c", ("min", "difference")] == 2.0 - 426.0


def test_printed_table_flags():
    flags = tr.printed_table_flags()
    keys = set(zip(flags["table"], flags["row"], flags["statistic"], strict=True))
    assert ("1", "q2", "max") in keys and ("1", "q3", "variance") in keys
    assert ("1", "theta", "variance") in keys
    assert ("2", "c", "mean") in keys and ("2", "q1", "variance") in keys
    assert ("2", "theta", "mean") not in keys  # consistent with Table 1
    row = flags[(flags["table"] == "2") & (flags["row"] == "c") & (flags["statistic"] == "mean")]
    assert row["implied"].iloc[0] == pytest.approx((525.1945 - 426) / 208, abs=1e-4)


def test_dataset_split_and_csv_roundtrip(tmp_path):
    g = TriceptGeometry.paper_fit()
    df = data.make_dataset(g, 500, seed=1)
    assert df["split"].value_counts().to_dict() == {"train": 350, "val": 75, "test": 75}
    path = tmp_path / "d.csv"
    digest = data.write_dataset(df, path)
    assert digest == data.write_dataset(data.make_dataset(g, 500, seed=1), tmp_path / "e.csv")
    back = data.read_dataset(path)
    pd.testing.assert_frame_equal(back, df)
    assert path.read_text().splitlines()[0] == "theta_rad,psi_rad,c_mm,q1_mm,q2_mm,q3_mm,split"
    x, y = data.split_arrays(back, "train")
    assert x.shape == (350, 3) and y.shape == (350, 3)
    with pytest.raises(ValueError, match="ratios"):
        data.dividerand(10, 0, (0.5, 0.5, 0.5))
    pd.DataFrame({"x": [1]}).to_csv(tmp_path / "bad.csv", index=False)
    with pytest.raises(ValueError, match="expected"):
        data.read_dataset(tmp_path / "bad.csv")


def test_chapters_trajectory_is_a_member_of_the_stroke_family():
    counts = tr.chapters_stroke_counts()
    assert counts.sum() == tr.N_SAMPLES and counts.min() >= 0
    a, b = tr.stroke_trajectory(counts).poses, tr.paper_trajectory().poses
    np.testing.assert_array_equal(a[np.lexsort(a.T)], b[np.lexsort(b.T)])


def test_stroke_family_checks_and_whole_counts():
    n = 1 + 5 * len(tr.STROKES)
    with pytest.raises(ValueError, match=f"{n} entries"):
        tr.stroke_segments(np.ones(3))
    with pytest.raises(ValueError, match=">= 0"):
        tr.stroke_segments(-np.ones(n))
    with pytest.raises(ValueError, match="whole"):
        tr.stroke_segments(np.full(n, 1.5))
    w = tr.whole_counts(np.r_[0.0, np.full(n - 1, 1.0)], 100)
    assert w.sum() == 100 and w[0] == 0
