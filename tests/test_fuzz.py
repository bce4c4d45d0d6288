"""Bad input at every public entry point: a ValueError or TypeError naming the parameter.

Every name that ``tricept_nb`` and each module's ``__all__`` export is either a case of
:data:`CASES` (a callable, with valid arguments and, per parameter, the kinds of bad values it
must refuse), or listed in :data:`NO_INPUT` (constants, and callables without arguments to get
wrong), or in :data:`FROM_RESULTS` (the sentence generators of the chapters, whose arguments are
the package's own result tables; their tests feed them results on both sides of every threshold). Each bad value is classified as

- ``clear``: ValueError or TypeError whose message names the parameter (the only pass);
- ``internal``: ValueError or TypeError that does not name it (from numpy, pandas, scipy);
- ``other``: another exception type (AttributeError, KeyError, IndexError, …);
- ``nan``: returned a result holding NaN or infinity;
- ``accepted``: returned normally;
- ``hang``: still running after :data:`LIMIT_S` seconds.

``python tests/test_fuzz.py`` enumerates every case and prints the counts per class.
"""

from __future__ import annotations

import functools
import importlib
import signal
import sys
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tricept_nb._moved import MOVED

LIMIT_S = 3.0
NAN, INF = float("nan"), float("inf")


class Hang(Exception):
    pass


def _alarm(signum, frame):
    raise Hang()


def _geometry():
    from tricept_nb import TriceptGeometry

    return TriceptGeometry.machine_size()


def _poses(n=6):
    rng = np.random.default_rng(0)
    return np.column_stack([rng.uniform(-0.4, 0.4, n), rng.uniform(-0.4, 0.4, n), rng.uniform(450, 600, n)])


def _q():
    from tricept_nb import inverse_kinematics

    return inverse_kinematics(_poses(), _geometry())


def _frame(columns, data=None):
    import pandas as pd

    return pd.DataFrame(np.zeros((4, len(columns))) if data is None else data, columns=list(columns))


def _dataset():
    from tricept_nb.paper.data import make_dataset

    return make_dataset(_geometry(), n_samples=200)


# Bad values by kind. Each kind lists values no parameter of that kind may accept.
def _bad_values():
    import pandas as pd

    poses = _poses(3)
    return {
        "geometry": ["paper_fit", None, 3.0, (1.0, 2.0, 3.0), {"a": 1.0, "b": 1.0, "d": 0.0}],
        "poses": [[["0", "0", "500"]], [[True, False, True]], poses.astype(complex), [[NAN, 0.0, 500.0]],
                  [[0.0, 0.0, INF]], [0.0, 0.0], np.zeros((2, 4)), np.zeros((0, 3)), np.zeros((2, 3, 1)),
                  None, "poses", [[0.0, 0.0, -5.0]], [[2.0, 0.0, 500.0]], [[0.0, 0.0, None]],
                  pd.DataFrame(poses, columns=["x", "y", "z"]), [[0.0, 0.0], [1.0, 2.0, 3.0]]],
        "pose": [["0", "0", "500"], [True, False, True], [0j, 0.0, 500.0], [NAN, 0.0, 500.0], [0.0, 0.0],
                 None, "pose", [0.0, 0.0, -5.0], [2.0, 0.0, 500.0]],
        "q": [[["500", "500", "500"]], [[True, True, True]], [[500j, 500, 500]], [[NAN, 500.0, 500.0]],
              [[500.0, 500.0]], np.zeros((0, 3)), None, "q", [[-1.0, 500.0, 500.0]],
              [[1.0, 5000.0, 500.0]]],
        "array2d": [[["1", "2"]], [[True, False]], np.ones((3, 2), dtype=complex), [[NAN, 1.0]],
                    np.zeros((0, 2)), None, "x", np.zeros((2, 2, 2)), [1.0, [2.0, 3.0]]],
        "array1d": [["1", "2"], [True, False], [1j, 2.0], [NAN, 1.0], None, "x", np.zeros((2, 2))],
        "count": [0, -1, True, 2.5, "10", None, 3 + 0j, NAN, 10**12],
        "count0": [-1, True, 2.5, "10", None, 3 + 0j, NAN, 10**12],
        "seed": [-1, 1.5, "0", True, NAN, 1j, [0]],
        "random_state": [-1, 1.5, "0", True, NAN, 1j, [0]],
        "positive": [0.0, -1.0, NAN, INF, "1.0", True, 1j, None],
        "nonnegative": [-1.0, NAN, INF, "1.0", True, 1j, None],
        "real": [NAN, INF, "1.0", True, 1j, None],
        "fraction": [-0.1, 1.0, NAN, "0.1", True, 1j, None],
        "choice": ["nope", 1, None, ["fixed"], True],
        "bool": [1, 0, "yes", None, 1.0],
        "df": [None, "x", np.zeros((3, 3)), _frame(["a", "b"]), _frame(["theta_rad"])[:0]],
        "seeds": [[], [-1], [1.5], "0", None, 3, [True]],
        "counts_or_none": [[], [0], [1.5], "3", 3, [True], [NAN]],
        "str": [None, 3, ["x"], b"x"],
        "callable": [None, 3, "f"],
        "path": [None, 3, 2.5],
        "dict": [None, 3, "x", [1, 2]],
        "results": [None, 3, "x", [1, 2], []],
        "ratios": [(0.5, 0.5), (1.5, -0.25, -0.25), (NAN, 0.5, 0.5), "0.7,0.15,0.15", None, (0.7, 0.15, "0.15")],
        "feature_range": [(1.0, 0.0), (0.0,), (NAN, 1.0), "01", None],
        "panels": [None, 3, "x", [], [1, 2]],
        "spread_pair": [(2.0, NAN), (-1.0, 2.0), ("2", "200"), (1j, 1.0)],
    }


@dataclass
class Case:
    """A callable, valid keyword arguments (``call`` receives them), and the kind of bad values
    of each parameter it must refuse."""

    name: str
    call: object
    valid: dict
    bad: dict
    skip: str | None = None
    exact: dict = field(default_factory=dict)  # extra (param, value) pairs not in a kind
    allow_none: tuple = ()  # parameters for which None is a valid value
    limit: float = LIMIT_S  # seconds before a call counts as a hang


#: The modules the cases name, by their short names.
_WHERE = {old.split(".", 1)[1]: new for old, new in MOVED.items()} | {
    "paper": "tricept_nb.paper.printed", "report": "tricept_nb.report.reproduction", "scaled": "tricept_nb.nets.scaled",
    "workspace": "tricept_nb.paper.workspace", "timing": "tricept_nb.pipeline.timing",
    "members": "tricept_nb.studies.members", "search": "tricept_nb.studies.search"}


def _m(module):
    return importlib.import_module(_WHERE.get(module, f"tricept_nb.{module}"))


@functools.cache
def _stored_table(name: str):
    # Chapter 10's tables from the files on record, built once per session.
    members = _m("members")
    if name == "MEMBERS":
        return members.read_members()
    if name == "CELLS":
        return members.member_cells(members.read_members())
    if name == "RUNS":
        return members.read_runs()
    return _m("search").search_grid(members.read_runs())


def _stored(value):
    # A stored table named by its key (the valid argument), anything else as given (a bad one).
    return _stored_table(value) if isinstance(value, str) and value in ("MEMBERS", "CELLS", "RUNS", "GRID") else value


def _case(name, call, valid, bad, **kw):
    return Case(name, call, valid, bad, **kw)


def _fit(cls_path):
    module, cls = cls_path.rsplit(".", 1)

    def call(X, y, **params):
        est = getattr(_m(module), cls)(**params)
        return est.fit(X, y).predict(X)

    return call


def _scaled_models(X, Y):
    # Two tiny fitted networks wrapped as the speed functions take them.
    from tricept_nb.nets.mlp import LMRegressor
    from tricept_nb.nets.rbf import NewRBRegressor
    from tricept_nb.nets.scaled import ScaledModel
    from tricept_nb.paper.trajectory import minmax_scaler

    sx, sy = minmax_scaler(X), minmax_scaler(Y)
    x, y = sx.transform(X), sy.transform(Y)
    return (ScaledModel(LMRegressor(hidden_layer_size=2, max_epochs=2, random_state=0).fit(x, y), sx, sy),
            ScaledModel(NewRBRegressor(max_neurons=2).fit(x, y), sx, sy))


def _fig5_6_case(curves, model) -> Case:
    # The figure takes the curves of performance_curves (or, in older versions, the model).
    import inspect

    call = _m("figures").fig5_6_performance
    first = next(iter(inspect.signature(call).parameters))
    return _case("figures.fig5_6_performance", lambda **kw: call(kw[first], kw["title"], kw["paper_mse"]),
                 {first: curves if first == "curves" else model, "title": "t", "paper_mse": None},
                 {first: "dict" if first == "curves" else "callable"},
                 exact={"title": [None, 3], "paper_mse": [NAN, -1.0, "1"]}, allow_none=("paper_mse",))


def _exists(case: Case) -> bool:
    module, name = case.name.split(".", 2)[:2]
    return hasattr(_m(module), name)


