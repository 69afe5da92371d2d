"""Inspect one pose of the stand-in robot: cable lengths, wrench matrix and the tensions that
hold the platform at rest there. Run from the repository root:

    PYTHONPATH=build/python /usr/bin/python3 examples/python/inspect_pose.py
"""
import numpy as np

import cdpr

robot = cdpr.load_robot("robots/hephaestus_standin.yaml")
pose = np.array([2.0, -0.5, 4.2, 0.0, 0.0, 0.1])  # m, rad
report = robot.inspect(pose)
print(f"{robot.name}: {robot.num_cables} cables at pose {pose}")
print("lengths (m):        ", np.round(report["lengths"], 3))
print("static tensions (N):", np.round(report["static_tensions"], 1), f"({report['static_tension_case']})")
# The tensions balance gravity: W·τ = −g.
residual = report["wrench_matrix"] @ report["static_tensions"] + report["gravity_wrench"]
print(f"|W·τ + g| = {np.linalg.norm(residual):.2e} N")
assert report["feasible"] and np.linalg.norm(residual) < 1e-6

# numpy conventions: one row per cable for the points (as in the robot file), batches of poses
# over a leading axis: the lengths along a vertical line, 5 poses at once -> (5, m).
assert robot.anchors.shape == (robot.num_cables, 3)
line = np.array([[2.0, -0.5, z, 0.0, 0.0, 0.1] for z in np.linspace(3.0, 5.0, 5)])
lengths = robot.lengths(line)
print(f"cdpr {cdpr.__version__}: lengths along z = 3..5 m, cable 1 (m):", np.round(lengths[:, 0], 3))
assert lengths.shape == (5, robot.num_cables)
