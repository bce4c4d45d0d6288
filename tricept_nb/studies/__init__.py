"""The experiments and studies of the chapters, each returning tables: the networks per seed, speed,
geometry sensitivity, baselines, forward kinematics, conditioning, learning curves, rounding.
Imports every layer below, never :mod:`tricept_nb.display` or :mod:`tricept_nb.report`.
"""

from .._lazy import attach

__all__, __getattr__, __dir__ = attach(__name__, {
    "baselines": [
        "PAPER_NETWORKS", "RBFInterpolatorRegressor", "baseline_models", "box_verdict", "compare_baselines",
        "trajectory_findings"
    ],
    "bench": [
        "LM_GRAM_TARGET", "lm_vs_dense", "lm_vs_gram", "lm_vs_scipy", "newrb_vs_plain"
    ],
    "compiled": [
        "compiled_beside_python", "compiled_closed_form", "compiled_mlp", "compiled_rbf", "compiled_speed_report",
        "compiled_speed_table", "compiled_verdict"
    ],
    "conditioning": [
        "CHARACTERISTIC_LENGTH", "ILL_CONDITIONED", "WELL_CONDITIONED", "condition_numbers", "condition_slices",
        "conditioning_finding", "conditioning_study", "conditioning_summary", "conditioning_verdict", "error_bins",
        "error_correlations", "homogeneous_jacobian", "surrogate_pose_errors"
    ],
    "experiments": [
        "RBF_VARIANTS", "RunResult", "SECTION_4_4_CLAIMS", "Split", "comparison_table", "error_fractions",
        "fraction_holds", "fractions_table", "input_repeats", "make_split", "performance_curves", "rbf_curves",
        "rbf_plateau", "rbf_range_table", "rbf_range_verdicts", "rbf_variant_runs", "run_mlp", "run_rbf", "run_seeds",
        "scaling_table", "seed_summary"
    ],
    "findings": [
        "ROUNDING_FACTOR", "dense_agreement_finding", "error_distribution_verdict", "mlp_seed_verdict"
    ],
    "forward": [
        "MACHINING_ACCURACY_MM", "Surrogate", "fk_findings", "fk_study", "newton_summary", "pose_errors",
        "singularity_bins", "surrogate_table", "train_surrogates"
    ],
    "joint": [
        "N_COUNTS", "SIZES", "best_members", "fit_cells", "fit_member", "joint_finding", "joint_study",
        "member_residuals", "member_set", "member_statistics", "residuals_table", "set_spread", "unreached_cells"
    ],
    "learning": [
        "RBF_MARGIN", "RBF_TREND", "THRESHOLDS_MM", "box_training_set", "evaluation_poses", "learning_curves",
        "learning_speed_verdict", "learning_verdict", "mlp_point", "rbf_curve", "reach_phrase", "reference_rows",
        "smallest_reaching"
    ],
    "members": [
        "CHAPTERS_MEMBER", "MEDIAN_TARGET_MM", "MEMBERS_CSV", "PLATEAU_CLAIM", "QUANTITIES", "ROWS", "RUNS_CSV",
        "SCALINGS", "SEEDS", "STARTS", "TOLERANCE", "check_members", "check_runs", "fit_members", "judged_members",
        "member_cells", "member_dataset", "member_geometry", "member_runs", "member_verdicts", "quantity_values",
        "rbf_on_all_rows", "read_members", "read_runs", "reconstruction_set", "run_member", "set_finding",
        "share_frequencies", "share_verdicts", "unreachable_cells", "verdict_frequencies", "verdict_sentences",
        "write_members"
    ],
    "rounding": [
        "N_DRAWS", "N_JOBS", "PAPER_AT", "QUANTILES", "distribution_sentence", "distribution_table",
        "distribution_verdicts", "draws_phrase", "paper_side", "plateau_distribution", "plateau_flags",
        "plateau_holds", "plateau_sentence", "repeat_pick_sentence", "repeat_pick_summary", "rounding_draw",
        "rounding_study", "row_order", "seed_spread", "side_verdict"
    ],
    "search": [
        "CONFIG", "SEED_MODES", "best_configurations", "frontier", "ratio_table", "recompute_configuration",
        "search_finding", "search_grid", "within_factor"
    ],
    "sensitivity": [
        "angle_dependence", "geometry_findings", "geometry_sweep", "geometry_task", "interpolated_geometries"
    ],
    "speed": [
        "closed_form_batch", "closed_form_single", "speed_report", "speed_table", "speed_verdict", "trained_pair"
    ],
    "sweeps": [
        "BACKENDS", "check_n_jobs", "run_sweep", "seed_runs"
    ],
})
