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
import re as _re
import warnings as _warnings

import numpy as _np

try:
    from . import _cdpr
except ImportError as _error:
    # Without the native half Python would only say "partially initialized module (circular
    # import)": say what is missing and how to make it.
    _here = _os.path.dirname(_os.path.abspath(__file__))
    _built = [f for f in _os.listdir(_here) if f.startswith("_cdpr.") and not f.endswith(".pyi")]
    if not _built:
        raise ImportError(
            f"cdpr: the native module cdpr._cdpr is not built in {_here}: build it with "
            "`cmake --build build --target cdpr_python` (needs pybind11-dev and python3-dev; "
            "scripts/paper-study.sh and scripts/build.sh build it), see docs/python.md") from None
    import sys as _sys
    raise ImportError(
        f"cdpr: {_os.path.join(_here, _built[0])} does not load in this Python "
        f"({_sys.executable}, {_sys.version.split()[0]}): {_error}. It is built for the "
        "interpreter CMake found (Debian's /usr/bin/python3 by default; -DPython3_EXECUTABLE=... "
        "picks another), see docs/python.md") from None
from ._cdpr import (  # noqa: F401  (re-exported)
    Controller,
    InputError,
    InputTypeError,
    Plant,
    Robot,
    Scenario,
    State,
    Trajectory,
    __version__,
    capacity_margin,
    catenary,
    controller_names,
    forward_kinematics,
    make_controller,
    make_plant,
    make_trajectory,
    workspace,
)
from .timeseries import parse_timeseries as _parse_timeseries

__all__ = [
    "Controller", "InputError", "InputTypeError", "PlausibilityWarning", "Plant", "PreflightWarning", "Robot", "Run", "Scenario", "State", "Trajectory",
    "capacity_margin", "catenary", "controller_names", "forward_kinematics", "import_caspr", "load_robot", "load_scenario", "make_controller", "make_plant",
    "make_trajectory", "preflight", "robot_from_dict", "scenario_from_dict", "simulate", "workspace",
]

# The inspect keys whose values are arrays (the rest are a name, numbers and flags).
_INSPECT_ARRAYS = ("pose", "lengths", "wrench_matrix", "mass_matrix", "gravity_wrench",
                   "static_tensions", "unit_vectors", "leaving_points", "wrap_angles")
# Integer arrays: the closest pair of cables (1-based, as the CLI prints it).
_INSPECT_INDEX_ARRAYS = ("closest_cables",)


def _inspect(self, pose):
    """What `cdpr inspect` prints at pose [x y z roll pitch yaw] (m, rad), as a dict: the same
    keys, arrays as numpy arrays (lengths m, wrench_matrix (6, m), mass_matrix (6, 6) about the
    reference point, gravity_wrench N and N·m, static_tensions N, unit_vectors (3, m),
    min_cable_clearance m and closest_cables (2,) 1-based; with pulleys leaving_points (3, m) and
    wrap_angles rad)."""
    out = _json.loads(self.inspect_json(pose))
    for key in _INSPECT_ARRAYS:
        if key in out:  # leaving_points and wrap_angles only for a robot with pulleys
            out[key] = _np.asarray(out[key], dtype=_np.float64)
    for key in _INSPECT_INDEX_ARRAYS:
        if key in out:
            out[key] = _np.asarray(out[key], dtype=_np.int64)
    return out


Robot.inspect = _inspect


# A number as a YAML 1.2 file writes it (what cdpr's loader reads as a number unquoted). PyYAML
# follows YAML 1.1 and returns some of these as strings: 6.0e9 and 7e-04 need a "." and a sign
# there. Such strings are passed on as the numbers they spell, exactly as the file loader reads
# the same text in a file.
_YAML12_NUMBER = _re.compile(r"[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?")