def build_cases() -> list[Case]:
    G = _geometry()
    P = _poses()
    Q = _q()
    df = _dataset()
    X = np.random.default_rng(1).uniform(0, 1, (30, 3))
    Y = X**2
    SCALED = _scaled_models(X, Y)
    NJOBS = [0, True, 2.5, "2", NAN, 1j, 10**12]
    import matplotlib.pyplot as plt
    import pandas as pd

    FIGURE = plt.figure()
    CURVES = {"step": np.arange(3), "train": np.ones((1, 3)), "test": np.ones((1, 3)), "validation": np.empty(0),
              "kept": None, "seeds": [0], "unit": "mm²", "kind": "epoch"}
    SWEEP = pd.DataFrame({"a [mm]": [1.0, 10.0], "MLP normalized": [1e-6, 1e-5], "MLP real": [1e-3, 1e-2],
                          "RBF normalized": [1e-6, 1e-5], "RBF real": [1e-3, 1e-2]})
    cases = [
        _case("geometry.TriceptGeometry", lambda a, b, d: _m("geometry").TriceptGeometry(a, b, d),
              {"a": 1.0, "b": 2.0, "d": 0.0}, {"a": "positive", "b": "positive", "d": "real"}),
        _case("geometry.TriceptGeometry.preset", lambda name: _m("geometry").TriceptGeometry.preset(name),
              {"name": "paper_fit"}, {"name": "choice"}),
        _case("geometry.check_passive_leg", lambda passive_leg: _m("geometry").check_passive_leg(passive_leg),
              {"passive_leg": "fixed"}, {"passive_leg": "choice"}),
        _case("kinematics.check_poses", lambda poses: _m("kinematics").check_poses(poses),
              {"poses": P}, {"poses": "poses"}),
        _case("kinematics.check_leg_lengths", lambda q, geometry: _m("kinematics").check_leg_lengths(q, geometry),
              {"q": Q, "geometry": G}, {"q": "q", "geometry": "geometry"}),
        _case("kinematics.rotation_from_angles", lambda theta, psi: _m("kinematics").rotation_from_angles(theta, psi),
              {"theta": [0.1], "psi": [0.2]}, {"theta": "array1d", "psi": "array1d"}),
    ]
    for fn in ("joint_positions", "inverse_kinematics", "jacobian"):
        cases.append(_case(
            f"kinematics.{fn}",
            lambda poses, geometry, passive_leg, fn=fn: getattr(_m("kinematics"), fn)(poses, geometry, passive_leg=passive_leg),
            {"poses": P, "geometry": G, "passive_leg": "fixed"},
            {"poses": "poses", "geometry": "geometry", "passive_leg": "choice"}))
    cases += [
        _case("kinematics.correctly_rounded_cos_sin", lambda x: _m("kinematics").correctly_rounded_cos_sin(x),
              {"x": [0.1, -0.2]}, {}, exact={"x": [["1", "2"], [True, False], [1j, 0.5], [NAN, 1.0], [INF], None, "x"]}),
        _case("trajectory.correctly_rounded_cube", lambda x: _m("trajectory").correctly_rounded_cube(x),
              {"x": [0.1, -0.2]}, {}, exact={"x": [["1", "2"], [True, False], [1j, 0.5], [NAN, 1.0], [INF], None, "x",
                                                  [1e200]]}),
        _case("data.digest_sentence", lambda digest: _m("data").digest_sentence(digest), {"digest": "0" * 64}, {},
              exact={"digest": [None, 3, "abc", b"0" * 64]}),
        _case("text.rounding_level", lambda spec, floor: _m("text").rounding_level(spec, floor)(1e-3),
              {"spec": ".3g", "floor": 1e-9}, {"floor": "positive"}, exact={"spec": [None, 3, b".3g"]}),
        _case("kinematics.forward_kinematics",
              lambda q, geometry, passive_leg, initial, tol, max_iter: _m("kinematics").forward_kinematics(
                  q, geometry, passive_leg=passive_leg, initial=initial, tol=tol, max_iter=max_iter),
              {"q": Q, "geometry": G, "passive_leg": "fixed", "initial": None, "tol": 1e-10, "max_iter": 50},
              {"q": "q", "geometry": "geometry", "passive_leg": "choice", "initial": "poses", "tol": "positive",
               "max_iter": "count"}, allow_none=("initial",)),
        _case("trajectory.minimum_jerk", lambda tau: _m("trajectory").minimum_jerk(tau), {"tau": [0.0, 0.5, 1.0]},
              {}, exact={"tau": [["1", "2"], [True, False], [1j, 0.5], [NAN, 1.0], None, "x", [-0.5, 0.5], [1.5]]}),
        _case("trajectory.paper_trajectory", lambda n_samples: _m("trajectory").paper_trajectory(n_samples),
              {"n_samples": 100}, {"n_samples": "count"}, exact={"n_samples": [30, 10**8]}),
        _case("trajectory.fit_durations",
              lambda n_samples, regularization, rounds: _m("trajectory").fit_durations(n_samples, regularization, rounds),
              {"n_samples": 4818, "regularization": 0.05, "rounds": 1},
              {"n_samples": "count", "regularization": "nonnegative", "rounds": "count"}),
        _case("trajectory.statistics_table", lambda data: _m("trajectory").statistics_table(data),
              {"data": np.hstack([P, Q])}, {"data": "array2d"}, exact={"data": [np.zeros((1, 6)), np.zeros((4, 5))]}),
        _case("trajectory.normalized_statistics_table", lambda data: _m("trajectory").normalized_statistics_table(data),
              {"data": np.hstack([P, Q])}, {"data": "array2d"}, exact={"data": [np.zeros((1, 6)), np.zeros((4, 5))]}),
        _case("trajectory.compare_tables",
              lambda ours, printed: _m("trajectory").compare_tables(ours, printed),
              {"ours": _m("trajectory").statistics_table(np.hstack([P, Q])), "printed": _m("paper").TABLE1},
              {"ours": "df", "printed": "dict"}),
        _case("trajectory.minmax_scaler", lambda data, feature_range: _m("trajectory").minmax_scaler(data, feature_range),
              {"data": P, "feature_range": (0.0, 1.0)}, {"data": "array2d", "feature_range": "feature_range"}),
        _case("trajectory.mapminmax", lambda data: _m("trajectory").mapminmax(data), {"data": P}, {"data": "array2d"}),
        _case("trajectory.printed_table_flags", lambda tolerance: _m("trajectory").printed_table_flags(tolerance),
              {"tolerance": 2e-3}, {"tolerance": "positive"}),
        _case("data.dividerand", lambda n, random_state, ratios: _m("data").dividerand(n, random_state, ratios),
              {"n": 100, "random_state": 0, "ratios": (0.7, 0.15, 0.15)},
              {"n": "count", "random_state": "random_state", "ratios": "ratios"}),
        _case("data.make_dataset",
              lambda geometry, n_samples, seed, passive_leg, poses: _m("data").make_dataset(
                  geometry, n_samples, seed, passive_leg=passive_leg, poses=poses),
              {"geometry": G, "n_samples": 100, "seed": 0, "passive_leg": "fixed", "poses": None},
              {"geometry": "geometry", "n_samples": "count", "seed": "seed", "passive_leg": "choice", "poses": "poses"},
              allow_none=("poses",)),
        _case("data.write_dataset", lambda df, path: _m("data").write_dataset(df, path),
              {"df": df, "path": "/tmp/tricept_fuzz/d.csv"}, {"df": "df", "path": "path"}),
        _case("data.read_dataset", lambda path: _m("data").read_dataset(path),
              {"path": "/tmp/tricept_fuzz/d.csv"}, {"path": "path"},
              exact={"path": ["/nonexistent/x.csv", "/tmp/tricept_fuzz/not_a_dataset.csv"]}),
        _case("data.split_arrays", lambda df, split: _m("data").split_arrays(df, split),
              {"df": df, "split": "train"}, {"df": "df", "split": "choice"}, exact={"split": [("train", "nope"), ()]}),
        _case("reconstruction.leg_lengths",
              lambda poses, geometry, equations, passive_leg: _m("reconstruction").leg_lengths(
                  poses, geometry, equations=equations, passive_leg=passive_leg),
              {"poses": P, "geometry": G, "equations": "derived", "passive_leg": "fixed"},
              {"poses": "poses", "geometry": "geometry", "equations": "choice", "passive_leg": "choice"}),
        _case("reconstruction.leg_length_extremes",
              lambda geometry, equations, passive_leg, grid: _m("reconstruction").leg_length_extremes(
                  geometry, equations=equations, passive_leg=passive_leg, grid=grid),
              {"geometry": G, "equations": "derived", "passive_leg": "fixed", "grid": 5},
              {"geometry": "geometry", "equations": "choice", "passive_leg": "choice", "grid": "count"}),
        _case("reconstruction.fit_geometry",
              lambda equations, passive_leg, starts, grid, tolerance: _m("reconstruction").fit_geometry(
                  equations=equations, passive_leg=passive_leg, starts=starts, grid=grid, tolerance=tolerance),
              {"equations": "derived", "passive_leg": "fixed", "starts": [[30.0, 500.0, -30.0]], "grid": 3,
               "tolerance": 0.1},
              {"equations": "choice", "passive_leg": "choice", "starts": "array2d", "grid": "count",
               "tolerance": "positive"}, allow_none=("starts",)),
        _case("reconstruction.singularity_report",
              lambda geometry, passive_leg, grid: _m("reconstruction").singularity_report(
                  geometry, passive_leg=passive_leg, grid=grid),
              {"geometry": G, "passive_leg": "fixed", "grid": 5},
              {"geometry": "geometry", "passive_leg": "choice", "grid": "count"}),
        _case("reconstruction.candidates_table",
              lambda fits, poses, equations, passive_leg: _m("reconstruction").candidates_table(
                  fits, poses, equations=equations, passive_leg=passive_leg),
              {"fits": [_m("reconstruction").GeometryFit(G, np.zeros(4), 1)], "poses": P, "equations": "derived",
               "passive_leg": "fixed"},
              {"fits": "results", "poses": "poses", "equations": "choice", "passive_leg": "choice"}),
        _case("reconstruction.GeometryFit",
              lambda geometry, residuals, n_starts: _m("reconstruction").GeometryFit(geometry, residuals, n_starts),
              {"geometry": G, "residuals": np.zeros(4), "n_starts": 1},
              {"geometry": "geometry", "residuals": "array1d", "n_starts": "count"}),
        _case("symbolic.derived_leg_lengths_squared",
              lambda passive_leg: _m("symbolic").derived_leg_lengths_squared(passive_leg),
              {"passive_leg": "fixed"}, {"passive_leg": "choice"}),
        _case("symbolic.numeric_check", lambda poses, geometries: _m("symbolic").numeric_check(poses, geometries),
              {"poses": P, "geometries": {"m": G}}, {"poses": "poses", "geometries": "dict"},
              exact={"geometries": [{"m": "paper_fit"}, {}]}),
        _case("symbolic.latex_terms", lambda expr, per_line: _m("symbolic").latex_terms(expr, per_line),
              {"expr": _m("symbolic").a + _m("symbolic").b, "per_line": 1}, {"per_line": "count"},
              exact={"expr": [None, "a + b", 3.0]}),
        _case("symbolic.latex_equations", lambda rows, tag: _m("symbolic").latex_equations(rows, tag),
              {"rows": [("x", _m("symbolic").a)], "tag": 1}, {"rows": "panels"},
              exact={"tag": [1.5, [1], object()], "rows": [[("x",)], [(1, 2, 3)]]}),
        _case("widgets.mechanism_explorer",
              lambda geometry, passive_leg: _m("widgets").mechanism_explorer(geometry, passive_leg=passive_leg),
              {"geometry": G, "passive_leg": "fixed"}, {"geometry": "geometry", "passive_leg": "choice"}),
        _case("speed.closed_form_single",
              lambda theta, psi, c, a, b, d: _m("speed").closed_form_single(theta, psi, c, a, b, d),
              {"theta": 0.1, "psi": 0.1, "c": 500.0, "a": 1.0, "b": 300.0, "d": 0.0},
              {"theta": "real", "psi": "real", "c": "positive", "a": "positive", "b": "positive", "d": "real"}),
        _case("speed.closed_form_batch", lambda poses, a, b, d: _m("speed").closed_form_batch(poses, a, b, d),
              {"poses": P, "a": 1.0, "b": 300.0, "d": 0.0},
              {"poses": "poses", "a": "positive", "b": "positive", "d": "real"}),
        _case("workspace.random_workspace_poses", lambda n, seed: _m("workspace").random_workspace_poses(n, seed),
              {"n": 10, "seed": 0}, {"n": "count", "seed": "seed"}),
        _case("scaled.ScaledModel", lambda model, x_scaler, y_scaler: _m("scaled").ScaledModel(model, x_scaler, y_scaler),
              {"model": None, "x_scaler": None, "y_scaler": None}, {}, skip="a plain container"),
        _case("speed.trained_pair", lambda geometry, seed: _m("speed").trained_pair(geometry, seed),
              {"geometry": G, "seed": 0}, {"geometry": "geometry", "seed": "seed"}),
        _case("speed.speed_report", lambda geometry_preset, n_batch, seed: _m("speed").speed_report(
                  geometry_preset, n_batch, seed),
              {"geometry_preset": "paper_fit", "n_batch": 1000, "seed": 0},
              {"geometry_preset": "choice", "n_batch": "count", "seed": "seed"}),
        _case("speed.speed_table", lambda geometry, mlp, rbf, n_batch, n_single, repeat, seed: _m("speed").speed_table(
                  geometry, mlp, rbf, n_batch=n_batch, n_single=n_single, repeat=repeat, seed=seed),
              {"geometry": G, "mlp": SCALED[0], "rbf": SCALED[1], "n_batch": 100, "n_single": 10, "repeat": 1,
               "seed": 0},
              {"geometry": "geometry", "n_batch": "count", "n_single": "count", "repeat": "count", "seed": "seed",
               "mlp": "callable", "rbf": "callable"}),
        _case("scaled.mlp_single", lambda scaled: _m("scaled").mlp_single(scaled), {"scaled": None},
              {"scaled": "callable"}),
        _case("scaled.rbf_single", lambda scaled: _m("scaled").rbf_single(scaled), {"scaled": None},
              {"scaled": "callable"}),
        _case("trajectory.stroke_segments", lambda counts: _m("trajectory").stroke_segments(counts),
              {"counts": _m("trajectory").chapters_stroke_counts()}, {"counts": "poses"}),
        _case("trajectory.stroke_trajectory", lambda counts: _m("trajectory").stroke_trajectory(counts),
              {"counts": _m("trajectory").chapters_stroke_counts()}, {"counts": "poses"}),
        _case("trajectory.whole_counts", lambda counts, total: _m("trajectory").whole_counts(counts, total),
              {"counts": [1.0, 2.0, 3.0], "total": 60}, {"counts": "poses", "total": "count"}),
        _case("reconstruction.median_bound", lambda geometry: _m("reconstruction").median_bound(geometry, grid=5, offsets=3),
              {"geometry": G}, {"geometry": "geometry"}),
        _case("reconstruction.table1_residuals", lambda poses, geometry: _m("reconstruction").table1_residuals(
                  poses, geometry), {"poses": P, "geometry": G}, {"poses": "poses", "geometry": "geometry"}),
        _case("timing.best_time", lambda func, repeat: _m("timing").best_time(func, repeat),
              {"func": lambda: 1, "repeat": 1}, {"func": "callable", "repeat": "count"}),
        _case("bench.lm_vs_scipy", lambda x, y, epochs, hidden, seed, repeat: _m("bench").lm_vs_scipy(
                  x, y, epochs=epochs, hidden=hidden, seed=seed, repeat=repeat),
              {"x": X, "y": Y, "epochs": 2, "hidden": 2, "seed": 0, "repeat": 1},
              {"x": "array2d", "y": "array2d", "epochs": "count", "hidden": "count", "seed": "seed", "repeat": "count"}),
        _case("bench.lm_vs_dense", lambda x, y, epochs, hidden, seed, repeat, jacobian_scaling: _m("bench").lm_vs_dense(
                  x, y, epochs=epochs, hidden=hidden, seed=seed, repeat=repeat, jacobian_scaling=jacobian_scaling),
              {"x": X, "y": Y, "epochs": 2, "hidden": 2, "seed": 0, "repeat": 1, "jacobian_scaling": "mean"},
              {"x": "array2d", "y": "array2d", "epochs": "count", "hidden": "count", "seed": "seed", "repeat": "count",
               "jacobian_scaling": "choice"}),
        _case("bench.lm_vs_gram", lambda x, y, epochs, hidden, seed, repeat: _m("bench").lm_vs_gram(
                  x, y, epochs=epochs, hidden=hidden, seed=seed, repeat=repeat),
              {"x": X, "y": Y, "epochs": 2, "hidden": 2, "seed": 0, "repeat": 1},
              {"x": "array2d", "y": "array2d", "epochs": "count", "hidden": "count", "seed": "seed", "repeat": "count"}),
        _case("bench.newrb_vs_plain", lambda x, y, spread, neurons, repeat: _m("bench").newrb_vs_plain(
                  x, y, spread=spread, neurons=neurons, repeat=repeat),
              {"x": X, "y": Y, "spread": 1.0, "neurons": 2, "repeat": 1},
              {"x": "array2d", "y": "array2d", "spread": "positive", "neurons": "count", "repeat": "count"}),
        _case("sensitivity.interpolated_geometries", lambda n_points: _m("sensitivity").interpolated_geometries(n_points),
              {"n_points": 3}, {"n_points": "count"}),
        _case("sensitivity.angle_dependence", lambda geometry: _m("sensitivity").angle_dependence(geometry),
              {"geometry": G}, {"geometry": "geometry"}),
        _case("baselines.baseline_models", lambda seed: _m("baselines").baseline_models(seed), {"seed": 0},
              {"seed": "seed"}),
        _case("baselines.compare_baselines", lambda geometry_preset, seed, n_box, training: _m("baselines").compare_baselines(
                  geometry_preset, seed, n_box, training),
              {"geometry_preset": "paper_fit", "seed": 0, "n_box": 10, "training": "trajectory"},
              {"geometry_preset": "choice", "seed": "seed", "n_box": "count", "training": "choice"}),
        _case("baselines.RBFInterpolatorRegressor", _fit("baselines.RBFInterpolatorRegressor"),
              {"X": X, "y": Y, "kernel": "thin_plate_spline", "smoothing": 0.0, "degree": 1},
              {"X": "array2d", "y": "array2d", "kernel": "choice", "smoothing": "nonnegative"},
              exact={"degree": [-2, True, 2.5, "1", None, 11, NAN]}),
        _case("forward.pose_errors", lambda found, truth: _m("forward").pose_errors(found, truth),
              {"found": P, "truth": P}, {"found": "poses", "truth": "poses"}),
        _case("forward.newton_summary", lambda geometry, poses, initial, n_single: _m("forward").newton_summary(
                  geometry, poses, initial=initial, n_single=n_single),
              {"geometry": G, "poses": P, "initial": None, "n_single": 2},
              {"geometry": "geometry", "poses": "poses", "initial": "poses", "n_single": "count"},
              allow_none=("initial",)),
        _case("forward.singularity_bins", lambda geometry, poses, n_bins: _m("forward").singularity_bins(
                  geometry, poses, n_bins),
              {"geometry": G, "poses": P, "n_bins": 2}, {"geometry": "geometry", "poses": "poses", "n_bins": "count"}),
        _case("forward.Surrogate", lambda name, model, q_scaler, pose_scaler: _m("forward").Surrogate(
                  name, model, q_scaler, pose_scaler),
              {"name": "x", "model": None, "q_scaler": None, "pose_scaler": None}, {}, skip="a plain container"),
        _case("forward.train_surrogates", lambda geometry, n_train, seed, hidden, neurons: _m("forward").train_surrogates(
                  geometry, n_train=n_train, seed=seed, hidden=hidden, neurons=neurons),
              {"geometry": G, "n_train": 50, "seed": 0, "hidden": 2, "neurons": 2},
              {"geometry": "geometry", "n_train": "count", "seed": "seed", "hidden": "count", "neurons": "count"}),
        _case("forward.surrogate_table", lambda geometry, poses, surrogates: _m("forward").surrogate_table(
                  geometry, poses, surrogates),
              {"geometry": G, "poses": P, "surrogates": []},
              {"geometry": "geometry", "poses": "poses", "surrogates": "dict"}),
        _case("kinematics.passive_leg_gap", lambda poses, geometry, small_tilt: _m("kinematics").passive_leg_gap(
                  poses, geometry, small_tilt=small_tilt),
              {"poses": P, "geometry": G, "small_tilt": 0.05},
              {"poses": "poses", "geometry": "geometry", "small_tilt": "positive"}),
        _case("forward.fk_study", lambda geometry_preset, n_test, seed: _m("forward").fk_study(
                  geometry_preset, n_test, seed),
              {"geometry_preset": "paper_fit", "n_test": 10, "seed": 0},
              {"geometry_preset": "choice", "n_test": "count", "seed": "seed"}),
        _case("rbf.NewRBRegressor", _fit("rbf.NewRBRegressor"),
              {"X": X, "y": Y, "spread": 1.0, "goal": 0.0, "max_neurons": 3, "tol": 1e-12, "candidates": "all",
               "selection": "toolbox", "solver": "qr", "group_repeats": True, "solve_at": None},
              {"X": "array2d", "y": "array2d", "spread": "positive", "goal": "nonnegative", "max_neurons": "count",
               "tol": "positive", "candidates": "choice", "selection": "choice", "solver": "choice",
               "group_repeats": "bool", "solve_at": "counts_or_none"}),
        _case("rbf.solve_output_layer", lambda a, t, solver: _m("rbf").solve_output_layer(a, t, solver),
              {"a": X, "t": Y, "solver": "qr"}, {"a": "array2d", "t": "array2d", "solver": "choice"}),
        _case("mlp.LMRegressor", _fit("mlp.LMRegressor"),
              {"X": X, "y": Y, "hidden_layer_size": 2, "max_epochs": 2, "goal": 0.0, "min_grad": 1e-7, "mu": 1e-3,
               "mu_dec": 0.1, "mu_inc": 10.0, "mu_max": 1e10, "max_fail": 6, "validation_fraction": 0.2,
               "normalize": True, "random_state": 0, "activation": "tansig", "jacobian_scaling": "mean"},
              {"X": "array2d", "y": "array2d", "hidden_layer_size": "count", "max_epochs": "count0",
               "goal": "nonnegative", "min_grad": "nonnegative", "mu": "positive", "mu_dec": "fraction",
               "mu_inc": "positive", "mu_max": "positive", "max_fail": "count", "validation_fraction": "fraction",
               "normalize": "bool", "random_state": "random_state", "activation": "choice",
               "jacobian_scaling": "choice"}),
        _case("mlp.DenseLMRegressor", _fit("mlp.DenseLMRegressor"),
              {"X": X, "y": Y, "hidden_layer_size": 2, "max_epochs": 2, "random_state": 0},
              {"X": "array2d", "y": "array2d", "hidden_layer_size": "count", "max_epochs": "count0",
               "random_state": "random_state"}),
        _case("mlp.nguyen_widrow", lambda n_hidden, n_inputs, rng, activation: _m("mlp").nguyen_widrow(
                  n_hidden, n_inputs, rng, activation),
              {"n_hidden": 3, "n_inputs": 2, "rng": np.random.default_rng(0), "activation": "tansig"},
              {"n_hidden": "count", "n_inputs": "count", "activation": "choice"}),
        _case("rbf.radbas_design", lambda X, centres, spread: _m("rbf").radbas_design(X, centres, spread),
              {"X": X, "centres": X[:3], "spread": 1.0}, {"X": "array2d", "centres": "array2d", "spread": "positive"}),
        _case("validation.check_int", lambda value: _m("validation").check_int(value, "value", minimum=1, maximum=10),
              {"value": 3}, {"value": "count"}, exact={"value": [11, np.float64(3.0)]}),
        _case("validation.check_count", lambda value: _m("validation").check_count(value, "value"),
              {"value": 3}, {"value": "count"}),
        _case("validation.check_seed", lambda value: _m("validation").check_seed(value, "value"), {"value": 3},
              {"value": "seed"}),
        _case("validation.check_random_state", lambda value: _m("validation").check_random_state(value, "value"),
              {"value": 3}, {"value": "random_state"}),
        _case("validation.check_real", lambda value: _m("validation").check_real(
                  value, "value", minimum=0.0, exclusive_minimum=True), {"value": 1.0}, {"value": "positive"}),
        _case("validation.check_bool", lambda value: _m("validation").check_bool(value, "value"), {"value": True},
              {"value": "bool"}),
        _case("validation.check_str", lambda value: _m("validation").check_str(value, "value"), {"value": "x"},
              {"value": "str"}),
        _case("validation.check_choice", lambda value: _m("validation").check_choice(value, "value", ("fixed",)),
              {"value": "fixed"}, {"value": "choice"}),
        _case("geometry.check_preset", lambda value: _m("geometry").check_preset(value, "value"),
              {"value": "paper_fit"}, {"value": "choice"}),
        _case("validation.check_path", lambda value: _m("validation").check_path(value, "value"),
              {"value": "/tmp/x"}, {"value": "path"}),
        _case("paths.locked", lambda lock_path: _m("paths").locked(lock_path).__enter__(),
              {"lock_path": Path("/tmp/tricept_fuzz/x.lock")}, {}, skip="a context manager on a path the package builds"),
        _case("scaled.check_scaled", lambda scaled: _m("scaled").check_scaled(scaled, "scaled", _m("mlp").LMRegressor),
              {"scaled": None}, {"scaled": "callable"}),
        _case("geometry.check_geometry", lambda value: _m("geometry").check_geometry(value, "value"),
              {"value": G}, {"value": "geometry"}),
        _case("validation.check_array", lambda value: _m("validation").check_array(value, "value", ncols=3),
              {"value": P}, {}, exact={"value": [np.zeros((2, 2)), [["0", "0", "500"]], [[True, False, True]],
                                                 [[NAN, 0.0, 500.0]], None, "poses", np.zeros((0, 3))]}),
        _case("validation.check_numbers", lambda value: _m("validation").check_numbers(value, "value"),
              {"value": 1.0}, {}, exact={"value": [NAN, "1", True, [1j], None, [[1.0], [2.0, 3.0]]]}),
        _case("validation.check_finite", lambda value: _m("validation").check_finite(value, "value"),
              {"value": 1.0}, {}, exact={"value": [NAN, [1.0, INF]]}),
        _case("validation.check_int_sequence", lambda value: _m("validation").check_int_sequence(
                  value, "value", minimum=0),
              {"value": [1]}, {"value": "seeds"}, exact={"value": [[-1.5]]}),
        _case("validation.check_real_sequence", lambda value: _m("validation").check_real_sequence(
                  value, "value", length=2), {"value": (0.0, 1.0)}, {},
              exact={"value": [(0.0,), (NAN, 1.0), "01", None, (True, 1.0)]}),
        _case("validation.check_dataframe", lambda value: _m("validation").check_dataframe(
                  value, "value", ("theta_rad",)), {"value": df}, {"value": "df"}),
        _case("validation.check_estimator_params", lambda value: _m("validation").check_estimator_params(
                  _m("rbf").NewRBRegressor(spread=value), {"spread": "real"}), {"value": 1.0}, {"value": "real"},
              skip="covered through the estimators' cases"),
        _case("experiments.check_results", lambda value: _m("experiments").check_results(value, "value"),
              {"value": None}, {"value": "results"}),
        _case("validation.check_choice_sequence",
              lambda value: _m("validation").check_choice_sequence(value, "value", ("a", "b")),
              {"value": ["a"]}, {"value": "seeds"}),
        _case("notebook.declared_parameters", lambda path: _m("notebook").declared_parameters(path),
              {"path": "notebooks/01_kinematics.ipynb"}, {"path": "path"}, exact={"path": ["/nonexistent.ipynb"]},
              limit=30.0),
        _case("notebook.run_notebook", lambda path, output, parameters: _m("notebook").run_notebook(path, output, parameters),
              {"path": "notebooks/01_kinematics.ipynb", "output": "/tmp/tricept_fuzz/o.ipynb", "parameters": {}},
              {"path": "path", "parameters": "results"}, exact={"path": ["/nonexistent.ipynb"],
                                                                "parameters": [{"nope": 1}]},
              allow_none=("parameters",), limit=30.0),
        _case("cache.cached", lambda func: _m("cache").cached(func), {"func": _m("paper").__dict__.get("CITATION")},
              {"func": "callable"}, exact={"func": [lambda: 1]}),
        _case("cache.cache_key", lambda func: _m("cache").cache_key(func), {"func": None}, {"func": "callable"},
              exact={"func": [lambda: 1]}),
        _case("cache.prune", lambda max_bytes: _m("cache").prune(max_bytes), {"max_bytes": 10**9},
              {}, exact={"max_bytes": [-1, True, 2.5, "10", 3 + 0j, NAN]}),
        _case("provenance.set_context", lambda notebook, parameters: _m("provenance").set_context(notebook, parameters),
              {"notebook": "01_kinematics", "parameters": {}}, {"notebook": "str", "parameters": "dict"},
              exact={"parameters": [{"x": NAN}, {"x": object()}]}),
        _case("provenance.record", lambda name, path: _m("provenance").record(name, path),
              {"name": "x", "path": Path("/tmp/tricept_fuzz/x.png")}, {"name": "str", "path": "path"},
              exact={"path": [Path("/nonexistent/x.png")]}),
        _case("provenance.staged_path", lambda path: _m("provenance").staged_path(path), {"path": Path("/tmp/x.png")},
              {"path": "path"}),
        _case("experiments.make_split", lambda df, normalized, seed: _m("experiments").make_split(
                  df, normalized=normalized, seed=seed),
              {"df": df, "normalized": True, "seed": 0}, {"df": "df", "normalized": "bool", "seed": "seed"}),
        _case("experiments.run_mlp", lambda df, normalized, seed, epochs, hidden: _m("experiments").run_mlp(
                  df, normalized=normalized, seed=seed, epochs=epochs, hidden=hidden),
              {"df": df, "normalized": True, "seed": 0, "epochs": 2, "hidden": 2},
              {"df": "df", "normalized": "bool", "seed": "seed", "epochs": "count0", "hidden": "count"}),
        _case("experiments.run_rbf", lambda df, normalized, seed, spread, neurons: _m("experiments").run_rbf(
                  df, normalized=normalized, seed=seed, spread=spread, neurons=neurons),
              {"df": df, "normalized": True, "seed": 0, "spread": 1.0, "neurons": 2},
              {"df": "df", "normalized": "bool", "seed": "seed", "spread": "positive", "neurons": "count"},
              allow_none=("spread",)),
        _case("experiments.run_seeds", lambda df, network, seeds: _m("experiments").run_seeds(
                  df, network, seeds, epochs=2, hidden=2),
              {"df": df, "network": "MLP", "seeds": [0]}, {"df": "df", "network": "choice", "seeds": "seeds"}),
        _case("experiments.seed_summary", lambda results: _m("experiments").seed_summary(results), {"results": None},
              {"results": "results"}),
        _case("experiments.comparison_table", lambda results: _m("experiments").comparison_table(results),
              {"results": None}, {"results": "results"}),
        _case("experiments.fractions_table", lambda results: _m("experiments").fractions_table(results),
              {"results": None}, {"results": "results"}),
        _case("experiments.error_fractions", lambda errors, thresholds: _m("experiments").error_fractions(
                  errors, thresholds),
              {"errors": Q, "thresholds": (1e-5,)}, {"thresholds": "array1d"},
              exact={"errors": [[["1", "2"]], [[True, False]], [[1j]], [[NAN, 1.0]], np.zeros((0, 2)), None, "x"]}),
        _case("experiments.rbf_variant_runs", lambda df, seeds, neurons, spread: _m("experiments").rbf_variant_runs(
                  df, seeds, neurons=neurons, spread=spread),
              {"df": df, "seeds": [0], "neurons": 2, "spread": (2.0, 200.0)},
              {"df": "df", "seeds": "seeds", "neurons": "count", "spread": "spread_pair"}),
        _case("experiments.rbf_curves", lambda runs: _m("experiments").rbf_curves(runs), {"runs": None},
              {"runs": "results"}),
        _case("experiments.rbf_range_table", lambda curves, at: _m("experiments").rbf_range_table(curves, at),
              {"curves": None, "at": (14, 20)}, {"curves": "df"}),
        _case("experiments.rbf_plateau", lambda curves, after, until: _m("experiments").rbf_plateau(
                  curves, after, until), {"curves": pd.DataFrame(
                  [{"variant": "toolbox", "data": "real", "seed": 0, "neurons": n, "train MSE": 1.0 / n,
                    "repeat picks": 0} for n in range(1, 21)]), "after": 14, "until": 20},
              {"curves": "df", "after": "count", "until": "count"}),
        _case("experiments.performance_curves", lambda df, results, data: _m("experiments").performance_curves(
                  df, results, data), {"df": df, "results": None, "data": "normalized"},
              {"df": "df", "results": "results"}),
        _case("experiments.input_repeats", lambda x: _m("experiments").input_repeats(x), {"x": P}, {"x": "array2d"}),
        _case("experiments.rbf_range_verdicts", lambda table: _m("experiments").rbf_range_verdicts(table),
              {"table": None}, {"table": "df"}),
        _case("figures.fig_rbf_variants", lambda curves, paper: _m("figures").fig_rbf_variants(curves, paper),
              {"curves": None, "paper": {}}, {"curves": "df"}),
        _case("figures.fig_rbf_rounding", lambda runs, paper: _m("figures").fig_rbf_rounding(runs, paper),
              {"runs": None, "paper": {}}, {"runs": "df"}),
        _case("rounding.row_order", lambda n_rows, seed, draw: _m("rounding").row_order(n_rows, seed, draw),
              {"n_rows": 10, "seed": 0, "draw": 1}, {"n_rows": "count", "seed": "seed", "draw": "seed"}),
        _case("rounding.rounding_draw",
              lambda df, neurons, spread: _m("rounding").rounding_draw(df, False, 0, 1, neurons=neurons, spread=spread),
              {"df": _dataset(), "neurons": 3, "spread": 200.0}, {"neurons": "count", "spread": "positive"}),
        _case("members.member_dataset", lambda members, member, passive_leg: _m("members").member_dataset(
                  _stored(members), member, passive_leg=passive_leg),
              {"members": "MEMBERS", "member": "(32.93, 486.4, -35.13) #1", "passive_leg": "fixed"},
              {"members": "df", "member": "str", "passive_leg": "choice"}),
        _case("members.reconstruction_set", lambda cells, tolerance: _m("members").reconstruction_set(
                  _stored(cells), tolerance), {"cells": "CELLS", "tolerance": 100.0},
              {"cells": "df", "tolerance": "positive"}),
        _case("members.quantity_values", lambda runs, member, quantity, rows: _m("members").quantity_values(
                  _stored(runs), member, quantity, rows=rows),
              {"runs": "RUNS", "member": "(32.93, 486.4, -35.13) #1", "quantity": "MLP, real", "rows": "train"},
              {"runs": "df", "member": "str", "quantity": "choice", "rows": "choice"}),
        _case("members.member_verdicts", lambda runs, members, rows: _m("members").member_verdicts(
                  _stored(runs), members, rows=rows),
              {"runs": "RUNS", "members": ["(32.93, 486.4, -35.13) #1"], "rows": "test"},
              {"runs": "df", "members": "results", "rows": "choice"}),
        _case("members.run_member", lambda df, network, normalized, seed, option: _m("members").run_member(
                  df, network, normalized=normalized, seed=seed, option=option),
              {"df": _dataset(), "network": "MLP", "normalized": True, "seed": 0, "option": "mean"},
              {"df": "df", "network": "choice", "normalized": "bool", "seed": "seed", "option": "choice"}),
        _case("search.search_grid", lambda runs, seeds: _m("search").search_grid(_stored(runs), seeds=seeds),
              {"runs": "RUNS", "seeds": "shared"}, {"runs": "df", "seeds": "choice"}),
        _case("search.best_configurations", lambda grid, k: _m("search").best_configurations(_stored(grid), k),
              {"grid": "GRID", "k": 3}, {"grid": "df", "k": "count"}),
        _case("search.within_factor", lambda grid, factor: _m("search").within_factor(_stored(grid), factor),
              {"grid": "GRID", "factor": 2.0}, {"grid": "df", "factor": "positive"}),
        _case("search.search_finding", lambda grid, factor: _m("search").search_finding(_stored(grid), factor),
              {"grid": "GRID", "factor": 2.0}, {"grid": "df", "factor": "positive"}),
        _case("rounding.rounding_study",
              lambda df, seeds, n_draws: _m("rounding").rounding_study(df, seeds, n_draws, neurons=3, n_jobs=1),
              {"df": _dataset(), "seeds": [0], "n_draws": 1}, {"df": "df", "seeds": "seeds", "n_draws": "count0"}),
        _case("figures.fig2_mlp_diagram", lambda model, inputs: _m("figures").fig2_mlp_diagram(model, inputs),
              {"model": SCALED[0].model, "inputs": ("a", "b", "c")}, {"model": "callable"},
              exact={"model": [SCALED[1].model], "inputs": [("a",), None, (1, 2, 3)]}),
        _case("figures.fig3_rbf_diagram", lambda model, inputs: _m("figures").fig3_rbf_diagram(model, inputs),
              {"model": SCALED[1].model, "inputs": ("a", "b", "c")}, {"model": "callable"},
              exact={"model": [SCALED[0].model], "inputs": [("a",), None, (1, 2, 3)]}),
        _case("figures.mechanism_points", lambda pose, geometry, passive_leg: _m("figures").mechanism_points(
                  pose, geometry, passive_leg=passive_leg),
              {"pose": P[0], "geometry": G, "passive_leg": "fixed"},
              {"pose": "pose", "geometry": "geometry", "passive_leg": "choice"}),
        _case("figures.fig1_mechanism", lambda pose, geometry, passive_leg: _m("figures").fig1_mechanism(
                  pose, geometry, passive_leg=passive_leg),
              {"pose": P[0], "geometry": G, "passive_leg": "fixed"},
              {"pose": "pose", "geometry": "geometry", "passive_leg": "choice"}),
        _case("figures.fig1_mechanism_models", lambda pose, geometry: _m("figures").fig1_mechanism_models(pose, geometry),
              {"pose": P[0], "geometry": G}, {"pose": "pose", "geometry": "geometry"}),
        _case("figures.fig1_mechanism_panels", lambda panels: _m("figures").fig1_mechanism_panels(panels),
              {"panels": None}, {"panels": "panels"}),
        _case("figures.fig4_input_distribution", lambda poses: _m("figures").fig4_input_distribution(poses),
              {"poses": P}, {"poses": "poses"}),
        _fig5_6_case(CURVES, SCALED[0].model),
        _case("figures.fig7_error_histograms", lambda panels: _m("figures").fig7_error_histograms(panels),
              {"panels": None}, {"panels": "panels"}),
        _case("figures.fig_geometry_sweep", lambda table, paper: _m("figures").fig_geometry_sweep(table, paper),
              {"table": SWEEP, "paper": dict.fromkeys(SWEEP.columns[1:], 1.0)}, {"table": "df", "paper": "dict"}),
        _case("figures.save_figure", lambda fig, name: _m("figures").save_figure(fig, name),
              {"fig": FIGURE, "name": "x"}, {"fig": "callable", "name": "str"}, exact={"name": ["", "../x", ".x"]}),
        _case("figures.saved_png", lambda fig, path: _m("figures").saved_png(fig, path),
              {"fig": FIGURE, "path": Path("/tmp/tricept_fuzz/x.png")}, {"fig": "callable", "path": "path"}),
        _case("report.reproduction_table", lambda results: _m("report").reproduction_table(results),
              {"results": None}, {"results": "dict"}, allow_none=("results",)),
        _case("report.timing_table", lambda results: _m("report").timing_table(results),
              {"results": None}, {"results": "dict"}, allow_none=("results",)),
        _case("conditioning.homogeneous_jacobian", lambda poses, geometry, length, passive_leg: _m(
                  "conditioning").homogeneous_jacobian(poses, geometry, length=length, passive_leg=passive_leg),
              {"poses": P, "geometry": G, "length": 530.0, "passive_leg": "fixed"},
              {"poses": "poses", "geometry": "geometry", "length": "positive", "passive_leg": "choice"}),
        _case("conditioning.condition_numbers", lambda poses, geometry, length, passive_leg: _m(
                  "conditioning").condition_numbers(poses, geometry, length=length, passive_leg=passive_leg),
              {"poses": P, "geometry": G, "length": 530.0, "passive_leg": "fixed"},
              {"poses": "poses", "geometry": "geometry", "length": "positive", "passive_leg": "choice"}),
        _case("conditioning.condition_slices", lambda geometry, c_values, n_grid, length: _m(
                  "conditioning").condition_slices(geometry, c_values, n_grid, length=length),
              {"geometry": G, "c_values": None, "n_grid": 3, "length": 530.0},
              {"geometry": "geometry", "c_values": "array1d", "n_grid": "count", "length": "positive"},
              allow_none=("c_values",)),
        _case("conditioning.conditioning_summary", lambda poses, geometries, length: _m(
                  "conditioning").conditioning_summary(poses, geometries, length=length),
              {"poses": P, "geometries": {"m": G}, "length": 530.0},
              {"poses": "poses", "geometries": "dict", "length": "positive"}, exact={"geometries": [{"m": "x"}, {}]}),
        _case("conditioning.surrogate_pose_errors", lambda poses, geometry, models, length: _m(
                  "conditioning").surrogate_pose_errors(poses, geometry, models, length=length),
              {"poses": P, "geometry": G, "models": {"m": SCALED[0]}, "length": 530.0},
              {"poses": "poses", "geometry": "geometry", "models": "results", "length": "positive"},
              exact={"models": [{"x": 3}]}),
        _case("conditioning.error_bins", lambda per_pose, n_bins: _m("conditioning").error_bins(per_pose, n_bins),
              {"per_pose": None, "n_bins": 2}, {"per_pose": "df"}),
        _case("conditioning.error_correlations", lambda per_pose: _m("conditioning").error_correlations(per_pose),
              {"per_pose": None}, {"per_pose": "df"}),
        _case("conditioning.conditioning_study", lambda geometry_preset, n_box, n_grid, seed: _m(
                  "conditioning").conditioning_study(geometry_preset, n_box, n_grid, seed),
              {"geometry_preset": "paper_fit", "n_box": 10, "n_grid": 3, "seed": 0},
              {"geometry_preset": "choice", "n_box": "count", "n_grid": "count", "seed": "seed"}),
        _case("figures.fig_baselines", lambda tables, column: _m("figures").fig_baselines(tables, column),
              {"tables": {("paper_fit", "trajectory"): pd.DataFrame({"model": ["a"], "max |error| box [mm]": [1.0]})},
               "column": "max |error| box [mm]"}, {"tables": "dict"}, exact={"column": [None, 3, "nope"]}),
        _case("animation.mechanism_animation", lambda poses, geometry, n_frames, interval_ms:
              _m("animation").mechanism_animation(poses, geometry, n_frames=n_frames, interval_ms=interval_ms),
              {"poses": P, "geometry": G, "n_frames": 2, "interval_ms": 100},
              {"poses": "poses", "geometry": "geometry", "n_frames": "count", "interval_ms": "count"}),
        _case("animation.animation_html", lambda anim: _m("animation").animation_html(anim),
              {"anim": None}, {}, exact={"anim": [None, "html", 3]}),
        _case("animation.save_animation", lambda anim, name: _m("animation").save_animation(anim, name),
              {"anim": None, "name": "motion"}, {}, exact={"anim": [None, "html"]}),
        _case("animation.save_html", lambda html, name: _m("animation").save_html(html, name),
              {"html": "<script></script>", "name": "motion"}, {}, exact={"html": [None, 3, "no player"],
                                                                          "name": [None, "", "a/b", ".x", 3]}),
        _case("animation.show_player", lambda html, path, alt, caption: _m("animation").show_player(
                  html, path, alt=alt, caption=caption),
              {"html": '<img id="_anim_img0">', "path": Path("/tmp/tricept_fuzz/x.html"), "alt": "a", "caption": "c"},
              {}, exact={"html": [None, 3, "no player"], "path": [None, 3], "alt": [None, "", 3],
                         "caption": [None, " ", 3]}),
        _case("animation.offline_player", lambda html: _m("animation").offline_player(html),
              {"html": "<p></p>"}, {}, exact={"html": [None, 3, b"bytes"]}),
        _case("animation.motion_html", lambda geometry_preset, n_frames: _m("animation").motion_html(
                  geometry_preset, n_frames), {"geometry_preset": "paper_fit", "n_frames": 2},
              {"geometry_preset": "choice", "n_frames": "count"}),
        _case("verdicts.check_verdict", lambda verdict: _m("verdicts").check_verdict(verdict),
              {"verdict": "reproduced"}, {"verdict": "choice"}),  # the message names what the word is
        _case("verdicts.judge", lambda evidence: _m("verdicts").judge(evidence), {"evidence": {"kind": "definition"}},
              {}, exact={"evidence": [None, "x", {"kind": "guess"}, {"kind": "band", "printed": 1.0},
                                      {"kind": "share", "holds": []}, {"kind": "claim", "holds": 1}]}),
        _case("verdicts.band_side", lambda printed, runs: _m("verdicts").band_side(printed, runs),
              {"printed": 1.0, "runs": [0.5, 1.0, 1.5, 2.0]}, {"printed": "real", "runs": "seeds"}),
        _case("verdicts.side_phrase", lambda side: _m("verdicts").side_phrase(side), {"side": "inside"},
              {"side": "choice"}),
        _case("verdicts.band_verdict", lambda side, lo, hi: _m("verdicts").band_verdict(side, lo, hi),
              {"side": "inside", "lo": 1.0, "hi": 2.0}, {"side": "choice", "lo": "real", "hi": "real"}),
        _case("verdicts.claim_verdict", lambda holds: _m("verdicts").claim_verdict(holds), {"holds": True},
              {"holds": "bool"}),
        _case("sweeps.check_n_jobs", lambda n_jobs: _m("sweeps").check_n_jobs(n_jobs), {"n_jobs": 1},
              {}, exact={"n_jobs": NJOBS}),
        _case("sweeps.run_sweep", lambda func, tasks, n_jobs, backend: _m("sweeps").run_sweep(
                  func, tasks, n_jobs=n_jobs, backend=backend),
              {"func": dict, "tasks": [{}], "n_jobs": 1, "backend": None},
              {"func": "callable", "backend": "choice"},
              exact={"tasks": [None, 3, "x", [1]], "n_jobs": NJOBS}, allow_none=("n_jobs", "backend")),
        _case("sweeps.seed_runs", lambda df, network, seeds, n_jobs: _m("sweeps").seed_runs(
                  df, network, seeds, n_jobs=n_jobs, epochs=2, hidden=2),
              {"df": df, "network": "MLP", "seeds": [0], "n_jobs": 1},
              {"df": "df", "network": "choice", "seeds": "seeds"}, exact={"n_jobs": NJOBS}),
        _case("sensitivity.geometry_task", lambda geometry, network, normalized, seed, box: _m("sensitivity").geometry_task(
                  geometry, network, normalized, seed, box),
              {"geometry": G, "network": "MLP", "normalized": True, "seed": 0, "box": None},
              {"geometry": "geometry", "network": "choice", "normalized": "bool", "seed": "seed", "box": "poses"},
              allow_none=("box",)),
        _case("sensitivity.geometry_sweep", lambda n_points, seeds, n_box, n_jobs: _m("sensitivity").geometry_sweep(
                  n_points, seeds, n_box, n_jobs=n_jobs),
              {"n_points": 2, "seeds": (0,), "n_box": 10, "n_jobs": 1},
              {"n_points": "count", "seeds": "seeds", "n_box": "count"}, exact={"n_jobs": NJOBS}),
        _case("text.as_printed", lambda value: _m("text").as_printed(value), {"value": 1.5}, {},
              exact={"value": [None, [1], object(), 1j]}),
        _case("text.column_format", lambda values: _m("text").column_format(values), {"values": [1.0, 2.0]},
              {}, exact={"values": [["1", "2"], [True, False], [1j, 2.0], None, "x", np.zeros((2, 2))]}),
        _case("text.fixed", lambda decimals, sign: _m("text").fixed(decimals, sign=sign), {"decimals": 2, "sign": False},
              {"decimals": "count0", "sign": "bool"}),
        _case("book.markdown_table", lambda table, formats: _m("book").markdown_table(table, formats),
              {"table": SWEEP, "formats": None}, {"formats": "results"},
              exact={"table": [None, "x", np.zeros(3)], "formats": [{"nope": ".3f"}, {"a [mm]": 3}]},
              allow_none=("formats",)),
        _case("book.statistics_beside_printed", lambda ours, printed: _m("book").statistics_beside_printed(ours, printed),
              {"ours": _m("trajectory").statistics_table(np.hstack([P, Q])), "printed": _m("paper").TABLE1},
              {"ours": "df", "printed": "dict"}),
        _case("book.download_links", lambda paths, labels: _m("book").download_links(paths, labels),
              {"paths": [Path("/tmp/tricept_fuzz/x.png")], "labels": None}, {"paths": "path"},
              exact={"labels": [["a", "b"], 3, "x"]}, allow_none=("labels",)),
        _case("book.show_figure", lambda fig, path: _m("book").show_figure(fig, path),
              {"fig": FIGURE, "path": Path("/tmp/tricept_fuzz/x.png")}, {"fig": "callable", "path": "path"}),
        _case("readme.headline_markdown", lambda results: _m("readme").headline_markdown(results),
              {"results": None}, {"results": "dict"}, allow_none=("results",)),
        _case("readme.replace_block", lambda text, block: _m("readme").replace_block(text, block),
              {"text": f"{_m('readme').BEGIN}\nold\n{_m('readme').END}\n", "block": "new"},
              {"text": "str", "block": "str"}, exact={"text": ["no markers"]}),
        _case("readme.main", lambda argv: _m("readme").main(argv), {"argv": []}, {},
              exact={"argv": ["x", 3, ["--nope"]]}, skip="a command line; argparse reports its own errors"),
        _case("report.badge", lambda verdict: _m("report").badge(verdict), {"verdict": "reproduced"},
              {"verdict": "choice"}),
        _case("report.section_of", lambda item: _m("report").section_of(item), {"item": "Eq. (1)"}, {"item": "str"}),
        _case("report.verdict_counts", lambda table: _m("report").verdict_counts(table), {"table": None},
              {"table": "df"}),
        _case("report.summary_markdown", lambda table: _m("report").summary_markdown(table), {"table": None},
              {"table": "df"}),
        _case("report.to_markdown", lambda table: _m("report").to_markdown(table), {"table": SWEEP},
              {}, exact={"table": [None, "x", np.zeros(3), [[1, 2]]]}),
    ]
    return cases


