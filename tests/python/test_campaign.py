#!/usr/bin/python3
"""Tests of cdpr_study.campaign (summary.md and figures of `cdpr campaign`) on a synthetic runs.csv
whose statistics are known by construction."""

import os
import shutil
import sys
import tempfile
import unittest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PYTHON_DIR = os.path.join(REPO, "python")
if PYTHON_DIR not in sys.path:
    sys.path.insert(0, PYTHON_DIR)

from cdpr_study import campaign  # noqa: E402

HEADER = ("run,controller,sample,plant.perturb.mass_scale,disturbances.0.wrench,"
          "max_translation_error,rms_translation_error,max_rotation_error,rms_rotation_error,"
          "max_tension,min_tension,max_tension_rate,max_rms_tension_rate,energy,status,"
          "max_cable_tension,min_cable_tension,stop_time,message")


def row(run, controller, mass, max_error_mm, status="completed"):
    e = max_error_mm * 1e-3
    metrics = [e, e / 2, 0.0, 0.0, 1000.0 + run, 10.0, 0.0, 0.0, 1.0]
    cells = [str(run), controller, str(run // 2), repr(mass), "1 2 3 4 5 6"]
    if status == "completed":
        cells += [repr(v) for v in metrics] + [status, "", "", "6", ""]
    else:
        cells += [""] * 9 + [status, "", "", "2.5", '"diverged, at t = 2.5 s"']
    return ",".join(cells)


class CampaignSummaryTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="cdpr_campaign_py_")

    def tearDown(self):
        shutil.rmtree(self.dir)

    def write(self, rows):
        with open(os.path.join(self.dir, "runs.csv"), "w") as f:
            f.write(HEADER + "\n" + "\n".join(rows) + "\n")

    def test_statistics_and_failure_rate_per_controller(self):
        # a: max errors 1..9 mm (median 5); b: 2, 4, 6 mm and one diverged run (25 %).
        rows = [row(i, "a", 1.0 + 0.01 * i, float(i + 1)) for i in range(9)]
        rows += [row(9 + i, "b", 1.0, 2.0 * (i + 1)) for i in range(3)]
        rows.append(row(12, "b", 1.1, 0.0, status="diverged"))
        self.write(reversed(rows))  # order of rows must not matter
        path = campaign.run(self.dir)
        with open(path) as f:
            text = f.read()
        lines = {line.split("|")[1].strip(): line for line in text.splitlines()
                 if line.startswith("| a ") or line.startswith("| b ")}
        self.assertIn("| 9 | 0 (0 %) | 5 / 8.2 / 9 |", lines["a"])
        self.assertIn("| 4 | 1 (25 %) | 4 / 5.6 / 6 |", lines["b"])
        self.assertIn("diverged: 1", text)
        for name in ("campaign_distributions.png", "campaign_versus.png"):
            self.assertGreater(os.path.getsize(os.path.join(self.dir, name)), 1000)

    def test_missing_runs_is_one_line_error(self):
        self.assertEqual(campaign.main([self.dir]), 1)


if __name__ == "__main__":
    unittest.main()
