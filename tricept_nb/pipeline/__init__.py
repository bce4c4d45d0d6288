"""The machinery under the chapters: where outputs go, the result cache, figure provenance, the
notebook runner, the BLAS threads, wall-clock timing. Imports nothing of the package but :mod:`tricept_nb.validation`.
"""

from .._lazy import attach

__all__, __getattr__, __dir__ = attach(__name__, {
    "cache": [
        "CacheWarning", "cache_key", "cached", "code_fingerprint", "library_versions", "numeric_environment", "prune"
    ],
    "notebook": [
        "DEFAULT_TIMEOUT_S", "ParameterError", "declared_parameters", "run_notebook"
    ],
    "paths": [
        "PACKAGE_DIR", "ROOT", "build_dir", "data_dir", "figures_dir", "locked"
    ],
    "provenance": [
        "commit", "current_context", "discard", "finish", "read_manifest", "record", "set_context", "staged_path"
    ],
    "threads": [
        "one_blas_thread"
    ],
    "timing": [
        "MAX_REPEAT", "best_time"
    ],
})
