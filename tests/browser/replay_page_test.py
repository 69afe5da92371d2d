"""The replay page in a real browser (headless Chromium): it shows the recorded true pose at the
instants asked, works offline, escapes a hostile robot name and draws a picture.

Runs `cdpr compare` (PID+ and SMC) on the strong-gust scenario with a robot named
`</script><img src=x onerror=alert(1)>`, opens DIR/replay.html from disk, seeks with #t= and
compares what #cdpr-state shows against timeseries.csv of the first run.

    replay_page_test.py CDPR_CLI SOURCE_DIR WORK_DIR   (env CDPR_CHROMIUM, CDPR_NODE override paths)
"""
import csv
import json
import os
import re
import shutil
import subprocess
import sys
import unittest

import matplotlib.image
import numpy

CLI, SOURCE, WORK = sys.argv[1:4] if len(sys.argv) >= 4 else (None, None, None)
CHROMIUM = os.environ.get("CDPR_CHROMIUM", "chromium")
NODE = os.environ.get("CDPR_NODE", "node")
HOSTILE_NAME = "</script><img src=x onerror=alert(1)>"
# Instants asked: before, inside (at the first sample of) and after the gust, between decimated
# samples, and the last sample. Every one is a control sample (1 ms period), so the record holds
# the true pose there.
INSTANTS = ["0.5", "2.05", "2.0", "2.123", "3.777", "100"]
# The only web addresses allowed in the page: namespace identifiers inside three.js, which are
# names, not fetched resources (the page's Content-Security-Policy forbids any fetch anyway).
ALLOWED_URLS = {"http://www.w3.org/1999/xhtml",
                "https://graphics.stanford.edu/papers/envmap/envmap.pdf"}


def read_timeseries(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    t = numpy.array([float(r["t"]) for r in rows])
    pose = numpy.array([[float(r[c]) for c in ("x", "y", "z", "roll", "pitch", "yaw")] for r in rows])
    return t, pose


class ReplayPageInBrowser(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.work = os.path.abspath(WORK)
        shutil.rmtree(cls.work, ignore_errors=True)
        os.makedirs(cls.work)
        with open(os.path.join(SOURCE, "robots", "hephaestus_standin.yaml")) as f:
            robot = f.read()
        robot = re.sub(r"(?m)^name:.*$", "name: " + json.dumps(HOSTILE_NAME), robot)
        robot_path = os.path.join(cls.work, "hostile <robot>.yaml")
        with open(robot_path, "w") as f:
            f.write(robot)
        with open(os.path.join(SOURCE, "scenarios", "paper_disturbance_strong.yaml")) as f:
            scenario = f.read()
        scenario = re.sub(r"(?m)^robot:.*$", "robot: " + json.dumps(robot_path), scenario)
        cls.scenario_path = os.path.join(cls.work, "scenario.yaml")
        with open(cls.scenario_path, "w") as f:
            f.write(scenario)
        cls.out = os.path.join(cls.work, "study")
        subprocess.run([CLI, "compare", cls.scenario_path, "--out", cls.out, "--controllers",
                        "pid_plus", "smc", "--no-figures", "--quiet"], check=True, timeout=120)
        cls.page_path = os.path.join(cls.out, "replay.html")
        with open(cls.page_path, encoding="utf-8") as f:
            cls.html = f.read()
        cls.result_path = os.path.join(cls.work, "browser.json")
        subprocess.run([NODE,
                        os.path.join(SOURCE, "tests", "browser", "replay_driver.mjs"), CHROMIUM,
                        cls.page_path, cls.result_path, os.path.join(cls.work, "shot"), *INSTANTS],
                       check=True, timeout=240)  # the driver's 150 s + stopping Chromium
        with open(cls.result_path) as f:
            cls.browser = json.load(f)
        cls.t, cls.pose = read_timeseries(os.path.join(cls.out, "pid_plus", "timeseries.csv"))

    def test_shows_the_recorded_true_pose_at_each_instant_asked(self):
        self.assertEqual(len(self.browser["states"]), len(INSTANTS))
        for asked, state in zip(INSTANTS, self.browser["states"]):
            expected_t = min(float(asked), self.t[-1])
            self.assertAlmostEqual(state["t"], expected_t, delta=1e-9, msg=f"#t={asked}")
            k = int(numpy.argmin(numpy.abs(self.t - expected_t)))
            self.assertAlmostEqual(self.t[k], expected_t, delta=1e-9)
            shown = numpy.array(state["pose"])
            self.assertEqual(shown.shape, (6,))
            position_miss = numpy.max(numpy.abs(shown[:3] - self.pose[k, :3]))
            angle_miss = numpy.max(numpy.abs(shown[3:] - self.pose[k, 3:]))
            self.assertLess(position_miss, 1e-3, f"#t={asked}: position off by {position_miss} m")
            self.assertLess(angle_miss, 1e-3, f"#t={asked}: angles off by {angle_miss} rad")

    def test_the_platform_moves_between_the_instants(self):
        # The comparison above must not pass on a page that always shows one pose.
        poses = numpy.array([s["pose"] for s in self.browser["states"]])
        self.assertGreater(numpy.ptp(poses[:, 1]), 0.5)

    def test_no_console_error_no_exception(self):
        self.assertEqual(self.browser["problems"], [])
        self.assertTrue(self.browser["page"]["webgl"], "no WebGL canvas: the 3D view did not start")

    def test_hostile_names_are_text(self):
        page = self.browser["page"]
        self.assertEqual(page["title"], "robot " + HOSTILE_NAME)
        self.assertEqual(page["images"], 0)
        self.assertNotIn("<img src=x", self.html)
        self.assertEqual(page["runs"], ["pid_plus", "smc"])

    def test_offline(self):
        urls = set(re.findall(r"https?://[^\s\"'`)<>]+", self.html))
        self.assertLessEqual(urls, ALLOWED_URLS)
        self.assertNotRegex(self.html, r"(?i)(src|href)\s*=\s*[\"']?(https?:)?//")
        self.assertIn("default-src 'none'", self.html)

    def test_small(self):
        self.assertLess(os.path.getsize(self.page_path), 10e6 / 4)

    def test_screenshots_are_not_blank(self):
        for state in self.browser["states"]:
            image = matplotlib.image.imread(state["screenshot"])[:, :, :3]
            height = image.shape[0]
            view = image[: int(0.6 * height)]  # the 3D view above the timeline and the plots
            pixels = (view * 255).astype(int).reshape(-1, 3)
            background = numpy.array([0x15, 0x18, 0x1D])
            drawn = numpy.mean(numpy.any(numpy.abs(pixels - background) > 12, axis=1))
            colours = len(numpy.unique(pixels[:, 0] * 65536 + pixels[:, 1] * 256 + pixels[:, 2]))
            self.assertGreater(drawn, 0.02, state["screenshot"] + ": the 3D view is empty")
            self.assertGreater(colours, 200, state["screenshot"] + ": too few colours")


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
