"""cdpr.forward_kinematics against the robot's own length function and `cdpr fk`, and
`cdpr calibrate` end to end (CSV in, robot file and JSON out) on a perturbed stand-in."""
import json

import numpy as np
import pytest

import cdpr
from conftest import COGIRO, REPO, STANDIN, cli_json, run_cli


@pytest.mark.parametrize("robot_path", [STANDIN, COGIRO], ids=["standin", "cogiro"])
def test_forward_kinematics_inverts_the_lengths_and_equals_the_cli(cli, robot_path):
    robot = cdpr.load_robot(str(robot_path))
    centre = {STANDIN: [2.0, -0.5, 4.2, 0, 0, 0], COGIRO: [0.0, 0.0, 2.5, 0, 0, 0]}[robot_path]
    rng = np.random.default_rng(4)
    for _ in range(5):
        x = np.array(centre) + np.array([0.5, 0.5, 0.5, 0.1, 0.1, 0.2]) * rng.uniform(-1, 1, 6)
        lengths = robot.lengths(x)
        ours = cdpr.forward_kinematics(robot, lengths, guess=x + 0.01)
        assert ours["converged"] and ours["status"] == "converged"
        np.testing.assert_allclose(ours["pose"], x, atol=1e-9)
        assert ours["covariance"].shape == (6, 6) and ours["residuals"].shape == lengths.shape
        theirs = cli_json(cli, "fk", robot_path, "--lengths", *[repr(float(v)) for v in lengths],
                          "--guess", *[repr(float(v)) for v in x + 0.01])
        assert list(theirs)[:5] == ["pose", "residual", "converged", "iterations", "covariance"]
        np.testing.assert_array_equal(ours["pose"], np.asarray(theirs["pose"]))
        np.testing.assert_array_equal(ours["covariance"], np.asarray(theirs["covariance"]))
        assert ours["iterations"] == theirs["iterations"]


def test_forward_kinematics_refuses_a_wrong_count_and_the_cli_exits_2_and_3(cli):
    robot = cdpr.load_robot(str(STANDIN))
    with pytest.raises(ValueError):
        cdpr.forward_kinematics(robot, [5.0] * 7)
    code, out, err = run_cli(cli, "fk", STANDIN, "--lengths", *(["5"] * 7))
    assert code == 2 and out == "" and "--lengths" in err
    # Every cable 1 mm: no pose has these lengths.
    code, out, err = run_cli(cli, "fk", STANDIN, "--lengths", *(["0.001"] * 8))
    assert code == 3, err
    assert json.loads(out)["converged"] is False


def anchors_3xm(robot):
    """robot.anchors as (3, m), whichever of (3, m) or (m, 3) the module gives (m >= 6)."""
    a = np.asarray(robot.anchors)
    return a if a.shape[0] == 3 else a.T


def test_calibrate_recovers_perturbed_anchors_from_a_measurements_csv(cli, tmp_path):
    nominal = cdpr.load_robot(str(STANDIN))
    text = STANDIN.read_text()
    rng = np.random.default_rng(12)
    # The truth: every anchor moved by up to 5 mm per coordinate.
    true_anchors = anchors_3xm(nominal) + rng.uniform(-5e-3, 5e-3, (3, nominal.num_cables))
    lines = text.splitlines()
    out_lines, cable = [], 0
    for line in lines:
        if line.strip().startswith("- {anchor:"):
            a = true_anchors[:, cable]
            rest = line[line.index("attachment"):]
            line = line[:line.index("[")] + f"[{a[0]!r}, {a[1]!r}, {a[2]!r}], " + rest
            cable += 1
        out_lines.append(line)
    assert cable == nominal.num_cables
    truth_path = tmp_path / "truth.yaml"
    truth_path.write_text("\n".join(out_lines) + "\n")
    truth = cdpr.load_robot(str(truth_path))
    rows = ["x,y,z,roll,pitch,yaw," + ",".join(f"l_{i + 1}" for i in range(truth.num_cables))]
    for _ in range(50):
        x = np.array([2.0, 0.0, 6.0, 0, 0, 0]) + np.array([1.5, 4, 4, 0.3, 0.3, 0.3]) * rng.uniform(-1, 1, 6)
        lengths = truth.lengths(x) + rng.normal(0.0, 10e-6, truth.num_cables)
        rows.append(",".join(repr(float(v)) for v in [*x, *lengths]))
    measurements = tmp_path / "measurements.csv"
    measurements.write_text("\n".join(rows) + "\n")
    calibrated_path = tmp_path / "calibrated.yaml"
    summary = cli_json(cli, "calibrate", STANDIN, measurements, "--out", calibrated_path)
    assert summary["rms_residual_before"] > 1e-3 and summary["rms_residual_after"] < 15e-6
    assert "cables[0].anchor.x" in summary["sigma"] and "cables[7].length_offset" in summary["sigma"]
    calibrated = cdpr.load_robot(str(calibrated_path))
    error = anchors_3xm(calibrated) - true_anchors
    assert np.sqrt(np.mean(error ** 2)) < 1e-4
    # A bad header names the file and exits 2, leaving no robot file behind.
    bad = tmp_path / "bad.csv"
    bad.write_text("l_1,l_2\n1,2\n")
    code, out, err = run_cli(cli, "calibrate", STANDIN, bad, "--out", tmp_path / "none.yaml")
    assert code == 2 and "bad.csv" in err and "header" in err
    assert not (tmp_path / "none.yaml").exists()
