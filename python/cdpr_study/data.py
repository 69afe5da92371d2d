"""Loading and validating the folder that `cdpr compare` writes.

Layout (see docs/interfaces.md and the `cdpr compare` documentation):
  DIR/scenario.json                 the scenario as the C++ side resolved it
  DIR/metrics.csv                   one row per controller
  DIR/<controller>/timeseries.csv   one row per control sample
  DIR/<controller>/metrics.json     the contract's metrics plus status/complete/stop_time

Every problem is reported as a StudyInputError whose message is one line naming the file, the
field and what is wrong, so that the command line can print it as is.
"""

import csv
import json
import math
import os
from dataclasses import dataclass, field

import numpy as np

from .units import set_controller_labels

#: The scalar metric keys of the contract, in the order of the paper's Fig. 4 and metrics.json.
SCALAR_METRICS = (
    "max_translation_error",
    "rms_translation_error",
    "max_rotation_error",
    "rms_rotation_error",
    "max_tension",
    "min_tension",
    "max_tension_rate",
    "max_rms_tension_rate",
    "energy",
)

POSE_AXES = ("x", "y", "z", "roll", "pitch", "yaw")


class StudyInputError(Exception):
    """A missing, unreadable or inconsistent input file; the message is one line."""

    def __init__(self, path, message):
        super().__init__(f"{path}: {message}")
        self.path = path


@dataclass
class Disturbance:
    start: float  # s
    duration: float  # s
    wrench: list  # [N, N, N, N·m, N·m, N·m], world frame, at the platform reference point


@dataclass
class Scenario:
    path: str  # the scenario file as given to `cdpr compare`
    name: str  # its base name without extension (the report's title)
    robot_path: str
    robot_name: str
    num_cables: int
    mass: object  # kg, or None when scenario.json does not say
    control_period: float  # s
    tension_min: object  # N, a float or a list of one per cable
    tension_max: object  # N, a float or a list of one per cable
    max_tension_rate: object  # N/s or None (no MPC in the scenario)
    disturbances: list
    trajectory: dict
    controllers: dict
    assumptions: list
    controller_labels: dict = field(default_factory=dict)  # the C++ registry: name -> label

    @property
    def tension_min_all(self):
        """Smallest lower tension bound over the cables, N."""
        return float(min(self.tension_min)) if isinstance(self.tension_min, list) else float(self.tension_min)

    @property
    def tension_max_all(self):
        """Largest upper tension bound over the cables, N."""
        return float(max(self.tension_max)) if isinstance(self.tension_max, list) else float(self.tension_max)


@dataclass
class Run:
    """One controller's results."""

    controller: str
    columns: dict  # column name -> 1-D float array (only the contract's columns)
    tensions: np.ndarray  # N samples x m cables, N
    metrics_json: dict
    metrics_row: dict  # column of metrics.csv -> the text exactly as written there
    metrics: dict  # column of metrics.csv -> float (from metrics_row)
    complete: bool
    status: str
    stop_time: float
    #: With an elastic plant: N samples x m tensions the cables really carried at the platform (the
    #: timeseries' cable_tension_i columns), else None. Figures show these, not the commands.
    cable_tensions: object = None

    @property
    def time(self):
        return self.columns["t"]

    @property
    def shown_tensions(self):
        """The cables' own tensions when the run has them, else the commands."""
        return self.cable_tensions if self.cable_tensions is not None else self.tensions


@dataclass
class Study:
    directory: str
    scenario: Scenario
    metrics_columns: list  # header of metrics.csv after "controller", in file order
    runs: dict = field(default_factory=dict)  # controller -> Run, in metrics.csv order

    @property
    def controllers(self):
        return list(self.runs)


def _read_text(path):
    try:
        with open(path, "r", encoding="utf-8", newline="") as handle:
            return handle.read()
    except FileNotFoundError:
        raise StudyInputError(path, "file not found") from None
    except (OSError, UnicodeDecodeError) as error:
        raise StudyInputError(path, f"cannot read ({error.__class__.__name__}: {error})") from None


def _read_json_object(path):
    text = _read_text(path)
    try:
        value = json.loads(text)
    except json.JSONDecodeError as error:
        raise StudyInputError(path, f"not valid JSON (line {error.lineno}: {error.msg})") from None
    if not isinstance(value, dict):
        raise StudyInputError(path, "expected a JSON object at the top level")
    return value


def _number(path, field_name, value, allow_none=False, positive=False, non_negative=False):
    if value is None and allow_none:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise StudyInputError(path, f"field '{field_name}': {value!r} is not a number")
    value = float(value)
    if not math.isfinite(value):
        raise StudyInputError(path, f"field '{field_name}': {value!r} is not finite")
    if positive and value <= 0.0:
        raise StudyInputError(path, f"field '{field_name}': {value!r} must be > 0")
    if non_negative and value < 0.0:
        raise StudyInputError(path, f"field '{field_name}': {value!r} must be >= 0")
    return value


