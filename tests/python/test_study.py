#!/usr/bin/python3
"""Tests of the cdpr_study package (figures and report of `cdpr compare`).

Run: PYTHONPATH=python /usr/bin/python3 -m unittest discover -s tests/python

A synthetic `cdpr compare` folder is generated with analytic time series: the disturbance response
of each controller is a damped sine (oscillatory) or a bump s/τ·e^(1−s/τ) (not oscillatory), whose
settling times and zero crossings are known in closed form; the tensions are ramps of chosen rates
and plateaus plus a chosen chatter, and the metrics are computed here from the contract's
definitions. The report's verdicts are then checked against verdicts derived here from the same
numbers, in cases built so that every claim holds, and so that every claim fails.
"""

import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ElementTree

import numpy as np

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PYTHON_DIR = os.path.join(REPO, "python")
if PYTHON_DIR not in sys.path:
    sys.path.insert(0, PYTHON_DIR)

from cdpr_study import claims as claim_rules  # noqa: E402
from cdpr_study import data  # noqa: E402

PERIOD = 0.002  # s
DURATION = 4.0  # s
MOTION_END = 1.5  # s: the reference is at rest from here on
T_D = 2.0  # s: the disturbance's start
TAU_MIN, TAU_MAX = 100.0, 14000.0  # N
RATE_CAP = 8.0e5  # N/s
NUM_CABLES = 8
START = np.array([2.0, -1.0, 4.0])
GOAL = np.array([2.0, 0.0, 4.5])
METRIC_KEYS = list(data.SCALAR_METRICS)
TIME_KEYS = ["control_time_us_median", "control_time_us_p99", "control_time_us_max"]

# The damped sine of PID+ in the "holds" case: ln(20)·ω/(σπ) = 4.79, so 4 crossings (see below).
OSC = {"kind": "osc", "amplitude": 6e-3, "sigma": 2.5, "omega": 2 * math.pi * 2.0}


def oscillation_crossings(sigma, omega, hysteresis):
    """Zero crossings (with hysteresis h = fraction of the first peak) of A·e^(−σs)·sin(ωs): its
    extrema are at s_k = (atan(ω/σ) + kπ)/ω with magnitudes ∝ e^(−σ s_k); lobe k counts while
    e^(−σkπ/ω) > h, and each counted lobe after the first is one crossing."""
    return math.floor(math.log(1.0 / hysteresis) * omega / (sigma * math.pi))


def response_shape(spec, s):
    """Deviation along x [m] at s = t − t_d ≥ 0."""
    if spec["kind"] == "osc":
        return spec["amplitude"] * np.exp(-spec["sigma"] * s) * np.sin(spec["omega"] * s)
    x = s / spec["tau"]
    return spec["amplitude"] * x * np.exp(1.0 - x)


def expected_settling(spec):
    """Last time |d| > 5 % of its peak, on a 1 µs grid of the analytic response (not the samples)."""
    s = np.arange(0.0, DURATION - T_D, 1e-6)
    e = np.abs(response_shape(spec, s))
    above = np.nonzero(e > claim_rules.SETTLING_BAND_FRACTION * e.max())[0]
    return s[above[-1]]


def tension_ramp(t, start, base, peak, rate, hold):
    """base → peak at `rate` from `start`, `hold` s at the peak, back at `rate` [N]."""
    rise = (peak - base) / rate
    up = np.clip((t - start) / rise, 0.0, 1.0)
    down = np.clip((t - (start + rise + hold)) / rise, 0.0, 1.0)
    return base + (peak - base) * (up - down)


def make_run(spec):
    """Time series of one controller and its metrics computed from the contract's definitions."""
    t = np.arange(0.0, DURATION + PERIOD / 2, PERIOD)
    phase = np.clip(t / MOTION_END, 0.0, 1.0)
    progress = 0.5 * (1.0 - np.cos(math.pi * phase))  # rest to rest
    speed = np.where(t < MOTION_END, 0.5 * math.pi / MOTION_END * np.sin(math.pi * phase), 0.0)
    p_ref = START + progress[:, None] * (GOAL - START)
    direction = (GOAL - START) / np.linalg.norm(GOAL - START)
    lag = spec.get("lag", 4e-4) * speed / speed.max()
    deviation = -lag[:, None] * direction  # the platform lags behind the reference
    s = np.clip(t - T_D, 0.0, None)
    deviation[:, 0] += np.where(t >= T_D, response_shape(spec["response"], s), 0.0)
    p = p_ref + deviation
    roll = 0.5 * deviation[:, 0]  # rad; e_rot = |roll| for a zero reference orientation
    e_trans = np.linalg.norm(deviation, axis=1)
    e_rot = np.abs(roll)

    base = 6000.0 + 250.0 * np.arange(NUM_CABLES) + 800.0 * progress[:, None]
    tensions = base.copy()
    event = spec["tension_event"]
    tensions[:, 0] = tension_ramp(t, T_D, base[:, 0], event["peak"], event["rate"], event["hold"])
    chatter = spec.get("chatter", 0.0)  # N, amplitude of a 25 Hz ripple on cables 2 … m
    tensions[:, 1:] += chatter * np.sin(2 * math.pi * 25.0 * t)[:, None]

    rates = np.abs(np.diff(tensions, axis=0)) / PERIOD
    metrics = {
        "max_translation_error": float(e_trans.max()),
        "rms_translation_error": float(np.sqrt(np.mean(e_trans**2))),
        "max_rotation_error": float(e_rot.max()),
        "rms_rotation_error": float(np.sqrt(np.mean(e_rot**2))),
        "max_tension": float(tensions.max()),
        "min_tension": float(tensions.min()),
        "max_tension_rate": float(rates.max()),
        "max_rms_tension_rate": float(np.sqrt(np.mean(rates**2, axis=0)).max()),
        "energy": spec["energy"],
    }
    rows = []
    for k in range(t.size):
        pose = [*p[k], roll[k], 0.0, 0.0]
        ref = [*p_ref[k], 0.0, 0.0, 0.0]
        rows.append([t[k], *pose, *ref, e_trans[k], e_rot[k], *tensions[k], "interior", "solved", 7, 12.5])
    stop = spec.get("stop_after")
    if stop is not None:
        rows = [r for r in rows if r[0] <= stop]
    return rows, metrics


