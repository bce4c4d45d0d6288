"""Run by tests/test_wheel.py inside a fresh virtual environment holding only the installed wheel
and its runtime dependencies: the library as a researcher would use it, outside this repository."""

import importlib.util
import sys
from pathlib import Path

import numpy as np

import tricept_nb as tn
from tricept_nb.nets.mlp import LMRegressor
from tricept_nb.nets.rbf import NewRBRegressor

assert Path(tn.__file__).resolve().is_relative_to(Path(sys.prefix).resolve()), tn.__file__
for tool in ("ipywidgets", "papermill", "jupyterlab", "pytest"):
    assert importlib.util.find_spec(tool) is None, f"{tool} is not a runtime dependency"

geometry = tn.TriceptGeometry.preset("machine_size")
rng = np.random.default_rng(0)
poses = np.column_stack([rng.uniform(-0.3, 0.3, 200), rng.uniform(-0.3, 0.3, 200), rng.uniform(450, 600, 200)])
q = tn.inverse_kinematics(poses, geometry)
back = tn.forward_kinematics(q, geometry, initial=poses + 0.01)
assert back.converged.all()
np.testing.assert_allclose(back.poses, poses, atol=1e-8)

for model in (LMRegressor(max_epochs=50, random_state=0), NewRBRegressor(spread=100.0, max_neurons=30)):
    model.fit(poses, q)
    error = np.abs(model.predict(poses) - q).max()
    assert error < 5.0, (type(model).__name__, error)
    print(f"{type(model).__name__}: max |error| {error:.3g} mm")
print("wheel smoke test passed")
