#!/usr/bin/env python3
"""What the MPC options do on one scenario: runs `cdpr simulate ... --controller mpc` once per
variant (a copy of the scenario with some `controllers.mpc` keys changed) and prints one Markdown
table row per variant (docs/mpc.md shows the tables).

    /usr/bin/python3 scripts/mpc_variants_study.py scenarios/paper_disturbance_strong.yaml \
        --out results/mpc_variants [--cdpr build/bin/cdpr] [--window 2.0 2.5]

Columns: bound-to-bound switches in the window (a cable that reaches τmin and then τmax, or the
other way round, counts one; the largest count over the cables and the sum over all cables), the
largest and the largest per-cable RMS tension rate (whole run, metrics.json), the largest and RMS
e_trans, the largest e_rot, the largest e_trans in the 0.5 s before the window (the steady error
before the gust) and at the end, and the median step time.
"""
import argparse
import csv
import json
import os
import subprocess
import sys

import yaml

# name: overrides of controllers.mpc
VARIANTS = [
    ("paper (N = 20)", {}),
    ("w_r = 1e-6", {"weight_tension_rate": 1e-6}),
    ("w_r = 1e-4", {"weight_tension_rate": 1e-4}),
    ("w_r = 1e-3", {"weight_tension_rate": 1e-3}),
    ("w_r = 1e-2", {"weight_tension_rate": 1e-2}),
    ("w_r = 1e-1", {"weight_tension_rate": 1e-1}),
    ("N = 30", {"horizon": 30}),
    ("N = 40", {"horizon": 40}),
    ("N = 40, w_r = 1e-2", {"horizon": 40, "weight_tension_rate": 1e-2}),
    ("static", {"tension_reference": "static"}),
    ("ltv", {"model": "ltv"}),
    ("ltv, static", {"model": "ltv", "tension_reference": "static"}),
]


def switches(column, low, high, tolerance):
    """Bound-to-bound switches of one cable's tension samples."""
    last, count = None, 0
    for tau in column:
        at = "min" if tau <= low + tolerance else "max" if tau >= high - tolerance else None
        if at is not None and last is not None and at != last:
            count += 1
        if at is not None:
            last = at
    return count


def run(cdpr, scenario_path, overrides, out_dir):
    with open(scenario_path) as handle:
        scenario = yaml.safe_load(handle)
    base = os.path.dirname(os.path.abspath(scenario_path))
    scenario["robot"] = os.path.normpath(os.path.join(base, scenario["robot"]))
    scenario["controllers"]["mpc"].update(overrides)
    os.makedirs(out_dir, exist_ok=True)
    copy = os.path.join(out_dir, "scenario.yaml")
    with open(copy, "w") as handle:
        yaml.safe_dump(scenario, handle, sort_keys=False)
    subprocess.run([cdpr, "simulate", copy, "--controller", "mpc", "--out", out_dir], check=True,
                   stdout=subprocess.DEVNULL)
    with open(os.path.join(out_dir, "metrics.json")) as handle:
        metrics = json.load(handle)
    with open(os.path.join(out_dir, "timeseries.csv")) as handle:
        rows = list(csv.DictReader(handle))
    return metrics, rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("scenario")
    parser.add_argument("--out", required=True)
    parser.add_argument("--cdpr", default=os.path.join(os.path.dirname(__file__), "..", "build", "bin", "cdpr"))
    parser.add_argument("--window", nargs=2, type=float, default=[2.0, 2.5])
    parser.add_argument("--tau-min", type=float, default=100.0, help="N (the robot's τmin)")
    parser.add_argument("--tau-max", type=float, default=14000.0, help="N (the robot's τmax)")
    args = parser.parse_args()
    start, end = args.window
    tolerance = 1e-3 * (args.tau_max - args.tau_min)
    print("| variant | switches (max/cable, all) | max τ̇ (kN/s) | max rms τ̇ (kN/s) | max e_trans (mm) "
          "| rms e_trans (mm) | max e_rot (mrad) | e_trans before (µm) | e_trans end (µm) | step median (µs) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for index, (name, overrides) in enumerate(VARIANTS):
        metrics, rows = run(args.cdpr, args.scenario, overrides, os.path.join(args.out, f"v{index}"))
        cables = sorted(k for k in rows[0] if k.startswith("tension_") and k[8:].isdigit())
        window = [r for r in rows if start <= float(r["t"]) <= end]
        counts = [switches([float(r[c]) for r in window], args.tau_min, args.tau_max, tolerance) for c in cables]
        before = [float(r["e_trans"]) for r in rows if start - 0.5 <= float(r["t"]) < start]
        print(f"| {name} | {max(counts)}, {sum(counts)} | {metrics['max_tension_rate'] * 1e-3:.0f} "
              f"| {metrics['max_rms_tension_rate'] * 1e-3:.1f} | {metrics['max_translation_error'] * 1e3:.2f} "
              f"| {metrics['rms_translation_error'] * 1e3:.3f} | {metrics['max_rotation_error'] * 1e3:.2f} "
              f"| {max(before) * 1e6:.2f} | {float(rows[-1]['e_trans']) * 1e6:.3f} "
              f"| {metrics['control_time_us']['median']:.0f} |")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
