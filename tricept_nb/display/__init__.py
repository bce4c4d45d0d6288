"""What the chapters show: the paper's figures redrawn, the figures beyond them, the animation,
the live widgets, tables that fit the book"s column. Imports the robot, the paper and the bottom
layer, never a study.
"""

from .._lazy import attach

__all__, __getattr__, __dir__ = attach(__name__, {
    "animation": [
        "MAX_FRAMES", "animation_html", "mechanism_animation", "motion_html", "offline_player", "passive_leg_finding",
        "save_animation", "save_html", "show_player"
    ],
    "figures": [
        "fig1_mechanism", "fig1_mechanism_models", "fig1_mechanism_panels", "fig2_mlp_diagram", "fig3_rbf_diagram",
        "fig4_input_distribution", "fig5_6_performance", "fig7_error_histograms", "fig_baselines",
        "fig_geometry_sweep", "fig_rbf_rounding", "fig_rbf_variants", "mechanism_points", "save_figure", "saved_png"
    ],
    "figures_beyond": [
        "fig_condition_slices", "fig_error_vs_condition", "fig_learning_curves", "fig_search_frontier"
    ],
    "tables": [
        "SYMBOLS", "download_links", "markdown_table", "show_figure", "statistics_beside_printed"
    ],
    "widgets": [
        "mechanism_explorer"
    ],
})
