"""The networks, as scikit-learn estimators: MATLAB"s trainlm MLP, newrb"s RBF, and a network
trained on normalized data wrapped to take poses in mm. Imports only the bottom layer.
"""

from .._lazy import attach

__all__, __getattr__, __dir__ = attach(__name__, {
    "base": [
        "MultiOutputRegressor", "check_fit_data", "check_predict_data"
    ],
    "mlp": [
        "DENSE_SUMMATIONS", "DenseLMRegressor", "JACOBIAN_SCALINGS", "LMRegressor", "LM_PARAMS", "MU_FLOOR",
        "nguyen_widrow"
    ],
    "rbf": [
        "CANDIDATES", "NEWRB_PARAMS", "NewRBRegressor", "RADBAS_HALF", "SELECTIONS", "SOLVERS", "radbas_design",
        "solve_output_layer"
    ],
    "scaled": [
        "RBF_FOLDED", "ScaledModel", "check_scaled", "free_variables", "mlp_single", "rbf_rounding_bound",
        "rbf_single"
    ],
})
