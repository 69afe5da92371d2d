"""cdpr: modelling, simulation and control of cable-driven parallel robots, from Python.

Units are SI throughout: m, rad, s, N, kg. Poses are [x, y, z, roll, pitch, yaw] (m, rad; the
rotation is R = Rz(yaw)·Ry(pitch)·Rx(roll)), twists [ṗ; ω] (m/s, rad/s, world frame).

    robot = cdpr.load_robot("robots/hephaestus_standin.yaml")
    robot.inspect([0, 0, 1, 0, 0, 0])["static_tensions"]
    run = cdpr.simulate(cdpr.load_scenario("scenarios/paper_disturbance.yaml"), "mpc")
    run.metrics["max_translation_error"], run.timeseries["e_trans"]

See docs/python.md for a walkthrough (including stepping a controller in your own loop).
"""
import json as _json
import os as _os

import numpy as _np

from . import _cdpr
from ._cdpr import (  # noqa: F401  (re-exported)
    Controller,
    InputError,
    Plant,
    Robot,
    Scenario,
    State,
    Trajectory,
    capacity_margin,
    catenary,
    controller_names,
    import_caspr,
    load_robot,
    load_scenario,
    make_controller,
    make_plant,
    make_trajectory,
    workspace,
)
from .timeseries import parse_timeseries as _parse_timeseries

__all__ = [
    "Controller", "InputError", "Plant", "Robot", "Run", "Scenario", "State", "Trajectory",
    "capacity_margin", "catenary", "controller_names", "import_caspr", "load_robot", "load_scenario", "make_controller", "make_plant",
    "make_trajectory", "robot_from_dict", "scenario_from_dict", "simulate", "workspace",
]

# The inspect keys whose values are arrays (the rest are a name, numbers and flags).
_INSPECT_ARRAYS = ("pose", "lengths", "wrench_matrix", "mass_matrix", "gravity_wrench",
                   "static_tensions", "unit_vectors")


def _inspect(self, pose):
    """What `cdpr inspect` prints at pose [x y z roll pitch yaw] (m, rad), as a dict: the same
    keys, arrays as numpy arrays (lengths m, wrench_matrix (6, m), mass_matrix (6, 6) about the
    reference point, gravity_wrench N and N·m, static_tensions N, unit_vectors (3, m))."""
    out = _json.loads(self.inspect_json(pose))
    for key in _INSPECT_ARRAYS:
        out[key] = _np.asarray(out[key], dtype=_np.float64)
    return out


Robot.inspect = _inspect


def _text_of(data, what):
    if not isinstance(data, dict):
        raise TypeError(f"{what}: expected a dict, got {type(data).__name__}")
    try:
        # JSON is YAML: the file loaders validate a dict exactly as they validate a file.
        return _json.dumps(data, allow_nan=False, default=_plain)
    except (TypeError, ValueError) as e:
        raise InputError(f"{what}: {e}") from None


def _plain(value):
    if isinstance(value, _np.ndarray):
        return value.tolist()
    if isinstance(value, _np.generic):
        return value.item()
    raise TypeError(f"Object of type {type(value).__name__} is not a number, string, list or dict")


def robot_from_dict(data, name="<dict>"):
    """A robot from a dict with the fields of a robot file (docs/interfaces.md). Raises InputError
    naming the field for bad content."""
    return _cdpr.parse_robot(_text_of(data, name), name)


def scenario_from_dict(data, base_dir=".", name="<dict>"):
    """A scenario from a dict with the fields of a scenario file; a relative `robot` path resolves
    against base_dir. Raises InputError naming the field for bad content."""
    return _cdpr.parse_scenario(_text_of(data, name), name, _os.fspath(base_dir))


class Run:
    """One closed-loop run: .metrics (dict, the keys of metrics.json) and .timeseries (dict,
    column of timeseries.csv -> numpy array, one row per control sample)."""

    def __init__(self, metrics_json, timeseries_csv):
        self.metrics = _json.loads(metrics_json)
        self.timeseries = _parse_timeseries(timeseries_csv)
        self.metrics_json = metrics_json
        self.timeseries_csv = timeseries_csv

    @property
    def complete(self):
        """True when the run reached its end (else it diverged; the record is partial)."""
        return bool(self.metrics["complete"])

    def dataframe(self):
        """The time series as a pandas DataFrame (needs pandas)."""
        try:
            import pandas
        except ImportError as e:
            raise ImportError("Run.dataframe() needs pandas (apt-get install python3-pandas)") from e
        return pandas.DataFrame(self.timeseries)

    def __repr__(self):
        return (f"<cdpr.Run {self.metrics['controller']}: {self.metrics['status']}, "
                f"{self.metrics['samples']} samples>")


def simulate(scenario, controller):
    """Runs `scenario` (a Scenario) with the named controller ("pid_plus", "smc" or "mpc"), exactly
    as `cdpr simulate` does, and returns a Run. The run releases the GIL (run several in a thread
    pool) and Ctrl-C stops it with KeyboardInterrupt."""
    if not isinstance(scenario, Scenario):
        raise TypeError(f"scenario: expected a cdpr.Scenario, got {type(scenario).__name__}")
    if not isinstance(controller, str):
        raise TypeError(f"controller: expected a controller name (str), got {type(controller).__name__}")
    metrics_json, timeseries_csv = _cdpr.run_scenario(scenario, controller)
    return Run(metrics_json, timeseries_csv)
