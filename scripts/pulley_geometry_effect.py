#!/usr/bin/env python3
"""How far the ideal model (straight cables from fixed points) is from the swivel-pulley model.

For each robot, the pulley variant and the ideal variant (the same file without its `pulley`
keys) are evaluated with `cdpr inspect` on a grid of positions (orientation 0); over the poses
where the ideal model is wrench-feasible, it reports max and RMS of the length difference
l_pulley - l_ideal (m), its largest spread over the poses for one cable (what a constant
per-cable offset cannot absorb) and of the direction change of each cable's unit vector (deg; W's force
rows), and the largest |dW| entry. Writes DIR/pulley_effect.json and DIR/pulley_effect.png
(docs/geometry.md quotes them).

usage: pulley_geometry_effect.py CDPR_BINARY OUT_DIR
"""
import json
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

# robot name, pulley robot file (or (base file, pulley radius, axis rule)), position grid
CASES = [
    ("stand-in (0.1 m pulleys)", os.path.join(ROOT, "robots", "hephaestus_standin_pulleys.yaml"),
     None, (np.arange(0.5, 3.51, 0.5), np.arange(-4.0, 4.01, 1.0), np.arange(2.0, 9.01, 1.0))),
    # CoGiRo's posts: each cable assumed to come up its post from a winch at the foot (axis +z).
    ("CoGiRo (0.1 m pulleys, assumed)", os.path.join(ROOT, "robots", "cogiro.yaml"), 0.1,
     (np.arange(-5.0, 5.01, 1.0), np.arange(-4.0, 4.01, 1.0), np.arange(1.0, 4.01, 0.5))),
]


def variants(path, radius, out_dir, tag):
    with open(path) as f:
        robot = yaml.safe_load(f)
    ideal = json.loads(json.dumps(robot))
    for cable in ideal["cables"]:
        cable.pop("pulley", None)
    if radius is not None:
        for cable in robot["cables"]:
            cable["pulley"] = {"radius": radius, "axis": [0, 0, 1]}
    files = []
    for name, data in (("pulley", robot), ("ideal", ideal)):
        file = os.path.join(out_dir, f"{tag}_{name}.yaml")
        with open(file, "w") as f:
            yaml.safe_dump(data, f)
        files.append(file)
    return files


def inspect(binary, robot, position):
    out = subprocess.run([binary, "inspect", robot, "--pose"] + [repr(float(v)) for v in position]
                         + ["0", "0", "0"], capture_output=True, text=True)
    return json.loads(out.stdout) if out.returncode == 0 else None


def main():
    binary, out_dir = sys.argv[1:3]
    os.makedirs(out_dir, exist_ok=True)
    summary = {}
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for k, (label, path, radius, grid) in enumerate(CASES):
        pulley_file, ideal_file = variants(path, radius, out_dir, f"robot{k}")
        dl, angle, dw = [], [], []
        for x in grid[0]:
            for y in grid[1]:
                for z in grid[2]:
                    a = inspect(binary, pulley_file, (x, y, z))
                    b = inspect(binary, ideal_file, (x, y, z))
                    if a is None or b is None or not b["feasible"]:
                        continue
                    dl.append(np.array(a["lengths"]) - np.array(b["lengths"]))
                    ua, ub = np.array(a["unit_vectors"]), np.array(b["unit_vectors"])
                    cos = np.clip(np.sum(ua * ub, axis=0), -1.0, 1.0)
                    angle.append(np.degrees(np.arccos(cos)))
                    dw.append(np.abs(np.array(a["wrench_matrix"]) - np.array(b["wrench_matrix"])).max())
        dl, angle, dw = np.array(dl), np.array(angle), np.array(dw)
        summary[label] = {
            "poses": int(len(dl)),
            "length_difference_max_m": float(np.abs(dl).max()),
            "length_difference_rms_m": float(np.sqrt(np.mean(dl ** 2))),
            "length_difference_mean_m": float(dl.mean()),
            # What a constant length offset per cable (calibration) cannot absorb.
            "length_difference_spread_max_m": float((dl.max(axis=0) - dl.min(axis=0)).max()),
            "direction_change_max_deg": float(angle.max()),
            "direction_change_rms_deg": float(np.sqrt(np.mean(angle ** 2))),
            "wrench_matrix_max_abs_difference": float(dw.max()),
        }
        axes[0].hist(dl.ravel() * 1000.0, bins=40, alpha=0.6, label=label)
        axes[1].hist(angle.ravel(), bins=40, alpha=0.6, label=label)
    axes[0].set_xlabel("l_pulley - l_ideal per cable (mm)")
    axes[0].set_ylabel("cable-poses")
    axes[1].set_xlabel("direction change of u_i (deg)")
    for ax in axes:
        ax.legend(fontsize=8)
    fig.suptitle("Ideal cable model vs swivel pulleys, over the wrench-feasible grid")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "pulley_effect.png"), dpi=120)
    with open(os.path.join(out_dir, "pulley_effect.json"), "w") as f:
        json.dump(summary, f, indent=2)
    print(json.dumps(summary, indent=2))


if __name__ == "__main__":
    main()
