"""Likely unit slips are warned of, one line each, `cdpr: warning: FILE: FIELD: VALUE ... (did you
mean ...?)`, by the CLI and as cdpr.PlausibilityWarning; the shipped files raise none."""
import re
import math
import warnings

import pytest
import yaml

import cdpr
from conftest import REPO, STANDIN, run_cli, short_paper_scenario

# scenarios/ also holds the ladder's rung rules (ladder_rungs.yaml): a scenario has a robot.
SHIPPED = sorted((REPO / "robots").glob("*.yaml")) + sorted(
    p for p in (REPO / "scenarios").glob("*.yaml") if re.search(r"^robot:", p.read_text(), re.M))


def in_millimetres(tmp_path):
    data = yaml.safe_load(STANDIN.read_text())
    for cable in data["cables"]:
        cable["anchor"] = [1000 * v for v in cable["anchor"]]
        cable["attachment"] = [1000 * v for v in cable["attachment"]]
    path = tmp_path / "mm.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_a_robot_in_millimetres(cli, tmp_path):
    path = in_millimetres(tmp_path)
    anchors = cdpr.robot_from_dict(yaml.safe_load(STANDIN.read_text())).anchors
    frame = max(anchors.max(axis=0) - anchors.min(axis=0))  # 14 m
    code, _, err = run_cli(cli, "inspect", path, "--pose", 2000, 0, 4000, 0, 0, 0)
    lines = [line for line in err.splitlines() if line.startswith("cdpr: warning:")]
    assert lines[0] == (f"cdpr: warning: {path}: cables[].anchor: the frame spans {1000 * frame:g} m "
                        f"(did you mean millimetres? robot files are in metres: {frame:g} m)")
    assert "cables[].attachment: the platform spans" in lines[1]
    with pytest.warns(cdpr.PlausibilityWarning) as caught:
        cdpr.load_robot(path)
    assert [f"cdpr: warning: {w.message}" for w in caught] == lines


def test_a_yaw_in_degrees(cli, tmp_path):
    path = short_paper_scenario(tmp_path, goal="[2.0, -0.8, 4.1, 0.0, 0.0, 30.0]")
    code, _, err = run_cli(cli, "simulate", path, "--controller", "pid_plus", "--out", tmp_path / "o", "--quiet")
    expected = (f"cdpr: warning: {path}: trajectory.goal[5] (yaw): 30 rad is beyond ±π (did you mean "
                f"degrees? 30° = {math.radians(30):g} rad)")
    assert expected in err.splitlines()
    assert err.index(expected) == 0  # before anything the pre-flight check says
    with pytest.warns(cdpr.PlausibilityWarning, match=r"trajectory.goal\[5\] \(yaw\): 30 rad"):
        cdpr.load_scenario(path)


def test_a_megaton_on_a_two_metre_frame():
    data = yaml.safe_load(STANDIN.read_text())
    for cable in data["cables"]:
        cable["anchor"] = [v / 7.0 for v in cable["anchor"]]  # a 2 m frame
        cable["attachment"] = [v / 7.0 for v in cable["attachment"]]
    data["platform"]["mass"] = 1.0e6
    with pytest.warns(cdpr.PlausibilityWarning,
                      match=r"<dict>: platform.mass: 1e\+06 kg for a frame of 2 m, heavier than solid steel"):
        cdpr.robot_from_dict(data)
    data["platform"]["mass"] = 1000.0  # a tonne is plausible
    with warnings.catch_warnings():
        warnings.simplefilter("error", cdpr.PlausibilityWarning)
        cdpr.robot_from_dict(data)


@pytest.mark.parametrize("path", SHIPPED, ids=[f"{p.parent.name}/{p.stem}" for p in SHIPPED])
def test_shipped_files_are_plausible(path):
    with warnings.catch_warnings():
        warnings.simplefilter("error", cdpr.PlausibilityWarning)
        (cdpr.load_robot if path.parent.name == "robots" else cdpr.load_scenario)(path)
