#!/usr/bin/env python3
"""`cdpr ladder` on hostile scenario file names, read back with Python's csv module (RFC 4180).

Usage: csv_quoting_check.py CDPR_CLI SOURCE_DIR WORK_DIR

Four scenarios: a/s.yaml and b/s.yaml (the same file name: two groups, two output trees), a,b.yaml
(a comma) and 'q"x<newline>y.yaml' (a quote and a newline). ladder.csv must parse to rows of the
header's length whose `scenario` cells are exactly the unique names, and every CSV cdpr wrote there
(ladder.csv, each rung's metrics.csv and timeseries.csv) must parse the same way.
"""

import csv
import os
import shutil
import subprocess
import sys

SCENARIO = """robot: {robot}
control_period: 0.001
trajectory:
  start: [2.0, -1.0, 4.0, 0.0, 0.0, 0.0]
  goal:  [2.0, -0.98, 4.01, 0.0, 0.0, 0.0]
  max_velocity: 0.3
  max_acceleration: 0.3
  max_jerk: 1.0
  hold: 0.1
controllers:
  smc: {{ce: 2.0e-3, cd: 36.0, q: 40.0, k: 0.2, boundary_translation: 6.0e-4, boundary_rotation: 0.5}}
"""


def read_csv(path):
    with open(path, newline="", encoding="utf-8") as handle:
        rows = list(csv.reader(handle))
    header, body = rows[0], rows[1:]
    for number, row in enumerate(body, start=2):
        if len(row) != len(header):
            raise AssertionError(f"{path}: record {number} has {len(row)} fields, the header {len(header)}")
    return header, body


def main():
    cli, source, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    robot = os.path.join(os.path.abspath(source), "robots", "hephaestus_standin.yaml")
    text = SCENARIO.format(robot=robot)
    hostile = ["a/s.yaml", "b/s.yaml", "a,b.yaml", 'q"x\ny.yaml']
    paths = []
    for name in hostile:
        path = os.path.join(work, "in", name)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w") as handle:
            handle.write(text)
        paths.append(path)
    out = os.path.join(work, "out")
    result = subprocess.run([cli, "ladder", *paths, "--out", out, "--no-figures", "--quiet"],
                            capture_output=True, text=True)
    if result.returncode != 0:
        raise AssertionError(f"cdpr ladder exit {result.returncode}: {result.stderr}")
    header, rows = read_csv(os.path.join(out, "ladder.csv"))
    column = header.index("scenario")
    names = []
    for row in rows:
        if row[column] not in names:
            names.append(row[column])
    expected = ["s", "s-2", "a,b", 'q"x\ny']
    if names != expected:
        raise AssertionError(f"ladder.csv scenario names {names!r}, expected {expected!r}")
    if len(rows) != 4 * 5:
        raise AssertionError(f"ladder.csv has {len(rows)} rows, expected 20 (4 scenarios x 5 rungs x smc)")
    for name in expected:  # one output tree each: b/s.yaml did not overwrite a/s.yaml
        for rung in ("ideal", "winches"):
            folder = os.path.join(out, name, rung)
            read_csv(os.path.join(folder, "metrics.csv"))
            read_csv(os.path.join(folder, "smc", "timeseries.csv"))
    for extra in ("slack_cable_steps", "cable_over_max_steps", "bound_steps", "rate_limited_steps"):
        if extra not in header:
            raise AssertionError(f"ladder.csv has no column {extra}")
    print("ok: ladder.csv and every metrics.csv / timeseries.csv parse as RFC 4180 with hostile names")


if __name__ == "__main__":
    main()
