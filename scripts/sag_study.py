#!/usr/bin/env python3
"""What sagging cables change (docs/geometry.md): prints the docs' Markdown tables and draws
docs/figures/sag_study.png.

    PYTHONPATH=build/python /usr/bin/python3 scripts/sag_study.py --out results/sag_study \
        [--cdpr build/bin/cdpr] [--figure docs/figures/sag_study.png]

1. Sag at rest (`cdpr inspect --sag M --stiffness EA`) on the stand-in and on CoGiRo for 6 mm
   steel and 6 mm Dyneema: the largest sag, the sag of the least-loaded cable, how far the static
   tensions move from the straight cables' and the anchor-to-attachment tension gap.
2. One cable (`cdpr.catenary`): sag against tension for 10 m and 15 m spans at 30° (figure, left).
3. Tracking with a sagging plant and a straight-cable controller model: `cdpr simulate` of
   scenarios/paper_sag.yaml and scenarios/cogiro_sag.yaml (elastic cables on winches) with
   plant.cables.mass_per_length set to each mass of MASSES, every controller (figure, right).
"""
import argparse
import json
import math
import os
import subprocess

import yaml

CABLES = [("6 mm steel", 0.14, 3.0e6), ("6 mm Dyneema", 0.022, 3.0e5)]
ROBOTS = [("stand-in", "robots/hephaestus_standin.yaml", [2.0, -1.0, 4.0, 0.0, 0.0, 0.0]),
          ("CoGiRo", "robots/cogiro.yaml", [-1.0, -1.0, 3.0, 0.0, 0.0, 0.0])]
SCENARIOS = [("stand-in", "scenarios/paper_sag.yaml"), ("CoGiRo", "scenarios/cogiro_sag.yaml")]
MASSES = [0.0, 0.022, 0.14, 0.5, 1.0]  # kg/m: straight, Dyneema, steel, heavier (16 mm), 22 mm
CONTROLLERS = ["pid_plus", "smc", "mpc"]


def inspect(cdpr, robot, pose, mass=None, ea=None):
    args = [cdpr, "inspect", robot, "--pose", *map(str, pose)]
    if mass is not None:
        args += ["--sag", str(mass), "--stiffness", str(ea)]
    return json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)


def sag_at_rest(cdpr):
    print("| robot | cable | largest sag (mm) | sag at the least tension (mm, N) | "
          "max change of static tension (N) | max anchor − attachment tension (N) |")
    print("|---|---|---|---|---|---|")
    for name, robot, pose in ROBOTS:
        straight = inspect(cdpr, robot, pose)
        for cable, mass, ea in CABLES:
            j = inspect(cdpr, robot, pose, mass, ea)
            tau, sag, anchor = j["static_tensions"], j["sag"], j["anchor_tensions"]
            low = min(range(len(tau)), key=lambda i: tau[i])
            change = max(abs(a - b) for a, b in zip(tau, straight["static_tensions"]))
            gap = max(abs(a - b) for a, b in zip(anchor, tau))
            print(f"| {name} | {cable} | {1e3 * max(sag):.1f} | {1e3 * sag[low]:.1f} at "
                  f"{tau[low]:.0f} | {change:.1f} | {gap:.1f} |")


def sag_curves():
    import cdpr as lib
    tensions = [10.0 * 10 ** (k / 20.0) for k in range(61)]  # 10 N .. 10 kN
    curves = []
    for span in (10.0, 15.0):
        slope = math.radians(30.0)
        anchor = [0.0, 0.0, 0.0]
        attachment = [span * math.cos(slope), 0.0, -span * math.sin(slope)]
        for cable, mass, ea in CABLES:
            sags = []
            for t in tensions:
                length, r = lib_length_for_tension(lib, anchor, attachment, t, mass, ea)
                sags.append(r["sag"] if r else float("nan"))
            curves.append((f"{cable}, {span:.0f} m", tensions, sags))
    return curves