def write_study(root, specs, scenario_overrides=None, complete=None):
    """A folder as `cdpr compare` writes it; returns {controller: metrics}."""
    os.makedirs(root, exist_ok=True)
    complete = complete or {}
    header = ["t", "x", "y", "z", "roll", "pitch", "yaw"]
    header += [f"{a}_ref" for a in ("x", "y", "z", "roll", "pitch", "yaw")] + ["e_trans", "e_rot"]
    header += [f"tension_{i}" for i in range(1, NUM_CABLES + 1)]
    header += ["tension_case", "qp_status", "qp_iterations", "control_time_us"]
    all_metrics = {}
    for name, spec in specs.items():
        rows, metrics = make_run(spec)
        folder = os.path.join(root, name)
        os.makedirs(folder, exist_ok=True)
        with open(os.path.join(folder, "timeseries.csv"), "w", newline="") as handle:
            writer = csv.writer(handle)
            writer.writerow(header)
            writer.writerows([repr(v) if isinstance(v, float) else v for v in row] for row in rows)
        is_complete = complete.get(name, True)
        if not is_complete:  # the metrics of a partial run cover the rows written
            metrics = dict(metrics)
        payload = dict(metrics)
        payload["control_time_us"] = {"median": 12.5, "p99": 30.25, "max": 101.0}
        payload.update(
            {
                "status": "completed" if is_complete else "diverged",
                "complete": is_complete,
                "stop_time": rows[-1][0],
            }
        )
        with open(os.path.join(folder, "metrics.json"), "w") as handle:
            json.dump(payload, handle, indent=2)
        all_metrics[name] = metrics
    with open(os.path.join(root, "metrics.csv"), "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["controller", *METRIC_KEYS, *TIME_KEYS])
        for name, metrics in all_metrics.items():
            writer.writerow([name, *(repr(metrics[k]) for k in METRIC_KEYS), "12.5", "30.25", "101"])
    scenario = {
        "scenario": "scenarios/synthetic_disturbance.yaml",
        "robot": "robots/hephaestus_standin.yaml",
        "robot_name": "hephaestus-standin",
        "num_cables": NUM_CABLES,
        "mass": 1000.0,
        "control_period": PERIOD,
        "tension_min": TAU_MIN,
        "tension_max": TAU_MAX,
        "max_tension_rate": RATE_CAP if "mpc" in specs else None,
        "disturbances": [{"start": T_D, "duration": 0.1, "wrench": [55.0, 55.0, 550.0, 0.0, 0.0, 0.0]}],
        "trajectory": {
            "start": [*START, 0.0, 0.0, 0.0],
            "goal": [*GOAL, 0.0, 0.0, 0.0],
            "max_velocity": 0.3,
            "max_acceleration": 0.3,
            "max_jerk": 1.0,
            "hold": 2.5,
            "duration": DURATION,
        },
        "controllers": {
            "pid_plus": {"kp": 71400.0, "ki": 71400.0, "kd": 71400.0},
            "smc": {"ce": 2.0e-3, "cd": 36.0, "q": 40.0, "k": 0.2},
            "mpc": {"horizon": 20, "weight_pose": 6.0e9, "max_tension_rate": RATE_CAP},
        },
        "assumptions": ["control period 2 ms (synthetic test data)", "the wrench lasts 0.1 s"],
        "controller_labels": {"pid_plus": "PID+", "smc": "SMC", "mpc": "MPC"},
    }
    scenario["controllers"] = {k: v for k, v in scenario["controllers"].items() if k in specs}
    scenario.update(scenario_overrides or {})
    with open(os.path.join(root, "scenario.json"), "w") as handle:
        json.dump(scenario, handle, indent=2)
    return all_metrics


def holds_case():
    """Every claim of the paper holds."""
    return {
        "pid_plus": {
            "response": OSC,
            "tension_event": {"peak": 9100.0, "rate": 6.0e4, "hold": 0.05},
            "energy": 50.0e3,
        },
        "smc": {
            "response": {"kind": "bump", "amplitude": 3e-3, "tau": 0.08},
            # 13.7 kN; the 4.95 kN rise in 2.2 steps: the largest rate of all.
            "tension_event": {"peak": 13700.0, "rate": 2.25e6, "hold": 0.05},
            "energy": 51.0e3,
        },
        "mpc": {
            "response": {"kind": "bump", "amplitude": 1e-3, "tau": 0.04},
            "tension_event": {"peak": TAU_MAX, "rate": RATE_CAP, "hold": 0.08},
            "chatter": 1500.0,  # RMS rate 2π·25·1500/√2 ≈ 167 kN/s: the largest
            "energy": 52.5e3,
            "lag": 1e-4,
        },
    }


def fails_case():
    """Every claim of the paper fails."""
    return {
        "pid_plus": {  # not oscillatory, and the fastest to settle
            "response": {"kind": "bump", "amplitude": 2e-3, "tau": 0.02},
            "tension_event": {"peak": 12000.0, "rate": 3.0e6, "hold": 0.05},  # the largest max rate
            "energy": 40.0e3,
        },
        "smc": {
            "response": {"kind": "bump", "amplitude": 3e-3, "tau": 0.08},
            "tension_event": {"peak": 10000.0, "rate": 1.0e6, "hold": 0.05},  # 28.6 % below τmax
            "chatter": 1500.0,  # the largest RMS rate
            "energy": 60.0e3,  # spread 1/3, MPC not the highest
        },
        "mpc": {  # the largest errors; τmax and the cap not reached
            "response": {"kind": "bump", "amplitude": 8e-3, "tau": 0.04},
            "tension_event": {"peak": 12000.0, "rate": 5.0e5, "hold": 0.08},
            "energy": 45.0e3,
        },
    }


def update_metrics_json(root, name, values):
    """Sets keys of ROOT/NAME/metrics.json."""
    path = os.path.join(root, name, "metrics.json")
    with open(path) as handle:
        payload = json.load(handle)
    payload.update(values)
    with open(path, "w") as handle:
        json.dump(payload, handle)


def run_package(directory):
    env = dict(os.environ, PYTHONPATH=PYTHON_DIR)
    return subprocess.run(
        ["/usr/bin/python3", "-m", "cdpr_study", directory],
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )


def claim_rows(report):
    """{claim number: (measured text, verdict)} from the report's claims table."""
    section = report.split("## The paper's claims", 1)[1]
    rows = {}
    for line in section.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split(" | ")]
        if len(cells) == 4 and cells[0].isdigit():
            rows[int(cells[0])] = (cells[2], cells[3].strip("*"))
    return rows