#: Exported names that take no input to get wrong (constants, argument-free functions,
#: result containers); the fuzz suite checks only that they exist.
NO_INPUT = {
    "tricept_nb": {"ANGLE_LIMIT", "PASSIVE_LEG_MODELS", "PRESETS", "ForwardKinematicsResult"},
    "geometry": {"PASSIVE_LEG_MODELS", "PRESETS"},
    "kinematics": {"ANGLE_LIMIT", "ForwardKinematicsResult"},
    "trajectory": {"HOME", "WAYPOINTS", "DURATIONS", "Trajectory", "STROKES", "STROKE_SEGMENTS", "chapters_stroke_counts"},
    "data": {"INPUT_COLUMNS", "TARGET_COLUMNS", "PAPER_FIT_SHA256"},
    "reconstruction": {"EXTREME_NAMES", "START_GRID", "printed_extremes", "TABLE1_CELLS", "printed_medians"},
    "symbolic": {"theta", "psi", "a", "b", "c", "d", "rotation", "platform_matrix", "base_matrix",
                 "printed_joint_matrix", "printed_joint_product", "derived_joint_matrix",
                 "derived_joint_matrix_rotating", "printed_leg_lengths_squared", "leg_length_from_loop_closure",
                 "Erratum", "errata", "errata_table", "errata_markdown"},
    "cache": {"code_fingerprint", "library_versions", "numeric_environment", "CacheWarning", "LIBRARIES"},
    "provenance": {"current_context", "read_manifest", "commit", "finish", "discard"},
    "threads": {"one_blas_thread"},
    "experiments": {"Split", "RunResult", "SECTION_4_4_CLAIMS", "RBF_VARIANTS"},
    "report": {"chapter_results", "figure_manifest_markdown", "BADGES", "rule_markdown", "HEADLINE", "FITTED_CELLS",
               "MSE_USED", "SUMMARY_GROUPS", "BREAKPOINT_EPOCHS"},
    "paper": {"CITATION", "DOI", "N_SAMPLES", "THETA_RANGE", "PSI_RANGE", "C_RANGE", "WORKSPACE", "TABLE1",
              "TABLE2", "TABLE_COLUMNS", "TABLE_ROWS", "GOAL_ERROR", "MLP", "RBF", "ERROR_FRACTIONS"},
    "paths": {"build_dir", "figures_dir", "data_dir", "PACKAGE_DIR", "ROOT"},
    "rbf": {"RADBAS_HALF", "CANDIDATES", "SELECTIONS", "SOLVERS", "NEWRB_PARAMS"},
    "bench": {"LM_GRAM_TARGET"},
    "members": {"STARTS", "SEEDS", "TOLERANCE", "MEDIAN_TARGET_MM", "SCALINGS", "ROWS", "QUANTITIES", "MEMBERS_CSV",
                "RUNS_CSV", "CHAPTERS_MEMBER", "PLATEAU_CLAIM"},
    "search": {"SEED_MODES", "CONFIG"},
    "mlp": {"JACOBIAN_SCALINGS", "MU_FLOOR", "LM_PARAMS", "DENSE_SUMMATIONS"},
    "validation": {"MAX_SAMPLES", "ParameterTypeError"},
    "speed": set(),
    "verdicts": {"REPRODUCED", "DIFFERS", "WRONG", "NOT_TESTABLE", "USED", "MATCHED", "VERDICTS", "KINDS", "RULE",
                 "BAND", "MAX_BAND_RATIO"},
    "sweeps": {"BACKENDS"},
    "conditioning": {"CHARACTERISTIC_LENGTH"},
    "book": {"SYMBOLS"},
    "text": {"MISSING"},
    "scaled": {"RBF_FOLDED"},
    "timing": {"MAX_REPEAT"},
    "readme": {"BEGIN", "END"},
    "animation": {"MAX_FRAMES"},
    "notebook": {"ParameterError", "DEFAULT_TIMEOUT_S"},
}

