"""Every shipped robot and scenario read with PyYAML (YAML 1.1: `6.0e9` and `7e-04` come back as
strings) and given to robot_from_dict / scenario_from_dict is the robot / scenario the file loader
reads."""
import re
import warnings

import numpy as np
import pytest
import yaml  # Debian python3-yaml

import cdpr
from conftest import REPO

ROBOTS = sorted((REPO / "robots").glob("*.yaml"))
# scenarios/ also holds the ladder's rung rules (ladder_rungs.yaml): a scenario has a robot.
SCENARIOS = sorted(p for p in (REPO / "scenarios").glob("*.yaml")
                   if re.search(r"^robot:", p.read_text(), re.M))


def test_pyyaml_reads_the_shipped_style_as_strings():
    # The premise of the tests below (else they test nothing new).
    assert yaml.safe_load("w: 6.0e9")["w"] == "6.0e9"


def same_robot(a, b):
    assert (a.name, a.num_cables, a.mass, a.gravity) == (b.name, b.num_cables, b.mass, b.gravity)
    for key in ("tension_min", "tension_max", "anchors", "attachments"):
        np.testing.assert_array_equal(getattr(a, key), getattr(b, key), err_msg=key)
    centre = a.anchors.mean(axis=0)
    pose = [centre[0], centre[1], centre[2], 0.02, -0.01, 0.03]
    np.testing.assert_array_equal(a.mass_matrix(pose), b.mass_matrix(pose))


@pytest.mark.parametrize("path", ROBOTS, ids=[p.stem for p in ROBOTS])
def test_every_shipped_robot_round_trips(path):
    same_robot(cdpr.robot_from_dict(yaml.safe_load(path.read_text())), cdpr.load_robot(str(path)))


@pytest.mark.parametrize("path", SCENARIOS, ids=[p.stem for p in SCENARIOS])
def test_every_shipped_scenario_round_trips(path):
    from_file = cdpr.load_scenario(str(path))
    from_dict = cdpr.scenario_from_dict(yaml.safe_load(path.read_text()), base_dir=path.parent)
    same_robot(from_dict.robot, from_file.robot)
    for key in ("controllers", "has_plant", "control_period", "duration", "hold", "mpc_horizon"):
        assert getattr(from_dict, key) == getattr(from_file, key), key
    np.testing.assert_array_equal(from_dict.start, from_file.start)
    np.testing.assert_array_equal(from_dict.goal, from_file.goal)
    # Everything else (gains, weights, plant, disturbances) through the first steps of a run.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", cdpr.PreflightWarning)
        for scenario in (from_file, from_dict):
            scenario.duration = 0.02
        name = from_file.controllers[-1]
        a, b = cdpr.simulate(from_file, name), cdpr.simulate(from_dict, name)
    for column in a.timeseries:
        if column != "control_time_us":
            np.testing.assert_array_equal(a.timeseries[column], b.timeseries[column], err_msg=column)


def test_numeric_strings_only_where_the_file_would_have_a_number():
    data = yaml.safe_load((REPO / "robots" / "cogiro.yaml").read_text())
    data["name"] = "6.0e9"  # a name stays its text
    assert cdpr.robot_from_dict(data).name == "6.0e9"
    data["platform"]["mass"] = "heavy"
    with pytest.raises(cdpr.InputError, match="platform.mass"):
        cdpr.robot_from_dict(data)
    data["platform"]["mass"] = float("nan")  # the loader names the field of a non-finite number
    with pytest.raises(cdpr.InputError, match="platform.mass"):
        cdpr.robot_from_dict(data)