def expected_verdicts(metrics, settling, oscillatory):
    """The claims' verdicts from the numbers, written independently of cdpr_study.claims."""
    present = set(metrics)

    def strict_extreme(subject, key, largest):
        if subject not in present or len(present) < 2:
            return "not applicable"
        others = [metrics[n][key] for n in present if n != subject]
        better = metrics[subject][key] > max(others) if largest else metrics[subject][key] < min(others)
        return "holds" if better else "does not hold"

    verdicts = {}
    if "mpc" in present and len(present) >= 2:
        ok = all(strict_extreme("mpc", k, False) == "holds" for k in ("max_translation_error", "rms_translation_error"))
        verdicts[1] = "holds" if ok else "does not hold"
    else:
        verdicts[1] = "not applicable"
    if "pid_plus" in present and len(present) >= 2:
        slowest = all(settling["pid_plus"] > settling[n] for n in present if n != "pid_plus")
        verdicts[2] = "holds" if slowest and oscillatory["pid_plus"] else "does not hold"
    else:
        verdicts[2] = "not applicable"
    if "mpc" in present:
        m = metrics["mpc"]
        ok = abs(m["max_tension"] - TAU_MAX) <= 0.01 * TAU_MAX and abs(m["max_tension_rate"] - RATE_CAP) <= 0.01 * RATE_CAP
        verdicts[3] = "holds" if ok else "does not hold"
    else:
        verdicts[3] = "not applicable"
    if "smc" in present:
        verdicts[4] = "holds" if abs(metrics["smc"]["max_tension"] - TAU_MAX) <= 0.05 * TAU_MAX else "does not hold"
    else:
        verdicts[4] = "not applicable"
    verdicts[5] = strict_extreme("smc", "max_tension_rate", True)
    verdicts[6] = strict_extreme("mpc", "max_rms_tension_rate", True)
    if "mpc" in present and len(present) >= 2:
        energies = [metrics[n]["energy"] for n in present]
        close = (max(energies) - min(energies)) <= 0.10 * max(energies)
        verdicts[7] = "holds" if close and strict_extreme("mpc", "energy", True) == "holds" else "does not hold"
    else:
        verdicts[7] = "not applicable"
    return verdicts


