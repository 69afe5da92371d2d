"""cdpr.catenary against independent truths computed here in numpy: Irvine's closed form as the
forward map (from the returned end forces, where does the cable end?), the tension gap w·Δz of an
inextensible cable, the sag of the closed-form shape sampled densely, the straight spring as the
mass goes to 0, and `cdpr inspect --sag` against per-cable catenaries."""
import json
import math

import numpy as np
import pytest

import cdpr
from conftest import STANDIN, run_cli

G = 9.81
STEEL = (0.14, 3.0e6)  # kg/m, EA (N): 6 mm steel
DYNEEMA = (0.022, 2.5e5)  # 6 mm Dyneema SK78, roughly


def forward(h, v0, s, w, ea):
    """Irvine's closed form, plain: (x, z) at unstrained arc length s (from the anchor)."""
    v1 = v0 + w * s
    x = h * s / ea + h / w * (math.asinh(v1 / h) - math.asinh(v0 / h))
    z = (v0 * s + 0.5 * w * s * s) / ea + (math.hypot(h, v1) - math.hypot(h, v0)) / w
    return x, z


def spans(seed, count):
    rng = np.random.default_rng(seed)
    for k in range(count):
        chord = 0.5 + 25.0 * rng.random()
        slope = math.radians(-85.0 + 170.0 * rng.random())
        azimuth = 2.0 * math.pi * rng.random()
        anchor = rng.random(3) * [10.0, 10.0, 5.0]
        d = np.array([math.cos(slope) * math.cos(azimuth), math.cos(slope) * math.sin(azimuth),
                      math.sin(slope)])
        slack = [1e-5, 1e-4, 1e-3, 1e-2, 0.1, 0.5, 1.0, 2.0][k % 8]  # nearly taut .. deep sag
        yield anchor, anchor + chord * d, chord * (1.0 + slack)


def end_forces(result, length, w):
    """(H, V0) from the returned forces: H is horizontal, V0 the anchor end's vertical pull."""
    f = np.asarray(result["force_on_anchor"])
    return math.hypot(f[0], f[1]), f[2]


@pytest.mark.parametrize("mass, ea", [STEEL, DYNEEMA, (0.14, math.inf)])
def test_agrees_with_irvines_closed_form(mass, ea):
    w = mass * G
    for anchor, attachment, length in spans(4, 120):
        r = cdpr.catenary(anchor, attachment, length, mass, ea)
        assert r["status"] == "converged"
        h, v0 = end_forces(r, length, w)
        x, z = forward(h, v0, length, w, ea)
        d = attachment - anchor
        chord = np.linalg.norm(d)
        assert x == pytest.approx(math.hypot(d[0], d[1]), rel=1e-6, abs=1e-6 * chord)
        assert z == pytest.approx(d[2], rel=1e-6, abs=1e-6 * chord)
        # The attachment force: −(H·e + V1·ẑ), V1 = V0 + w·L0, e from the anchor towards it.
        e = np.array([d[0], d[1], 0.0]) / math.hypot(d[0], d[1])
        expected = -(h * e + np.array([0.0, 0.0, v0 + w * length]))
        np.testing.assert_allclose(r["force_on_attachment"], expected, rtol=1e-9,
                                   atol=1e-9 * r["tension_anchor"])
        assert r["tension_attachment"] == pytest.approx(np.linalg.norm(expected), rel=1e-9)


def test_upper_end_pulls_harder_by_weight_times_rise():
    mass = 0.14
    for anchor, attachment, length in spans(8, 60):
        r = cdpr.catenary(anchor, attachment, length, mass, math.inf)
        rise = attachment[2] - anchor[2]
        scale = r["tension_anchor"] + mass * G * length
        assert r["tension_attachment"] - r["tension_anchor"] == pytest.approx(
            mass * G * rise, abs=1e-9 * scale)


def test_sag_is_the_largest_distance_of_the_shape_from_its_chord():
    mass, ea = STEEL
    w = mass * G
    for anchor, attachment, length in spans(12, 40):
        r = cdpr.catenary(anchor, attachment, length, mass, ea)
        h, v0 = end_forces(r, length, w)
        d = attachment - anchor
        span, chord = math.hypot(d[0], d[1]), np.linalg.norm(d)
        s = np.linspace(0.0, length, 20001)
        pts = np.array([forward(h, v0, si, w, ea) if si > 0 else (0.0, 0.0) for si in s])
        largest = np.max(np.abs(-d[2] * pts[:, 0] + span * pts[:, 1]) / chord)
        assert r["sag"] == pytest.approx(largest, rel=1e-6, abs=1e-9 * chord)


def test_weightless_limit_is_the_straight_spring():
    for anchor, attachment, _ in spans(2, 30):
        chord = np.linalg.norm(attachment - anchor)
        length = chord / 1.001
        r = cdpr.catenary(anchor, attachment, length, 1e-12, 3e6)
        spring = 3e6 * (chord - length) / length
        assert r["tension_attachment"] == pytest.approx(spring, rel=1e-9)
        np.testing.assert_allclose(r["force_on_attachment"],
                                   spring * (anchor - attachment) / chord, rtol=1e-8, atol=1e-6)
        assert r["sag"] < 1e-9


def test_rejects_what_has_no_shape():
    with pytest.raises(ValueError):
        cdpr.catenary([0, 0, 0], [10, 0, 0], 9.0, 0.14, math.inf)  # inextensible, too short
    with pytest.raises(ValueError):
        cdpr.catenary([0, 0, 0], [10, 0, 0], -1.0, 0.14, 3e6)
    with pytest.raises(ValueError):
        cdpr.catenary([0, 0, 0], [10, 0], 11.0, 0.14, 3e6)


def test_inspect_sag_matches_per_cable_catenaries(cli):
    pose = [2.0, -1.0, 4.0, 0.0, 0.0, 0.0]
    code, out, err = run_cli(cli, "inspect", STANDIN, "--pose", *pose, "--sag", 0.5,
                             "--stiffness", 3e6)
    assert code == 0, err
    j = json.loads(out)
    robot = cdpr.load_robot(str(STANDIN))
    straight = robot.inspect(pose)
    lengths = np.asarray(j["unstrained_lengths"])
    assert j["sag_converged"] and j["feasible"]
    forces = np.zeros(3)
    for i in range(len(lengths)):
        # The anchor is the attachment plus the cable vector: unit vector × length.
        u = np.asarray(straight["unit_vectors"])[:, i]
        attachment = np.zeros(3)  # the chord only matters relatively
        anchor = attachment + u * straight["lengths"][i]
        r = cdpr.catenary(anchor, attachment, lengths[i], 0.5, 3e6)
        assert r["tension_attachment"] == pytest.approx(j["static_tensions"][i], rel=1e-8)
        assert r["tension_anchor"] == pytest.approx(j["anchor_tensions"][i], rel=1e-8)
        assert r["sag"] == pytest.approx(j["sag"][i], rel=1e-6)
        forces += r["force_on_attachment"]
    # The cables' pull holds the platform's weight (no external force at rest).
    weight = -straight["gravity_wrench"][2]
    assert forces[2] == pytest.approx(weight, rel=1e-3)
    assert math.hypot(forces[0], forces[1]) < 1e-3 * weight
