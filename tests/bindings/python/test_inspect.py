"""Robot.inspect and the model queries against `cdpr inspect` and an independent numpy model."""
import numpy as np
import pytest

import cdpr
from conftest import COGIRO, STANDIN, cli_json

# Poses around each robot's workspace centre (m, rad), seeded.
CENTRES = {STANDIN: [2.0, -0.5, 4.2, 0, 0, 0], COGIRO: [0.0, 0.0, 2.5, 0, 0, 0]}


def poses(robot_path, count=12, seed=15):
    rng = np.random.default_rng(seed)
    centre = np.array(CENTRES[robot_path], dtype=float)
    spread = np.array([0.8, 0.8, 0.8, 0.15, 0.15, 0.3])
    return [centre + spread * rng.uniform(-1, 1, 6) for _ in range(count)]


def rotation(rpy):
    r, p, y = rpy
    rx = np.array([[1, 0, 0], [0, np.cos(r), -np.sin(r)], [0, np.sin(r), np.cos(r)]])
    ry = np.array([[np.cos(p), 0, np.sin(p)], [0, 1, 0], [-np.sin(p), 0, np.cos(p)]])
    rz = np.array([[np.cos(y), -np.sin(y), 0], [np.sin(y), np.cos(y), 0], [0, 0, 1]])
    return rz @ ry @ rx


@pytest.mark.parametrize("robot_path", [STANDIN, COGIRO], ids=["standin", "cogiro"])
def test_inspect_equals_the_cli_at_many_poses(cli, robot_path):
    robot = cdpr.load_robot(str(robot_path))
    for x in poses(robot_path):
        ours = robot.inspect(x)
        theirs = cli_json(cli, "inspect", robot_path, "--pose", *[repr(float(v)) for v in x])
        assert list(ours) == list(theirs)
        for key, value in theirs.items():
            if isinstance(value, list):
                assert isinstance(ours[key], np.ndarray), key
                np.testing.assert_array_equal(ours[key], np.asarray(value, dtype=float), err_msg=key)
            else:
                assert ours[key] == value, key


@pytest.mark.parametrize("robot_path", [STANDIN, COGIRO], ids=["standin", "cogiro"])
def test_model_queries_match_an_independent_numpy_model(robot_path):
    robot = cdpr.load_robot(str(robot_path))
    # One row per cable, as the robot file lists them; the columns below for the matrix algebra.
    assert robot.anchors.shape == (robot.num_cables, 3) and robot.attachments.shape == (robot.num_cables, 3)
    anchors, attachments = robot.anchors.T, robot.attachments.T
    for x in poses(robot_path, count=6, seed=3):
        rot = rotation(x[3:])
        b_world = rot @ attachments
        cables = anchors - x[:3, None] - b_world
        lengths = np.linalg.norm(cables, axis=0)
        units = cables / lengths
        wrench = np.vstack([units, np.cross(b_world.T, units.T).T])
        np.testing.assert_allclose(robot.lengths(x), lengths, rtol=1e-12)
        np.testing.assert_allclose(robot.unit_vectors(x), units, rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(robot.wrench_matrix(x), wrench, rtol=1e-12, atol=1e-12)
        g = robot.gravity_wrench(x)
        np.testing.assert_allclose(g[:3], [0, 0, -robot.mass * robot.gravity], rtol=1e-12)
        m = robot.mass_matrix(x)
        np.testing.assert_allclose(m, m.T, atol=1e-9)
        np.testing.assert_allclose(m[:3, :3], robot.mass * np.eye(3), rtol=1e-12)
        tau, case = robot.static_tensions(x)
        if case == "exact":
            np.testing.assert_allclose(wrench @ tau, -g, atol=1e-6 * max(1, np.linalg.norm(g)))
            assert np.all(tau >= robot.tension_min - 1e-9) and np.all(tau <= robot.tension_max + 1e-9)
        # C(x, ẋ)·ẋ is what the matrix says, and vanishes at rest.
        twist = np.array([0.1, -0.2, 0.05, 0.3, -0.1, 0.2])
        np.testing.assert_allclose(robot.coriolis_matrix(x, twist) @ twist, robot.coriolis_wrench(x, twist),
                                   atol=1e-9)
        np.testing.assert_array_equal(robot.coriolis_wrench(x, np.zeros(6)), np.zeros(6))


def test_robot_from_dict_equals_the_file():
    import yaml  # Debian python3-yaml, only to read the file into a dict here
    data = yaml.safe_load(STANDIN.read_text())
    from_dict = cdpr.robot_from_dict(data)
    from_file = cdpr.load_robot(str(STANDIN))
    x = [2.0, -0.5, 4.2, 0.05, -0.02, 0.1]
    np.testing.assert_array_equal(from_dict.inspect(x)["static_tensions"], from_file.inspect(x)["static_tensions"])
    data["platform"]["mass"] = 500.0
    assert cdpr.robot_from_dict(data).mass == 500.0