def check_png(test, path):
    with open(path, "rb") as handle:
        content = handle.read()
    test.assertTrue(content.startswith(b"\x89PNG\r\n\x1a\n"), path)
    test.assertGreater(len(content), 20000, path)  # a real plot, not an empty canvas
    width, height = int.from_bytes(content[16:20], "big"), int.from_bytes(content[20:24], "big")
    test.assertGreater(width, 800, path)
    test.assertGreater(height, 500, path)


def check_svg(test, path):
    root = ElementTree.parse(path).getroot()
    test.assertEqual(root.tag, "{http://www.w3.org/2000/svg}svg", path)
    test.assertGreater(os.path.getsize(path), 20000, path)


FIGURES = ["fig3_errors", "fig4_metrics", "fig5_tensions"]


class StudyTestBase(unittest.TestCase):
    def setUp(self):
        self.root = tempfile.mkdtemp(prefix="cdpr_study_test_")

    def tearDown(self):
        shutil.rmtree(self.root, ignore_errors=True)

    def run_ok(self, directory):
        result = run_package(directory)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertNotIn("cdpr_study", result.stderr)  # (matplotlib may warn about its cache folder)
        self.assertEqual(result.stdout.strip(), f"report: {os.path.join(directory, 'report.md')}")
        with open(os.path.join(directory, "report.md"), encoding="utf-8") as handle:
            return handle.read()

    def assert_outputs(self, directory):
        for name in FIGURES:
            check_png(self, os.path.join(directory, f"{name}.png"))
            check_svg(self, os.path.join(directory, f"{name}.svg"))
        leftovers = [f for f in os.listdir(directory) if f.endswith(".tmp")]
        self.assertEqual(leftovers, [], "temporary files left behind")

    def assert_metrics_in_report(self, directory, report):
        with open(os.path.join(directory, "metrics.csv"), newline="") as handle:
            rows = list(csv.DictReader(handle))
        metrics_section = report.split("## Metrics", 1)[1].split("## Figures", 1)[0]
        for row in rows:
            for key, text in row.items():
                if key != "controller":
                    self.assertIn(text, metrics_section, f"{row['controller']} {key}")
        for link in FIGURES:
            self.assertIn(f"]({link}.png)", report)


class HoldsCaseTest(StudyTestBase):
    """The case built so that every claim of the paper holds."""

    def test_outputs_metrics_and_verdicts(self):
        specs = holds_case()
        metrics = write_study(self.root, specs)
        report = self.run_ok(self.root)
        self.assert_outputs(self.root)
        self.assert_metrics_in_report(self.root, report)
        self.assertIn("# cdpr compare — synthetic_disturbance", report)
        # The settling band the report defines is the one the expected settling times use.
        self.assertEqual(claim_rules.SETTLING_BAND_FRACTION, 0.05)
        self.assertIn("e_trans ≤ e_pre + max(5 % · (e_peak − e_pre), 0.01000 mm)", report)
        self.assertNotIn("⚠", report)  # complete runs, consistent files: no warning

        settling = {n: expected_settling(s["response"]) for n, s in specs.items()}
        oscillatory = {n: s["response"]["kind"] == "osc" for n, s in specs.items()}
        expected = expected_verdicts(metrics, settling, oscillatory)
        self.assertEqual(set(expected.values()), {"holds"}, "the synthetic case is not what it claims to be")
        rows = claim_rows(report)
        self.assertEqual({n: v for n, (_, v) in rows.items()}, expected)
        # The numbers the verdicts use are printed next to them.
        self.assertIn("+0.000 %", rows[3][0])  # MPC exactly at τmax and at its cap
        self.assertIn("-2.143 %", rows[4][0])  # SMC 13.7 kN of 14 kN
        self.assertIn("spread (E_max − E_min)/E_max = 4.762 %", rows[7][0])

    def test_disturbance_response_measures(self):
        """Settling times and zero crossings against the closed forms of the analytic responses."""
        specs = holds_case()
        write_study(self.root, specs)
        study = data.load_study(self.root)
        responses, _ = claim_rules.analyse(study)
        for name, spec in specs.items():
            response = responses[name]
            self.assertAlmostEqual(response.settling_time, expected_settling(spec["response"]), delta=1.01 * PERIOD)
            self.assertEqual(response.axis, "x")
            self.assertAlmostEqual(response.pre_level, 0.0, places=12)  # the reference is at rest
        self.assertEqual(
            responses["pid_plus"].crossings,
            oscillation_crossings(OSC["sigma"], OSC["omega"], claim_rules.CROSSING_HYSTERESIS_FRACTION),
        )
        self.assertEqual(responses["pid_plus"].crossings, 4)
        self.assertEqual(responses["smc"].crossings, 0)
        self.assertEqual(responses["mpc"].crossings, 0)


class FailsCaseTest(StudyTestBase):
    """The case built so that every claim of the paper fails."""

    def test_verdicts(self):
        specs = fails_case()
        metrics = write_study(self.root, specs)
        report = self.run_ok(self.root)
        self.assert_metrics_in_report(self.root, report)
        settling = {n: expected_settling(s["response"]) for n, s in specs.items()}
        oscillatory = {n: s["response"]["kind"] == "osc" for n, s in specs.items()}
        expected = expected_verdicts(metrics, settling, oscillatory)
        self.assertEqual(set(expected.values()), {"does not hold"}, "the synthetic case is not what it claims to be")
        self.assertEqual({n: v for n, (_, v) in claim_rows(report).items()}, expected)