def _bound(path, field_name, value, num_cables):
    """A tension bound: one number, or a list of one per cable."""
    if isinstance(value, list):
        if len(value) != num_cables:
            raise StudyInputError(
                path, f"field '{field_name}': {len(value)} values, expected 1 or num_cables = {num_cables}"
            )
        return [_number(path, f"{field_name}[{i}]", v) for i, v in enumerate(value)]
    return _number(path, field_name, value)


def load_scenario(directory):
    path = os.path.join(directory, "scenario.json")
    raw = _read_json_object(path)
    for key in ("num_cables", "control_period", "tension_min", "tension_max"):
        if key not in raw:
            raise StudyInputError(path, f"missing field '{key}'")
    num_cables = raw["num_cables"]
    if isinstance(num_cables, bool) or not isinstance(num_cables, int) or num_cables < 1:
        raise StudyInputError(path, f"field 'num_cables': {num_cables!r} is not a positive integer")
    control_period = _number(path, "control_period", raw["control_period"], positive=True)
    tension_min = _bound(path, "tension_min", raw["tension_min"], num_cables)
    tension_max = _bound(path, "tension_max", raw["tension_max"], num_cables)
    rate = _number(path, "max_tension_rate", raw.get("max_tension_rate"), allow_none=True, positive=True)

    disturbances = []
    raw_disturbances = raw.get("disturbances", [])
    if not isinstance(raw_disturbances, list):
        raise StudyInputError(path, "field 'disturbances': expected a list")
    for i, item in enumerate(raw_disturbances):
        where = f"disturbances[{i}]"
        if not isinstance(item, dict):
            raise StudyInputError(path, f"field '{where}': expected an object")
        for key in ("start", "duration", "wrench"):
            if key not in item:
                raise StudyInputError(path, f"field '{where}': missing '{key}'")
        wrench = item["wrench"]
        if not isinstance(wrench, list) or len(wrench) != 6:
            raise StudyInputError(path, f"field '{where}.wrench': expected a list of 6 numbers")
        disturbances.append(
            Disturbance(
                start=_number(path, f"{where}.start", item["start"]),
                duration=_number(path, f"{where}.duration", item["duration"], non_negative=True),
                wrench=[_number(path, f"{where}.wrench[{j}]", w) for j, w in enumerate(wrench)],
            )
        )
    disturbances.sort(key=lambda d: d.start)

    trajectory = raw.get("trajectory", {})
    controllers = raw.get("controllers", {})
    assumptions = raw.get("assumptions", [])
    if not isinstance(trajectory, dict):
        raise StudyInputError(path, "field 'trajectory': expected an object")
    if not isinstance(controllers, dict):
        raise StudyInputError(path, "field 'controllers': expected an object")
    if not isinstance(assumptions, list) or not all(isinstance(a, str) for a in assumptions):
        raise StudyInputError(path, "field 'assumptions': expected a list of strings")
    labels = raw.get("controller_labels", {})
    if not isinstance(labels, dict) or not all(isinstance(v, str) for v in labels.values()):
        raise StudyInputError(path, "field 'controller_labels': expected an object of strings")

    scenario_path = raw.get("scenario")
    scenario_path = scenario_path if isinstance(scenario_path, str) and scenario_path else ""
    base = os.path.basename(scenario_path) if scenario_path else os.path.basename(os.path.abspath(directory))
    name = os.path.splitext(base)[0] or base
    robot = raw.get("robot")
    robot_name = raw.get("robot_name")
    return Scenario(
        path=scenario_path,
        name=name,
        robot_path=robot if isinstance(robot, str) else "",
        robot_name=robot_name if isinstance(robot_name, str) else "",
        num_cables=num_cables,
        mass=_number(path, "mass", raw.get("mass"), allow_none=True, positive=True),
        control_period=control_period,
        tension_min=tension_min,
        tension_max=tension_max,
        max_tension_rate=rate,
        disturbances=disturbances,
        trajectory=trajectory,
        controllers=controllers,
        assumptions=assumptions,
        controller_labels=labels,
    )


def _parse_float(path, line, column, text):
    try:
        return float(text)
    except ValueError:
        raise StudyInputError(path, f"line {line}, column '{column}': {text!r} is not a number") from None


def load_metrics_csv(directory):
    """Returns (metric column names after 'controller', {controller: {column: text}})."""
    path = os.path.join(directory, "metrics.csv")
    rows = list(csv.reader(_read_text(path).splitlines()))
    rows = [r for r in rows if any(cell.strip() for cell in r)]
    if not rows:
        raise StudyInputError(path, "empty file (expected a header and a row per controller)")
    header = [cell.strip() for cell in rows[0]]
    if not header or header[0] != "controller":
        raise StudyInputError(path, "line 1: the first column must be 'controller'")
    if len(set(header)) != len(header):
        raise StudyInputError(path, "line 1: duplicate column names")
    for key in SCALAR_METRICS:
        if key not in header:
            raise StudyInputError(path, f"line 1: missing column '{key}'")
    if len(rows) < 2:
        raise StudyInputError(path, "no controller rows")
    table = {}
    for line_index, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise StudyInputError(path, f"line {line_index}: {len(row)} fields, the header has {len(header)}")
        cells = {name: cell.strip() for name, cell in zip(header, row)}
        controller = cells.pop("controller")
        if not controller or "/" in controller or controller.startswith("."):
            raise StudyInputError(path, f"line {line_index}, column 'controller': {controller!r} is not a controller name")
        if controller in table:
            raise StudyInputError(path, f"line {line_index}: controller '{controller}' appears twice")
        for name, text in cells.items():
            _parse_float(path, line_index, name, text)
        table[controller] = cells
    return header[1:], table


