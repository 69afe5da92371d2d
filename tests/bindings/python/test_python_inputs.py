"""What a Python user passes is checked as the file loader checks a file: setters keep the file's
limits (same messages), and poses take real numbers only (no complex, no strings, no 10**400)."""
import numpy as np
import pytest

import cdpr
from conftest import PAPER, STANDIN

POSE = [2.0, -0.5, 4.2, 0.0, 0.0, 0.0]


def loader_message(tmp_path, old, new):
    """The InputError of the scenario file with one edit (its text after the file:line prefix)."""
    bad = tmp_path / "bad.yaml"
    bad.write_text(PAPER.read_text().replace(old, new).replace("robot: ../robots/", f"robot: {PAPER.parent.parent}/robots/"))
    with pytest.raises(cdpr.InputError) as error:
        cdpr.load_scenario(str(bad))
    return str(error.value).split(": ", 1)[1]


def test_mpc_horizon_setter_refuses_what_the_file_refuses_with_its_message(tmp_path):
    scenario = cdpr.load_scenario(str(PAPER))
    with pytest.raises(cdpr.InputError) as error:
        scenario.mpc_horizon = 100000
    expected = loader_message(tmp_path, "horizon: 20,", "horizon: 100000,")
    assert str(error.value).split(": ", 1)[1] == expected
    assert scenario.mpc_horizon == 20  # unchanged
    for bad in (1, 251):  # the stand-in has 8 cables: at most 2000/8 = 250 steps
        with pytest.raises(cdpr.InputError, match="controllers.mpc.horizon"):
            scenario.mpc_horizon = bad
    scenario.mpc_horizon = 250
    with pytest.raises(TypeError):
        scenario.mpc_horizon = 2.5


def test_duration_setter_refuses_a_run_the_file_could_not_describe():
    scenario = cdpr.load_scenario(str(PAPER))
    with pytest.raises(cdpr.InputError, match=r"duration: got 1e\+09, which makes a 1e\+09 s run .*at most 1e\+06 control samples"):
        scenario.duration = 1e9
    with pytest.raises(cdpr.InputError, match="duration"):
        scenario.duration = -1.0
    scenario.duration = 1000.0  # 1e6 samples at 1 ms: the limit itself is allowed
    assert scenario.duration == 1000.0


def test_hold_setter_keeps_the_run_within_the_limit():
    scenario = cdpr.load_scenario(str(PAPER))
    hold = scenario.hold
    with pytest.raises(cdpr.InputError, match="hold"):
        scenario.hold = 1e9
    assert scenario.hold == hold


def test_substeps_setter_takes_integers_in_range():
    scenario = cdpr.load_scenario(str(PAPER))
    with pytest.raises(cdpr.InputError, match="substeps"):
        scenario.substeps = 10**400
    with pytest.raises(cdpr.InputError, match="substeps"):
        scenario.substeps = 0
    with pytest.raises(TypeError):
        scenario.substeps = "10"
    scenario.substeps = np.int64(20)
    assert scenario.substeps == 20


@pytest.mark.parametrize("pose, exception, where", [
    ([2.0 + 1j, -0.5, 4.2, 0, 0, 0], TypeError, r"pose\[0\]: got \(2\+1j\) \(complex\)"),
    (np.array(POSE, dtype=complex), TypeError, r"pose\[0\].*complex"),
    (["0", "0", "3", "0", "0", "0"], TypeError, r"pose\[0\]: got '0' \(str\)"),
    ([10**400, 0, 3, 0, 0, 0], cdpr.InputError, r"pose\[0\].*expected a finite number"),
    ([True, 0, 3, 0, 0, 0], TypeError, r"pose\[0\]: got True \(bool\)"),
])
def test_poses_take_real_numbers_only(pose, exception, where):
    robot = cdpr.load_robot(str(STANDIN))
    for query in (robot.inspect, robot.lengths, robot.static_tensions):
        with pytest.raises(exception, match=where) as error:
            query(pose)
        assert isinstance(error.value, cdpr.InputError)  # a clear InputError, whatever the kind


def test_numpy_reals_and_ints_are_accepted():
    robot = cdpr.load_robot(str(STANDIN))
    expected = robot.lengths(POSE)
    assert robot.lengths(np.array(POSE, dtype=np.float32)).shape == (robot.num_cables,)
    for pose in ([np.float64(v) for v in POSE],
                 [2, np.int32(0) - 0.5, 4.2, 0, 0, 0], tuple(POSE)):
        np.testing.assert_array_equal(robot.lengths(pose), expected)
    assert robot.inspect(np.array([2, 0, 4, 0, 0, 0]))["pose"].tolist() == [2, 0, 4, 0, 0, 0]