class MissingControllerTest(StudyTestBase):
    def test_claims_naming_a_missing_controller_are_not_applicable(self):
        specs = {k: v for k, v in holds_case().items() if k != "mpc"}
        metrics = write_study(self.root, specs)
        report = self.run_ok(self.root)
        self.assert_outputs(self.root)
        self.assert_metrics_in_report(self.root, report)
        rows = claim_rows(report)
        settling = {n: expected_settling(s["response"]) for n, s in specs.items()}
        expected = expected_verdicts(metrics, settling, {"pid_plus": True, "smc": False})
        self.assertEqual({n: v for n, (_, v) in rows.items()}, expected)
        for number in (1, 3, 6, 7):
            self.assertEqual(rows[number][1], "not applicable")
        for number in (2, 4, 5):
            self.assertEqual(rows[number][1], "holds")

    def test_single_controller(self):
        write_study(self.root, {"smc": holds_case()["smc"]})
        rows = claim_rows(self.run_ok(self.root))
        self.assert_outputs(self.root)
        self.assertEqual(rows[4][1], "holds")
        self.assertEqual({rows[n][1] for n in (1, 2, 3, 5, 6, 7)}, {"not applicable"})


class DivergedRunTest(StudyTestBase):
    def test_incomplete_run_is_flagged(self):
        specs = holds_case()
        specs["smc"]["stop_after"] = 2.3001
        specs["smc"]["response"] = {"kind": "bump", "amplitude": 0.2, "tau": 1.0}  # runs away
        write_study(self.root, specs, complete={"smc": False})
        # The metrics of the diverged run were computed on its partial record, as cdpr does.
        study_metrics = self._partial_metrics(specs["smc"])
        self._rewrite_metrics("smc", study_metrics)
        report = self.run_ok(self.root)
        self.assert_outputs(self.root)
        self.assertIn("## ⚠ Warnings", report)
        self.assertIn("SMC did not complete", report)
        self.assertIn("complete = false", report)
        self.assertIn("stopped at t = 2.300 s", report)
        self.assertIn("⚠ incomplete run (SMC diverged", claim_rows(report)[1][0])
        # No cross-check warning: the metrics agree with the partial record.
        self.assertNotIn("recomputed from", report)

    def _partial_metrics(self, spec):
        rows, _ = make_run(spec)
        table = np.array([[float(v) for v in r[: 15 + NUM_CABLES]] for r in rows])
        e_trans, e_rot, tau = table[:, 13], table[:, 14], table[:, 15:]
        rates = np.abs(np.diff(tau, axis=0)) / PERIOD
        return {
            "max_translation_error": float(e_trans.max()),
            "rms_translation_error": float(np.sqrt(np.mean(e_trans**2))),
            "max_rotation_error": float(e_rot.max()),
            "rms_rotation_error": float(np.sqrt(np.mean(e_rot**2))),
            "max_tension": float(tau.max()),
            "min_tension": float(tau.min()),
            "max_tension_rate": float(rates.max()),
            "max_rms_tension_rate": float(np.sqrt(np.mean(rates**2, axis=0)).max()),
            "energy": 20.0e3,
        }

    def _rewrite_metrics(self, name, metrics):
        update_metrics_json(self.root, name, metrics)
        csv_path = os.path.join(self.root, "metrics.csv")
        with open(csv_path, newline="") as handle:
            rows = list(csv.reader(handle))
        for row in rows[1:]:
            if row[0] == name:
                row[1 : 1 + len(METRIC_KEYS)] = [repr(metrics[k]) for k in METRIC_KEYS]
        with open(csv_path, "w", newline="") as handle:
            csv.writer(handle).writerows(rows)


class InconsistentMetricsTest(StudyTestBase):
    def test_metrics_that_disagree_with_the_time_series_are_flagged(self):
        write_study(self.root, holds_case())
        csv_path = os.path.join(self.root, "metrics.csv")
        with open(csv_path, newline="") as handle:
            rows = list(csv.reader(handle))
        column = rows[0].index("max_tension")
        rows[1][column] = "9500.0"  # pid_plus: 9100 N in its time series
        with open(csv_path, "w", newline="") as handle:
            csv.writer(handle).writerows(rows)
        report = self.run_ok(self.root)
        self.assertIn("PID+: max_tension = 9500.000 in metrics.csv, but 9100.000 recomputed", report)
        self.assertIn("in metrics.csv but", report)  # and it disagrees with metrics.json