def _yaml_text(value, path):
    """Flow-style YAML (JSON, but numeric strings unquoted and non-finite floats as .nan/.inf, for
    the loader to name the field) of a dict of the fields of a file."""
    if isinstance(value, dict):
        return "{" + ", ".join(_json.dumps(str(k), ensure_ascii=False) + ": " + _yaml_text(v, f"{path}.{k}")
                               for k, v in value.items()) + "}"
    if isinstance(value, _np.ndarray):
        value = value.tolist()
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_yaml_text(v, f"{path}[{i}]") for i, v in enumerate(value)) + "]"
    if isinstance(value, _np.generic):
        value = value.item()
    if value is None or isinstance(value, bool):
        return _json.dumps(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if value != value:
            return ".nan"
        if value in (float("inf"), float("-inf")):
            return ".inf" if value > 0 else "-.inf"
        return repr(value)
    if isinstance(value, str):
        return value if _YAML12_NUMBER.fullmatch(value) else _json.dumps(value, ensure_ascii=False)
    if isinstance(value, _os.PathLike):
        return _json.dumps(_os.fspath(value), ensure_ascii=False)
    raise InputError(f"{path}: got a {type(value).__name__}; expected a number, string, list or dict")


def _text_of(data, what):
    if not isinstance(data, dict):
        raise TypeError(f"{what}: expected a dict, got {type(data).__name__}")
    # Flow YAML is read by the same loader as a file: a dict is validated exactly as a file.
    return _yaml_text(data, what)


class PlausibilityWarning(UserWarning):
    """A legal value that is most likely a unit slip (a frame of kilometres, a yaw of 30 rad): the
    CLI's `cdpr: warning: FILE: FIELD: ... (did you mean ...?)` lines."""


def _warn_plausibility(pairs):
    for file, message in pairs:
        _warnings.warn(f"{file}: {message}", PlausibilityWarning, stacklevel=3)


def _checked_robot(robot, file):
    _warn_plausibility(_cdpr.plausibility_warnings(robot, file))
    return robot


def _checked_scenario(scenario):
    _warn_plausibility(_cdpr.plausibility_warnings(scenario))
    return scenario


def load_robot(path):
    """Loads a robot file (YAML). Raises InputError for a bad file; likely unit slips (a frame in
    millimetres, ...) are issued as PlausibilityWarning."""
    path = _os.fspath(path)
    return _checked_robot(_cdpr.load_robot(path), path)


def load_scenario(path):
    """Loads a scenario file (YAML). Raises InputError for a bad file; likely unit slips (angles in
    degrees, a robot in millimetres) are issued as PlausibilityWarning."""
    return _checked_scenario(_cdpr.load_scenario(_os.fspath(path)))


def import_caspr(bodies, cables, cable_set="", tension_min=None):
    """A robot from a CASPR model (BODIES.xml, CABLES.xml, a cable set; default the file's
    default_cable_set), as `cdpr import caspr`. tension_min (N) replaces every cable's lower
    limit, as --tension-min (CASPR's force_min 0 makes an elastic cable start slack). Raises
    InputError for a model cdpr cannot represent."""
    robot, notes = _cdpr.import_caspr(_os.fspath(bodies), _os.fspath(cables), cable_set,
                                      tension_min=tension_min)
    for line in notes:  # "CABLES.xml: ...: force_min: 0 N ... (did you mean ...?)"
        _warnings.warn(line, PlausibilityWarning, stacklevel=2)
    return _checked_robot(robot, _os.fspath(cables))


def robot_from_dict(data, name="<dict>"):
    """A robot from a dict with the fields of a robot file (docs/interfaces.md), e.g. what
    yaml.safe_load gives for one (numeric strings such as PyYAML's "6.0e9" count as the numbers
    they spell, as in the file). Raises InputError naming the field for bad content."""
    return _checked_robot(_cdpr.parse_robot(_text_of(data, name), name), name)


def scenario_from_dict(data, base_dir=".", name="<dict>"):
    """A scenario from a dict with the fields of a scenario file (e.g. yaml.safe_load of one,
    numeric strings read as in the file); a relative `robot` path resolves against base_dir.
    Raises InputError naming the field for bad content."""
    return _checked_scenario(_cdpr.parse_scenario(_text_of(data, name), name, _os.fspath(base_dir)))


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


class PreflightWarning(UserWarning):
    """What the pre-flight check warns of (a thin tension margin, a cable that may go slack, a
    refused task run anyway with preflight=False): the CLI's `cdpr: warning:` lines."""


def preflight(scenario):
    """The pre-flight check of `cdpr simulate` (the one policy of every entry point): a dict with
    refused (bool), refusal (the one-line reason, or ""), warnings (lines) and summary."""
    if not isinstance(scenario, Scenario):
        raise TypeError(f"scenario: expected a cdpr.Scenario, got {type(scenario).__name__}")
    return _cdpr.preflight(scenario)


def simulate(scenario, controller, preflight=True):
    """Runs `scenario` (a Scenario) with the named controller ("pid_plus", "smc" or "mpc"), exactly
    as `cdpr simulate` does, and returns a Run. The run releases the GIL (run several in a thread
    pool) and Ctrl-C stops it with KeyboardInterrupt.

    First the pre-flight check, as the CLI's: a task it refuses (e.g. a goal where the static
    wrench is infeasible) raises InputError with the CLI's line and nothing runs; its warnings
    are issued as PreflightWarning. preflight=False runs a refused task anyway (the CLI's
    --force), with the refusal as a PreflightWarning."""
    if not isinstance(scenario, Scenario):
        raise TypeError(f"scenario: expected a cdpr.Scenario, got {type(scenario).__name__}")
    if not isinstance(controller, str):
        raise TypeError(f"controller: expected a controller name (str), got {type(controller).__name__}")
    if controller not in scenario.controllers:
        _cdpr.make_controller(scenario, controller)  # the library's InputError for the name
    decision = _cdpr.preflight(scenario)
    for line in decision["warnings"]:
        _warnings.warn(f"{scenario.path}: {line}", PreflightWarning, stacklevel=2)
    if decision["refused"]:
        if preflight:
            raise InputError(f"{scenario.path}: {decision['refusal']} (preflight=False runs it anyway)")
        _warnings.warn(f"{scenario.path}: {decision['refusal']}; running anyway (preflight=False)",
                       PreflightWarning, stacklevel=2)
    metrics_json, timeseries_csv = _cdpr.run_scenario(scenario, controller)
    return Run(metrics_json, timeseries_csv)
