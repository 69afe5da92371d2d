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