class UserFacingReportTest(StudyTestBase):
    """What a first user misread: grades on another robot, a silent saturation, a gust after the end."""

    def _patch_metrics_json(self, name, values):
        update_metrics_json(self.root, name, values)

    def test_claims_are_not_graded_off_the_papers_setup(self):
        write_study(self.root, holds_case(), scenario_overrides={"mass": 91.0})
        report = self.run_ok(self.root)
        rows = claim_rows(report)
        self.assertEqual(len(rows), 7)
        # The rankings of the controllers are the paper robot's; claims 3 and 4 hold a controller
        # against this scenario's own τmax and rate cap, and are graded on any robot.
        self.assertEqual({rows[n][1] for n in (1, 2, 5, 6, 7)}, {"not graded"})
        for n in (3, 4):
            self.assertIn(rows[n][1], {"holds", "does not hold"})
        self.assertIn("mass 91 kg where the paper's is 1000 kg", report)
        # What the run measured leads the report, before the scenario and the claims.
        self.assertLess(report.index("## What this run measured"), report.index("## Scenario"))
        self.assertNotIn("claims hold", report)
        # The measured numbers are still described.
        self.assertIn("max_translation_error", rows[1][0])

    def test_claims_are_not_graded_for_an_offset_free_mpc(self):
        controllers = {
            "pid_plus": {"kp": 71400.0, "ki": 71400.0, "kd": 71400.0},
            "smc": {"ce": 2.0e-3, "cd": 36.0, "q": 40.0, "k": 0.2},
            "mpc": {"horizon": 20, "weight_pose": 6.0e9, "max_tension_rate": RATE_CAP, "offset_free": True,
                    "estimator": "kalman"},
        }
        write_study(self.root, holds_case(), scenario_overrides={"controllers": controllers})
        report = self.run_ok(self.root)
        rows = claim_rows(report)
        self.assertEqual({rows[n][1] for n in (1, 2, 5, 6, 7)}, {"not graded"})
        self.assertIn("MPC gains (offset_free, estimator) differ from the paper's", report)

    def test_saturated_run_is_flagged_beside_the_controller(self):
        write_study(self.root, holds_case())
        samples = int(round(DURATION / PERIOD)) + 1
        for name in ("smc", "mpc"):
            self._patch_metrics_json(
                name, {"samples": samples, "saturated_steps": 0, "tension_fallback_steps": 0, "clipped_steps": 0}
            )
        self._patch_metrics_json(
            "pid_plus",
            {"samples": samples, "saturated_steps": 1990, "tension_fallback_steps": 1985, "clipped_steps": 7},
        )
        report = self.run_ok(self.root)
        self.assertIn("**PID+ ran saturated**", report)
        self.assertIn(f"⚠ 1990 of {samples} steps (99.5 %): tension distribution fell back in 1985, safety net clipped 7", report)
        self.assertIn(f"0 of {samples} steps (0.0 %)", report)
        self.assertNotIn("SMC ran saturated", report)

    def test_a_disturbance_after_the_runs_end_is_not_called_a_stop(self):
        late = [{"start": 10.0, "duration": 0.1, "wrench": [55.0, 55.0, 550.0, 0.0, 0.0, 0.0]}]
        write_study(self.root, holds_case(), scenario_overrides={"disturbances": late})
        report = self.run_ok(self.root)
        self.assertNotIn("stopped before", report)
        self.assertIn("after the run's end at 4", report)


