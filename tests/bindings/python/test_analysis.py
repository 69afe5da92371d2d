"""The workspace analysis and the CASPR import from Python, against the CLI's outputs."""
import csv

import numpy as np
import pytest

import cdpr
from conftest import COGIRO, REPO, STANDIN, cli_json, run_cli

CASPR = REPO / "tests" / "io" / "data" / "caspr"


def read_workspace_csv(path):
    with open(path) as fh:
        rows = list(csv.DictReader(fh))
    return rows


@pytest.mark.parametrize("robot_file, box, step", [
    (COGIRO, [-6.0, 6.0, -4.0, 4.0, 0.5, 4.5], 1.0),
    (STANDIN, [0.0, 4.0, -6.0, 6.0, 1.0, 12.0], 1.5),
])
def test_workspace_equals_the_cli(cli, tmp_path, robot_file, box, step):
    code, _, err = run_cli(cli, "workspace", robot_file, "--box", *box, "--step", step,
                           "--orientation", 0.05, -0.02, 0.1, "--out", tmp_path, "--no-figures",
                           "--quiet")
    assert code == 0, err
    rows = read_workspace_csv(tmp_path / "workspace.csv")
    robot = cdpr.load_robot(str(robot_file))
    w = cdpr.workspace(robot, box, step, orientation=[0.05, -0.02, 0.1], threads=2)
    assert w["poses"] == len(rows)
    assert w["feasible_count"] == sum(r["feasible"] == "1" for r in rows)
    for i, row in enumerate(rows):
        pose = [float(row[k]) for k in ("x", "y", "z", "roll", "pitch", "yaw")]
        np.testing.assert_array_equal(w["pose"][i], pose)
        assert bool(w["feasible"][i]) == (row["feasible"] == "1")
        assert w["capacity_margin"][i] == float(row["capacity_margin"])
        # One pose alone gives the grid's number, and feasible agrees with inspect's.
        if i % 7 == 0:
            one = cdpr.capacity_margin(robot, pose)
            assert one["capacity_margin"] == float(row["capacity_margin"])
            assert one["feasible"] == robot.inspect(pose)["feasible"]


def test_a_gust_box_lowers_the_margin():
    robot = cdpr.load_robot(str(COGIRO))
    pose = [0.0, 0.0, 2.5, 0.0, 0.0, 0.0]
    calm = cdpr.capacity_margin(robot, pose)["capacity_margin"]
    gusty = cdpr.capacity_margin(robot, pose, external_wrench_min=[-50, -50, 0, 0, 0, 0],
                                 external_wrench_max=[50, 50, 0, 0, 0, 0])["capacity_margin"]
    assert gusty < calm
    assert calm - gusty <= 50 * np.sqrt(2) + 1e-9  # a box corner is at most that far away


def test_import_caspr_equals_the_cli_import(cli, tmp_path):
    out = tmp_path / "cogiro.yaml"
    code, _, err = run_cli(cli, "import", "caspr", CASPR / "CoGiRo_bodies.xml",
                           CASPR / "CoGiRo_cables.xml", "--out", out)
    assert code == 0, err
    from_python = cdpr.import_caspr(str(CASPR / "CoGiRo_bodies.xml"),
                                    str(CASPR / "CoGiRo_cables.xml"))
    pose = [0.3, -0.2, 2.0, 0.05, 0.02, -0.1]
    expected = cli_json(cli, "inspect", out, "--pose", *pose)
    got = from_python.inspect(pose)
    for key in ("lengths", "wrench_matrix", "mass_matrix", "gravity_wrench", "static_tensions"):
        np.testing.assert_allclose(got[key], np.asarray(expected[key]), rtol=0, atol=1e-12)


def test_bad_inputs_raise_the_documented_exceptions():
    robot = cdpr.load_robot(str(COGIRO))
    with pytest.raises(ValueError):
        cdpr.capacity_margin(robot, [0.0, 0.0, 2.0])  # not 6 numbers
    with pytest.raises(ValueError):
        cdpr.capacity_margin(robot, [0.0] * 6, moment_length=-1.0)
    with pytest.raises(TypeError):
        cdpr.capacity_margin(robot, "pose")
    with pytest.raises(ValueError):
        cdpr.workspace(robot, [1.0, 0.0, 0.0, 1.0, 0.0, 1.0], 0.5)  # xmax < xmin
    with pytest.raises(cdpr.InputError):
        cdpr.import_caspr(str(CASPR / "two_links_bodies.xml"), str(CASPR / "CoGiRo_cables.xml"))
    with pytest.raises(cdpr.InputError):
        cdpr.import_caspr(str(CASPR / "missing.xml"), str(CASPR / "CoGiRo_cables.xml"))
