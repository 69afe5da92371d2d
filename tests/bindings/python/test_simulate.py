"""simulate() against `cdpr simulate`, and each controller stepped from Python against simulate()."""
import json

import numpy as np
import pytest

import cdpr
from conftest import PAPER, run_cli, short_paper_scenario

CONTROLLERS = ["pid_plus", "smc", "mpc"]


def without_timings(metrics):
    return {k: v for k, v in metrics.items() if k != "control_time_us"}


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_paper_scenario_metrics_equal_the_cli(cli, tmp_path, controller):
    code, _, err = run_cli(cli, "simulate", PAPER, "--controller", controller, "--out", tmp_path, "--quiet")
    assert code == 0, err
    cli_metrics = json.loads((tmp_path / "metrics.json").read_text())
    run = cdpr.simulate(cdpr.load_scenario(str(PAPER)), controller)
    assert set(run.metrics) == set(cli_metrics)
    assert without_timings(run.metrics) == without_timings(cli_metrics)
    assert run.complete
    # The time series too, column by column (all but the wall-clock timings).
    header = (tmp_path / "timeseries.csv").read_text().splitlines()[0].split(",")
    assert list(run.timeseries) == header
    cli_series = cdpr.timeseries.parse_timeseries((tmp_path / "timeseries.csv").read_text())
    for name in header:
        if name != "control_time_us":
            np.testing.assert_array_equal(run.timeseries[name], cli_series[name], err_msg=name)


def step_in_python(scenario, name):
    """The loop of docs/python.md: what simulate() does, written by a user."""
    controller = cdpr.make_controller(scenario, name)
    plant = cdpr.make_plant(scenario)
    reference = cdpr.make_trajectory(scenario)
    period = scenario.control_period
    last = round(scenario.duration / period)
    controller.reset(0.0, plant.reset(), reference)
    poses, tensions = [], []
    for k in range(last + 1):
        t = k * period
        state = plant.measure(t)
        tau = controller.step(t, state, reference)
        poses.append(plant.pose)
        tensions.append(tau)
        if k < last:
            plant.advance(t, tau)
    return np.array(poses), np.array(tensions)


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_stepping_each_controller_from_python_equals_simulate(tmp_path, controller):
    scenario = cdpr.load_scenario(str(short_paper_scenario(tmp_path)))
    run = cdpr.simulate(scenario, controller)
    poses, tensions = step_in_python(scenario, controller)
    series = run.timeseries
    assert len(series["t"]) == len(poses)
    for j, axis in enumerate(["x", "y", "z", "roll", "pitch", "yaw"]):
        np.testing.assert_array_equal(poses[:, j], series[axis], err_msg=axis)
    for i in range(tensions.shape[1]):
        np.testing.assert_array_equal(tensions[:, i], series[f"tension_{i + 1}"], err_msg=f"tension_{i + 1}")
    # The disturbance (moved to t = 0.5 s) is in the run: the loop really was closed.
    assert run.metrics["max_translation_error"] > 0


def test_scenario_edits_change_the_run(tmp_path):
    scenario = cdpr.load_scenario(str(short_paper_scenario(tmp_path)))
    edited = scenario.copy()
    edited.hold = 0.5
    assert edited.duration == pytest.approx(scenario.duration + 0.3)
    assert scenario.hold == pytest.approx(0.2)  # the copy is independent
    run = cdpr.simulate(edited, "pid_plus")
    assert run.metrics["samples"] == round(edited.duration / edited.control_period) + 1
    edited.duration = 0.1
    assert cdpr.simulate(edited, "pid_plus").metrics["samples"] == 101


def test_scenario_from_dict_equals_the_file(tmp_path):
    import yaml  # Debian python3-yaml, only to read the file into a dict here
    path = short_paper_scenario(tmp_path)
    data = yaml.safe_load(path.read_text())
    # PyYAML reads 6.0e9 (no sign in the exponent) as a string under YAML 1.1: give numbers.
    data["controllers"]["mpc"] = {"horizon": 20, "weight_pose": 6.0e9, "weight_velocity": 1.0e-2,
                                  "weight_tension": 2.0e-5, "max_tension_rate": 8.0e5}
    from_dict = cdpr.scenario_from_dict(data, base_dir=tmp_path)
    assert from_dict.controllers == ["pid_plus", "smc", "mpc"]
    a = cdpr.simulate(from_dict, "smc").metrics
    b = cdpr.simulate(cdpr.load_scenario(str(path)), "smc").metrics
    assert without_timings(a) == without_timings(b)


def test_dataframe_needs_pandas_or_gives_the_same_columns(tmp_path):
    scenario = cdpr.load_scenario(str(short_paper_scenario(tmp_path)))
    scenario.duration = 0.05
    run = cdpr.simulate(scenario, "pid_plus")
    try:
        import pandas  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match="pandas"):
            run.dataframe()
        return
    frame = run.dataframe()
    assert list(frame.columns) == list(run.timeseries)