class ElasticPlantTest(StudyTestBase):
    """With an elastic plant the cables carry what the commands do not say (the issue: 0.76-2.35 kN
    in the cables, figures and report showing commands <= 200 N)."""

    def _add_cable_tensions(self, name, extra):
        """Appends cable_tension_i = tension_i + extra to NAME/timeseries.csv, as cdpr writes them."""
        path = os.path.join(self.root, name, "timeseries.csv")
        with open(path, newline="") as handle:
            rows = list(csv.reader(handle))
        header = rows[0]
        first = header.index("tension_1")
        rows[0] = header + [f"cable_tension_{i}" for i in range(1, NUM_CABLES + 1)]
        for row in rows[1:]:
            row += [repr(float(row[first + i]) + extra) for i in range(NUM_CABLES)]
        with open(path, "w", newline="") as handle:
            csv.writer(handle).writerows(rows)

    def test_the_cables_real_tensions_are_read_shown_and_flagged(self):
        write_study(self.root, holds_case())
        self._add_cable_tensions("mpc", 2000.0)
        samples = int(round(DURATION / PERIOD)) + 1
        update_metrics_json(self.root, "mpc", {"max_cable_tension": TAU_MAX + 1500.0, "min_cable_tension": 2100.0,
                                                "samples": samples, "bound_steps": 900, "tension_max_steps": 300,
                                                "rate_limited_steps": 40})
        study = data.load_study(self.root)
        mpc = study.runs["mpc"]
        self.assertIsNotNone(mpc.cable_tensions)
        np.testing.assert_allclose(mpc.shown_tensions, mpc.tensions + 2000.0)
        self.assertIsNone(study.runs["smc"].cable_tensions)
        self.assertIs(study.runs["smc"].shown_tensions, study.runs["smc"].tensions)
        report = self.run_ok(self.root)
        self.assertIn("max_cable_tension (elastic plant)", report)
        self.assertIn("the cables carried more than τmax", report)
        self.assertIn(f"**MPC sat on τmax** in 300 of {samples} steps", report)
        self.assertIn(f"**MPC changed its tensions at its rate cap** in 40 of {samples} steps", report)
        self.assertIn(f"900 of {samples} steps", report)  # bound_steps, in the metrics table
        self.assertIn("the tensions the elastic cables carried, not the commands", report)

    def test_fig4_shows_what_the_cables_carried(self):
        from cdpr_study import figures

        write_study(self.root, holds_case())
        for index, name in enumerate(("pid_plus", "smc", "mpc")):
            update_metrics_json(self.root, name, {"max_cable_tension": TAU_MAX + 1000.0 * index, "min_cable_tension": 50.0})
        study = data.load_study(self.root)
        captured = {}
        original = figures._save
        figures._save = lambda figure, staging, name: captured.setdefault(name, figure)
        try:
            figures.figure_metrics(study, self.root)
        finally:
            figures._save = original
        panel = captured["fig4_metrics"].axes[2]
        self.assertEqual(panel.get_title(loc="left"), "(c) maximum tension the cables carried")
        heights = [patch.get_height() for patch in panel.patches]
        np.testing.assert_allclose(heights, [(TAU_MAX + 1000.0 * i) * 1e-3 for i in range(3)])

    def test_fig5_names_a_run_that_stopped_before_its_window(self):
        from cdpr_study import figures

        specs = holds_case()
        specs["pid_plus"]["stop_after"] = 0.5  # long before the disturbance's window
        write_study(self.root, specs, complete={"pid_plus": False})
        study = data.load_study(self.root)
        captured = {}
        original = figures._save
        figures._save = lambda figure, staging, name: captured.setdefault(name, figure)
        try:
            figures.figure_tensions(study, self.root)
        finally:
            figures._save = original
        axes = captured["fig5_tensions"].axes
        titles = [axis.get_title(loc="left") for axis in axes]
        self.assertTrue(any(t.startswith("(a) PID+") for t in titles), titles)


class HumanNumbersAndColoursTest(unittest.TestCase):
    def test_gains_read_in_six_digits_and_equal_lists_once(self):
        from cdpr_study import report

        # PID+ gains converted from a response: 8 copies of a 17-digit value.
        self.assertEqual(report._gain_text([16916.911964976898] * 8), "16916.9 (each of 8)")
        self.assertEqual(report._gain_text([1.0e-2, 2.5]), "[0.01, 2.5]")
        self.assertEqual(report._gain_text(71400.0), "71400")  # the paper's gains stay as written
        self.assertEqual(report._gain_text(6.0e9), "6000000000")

    def test_campaign_figures_colour_controllers_as_compare_does(self):
        from cdpr_study import campaign
        from cdpr_study.units import controller_colour

        from cdpr_study.units import set_controller_labels

        # What `cdpr compare` gets from scenario.json, `cdpr campaign` hands over in the environment.
        registry = campaign.registry_from_environment(
            {campaign.REGISTRY_VARIABLE: "pid_plus\tPID+\nsmc\tSMC\nmpc\tMPC\n"})
        self.assertEqual(registry, {"pid_plus": "PID+", "smc": "SMC", "mpc": "MPC"})
        set_controller_labels(registry)
        compare_colours = {c: controller_colour(c, list(registry)) for c in registry}
        # A campaign of SMC alone, or in another order, keeps compare's colour for each controller.
        self.assertEqual(campaign.colours(["smc"]), [compare_colours["smc"]])
        self.assertEqual(campaign.colours(["mpc", "pid_plus"]), [compare_colours["mpc"], compare_colours["pid_plus"]])
        self.assertIn("bound_steps", campaign.FIXED)  # a new runs.csv column, not a varied quantity


class BadInputTest(StudyTestBase):
    def assert_fails(self, fragment):
        result = run_package(self.root)
        self.assertEqual(result.returncode, 1)
        lines = result.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, result.stderr)
        self.assertIn(fragment, lines[0])
        self.assertEqual(result.stdout, "")
        produced = [f for f in os.listdir(self.root) if f.startswith(("fig", "report", ".fig", ".report"))]
        self.assertEqual(produced, [], "a failed run left outputs")

    def test_missing_metrics_csv(self):
        write_study(self.root, holds_case())
        os.remove(os.path.join(self.root, "metrics.csv"))
        self.assert_fails("metrics.csv: file not found")

    def test_corrupt_metrics_json_removes_stale_outputs(self):
        write_study(self.root, holds_case())
        for name in ("report.md", "fig3_errors.png"):  # an earlier, now stale, result
            with open(os.path.join(self.root, name), "w") as handle:
                handle.write("old\n")
        with open(os.path.join(self.root, "smc", "metrics.json"), "w") as handle:
            handle.write('{"max_translation_error": 0.1,')
        self.assert_fails("smc/metrics.json: not valid JSON")

    def test_non_numeric_time_series_cell(self):
        write_study(self.root, holds_case())
        path = os.path.join(self.root, "mpc", "timeseries.csv")
        with open(path) as handle:
            lines = handle.read().splitlines()
        cells = lines[5].split(",")
        cells[13] = "abc"
        lines[5] = ",".join(cells)
        with open(path, "w") as handle:
            handle.write("\n".join(lines) + "\n")
        self.assert_fails("mpc/timeseries.csv: line 6, column 'e_trans': 'abc' is not a number")

    def test_missing_tension_column(self):
        write_study(self.root, holds_case(), scenario_overrides={"num_cables": 9})
        self.assert_fails("missing column 'tension_9'")

    def test_controller_without_folder(self):
        write_study(self.root, holds_case())
        shutil.rmtree(os.path.join(self.root, "pid_plus"))
        self.assert_fails("controller 'pid_plus' has no folder")

    def test_missing_directory(self):
        shutil.rmtree(self.root)
        result = run_package(self.root)
        self.assertEqual(result.returncode, 1)
        self.assertEqual(len(result.stderr.strip().splitlines()), 1)
        self.assertIn("not a directory", result.stderr)
        os.makedirs(self.root)

    def test_usage(self):
        result = subprocess.run(
            ["/usr/bin/python3", "-m", "cdpr_study"],
            env=dict(os.environ, PYTHONPATH=PYTHON_DIR),
            capture_output=True,
            text=True,
        )
        self.assertEqual(result.returncode, 1)
        self.assertEqual(len(result.stderr.strip().splitlines()), 1)


