"""The Tricept itself: its dimensions, its inverse and forward kinematics, the sympy derivation
of the paper's equations. Imports only the bottom layer.
"""

from .._lazy import attach

__all__, __getattr__, __dir__ = attach(__name__, {
    "geometry": [
        "PASSIVE_LEG_MODELS", "PRESETS", "TriceptGeometry", "check_geometry", "check_passive_leg", "check_preset"
    ],
    "kinematics": [
        "ANGLE_LIMIT", "ForwardKinematicsResult", "check_leg_lengths", "check_poses", "correctly_rounded_cos_sin",
        "forward_kinematics", "inverse_kinematics", "jacobian", "joint_positions", "passive_leg_gap",
        "rotation_from_angles"
    ],
    "symbolic": [
        "Erratum", "a", "b", "base_matrix", "c", "d", "derived_joint_matrix", "derived_joint_matrix_rotating",
        "derived_leg_lengths_squared", "errata", "errata_markdown", "errata_table", "latex_equations", "latex_terms",
        "leg_length_from_loop_closure", "numeric_check", "platform_matrix", "printed_joint_matrix",
        "printed_joint_product", "printed_leg_lengths_squared", "psi", "rotation", "theta"
    ],
})
