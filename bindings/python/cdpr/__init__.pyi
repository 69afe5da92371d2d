"""cdpr: cable-driven parallel robots from Python (docs/python.md). SI units: m, rad, s, N."""
import os
from typing import Any

import numpy as np
import numpy.typing as npt

from ._cdpr import (
    Controller as Controller,
    InputError as InputError,
    Plant as Plant,
    Robot as Robot,
    Scenario as Scenario,
    State as State,
    Trajectory as Trajectory,
    capacity_margin as capacity_margin,
    catenary as catenary,
    controller_names as controller_names,
    import_caspr as import_caspr,
    load_robot as load_robot,
    load_scenario as load_scenario,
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

def robot_from_dict(data: dict, name: str = ...) -> Robot: ...
def scenario_from_dict(data: dict, base_dir: str | os.PathLike = ..., name: str = ...) -> Scenario: ...
def simulate(scenario: Scenario, controller: str) -> Run:
    """The run `cdpr simulate` does; releases the GIL; Ctrl-C raises KeyboardInterrupt."""