#: Functions that turn the package's own result tables into the chapters' sentences. No user
#: calls them with data of their own; each module's tests feed them results on both sides of every
#: threshold the sentence turns on.
FROM_RESULTS = {
    "forward": {"fk_findings"},
    "sensitivity": {"geometry_findings"},
    "baselines": {"box_verdict", "trajectory_findings"},
    "speed": {"speed_verdict"},
    "conditioning": {"conditioning_finding", "conditioning_verdict"},
    "animation": {"passive_leg_finding"},
    "text": {"word_list"},
    "reconstruction": {"median_bound_finding"},
    "report": {"equation_rows", "table_rows", "network_ranges", "toolbox_repeats", "rbf_rows", "beyond_rows",
               "reconstruction_frequencies",
               "report_rows", "headline_table"},
    "experiments": {"fraction_holds", "scaling_table"},
    "scaled": {"free_variables", "rbf_rounding_bound"},
    "members": {"fit_members", "read_members", "check_members", "member_geometry", "member_cells", "unreachable_cells",
                "judged_members",
                "set_finding", "rbf_on_all_rows", "member_runs", "write_members", "read_runs", "check_runs",
                "verdict_frequencies", "verdict_sentences", "share_verdicts", "share_frequencies"},
    "search": {"ratio_table", "frontier", "recompute_configuration"},
    "rounding": {"distribution_table", "paper_side", "side_verdict", "seed_spread", "repeat_pick_summary",
                 "plateau_distribution", "plateau_flags", "distribution_sentence", "distribution_verdicts", "plateau_holds",
                 "plateau_sentence", "repeat_pick_sentence", "draws_phrase"},
}
NO_INPUT.update({
    "forward": {"MACHINING_ACCURACY_MM"},
    "baselines": {"PAPER_NETWORKS"},
    "conditioning": NO_INPUT["conditioning"] | {"ILL_CONDITIONED", "WELL_CONDITIONED"},
    "rounding": {"N_DRAWS", "N_JOBS", "QUANTILES", "PAPER_AT"},
})