def load_timeseries(path, num_cables):
    """The contract's columns of one timeseries.csv, as float arrays; unknown columns are ignored."""
    lines = _read_text(path).splitlines()
    reader = csv.reader(lines)
    try:
        header = [cell.strip() for cell in next(reader)]
    except StopIteration:
        raise StudyInputError(path, "empty file") from None
    wanted = ["t", *POSE_AXES, *(f"{a}_ref" for a in POSE_AXES), "e_trans", "e_rot"]
    wanted += [f"tension_{i}" for i in range(1, num_cables + 1)]
    index = {}
    for name in wanted:
        if name not in header:
            raise StudyInputError(path, f"line 1: missing column '{name}' (num_cables = {num_cables})")
        index[name] = header.index(name)
    extra_tension = f"tension_{num_cables + 1}"
    if extra_tension in header:
        raise StudyInputError(path, f"line 1: column '{extra_tension}' but scenario.json says num_cables = {num_cables}")
    # An elastic plant adds the tension each cable really carries (cable_tension_i).
    cable_names = [f"cable_tension_{i}" for i in range(1, num_cables + 1)]
    if all(name in header for name in cable_names):
        for name in cable_names:
            index[name] = header.index(name)
        wanted += cable_names
    values = {name: [] for name in wanted}
    for line_number, row in enumerate(reader, start=2):
        if not row or not any(cell.strip() for cell in row):
            continue
        if len(row) < len(header):
            raise StudyInputError(path, f"line {line_number}: {len(row)} fields, the header has {len(header)}")
        for name in wanted:
            values[name].append(_parse_float(path, line_number, name, row[index[name]]))
    if not values["t"]:
        raise StudyInputError(path, "no data rows")
    columns = {name: np.asarray(v, dtype=float) for name, v in values.items()}
    time = columns["t"]
    if not np.all(np.isfinite(time)) or np.any(np.diff(time) <= 0.0):
        raise StudyInputError(path, "column 't': times must be finite and strictly increasing")
    tensions = np.column_stack([columns[f"tension_{i}"] for i in range(1, num_cables + 1)])
    return columns, tensions


def cable_tensions_of(columns, num_cables):
    """N x m cable tensions from load_timeseries' columns, or None without an elastic plant."""
    names = [f"cable_tension_{i}" for i in range(1, num_cables + 1)]
    if not all(name in columns for name in names):
        return None
    return np.column_stack([columns[name] for name in names])


def load_run(directory, controller, metrics_row, num_cables):
    folder = os.path.join(directory, controller)
    metrics_path = os.path.join(folder, "metrics.json")
    metrics_json = _read_json_object(metrics_path)
    for key in SCALAR_METRICS:
        if key not in metrics_json:
            raise StudyInputError(metrics_path, f"missing field '{key}'")
        _number(metrics_path, key, metrics_json[key])
    complete = metrics_json.get("complete", True)
    if not isinstance(complete, bool):
        raise StudyInputError(metrics_path, f"field 'complete': {complete!r} is not true or false")
    status = metrics_json.get("status", "completed" if complete else "diverged")
    status = status if isinstance(status, str) else str(status)
    columns, tensions = load_timeseries(os.path.join(folder, "timeseries.csv"), num_cables)
    stop_time = metrics_json.get("stop_time", float(columns["t"][-1]))
    stop_time = _number(metrics_path, "stop_time", stop_time)
    return Run(
        controller=controller,
        columns=columns,
        tensions=tensions,
        metrics_json=metrics_json,
        metrics_row=metrics_row,
        metrics={k: float(v) for k, v in metrics_row.items()},
        complete=complete,
        status=status,
        stop_time=stop_time,
        cable_tensions=cable_tensions_of(columns, num_cables),
    )


def load_study(directory):
    """Reads and validates everything; raises StudyInputError on the first problem."""
    if not os.path.isdir(directory):
        raise StudyInputError(directory, "not a directory")
    scenario = load_scenario(directory)
    set_controller_labels(scenario.controller_labels)
    metric_columns, table = load_metrics_csv(directory)
    study = Study(directory=directory, scenario=scenario, metrics_columns=metric_columns)
    for controller, row in table.items():
        if not os.path.isdir(os.path.join(directory, controller)):
            raise StudyInputError(
                os.path.join(directory, "metrics.csv"), f"controller '{controller}' has no folder {controller}/"
            )
        study.runs[controller] = load_run(directory, controller, row, scenario.num_cables)
    for name in scenario.controller_labels:
        folder = os.path.join(directory, name)
        if name not in table and os.path.isfile(os.path.join(folder, "metrics.json")):
            raise StudyInputError(
                os.path.join(directory, "metrics.csv"), f"no row for controller '{name}' although {name}/metrics.json exists"
            )
    return study
