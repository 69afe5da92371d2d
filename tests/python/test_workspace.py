"""cdpr_workspace: the boundary of a known feasible set, and the figures of a synthetic grid.

Independent truth: a ball of radius R on a cubic grid, whose boundary points (feasible, with an
infeasible neighbour along an axis) are counted here by a direct loop.
"""

import json
import os
import tempfile
import unittest

import numpy as np

import cdpr_workspace


def write_grid(directory, margin_of_xyz, step=0.25, half=2.0):
    values = np.arange(-half, half + step / 2, step)
    lines = ["x,y,z,roll,pitch,yaw,feasible,capacity_margin,min_static_tension,max_static_tension"]
    for z in values:
        for y in values:
            for x in values:  # x fastest, as cdpr writes it
                m = margin_of_xyz(x, y, z)
                lines.append(f"{x},{y},{z},0,0,0,{int(m >= 0)},{m},100,200")
    axis = {"min": -half, "max": half, "step": step, "count": len(values)}
    fixed = {"min": 0.0, "max": 0.0, "step": 1.0, "count": 1}
    summary = {
        "poses": len(values) ** 3,
        "feasible": sum(1 for line in lines[1:] if line.split(",")[6] == "1"),
        "robot": "synthetic",
        "grid": {"x": axis, "y": axis, "z": axis, "roll": fixed, "pitch": fixed, "yaw": fixed},
        "anchors": [[-3, -3, 3], [3, 3, 3]],
    }
    with open(os.path.join(directory, "workspace.csv"), "w", encoding="utf-8") as handle:
        handle.write("\n".join(lines) + "\n")
    with open(os.path.join(directory, "summary.json"), "w", encoding="utf-8") as handle:
        json.dump(summary, handle)
    return values


class BoundaryOfABall(unittest.TestCase):
    def test_boundary_points_are_feasible_points_with_an_infeasible_neighbour(self):
        radius = 1.3
        with tempfile.TemporaryDirectory() as directory:
            values = write_grid(directory, lambda x, y, z: radius - np.sqrt(x * x + y * y + z * z))
            margin, _, counts, _ = cdpr_workspace.load(directory)
            self.assertEqual(counts[:3], [len(values)] * 3)
            found = cdpr_workspace.boundary_points(margin[:, :, :, 0, 0, 0] >= 0.0)
            n = len(values)
            inside = lambda i, j, k: values[i] ** 2 + values[j] ** 2 + values[k] ** 2 <= radius**2
            expected = 0
            for i in range(n):
                for j in range(n):
                    for k in range(n):
                        if not inside(i, j, k):
                            continue
                        neighbours = [(i + d, j, k) for d in (-1, 1)] + [(i, j + d, k) for d in (-1, 1)]
                        neighbours += [(i, j, k + d) for d in (-1, 1)]
                        if any(0 <= a < n and 0 <= b < n and 0 <= c < n and not inside(a, b, c)
                               for a, b, c in neighbours):
                            expected += 1
            self.assertGreater(expected, 0)
            self.assertEqual(int(found.sum()), expected)

    def test_figures_are_written(self):
        with tempfile.TemporaryDirectory() as directory:
            write_grid(directory, lambda x, y, z: 1.0 - abs(x) - abs(y) - 0.2 * z, step=0.5)
            written = cdpr_workspace.run(directory)
            self.assertEqual(written, ["workspace_slices", "workspace_boundary"])
            for name in written:
                for ext in ("png", "svg"):
                    self.assertGreater(os.path.getsize(os.path.join(directory, f"{name}.{ext}")), 1000)

    def test_slices_show_yaw_zero_and_skip_levels_with_nothing_feasible(self):
        # Nine yaws from -0.4 to 0.4 rad: four evenly spread picks miss 0 unless it is kept.
        yaws = np.linspace(-0.4, 0.4, 9)
        levels = cdpr_workspace._slice_levels(yaws, np.ones(9, dtype=bool), angular=True)
        self.assertIn(4, levels)
        self.assertLessEqual(len(levels), cdpr_workspace.MAX_SLICES)
        # Heights: the top two planes hold no feasible pose, so no slice shows them.
        heights = np.linspace(0.0, 5.5, 12)
        feasible = heights < 4.6
        levels = cdpr_workspace._slice_levels(heights, feasible, angular=False)
        self.assertTrue(all(feasible[k] for k in levels), levels)
        self.assertEqual(levels[0], 0)
        self.assertEqual(levels[-1], int(np.nonzero(feasible)[0][-1]))
        # Nothing feasible anywhere: the levels are still spread over the whole axis.
        levels = cdpr_workspace._slice_levels(heights, np.zeros(12, dtype=bool), angular=False)
        self.assertEqual((levels[0], levels[-1]), (0, 11))

    def test_a_truncated_csv_is_an_input_error(self):
        with tempfile.TemporaryDirectory() as directory:
            write_grid(directory, lambda x, y, z: 1.0, step=1.0)
            path = os.path.join(directory, "workspace.csv")
            with open(path, encoding="utf-8") as handle:
                lines = handle.readlines()
            with open(path, "w", encoding="utf-8") as handle:
                handle.writelines(lines[:-3])
            with self.assertRaises(cdpr_workspace.WorkspaceInputError):
                cdpr_workspace.load(directory)


if __name__ == "__main__":
    unittest.main()