MODULES = ("geometry", "kinematics", "trajectory", "data", "reconstruction", "forward", "sensitivity",
           "baselines", "speed", "bench", "symbolic", "widgets", "notebook", "cache", "provenance",
           "experiments", "figures", "report", "paper", "paths", "rbf", "mlp", "validation", "verdicts",
           "sweeps", "book", "readme", "conditioning", "animation", "rounding", "text", "scaled", "workspace", "timing",
           "members", "search")


def classify(case: Case, param: str, value) -> tuple[str, str]:
    """Call ``case`` with ``param=value`` and the other arguments valid; (class, detail)."""
    kwargs = dict(case.valid)
    kwargs[param] = value
    old = signal.signal(signal.SIGALRM, _alarm)
    signal.setitimer(signal.ITIMER_REAL, case.limit)
    try:
        import warnings

        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore")
            out = case.call(**kwargs)
    except Hang:
        return "hang", ""
    except (ValueError, TypeError) as exc:
        text = str(exc)
        return ("clear" if param in text else "internal"), f"{type(exc).__name__}: {text[:150]}"
    except Exception as exc:  # noqa: BLE001 — classifying every outcome is the point
        return "other", f"{type(exc).__name__}: {str(exc)[:150]}"
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)
    try:
        import matplotlib.pyplot as plt

        plt.close("all")
    except ImportError:
        pass
    return ("nan" if _has_nonfinite(out) else "accepted"), repr(out)[:100]


