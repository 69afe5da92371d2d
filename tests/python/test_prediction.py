"""cdpr_prediction: reading prediction.csv back into (sample, stage) arrays, the figures with and
without a sweep, and a one-line error for a file with missing rows.

Independent truth: synthetic folders whose errors are a known function of (sample, model, stage).
"""

import json
import os
import tempfile
import unittest

import cdpr_prediction

HORIZON = 5


def error_of(sample, model, stage):
    return (1 + sample) * stage * (2.0 if model == "lti" else 1.0) * 1e-6


def write_run(directory, samples=6, drop_last_row=False):
    lines = ["t,model,stage,e_trans,e_rot"]
    for s in range(samples):
        for model in ("lti", "ltv"):
            for k in range(1, HORIZON + 1):
                e = error_of(s, model, k)
                lines.append(f"{0.01 * s},{model},{k},{e},{0.5 * e}")
    if drop_last_row:
        lines.pop()
    with open(os.path.join(directory, "prediction.csv"), "w", encoding="utf-8") as handle:
        handle.write("\n".join(lines) + "\n")
    rows = ["t,x,y,z,roll,pitch,yaw,speed_ref,speed,angular_speed_ref,angular_speed"]
    for s in range(samples):
        rows.append(f"{0.01 * s},2,{-1 + 0.1 * s},{4 + 0.05 * s},0,0,0,0.3,{0.05 * s},0,{0.1 * s}")
    with open(os.path.join(directory, "samples.csv"), "w", encoding="utf-8") as handle:
        handle.write("\n".join(rows) + "\n")


def write_summary(directory, sweep):
    run = {"scenario": "synthetic.yaml", "samples": 6, "skipped": 0, "complete": True}
    summary = {"horizon": HORIZON, "time_step": 0.005, "every": 1, "run": run,
               "sweep": dict(run, scenario="sweep.yaml") if sweep else None}
    with open(os.path.join(directory, "summary.json"), "w", encoding="utf-8") as handle:
        json.dump(summary, handle)


class ReadBack(unittest.TestCase):
    def test_errors_come_back_by_sample_and_stage(self):
        with tempfile.TemporaryDirectory() as directory:
            write_run(directory)
            write_summary(directory, sweep=False)
            _, errors, samples = cdpr_prediction.load(directory)
            self.assertEqual(samples["t"].size, 6)
            for model in ("lti", "ltv"):
                trans, rot = errors[model]
                self.assertEqual(trans.shape, (6, HORIZON))
                for s in range(6):
                    for k in range(1, HORIZON + 1):
                        self.assertAlmostEqual(trans[s, k - 1], error_of(s, model, k), places=15)
                        self.assertAlmostEqual(rot[s, k - 1], 0.5 * error_of(s, model, k), places=15)

    def test_missing_rows_are_a_one_line_error(self):
        with tempfile.TemporaryDirectory() as directory:
            write_run(directory, drop_last_row=True)
            write_summary(directory, sweep=False)
            with self.assertRaises(cdpr_prediction.PredictionInputError) as raised:
                cdpr_prediction.load(directory)
            self.assertIn("ltv rows", str(raised.exception))
            self.assertNotIn("\n", str(raised.exception))


class Figures(unittest.TestCase):
    def test_three_figures_with_and_without_a_sweep(self):
        for sweep in (False, True):
            with tempfile.TemporaryDirectory() as directory:
                write_run(directory)
                if sweep:
                    os.makedirs(os.path.join(directory, "sweep"))
                    write_run(os.path.join(directory, "sweep"), samples=6)
                write_summary(directory, sweep)
                written = cdpr_prediction.run(directory)
                self.assertEqual(written, ["fig_error_vs_stage", "fig_error_vs_speed", "fig_error_vs_position"])
                for name in written:
                    for fmt in ("png", "svg"):
                        self.assertGreater(os.path.getsize(os.path.join(directory, f"{name}.{fmt}")), 1000)


if __name__ == "__main__":
    unittest.main()
