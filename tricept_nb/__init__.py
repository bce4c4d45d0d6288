"""tricept_nb: the reproducible companion to Ghasemi, Moradinezhad & Hosseini (2017).

The package is grouped in layers; a module imports only from its own layer's subpackage or
from those below it (``tests/test_layers.py`` checks this on every run):

====  ======================================  ==================================================
 0    :mod:`~tricept_nb.validation`           one set of input checks
 1    :mod:`~tricept_nb.text`,                numbers and lists as the book writes them;
      :mod:`~tricept_nb.pipeline`             paths, cache, provenance, the notebook runner, timing
 2    :mod:`~tricept_nb.robot`,               the Tricept's geometry, kinematics, symbolic derivation;
      :mod:`~tricept_nb.nets`                 the MLP (trainlm) and RBF (newrb) estimators
 3    :mod:`~tricept_nb.paper`                the printed numbers, verdicts, trajectory, data set, reconstruction
 4    :mod:`~tricept_nb.studies`              the chapters' experiments and studies
 5    :mod:`~tricept_nb.display`              figures, animation, widgets, book tables
 6    :mod:`~tricept_nb.report`               the reproduction report and the README block
====  ======================================  ==================================================

The names below are the package's front door: the robot, the estimators and the data set, each
imported when first used (``import tricept_nb`` imports no numpy: the kernel's launcher, which
every notebook run starts, imports the package and nothing else of it).
"""

from . import _moved
from ._lazy import attach

_moved.install()

__all__ = [
    "ANGLE_LIMIT",
    "PASSIVE_LEG_MODELS",
    "PRESETS",
    "ForwardKinematicsResult",
    "TriceptGeometry",
    "check_leg_lengths",
    "check_passive_leg",
    "check_poses",
    "forward_kinematics",
    "inverse_kinematics",
    "jacobian",
    "joint_positions",
    "rotation_from_angles",
    "LMRegressor",
    "NewRBRegressor",
    "make_dataset",
    "paper_trajectory",
    "read_dataset",
    "write_dataset",
]
_, __getattr__, _dir = attach(__name__, {
    "robot.geometry": ["PASSIVE_LEG_MODELS", "PRESETS", "TriceptGeometry", "check_passive_leg"],
    "robot.kinematics": ["ANGLE_LIMIT", "ForwardKinematicsResult", "check_leg_lengths", "check_poses",
                         "forward_kinematics", "inverse_kinematics", "jacobian", "joint_positions",
                         "rotation_from_angles"],
    "nets.mlp": ["LMRegressor"],
    "nets.rbf": ["NewRBRegressor"],
    "paper.data": ["make_dataset", "read_dataset", "write_dataset"],
    "paper.trajectory": ["paper_trajectory"],
})


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_dir()))