def _has_nonfinite(out) -> bool:
    try:
        arr = np.asarray(out, dtype=float)
        return not np.all(np.isfinite(arr))
    except (TypeError, ValueError):
        if isinstance(out, tuple):
            return any(_has_nonfinite(o) for o in out)
        return False


def _bad_for(case: Case, kinds: dict) -> list[tuple[str, object]]:
    pairs = [(p, v) for p, kind in case.bad.items() for v in kinds[kind]
             if not (v is None and p in case.allow_none)]
    pairs += [(p, v) for p, values in case.exact.items() for v in values]
    return pairs


_CASES: list[Case] | None = None


def _cases() -> list[Case]:
    global _CASES
    if _CASES is None:
        Path("/tmp/tricept_fuzz").mkdir(exist_ok=True)
        Path("/tmp/tricept_fuzz/not_a_dataset.csv").write_text("a,b\n1,2\n")
        Path("/tmp/tricept_fuzz/x.png").write_bytes(b"png")
        _CASES = build_cases()
        _m("data").write_dataset(_dataset(), "/tmp/tricept_fuzz/d.csv")
    return _CASES


def _case_ids():
    return [c.name for c in _cases()]


@pytest.fixture(scope="module")
def kinds():
    return _bad_values()


@pytest.fixture(autouse=True)
def _isolated_build(tmp_path, monkeypatch):
    monkeypatch.setenv("TRICEPT_BUILD", str(tmp_path))


