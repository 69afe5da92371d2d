"""cdpr: cable-driven parallel robots from Python (docs/python.md). SI units: m, rad, s, N."""
import os
from typing import Any

import numpy as np
import numpy.typing as npt

from ._cdpr import (
    Controller as Controller,
    InputError as InputError,
    InputTypeError as InputTypeError,
    Plant as Plant,
    Robot as Robot,
    Scenario as Scenario,
    State as State,
    Trajectory as Trajectory,
    __version__ as __version__,
    capacity_margin as capacity_margin,
    catenary as catenary,
    controller_names as controller_names,
    forward_kinematics as forward_kinematics,
    make_controller as make_controller,
    make_plant as make_plant,
    make_trajectory as make_trajectory,
    workspace as workspace,
)

class Run:
    metrics: dict[str, Any]  # the keys of metrics.json
    timeseries: dict[str, npt.NDArray[Any]]  # column of timeseries.csv -> array
    metrics_json: str
    timeseries_csv: str
    @property
    def complete(self) -> bool: ...
    def dataframe(self) -> Any:
        """pandas.DataFrame of the time series (needs pandas)."""

class PreflightWarning(UserWarning): ...
class PlausibilityWarning(UserWarning): ...

def load_robot(path: str | os.PathLike) -> Robot:
    """A robot file; likely unit slips issue PlausibilityWarning."""
def load_scenario(path: str | os.PathLike) -> Scenario:
    """A scenario file; likely unit slips issue PlausibilityWarning."""
def import_caspr(bodies: str | os.PathLike, cables: str | os.PathLike, cable_set: str = "",
                 tension_min: float | None = None) -> Robot:
    """A robot from a CASPR model, as `cdpr import caspr [--tension-min N]`."""
def robot_from_dict(data: dict, name: str = ...) -> Robot:
    """Numeric strings (PyYAML's "6.0e9") count as the numbers they spell, as in a file."""
def scenario_from_dict(data: dict, base_dir: str | os.PathLike = ..., name: str = ...) -> Scenario: ...
def preflight(scenario: Scenario) -> dict[str, Any]:
    """{'refused', 'refusal', 'warnings', 'summary'}: the pre-flight check of `cdpr simulate`."""
def simulate(scenario: Scenario, controller: str, preflight: bool = True) -> Run:
    """The run `cdpr simulate` does, after its pre-flight check: a refused task raises
    InputError (preflight=False runs it anyway, as --force); releases the GIL; Ctrl-C raises
    KeyboardInterrupt."""
