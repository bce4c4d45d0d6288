"""What the paper printed and what it left out: its numbers as data (:mod:`~tricept_nb.paper.printed`),
the verdict vocabulary, the reconstructed trajectory and geometry, the 4818-sample data set,
poses of its workspace box. Imports the robot and the bottom layer.
"""

from .._lazy import attach

__all__, __getattr__, __dir__ = attach(__name__, {
    "data": [
        "INPUT_COLUMNS", "PAPER_FIT_SHA256", "TARGET_COLUMNS", "digest_sentence", "dividerand", "make_dataset",
        "read_dataset", "split_arrays", "write_dataset"
    ],
    "printed": [
        "CITATION", "C_RANGE", "DOI", "ERROR_FRACTIONS", "GOAL_ERROR", "MLP", "N_SAMPLES", "PSI_RANGE", "RBF",
        "TABLE1", "TABLE2", "TABLE_COLUMNS", "TABLE_ROWS", "THETA_RANGE", "WORKSPACE"
    ],
    "reconstruction": [
        "EXTREME_NAMES", "GeometryFit", "START_GRID", "TABLE1_CELLS", "candidates_table", "fit_geometry",
        "leg_length_extremes", "leg_lengths", "median_bound", "median_bound_finding", "printed_extremes",
        "printed_medians", "singularity_report", "table1_residuals"
    ],
    "trajectory": [
        "DURATIONS", "HOME", "STROKES", "STROKE_SEGMENTS", "Trajectory", "WAYPOINTS", "chapters_stroke_counts",
        "compare_tables", "correctly_rounded_cube", "fit_durations", "mapminmax", "minimum_jerk", "minmax_scaler",
        "normalized_statistics_table", "paper_trajectory", "printed_table_flags", "statistics_table",
        "stroke_segments", "stroke_trajectory", "whole_counts"
    ],
    "verdicts": [
        "BAND", "DIFFERS", "KINDS", "MATCHED", "MAX_BAND_RATIO", "NOT_TESTABLE", "REPRODUCED", "RULE", "USED",
        "VERDICTS", "WRONG", "band_side", "band_verdict", "check_verdict", "claim_verdict", "judge", "side_phrase"
    ],
    "workspace": [
        "random_workspace_poses"
    ],
})