@pytest.mark.parametrize("case", _cases(), ids=_case_ids())
def test_bad_input_gives_a_clear_error(case, kinds):
    if case.skip:
        pytest.skip(case.skip)
    if not _exists(case):
        pytest.skip(f"{case.name} is not in this version")
    pairs = _bad_for(case, kinds)

    @settings(max_examples=min(len(pairs), 25), deadline=None, database=None,
              suppress_health_check=list(HealthCheck))
    @given(st.sampled_from(range(len(pairs))))
    def check(i):
        param, value = pairs[i]
        outcome, detail = classify(case, param, value)
        assert outcome == "clear", f"{case.name}({param}={value!r}): {outcome} — {detail}"

    check()


@pytest.mark.parametrize("module", ("tricept_nb", *MODULES))
def test_every_exported_name_is_covered(module):
    mod = importlib.import_module(module) if module == "tricept_nb" else _m(module)
    covered = {c.name.split(".", 1)[1].split(".")[0] for c in _cases() if c.name.startswith(f"{module}.")}
    if module == "tricept_nb":
        covered = {c.name.split(".")[1] for c in _cases()}
    missing = set(mod.__all__) - covered - NO_INPUT.get(module, set()) - FROM_RESULTS.get(module, set())
    assert not missing, f"{module}: exported names without a fuzz case: {sorted(missing)}"


def main() -> None:
    import os
    import tempfile

    # Never touch the real build folder: pruning, figures and caches go to a scratch one.
    os.environ["TRICEPT_BUILD"] = tempfile.mkdtemp(prefix="tricept-fuzz-")
    kinds = _bad_values()
    totals, per_case = Counter(), {}
    for case in _cases():
        if case.skip:
            continue
        counts = Counter()
        for param, value in _bad_for(case, kinds):
            outcome, detail = classify(case, param, value)
            if outcome == "other" and detail.startswith("AttributeError: module 'tricept_nb"):
                outcome = "absent"  # an older version without this name
            counts[outcome] += 1
            if outcome != "clear" and "-v" in sys.argv:
                print(f"  {case.name}({param}={value!r:.60}): {outcome} — {detail}")
        totals.update(counts)
        per_case[case.name] = counts
    if "-v" in sys.argv:
        for name, counts in per_case.items():
            print(f"{name}: {dict(counts)}")
    print(f"{sum(totals.values()) - totals['absent']} calls:",
          {k: totals[k] for k in ("clear", "internal", "other", "nan", "accepted", "hang")},
          f"({totals['absent']} of names this version lacks)")


if __name__ == "__main__":
    main()
