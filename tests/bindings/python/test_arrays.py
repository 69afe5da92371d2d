"""numpy's conventions: one row per cable for point sets ((m, 3), as files and dicts list them),
batches of poses over a leading axis, and cdpr.__version__."""
import numpy as np
import pytest
import yaml  # Debian python3-yaml

import cdpr
from conftest import COGIRO, STANDIN, run_cli


@pytest.mark.parametrize("path", [STANDIN, COGIRO], ids=["standin", "cogiro"])
def test_points_have_one_row_per_cable_as_in_the_file(path):
    robot = cdpr.load_robot(str(path))
    data = yaml.safe_load(path.read_text())
    # dtype=float: PyYAML (YAML 1.1) reads a number such as 7e-04 as a string.
    np.testing.assert_array_equal(robot.anchors, np.array([c["anchor"] for c in data["cables"]], dtype=float))
    np.testing.assert_array_equal(robot.attachments,
                                  np.array([c["attachment"] for c in data["cables"]], dtype=float))


def test_a_robots_arrays_make_the_same_robot_through_a_dict():
    robot = cdpr.load_robot(str(STANDIN))
    data = yaml.safe_load(STANDIN.read_text())
    data["cables"] = [{"anchor": a, "attachment": b} for a, b in zip(robot.anchors, robot.attachments)]
    again = cdpr.robot_from_dict(data)
    pose = [2.0, -0.5, 4.2, 0.05, -0.02, 0.1]
    np.testing.assert_array_equal(again.lengths(pose), robot.lengths(pose))


def poses(count, seed):
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(1.0, 3.0, count), rng.uniform(-2.0, 2.0, count),
                            rng.uniform(3.0, 5.0, count), rng.uniform(-0.2, 0.2, (count, 3))])


@pytest.mark.parametrize("query, shape", [
    ("lengths", lambda m: (m,)), ("unit_vectors", lambda m: (3, m)), ("wrench_matrix", lambda m: (6, m)),
    ("mass_matrix", lambda m: (6, 6)), ("gravity_wrench", lambda m: (6,))])
def test_a_batch_of_poses_equals_one_pose_at_a_time(query, shape):
    robot = cdpr.load_robot(str(STANDIN))
    batch = poses(7, seed=11)
    one = getattr(robot, query)
    out = one(batch)
    assert out.shape == (7,) + shape(robot.num_cables)
    for k, pose in enumerate(batch):
        np.testing.assert_array_equal(out[k], one(pose))
    np.testing.assert_array_equal(one(batch.tolist()), out)  # a list of lists is a batch too
    assert one(np.zeros((0, 6))).shape[0] == 0


def test_a_batch_names_the_bad_row():
    robot = cdpr.load_robot(str(STANDIN))
    batch = poses(3, seed=2)
    batch[1, 2] = np.nan
    with pytest.raises(ValueError, match=r"pose\[1\]\[2\]"):
        robot.lengths(batch)
    with pytest.raises(ValueError, match=r"\(k, 6\)"):
        robot.lengths(np.zeros((3, 5)))
    # inspect and static_tensions answer for one pose only.
    with pytest.raises(ValueError):
        robot.inspect(np.zeros((2, 6)))


def test_version_is_the_clis(cli):
    code, out, _ = run_cli(cli, "--version")
    assert code == 0 and out.split() == ["cdpr", cdpr.__version__]