class ClaimToleranceTest(unittest.TestCase):
    """The tolerance edges of claims 3, 4 and 7, on metrics alone (no time series needed)."""

    def make_study(self, metrics_by_controller, rate_cap=RATE_CAP):
        scenario = data.Scenario(
            path="",
            name="edges",
            robot_path="",
            robot_name="",
            num_cables=1,
            mass=1000.0,
            control_period=PERIOD,
            tension_min=TAU_MIN,
            tension_max=TAU_MAX,
            max_tension_rate=rate_cap,
            disturbances=[],
            trajectory={},
            controllers={},
            assumptions=[],
        )
        study = data.Study(directory="", scenario=scenario, metrics_columns=METRIC_KEYS)
        for name, values in metrics_by_controller.items():
            metrics = {k: 1.0 for k in METRIC_KEYS}
            metrics.update(values)
            study.runs[name] = data.Run(
                controller=name,
                columns={},
                tensions=np.zeros((1, 1)),
                metrics_json={},
                metrics_row={k: repr(v) for k, v in metrics.items()},
                metrics=metrics,
                complete=True,
                status="completed",
                stop_time=1.0,
            )
        return study

    def verdict(self, study, number):
        return next(c.verdict for c in claim_rules.evaluate_claims(study, {}) if c.number == number)

    def test_mpc_tension_and_rate_tolerance(self):
        inside = {"max_tension": 0.9901 * TAU_MAX, "max_tension_rate": 1.0099 * RATE_CAP}
        self.assertEqual(self.verdict(self.make_study({"mpc": inside}), 3), "holds")
        below = {"max_tension": 0.9899 * TAU_MAX, "max_tension_rate": RATE_CAP}
        self.assertEqual(self.verdict(self.make_study({"mpc": below}), 3), "does not hold")
        over_cap = {"max_tension": TAU_MAX, "max_tension_rate": 1.0101 * RATE_CAP}
        self.assertEqual(self.verdict(self.make_study({"mpc": over_cap}), 3), "does not hold")
        self.assertEqual(self.verdict(self.make_study({"mpc": inside}, rate_cap=None), 3), "not applicable")

    def test_smc_tension_tolerance(self):
        self.assertEqual(self.verdict(self.make_study({"smc": {"max_tension": 0.951 * TAU_MAX}}), 4), "holds")
        self.assertEqual(self.verdict(self.make_study({"smc": {"max_tension": 0.949 * TAU_MAX}}), 4), "does not hold")

    def test_energy_spread(self):
        close = {"mpc": {"energy": 100.0}, "smc": {"energy": 90.1}, "pid_plus": {"energy": 95.0}}
        self.assertEqual(self.verdict(self.make_study(close), 7), "holds")
        apart = {"mpc": {"energy": 100.0}, "smc": {"energy": 89.9}, "pid_plus": {"energy": 95.0}}
        self.assertEqual(self.verdict(self.make_study(apart), 7), "does not hold")
        not_highest = {"mpc": {"energy": 100.0}, "smc": {"energy": 100.5}}
        self.assertEqual(self.verdict(self.make_study(not_highest), 7), "does not hold")

    def test_ties_are_not_extremes(self):
        tie = {"smc": {"max_tension_rate": 5.0}, "pid_plus": {"max_tension_rate": 5.0}}
        self.assertEqual(self.verdict(self.make_study(tie), 5), "does not hold")

    def test_crossing_count_hysteresis(self):
        self.assertEqual(claim_rules.count_crossings([0.0, 1.0, -0.04, 0.5, -0.5, 0.2], 0.05), 2)
        self.assertEqual(claim_rules.count_crossings(np.zeros(5), 0.05), 0)


if __name__ == "__main__":
    unittest.main()