def lib_length_for_tension(lib, anchor, attachment, tension, mass, ea):
    """The unstrained length whose attachment tension is `tension` (bisection on the taut branch)."""
    chord = math.dist(anchor, attachment)
    lo, hi = chord * (1.0 - 0.5), chord * 1.5
    f = lambda l0: lib.catenary(anchor, attachment, l0, mass, ea)["tension_attachment"] - tension
    if f(lo) < 0.0:
        return None, None
    # The taut branch ends at the least tension: search it from the short end.
    grid = [lo + (hi - lo) * k / 400.0 for k in range(401)]
    for a, b in zip(grid, grid[1:]):
        if f(a) >= 0.0 > f(b):
            for _ in range(80):
                m = 0.5 * (a + b)
                a, b = (m, b) if f(m) >= 0.0 else (a, m)
            return a, lib.catenary(anchor, attachment, a, mass, ea)
    return None, None


def tracking(cdpr, out):
    results = {}
    for name, scenario in SCENARIOS:
        with open(scenario) as fh:
            base = yaml.safe_load(fh)
        base["robot"] = os.path.abspath(os.path.join(os.path.dirname(scenario), base["robot"]))
        for mass in MASSES:
            variant = json.loads(json.dumps(base))
            variant["plant"]["cables"]["mass_per_length"] = mass
            folder = os.path.join(out, f"{name}_{mass}")
            os.makedirs(folder, exist_ok=True)
            path = os.path.join(folder, "scenario.yaml")
            with open(path, "w") as fh:
                yaml.safe_dump(variant, fh)
            for c in CONTROLLERS:
                run = os.path.join(folder, c)
                subprocess.run([cdpr, "simulate", path, "--controller", c, "--out", run, "--quiet"],
                               check=False, capture_output=True)
                try:
                    with open(os.path.join(run, "metrics.json")) as fh:
                        m = json.load(fh)
                except OSError:
                    m = {"status": "failed"}
                results[(name, mass, c)] = m
    print("| robot | mass per length (kg/m) | " +
          " | ".join(f"{c} max / RMS e_trans (mm)" for c in CONTROLLERS) + " | SMC min cable tension (N) |")
    print("|---|---|" + "---|" * (len(CONTROLLERS) + 1))
    for name, _ in SCENARIOS:
        for mass in MASSES:
            cells = []
            for c in CONTROLLERS:
                m = results[(name, mass, c)]
                e = m.get("max_translation_error")
                cells.append(f"{1e3 * e:.3f} / {1e3 * m['rms_translation_error']:.3f}"
                             if e is not None and m.get("status") == "completed" else "div.")
            smc = results[(name, mass, "smc")]
            cells.append(f"{smc.get('min_cable_tension', float('nan')):.1f}")
            print(f"| {name} | {mass} | " + " | ".join(cells) + " |")
    return results


def figure(curves, results, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2))
    for label, t, s in curves:
        left.loglog(t, [1e3 * v for v in s], label=label)
    left.set_xlabel("tension at the attachment (N)")
    left.set_ylabel("sag (mm)")
    left.set_title("One cable at 30°: sag against tension")
    left.grid(True, which="both", alpha=0.3)
    left.legend(fontsize=8)
    styles = {"stand-in": "-", "CoGiRo": "--"}
    for name, _ in SCENARIOS:
        for c in CONTROLLERS:
            xs, ys = [], []
            for mass in MASSES:
                m = results[(name, mass, c)]
                # A completed run that does not track (> 0.1 m) is left out with the diverged ones.
                if m.get("status") == "completed" and m["max_translation_error"] < 0.1:
                    xs.append(mass)
                    ys.append(1e3 * m["max_translation_error"])
            right.plot(xs, ys, styles[name], marker="o", label=f"{c}, {name}")
    right.set_xlabel("plant's cable mass per length (kg/m); controllers assume 0")
    right.set_ylabel("max translation error (mm)")
    right.set_yscale("log")
    right.set_title("Tracking with sagging cables (runs that diverge omitted)")
    right.grid(True, which="both", alpha=0.3)
    right.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", required=True)
    p.add_argument("--cdpr", default="build/bin/cdpr")
    p.add_argument("--figure", default="docs/figures/sag_study.png")
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    sag_at_rest(a.cdpr)
    print()
    curves = sag_curves()
    results = tracking(a.cdpr, a.out)
    figure(curves, results, a.figure)


if __name__ == "__main__":
    main()
