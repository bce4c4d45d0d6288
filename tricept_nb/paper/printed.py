"""Every number the paper prints, as data: compared against, never used as a result.

Source: J. Ghasemi, R. Moradinezhad, M. A. Hosseini, "Kinematic Synthesis of Parallel
Manipulator via Neural Network Approach", International Journal of Engineering 30(9), 2017,
doi:10.5829/ije.2017.30.09c.04. Values are transcribed as printed, typos included; where a
printed string cannot be read as a number it is kept as the string, with the reading we
infer beside it.
"""

from __future__ import annotations

__all__ = [
    "CITATION",
    "DOI",
    "N_SAMPLES",
    "THETA_RANGE",
    "PSI_RANGE",
    "C_RANGE",
    "WORKSPACE",
    "TABLE1",
    "TABLE2",
    "TABLE_COLUMNS",
    "TABLE_ROWS",
    "GOAL_ERROR",
    "MLP",
    "RBF",
    "ERROR_FRACTIONS",
]

DOI = "10.5829/ije.2017.30.09c.04"
CITATION = (
    "J. Ghasemi, R. Moradinezhad, M. A. Hosseini, \"Kinematic Synthesis of Parallel Manipulator "
    "via Neural Network Approach\", International Journal of Engineering 30(9), 2017, "
    f"doi:{DOI}"
)

#: "Input and target data are stored in two 3-column matrixes, each containing 4818 samples."
N_SAMPLES = 4818

#: Table 1, min and max of θ and ψ [rad] and of C [mm]: the workspace box.
THETA_RANGE = (-0.5027, 0.5027)
PSI_RANGE = (-0.5027, 0.5027)
C_RANGE = (426.0, 634.0)
WORKSPACE = {"theta": THETA_RANGE, "psi": PSI_RANGE, "c": C_RANGE}

TABLE_ROWS = ("theta", "psi", "c", "q1", "q2", "q3")
TABLE_COLUMNS = ("min", "max", "mean", "median", "variance")

#: Table 1, "Statistical information of input and target real data", as printed.
#: Two cells are not numbers as printed: q2 max "6649422" (a lost decimal point, 664.9422 as
#: for q3) and q3 variance "26.86.7" (two decimal points).
TABLE1 = {
    "theta": {"min": -0.5027, "max": 0.5027, "mean": -6e-4, "median": 0.0, "variance": 0.0},
    "psi": {"min": -0.5027, "max": 0.5027, "mean": 0.0117, "median": 0.0, "variance": 0.0},
    "c": {"min": 426.0, "max": 634.0, "mean": 525.1945, "median": 530.0, "variance": 3082.9},
    "q1": {"min": 470.2868, "max": 664.9327, "mean": 562.3404, "median": 566.0176,
           "variance": 2.6868},
    "q2": {"min": 470.2886, "max": 6649422.0, "mean": 562.3567, "median": 566.0284,
           "variance": 2.6869},
    "q3": {"min": 470.2886, "max": 664.9422, "mean": 562.321, "median": 565.9819,
           "variance": "26.86.7"},
}

#: Table 2, "Statistical information of input and target normalized data" (to [0, 1]).
TABLE2 = {
    "theta": {"min": 0.0, "max": 1.0, "mean": 0.4994, "median": 0.5, "variance": 0.0385},
    "psi": {"min": 0.0, "max": 1.0, "mean": 0.5117, "median": 0.5, "variance": 0.042},
    "c": {"min": 0.0, "max": 1.0, "mean": 0.5077, "median": 0.5294, "variance": 0.0631},
    "q1": {"min": 0.0, "max": 1.0, "mean": 0.5021, "median": 0.52, "variance": 0.0633},
    "q2": {"min": 0.0, "max": 1.0, "mean": 0.5022, "median": 0.52, "variance": 0.0633},
    "q3": {"min": 0.0, "max": 1.0, "mean": 0.502, "median": 0.5198, "variance": 0.0633},
}

#: "obtaining a performance with errors less than 1e-3 can be interpreted as an ideal
#: performance. We call this, goal error."
GOAL_ERROR = 1e-3

#: Section 4.1–4.3: the MLP.
MLP = {
    "hidden_layers": 1,
    "hidden_neurons": 5,
    "training": "Levenberg-Marquardt",
    "epochs": 222,
    "mse_normalized": 1.6e-9,
    "mse_real": 1.98e-5,
    "breakpoint_epoch_normalized": 52,
    "fast_phase_epochs": 10,
}

#: Section 4.1–4.3: the RBF network.
RBF = {
    "max_neurons": 20,
    "spread_normalized": 2.0,
    "spread_real": 200.0,
    "mse_normalized": 8.87e-10,
    "mse_real": 8.8e-5,
    "neurons_at_mse_real": 14,
    "neurons_added_without_change": 6,
    "breakpoint_neuron_normalized": 15,
}

#: Section 4.4, as printed: for each (network, data), the error levels the text names.
ERROR_FRACTIONS = {
    "mlp": {"most_below": {"normalized": 1e-5, "real": 1e-2},
            "very_few_above": {"normalized": 1e-4, "real": 1e-2}},
    "rbf": {"over_90_percent_below": {"normalized": 1e-4, "real": 1e-2}},
}
