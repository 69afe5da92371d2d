"""CASPR import: force_min 0 (IPAnema 2) is warned of, with --tension-min / tension_min to set a
positive lower limit; an inertia about the joint whose parallel-axis shift is not an inertia is
refused naming what the user wrote and how the shown matrix was computed."""
import re
import warnings

import numpy as np
import pytest
import yaml

import cdpr
from conftest import REPO, run_cli

DATA = REPO / "tests" / "io" / "data" / "caspr"
BODIES, CABLES = DATA / "IPAnema_2_bodies.xml", DATA / "IPAnema_2_cables.xml"


def test_force_min_zero_is_warned_of_with_the_fix(cli, tmp_path):
    code, _, err = run_cli(cli, "import", "caspr", BODIES, CABLES, "--out", tmp_path / "r.yaml")
    assert code == 0
    warning = [line for line in err.splitlines() if line.startswith("cdpr: warning:")]
    assert len(warning) == 1 and f"{CABLES}: " in warning[0]
    assert "force_min: 0 N for 8 of 8 cables" in warning[0] and "--tension-min VALUE" in warning[0]
    with pytest.warns(cdpr.PlausibilityWarning, match="--tension-min") as caught:
        robot = cdpr.import_caspr(BODIES, CABLES)
    assert [str(w.message) for w in caught] == [warning[0][len("cdpr: warning: "):]]
    assert np.all(robot.tension_min == 0.0)


def test_tension_min_sets_every_lower_limit(cli, tmp_path):
    out = tmp_path / "r.yaml"
    code, _, err = run_cli(cli, "import", "caspr", BODIES, CABLES, "--out", out, "--tension-min", 10)
    assert code == 0 and "warning" not in err
    written = cdpr.load_robot(str(out))
    np.testing.assert_array_equal(written.tension_min, np.full(8, 10.0))
    np.testing.assert_array_equal(written.tension_max, np.full(8, 200.0))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        robot = cdpr.import_caspr(BODIES, CABLES, tension_min=10)
    np.testing.assert_array_equal(robot.tension_min, written.tension_min)
    code, _, err = run_cli(cli, "import", "caspr", BODIES, CABLES, "--out", tmp_path / "x.yaml",
                           "--tension-min", 500)
    assert code == 2 and err.count("\n") == 1 and "--tension-min: got 500" in err
    assert not (tmp_path / "x.yaml").exists()


def test_a_negative_parallel_axis_shift_says_where_its_numbers_come_from(cli, tmp_path):
    # CoGiRo about its joint, with Ixx reduced below the mass's own moment m*(c_y^2 + c_z^2).
    text = (DATA / "CoGiRo_joint_inertia_bodies.xml").read_text()
    text = re.sub(r"<Ixx>[^<]*</Ixx>", "<Ixx>3.0</Ixx>", text)
    bodies = tmp_path / "bodies.xml"
    bodies.write_text(text)
    cables = DATA / "CoGiRo_cables.xml"
    code, _, err = run_cli(cli, "import", "caspr", bodies, cables, "--out", tmp_path / "r.yaml")
    assert code == 2 and err.count("\n") == 1
    mass, c = 91.058, np.array([-0.034, -0.013, 0.264])
    shifted_xx = 3.0 - mass * (c @ c - c[0] ** 2)  # what the message shows: not in the file
    assert "parallel-axis" in err and 'ref="joint"' in err
    assert "mass 91.058 kg" in err and "com_location [-0.034 -0.013 0.264] m" in err
    assert "[3 " in err  # the Ixx the user wrote
    assert f"{shifted_xx:.6g}"[:5] in err  # and the shifted value, computed independently
    with pytest.raises(cdpr.InputError, match="parallel-axis"):
        cdpr.import_caspr(bodies, cables)
