"""The reproduction report and the README"s headline block, built from the chapters" cached results:
the top layer.
"""

from .._lazy import attach

__all__, __getattr__, __dir__ = attach(__name__, {
    "readme": [
        "BEGIN", "END", "headline_markdown", "main", "replace_block"
    ],
    "reproduction": [
        "BADGES", "BREAKPOINT_EPOCHS", "FITTED_CELLS", "HEADLINE", "MSE_USED", "SUMMARY_GROUPS", "badge",
        "beyond_rows", "chapter_results", "equation_rows", "figure_manifest_markdown", "headline_table",
        "network_ranges", "rbf_rows", "reconstruction_frequencies", "report_rows", "reproduction_table",
        "rule_markdown", "section_of", "summary_markdown", "table_rows", "timing_table", "to_markdown",
        "toolbox_repeats", "verdict_counts"
    ],
})
