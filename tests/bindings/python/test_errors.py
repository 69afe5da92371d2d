"""Bad files, bad shapes and bad types raise the documented exceptions, never crash."""
import _thread
import threading
import time

import numpy as np
import pytest

import cdpr
from conftest import PAPER, REPO, STANDIN, run_cli, short_paper_scenario

POSE = [2.0, -0.5, 4.2, 0.0, 0.0, 0.0]


def test_input_error_is_a_value_error():
    assert issubclass(cdpr.InputError, ValueError)


def test_bad_robot_file_gives_the_clis_one_line_message(cli, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(STANDIN.read_text().replace("mass: 1000.0", "mass: -3"))
    with pytest.raises(cdpr.InputError) as error:
        cdpr.load_robot(str(bad))
    code, _, err = run_cli(cli, "inspect", bad, "--pose", *POSE)
    assert code == 2
    message = str(error.value)
    assert "\n" not in message and "platform.mass" in message and "-3" in message
    assert err.strip() == f"cdpr: {message}"


def test_missing_files_raise_input_error(tmp_path):
    with pytest.raises(cdpr.InputError, match="nowhere.yaml"):
        cdpr.load_robot(str(tmp_path / "nowhere.yaml"))
    with pytest.raises(cdpr.InputError, match="nowhere.yaml"):
        cdpr.load_scenario(str(tmp_path / "nowhere.yaml"))


def test_bad_scenario_dict_names_the_field(tmp_path):
    with pytest.raises(cdpr.InputError, match="control_period"):
        cdpr.scenario_from_dict({"robot": str(STANDIN), "control_period": "fast"})
    with pytest.raises(TypeError):
        cdpr.scenario_from_dict(["not", "a", "dict"])
    with pytest.raises(cdpr.InputError):
        cdpr.robot_from_dict({"name": "x", "platform": {"mass": float("nan")}})


@pytest.mark.parametrize("pose, error", [
    ([1.0, 2.0, 3.0], ValueError),
    (np.zeros((2, 5)), ValueError),
    (np.zeros((2, 6, 1)), ValueError),
    ([0, 0, float("nan"), 0, 0, 0], ValueError),
    ("123456", TypeError),
    (None, TypeError),
    ([1, 2, "a", 4, 5, 6], TypeError),
    ({"x": 1}, TypeError),
])
def test_bad_poses_raise(pose, error):
    robot = cdpr.load_robot(str(STANDIN))
    for query in (robot.inspect, robot.lengths, robot.wrench_matrix, robot.mass_matrix,
                  robot.gravity_wrench, robot.static_tensions):
        with pytest.raises(error):
            query(pose)
    with pytest.raises(error):
        cdpr.State(pose)


def test_a_pose_on_a_drawing_point_raises_value_error():
    robot = cdpr.load_robot(str(STANDIN))
    # The platform placed so that attachment 1 sits on anchor 1: the kinematics refuse it.
    anchor, attachment = robot.anchors[0], robot.attachments[0]
    with pytest.raises(ValueError):
        robot.lengths(list(anchor - attachment) + [0, 0, 0])


def test_loop_misuse_raises(tmp_path):
    scenario = cdpr.load_scenario(str(short_paper_scenario(tmp_path)))
    with pytest.raises(cdpr.InputError, match="nope"):
        cdpr.make_controller(scenario, "nope")
    with pytest.raises(cdpr.InputError, match="nope"):
        cdpr.simulate(scenario, "nope")
    with pytest.raises(TypeError):
        cdpr.simulate("scenario.yaml", "mpc")
    with pytest.raises(TypeError):
        cdpr.simulate(scenario, 3)
    controller = cdpr.make_controller(scenario, "mpc")
    plant = cdpr.make_plant(scenario)
    reference = cdpr.make_trajectory(scenario)
    with pytest.raises(ValueError):
        plant.measure(0.0)  # before reset()
    state = plant.reset()
    with pytest.raises(ValueError):
        controller.step(0.0, state, reference)  # before reset()
    controller.reset(0.0, state, reference)
    with pytest.raises(TypeError):
        controller.step(0.0, "state", reference)
    with pytest.raises(ValueError):
        controller.step(float("inf"), state, reference)
    tau = controller.step(0.0, plant.measure(0.0), reference)
    with pytest.raises(ValueError):
        plant.advance(0.0, tau[:3])
    with pytest.raises(ValueError):
        scenario.duration = -1.0
    with pytest.raises(ValueError):
        scenario.mpc_horizon = 0


# Issue #27: misuse that once hung, arrived late or ended in an internal message.

def test_absurd_substeps_are_refused_where_set():
    scenario = cdpr.load_scenario(str(PAPER))
    for bad in (0, 10**7, 10**12):
        with pytest.raises(ValueError, match="substeps"):
            scenario.substeps = bad
    scenario.substeps = 100000  # the most a control period may take
    assert scenario.substeps == 100000


def test_ctrl_c_arrives_inside_a_long_control_period():
    # 100000 sub-steps per control period: each period is a long integration, and the interrupt
    # is polled inside it (every 1024 sub-steps), not only between periods.
    scenario = cdpr.load_scenario(str(PAPER))
    scenario.substeps = 100000
    timer = threading.Timer(0.3, _thread.interrupt_main)
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        cdpr.simulate(scenario, "smc")
    timer.join()
    assert time.monotonic() - start < 10.0  # a hang guard, not a timing measurement


@pytest.mark.parametrize("key, text, field", [
    ("inertia", "inertia: 1.0e-15", "plant.winches.inertia"),
    ("kalman", "max_tension_rate: 8.0e5, estimator: kalman, kalman: {initial_force_sigma: 1e300}",
     "controllers.mpc.kalman.initial_force_sigma"),
    ("weight_pose", "weight_pose: 1e308", "controllers.mpc.weight_pose"),
])
def test_absurd_magnitudes_raise_input_error_naming_the_field(tmp_path, key, text, field):
    as_built = (REPO / "scenarios" / "paper_as_built.yaml").read_text()
    as_built = as_built.replace("robot: ../robots/", f"robot: {REPO / 'robots'}/")
    original = {"inertia": "inertia: 0.01", "kalman": "max_tension_rate: 8.0e5",
                "weight_pose": "weight_pose: 6.0e9"}[key]
    assert original in as_built
    path = tmp_path / "absurd.yaml"
    path.write_text(as_built.replace(original, text, 1))
    with pytest.raises(cdpr.InputError, match=field.replace(".", r"\.")):
        cdpr.load_scenario(str(path))


def test_a_robot_name_that_is_not_utf8_is_refused_with_a_readable_message(tmp_path):
    bad = tmp_path / "latin1.yaml"
    bad.write_bytes(STANDIN.read_bytes().replace(b"name: hephaestus-standin",
                                                 b'name: "Co\xff\xfeGi\xfd"'))
    with pytest.raises(cdpr.InputError) as error:
        cdpr.load_robot(str(bad))
    message = str(error.value)  # a str: the bad bytes are shown escaped
    assert "name" in message and "UTF-8" in message and "\\xff" in message
