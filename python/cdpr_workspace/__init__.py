"""Figures of `cdpr workspace` from DIR/workspace.csv and DIR/summary.json.

- workspace_slices.png/.svg: the capacity margin (colour, N) on slices of the grid — x-y at a few
  heights for a position grid (anchors marked), roll-pitch at a few yaws for an orientation grid —
  with the feasible boundary (margin = 0) drawn in black.
- workspace_boundary.png/.svg: a 3D view of the feasible set's boundary points (feasible grid
  points with an infeasible neighbour), when three axes of the grid vary.
"""

import json
import os

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import TwoSlopeNorm  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

AXES = ["x", "y", "z", "roll", "pitch", "yaw"]
UNITS = {"x": "m", "y": "m", "z": "m", "roll": "rad", "pitch": "rad", "yaw": "rad"}
MAX_SLICES = 4


class WorkspaceInputError(Exception):
    """A missing or malformed input file (one-line message)."""


def load(directory):
    """The grid as arrays: margin[i0, …, i5] (axis order x … yaw), the axis values, the summary."""
    summary_path = os.path.join(directory, "summary.json")
    csv_path = os.path.join(directory, "workspace.csv")
    try:
        with open(summary_path, encoding="utf-8") as handle:
            summary = json.load(handle)
        with open(csv_path, encoding="utf-8") as handle:
            header = handle.readline().strip().split(",")
            data = np.loadtxt(handle, delimiter=",", ndmin=2)
        table = {name: data[:, k] for k, name in enumerate(header)}
    except (OSError, ValueError) as error:
        raise WorkspaceInputError(f"{directory}: cannot read the workspace results ({error})") from error
    counts = [int(summary["grid"][name]["count"]) for name in AXES]
    missing = [name for name in AXES + ["capacity_margin"] if name not in table]
    if missing:
        raise WorkspaceInputError(f"{csv_path}: no column {missing[0]}")
    rows = table["capacity_margin"].size
    if rows != int(np.prod(counts)):
        raise WorkspaceInputError(f"{csv_path}: {rows} rows, expected {int(np.prod(counts))}")
    shape = tuple(reversed(counts))  # x runs fastest in the file
    margin = table["capacity_margin"].reshape(shape).transpose()
    values = [table[name].reshape(shape).transpose() for name in AXES]
    axes = [np.unique(v) if c > 1 else v.ravel()[:1] for v, c in zip(values, counts)]
    return margin, axes, counts, summary


def _save(figure, directory, name):
    for fmt in ("png", "svg"):
        final = os.path.join(directory, f"{name}.{fmt}")
        temporary = final + ".tmp." + fmt
        figure.savefig(temporary, format=fmt, bbox_inches="tight", dpi=120)
        os.replace(temporary, final)
    plt.close(figure)


def _label(axis_index):
    name = AXES[axis_index]
    return f"{name} [{UNITS[name]}]"


def _slice_levels(values, has_feasible, angular):
    """Up to MAX_SLICES level indices, evenly spread over the levels that hold some feasible pose
    (a plane with none shows nothing; all levels when none does), with the level nearest 0
    always among them for an angle (yaw = 0 is the slice a reader looks for first)."""
    candidates = [k for k in range(len(values)) if has_feasible[k]] or list(range(len(values)))
    if len(candidates) <= MAX_SLICES:
        chosen = list(candidates)
    else:
        last = len(candidates) - 1
        chosen = sorted({candidates[int(round(k * last / (MAX_SLICES - 1)))] for k in range(MAX_SLICES)})
    if angular:
        zero = min(candidates, key=lambda k: abs(values[k]))
        if zero not in chosen:
            chosen[min(range(len(chosen)), key=lambda j: abs(chosen[j] - zero))] = zero
    return sorted(set(chosen))


def figure_slices(margin, axes, counts, summary, directory):
    varying = [k for k in range(6) if counts[k] > 1]
    if len(varying) < 2:
        return None
    a, b = varying[0], varying[1]
    level_axis = varying[2] if len(varying) > 2 else None
    if level_axis is not None:
        has_feasible = np.moveaxis(margin >= 0.0, level_axis, 0).reshape(counts[level_axis], -1).any(axis=1)
        levels = _slice_levels(axes[level_axis], has_feasible, UNITS[AXES[level_axis]] == "rad")
    else:
        levels = [0]
    finite = margin[np.isfinite(margin)]
    if finite.size == 0:
        return None
    low, high = float(finite.min()), float(finite.max())
    norm = TwoSlopeNorm(vcenter=0.0, vmin=min(low, -1e-9), vmax=max(high, 1e-9))
    columns = len(levels)
    figure, panels = plt.subplots(
        1, columns, figsize=(3.6 * columns + 1.2, 4.6), squeeze=False, layout="constrained"
    )
    image = None
    for panel, level in zip(panels[0], levels):
        index = [0] * 6
        index[a] = slice(None)
        index[b] = slice(None)
        if level_axis is not None:
            index[level_axis] = level
        plane = margin[tuple(index)]  # shape (counts[a], counts[b])
        plane = np.where(np.isfinite(plane), plane, low)
        image = panel.pcolormesh(axes[a], axes[b], plane.T, cmap="RdYlGn", norm=norm, shading="nearest")
        if plane.min() < 0.0 < plane.max():
            panel.contour(axes[a], axes[b], plane.T, levels=[0.0], colors="black", linewidths=1.5)
        if (a, b) == (0, 1):
            anchors = np.asarray(summary.get("anchors", []), dtype=float).reshape(-1, 3)
            if anchors.size:
                panel.plot(anchors[:, 0], anchors[:, 1], "k^", markersize=7, label="anchors (x, y)")
                pad = 0.05 * max(float(np.ptp(anchors[:, 0])), float(np.ptp(anchors[:, 1])), 1.0)
                panel.set_xlim(min(axes[a][0], anchors[:, 0].min()) - pad, max(axes[a][-1], anchors[:, 0].max()) + pad)
                panel.set_ylim(min(axes[b][0], anchors[:, 1].min()) - pad, max(axes[b][-1], anchors[:, 1].max()) + pad)
        if level_axis is not None:
            value = float(axes[level_axis][level])
            span = float(np.ptp(axes[level_axis])) or 1.0
            value = 0.0 if abs(value) < 1e-9 * span else value  # a grid's 5.55e-17 is 0
            title = f"{AXES[level_axis]} = {value:.3g} {UNITS[AXES[level_axis]]}"
        else:
            title = ""
        panel.set_title(title)
        panel.set_xlabel(_label(a))
        panel.set_ylabel(_label(b))
        panel.set_aspect("equal" if (a, b) == (0, 1) else "auto")
    if (a, b) == (0, 1) and summary.get("anchors"):
        # Outside the panels: inside one it covers an anchor or part of the map.
        panels[0][0].legend(loc="upper center", bbox_to_anchor=(0.5, -0.14), fontsize=8)
    bar = figure.colorbar(image, ax=list(panels[0]), shrink=0.85)
    bar.set_label("capacity margin [N]")
    figure.suptitle(
        f"{summary.get('robot', '')}: capacity margin; black line: feasible boundary (margin = 0); "
        f"{summary['feasible']} of {summary['poses']} poses feasible",
        fontsize=10,
    )
    _save(figure, directory, "workspace_slices")
    return "workspace_slices"


def boundary_points(feasible):
    """Feasible points with at least one infeasible neighbour along a grid axis (3D mask)."""
    boundary = np.zeros_like(feasible)
    for axis in range(feasible.ndim):
        for shift in (1, -1):
            neighbour = np.roll(feasible, shift, axis=axis)
            edge = [slice(None)] * feasible.ndim
            edge[axis] = 0 if shift == 1 else -1
            neighbour[tuple(edge)] = True  # the grid's edge is not the set's boundary
            boundary |= feasible & ~neighbour
    return boundary


def figure_boundary(margin, axes, counts, summary, directory):
    varying = [k for k in range(6) if counts[k] > 1]
    if len(varying) < 3:
        return None
    a, b, c = varying[:3]
    index = [0] * 6
    for k in (a, b, c):
        index[k] = slice(None)
    block = margin[tuple(index)]
    boundary = boundary_points(block >= 0.0)
    ia, ib, ic = np.nonzero(boundary)
    figure = plt.figure(figsize=(7.5, 6.5))
    view = figure.add_subplot(projection="3d")
    points = view.scatter(axes[a][ia], axes[b][ib], axes[c][ic], c=axes[c][ic], cmap="viridis", s=4)
    if (a, b, c) == (0, 1, 2):
        anchors = np.asarray(summary.get("anchors", []), dtype=float).reshape(-1, 3)
        if anchors.size:
            view.scatter(anchors[:, 0], anchors[:, 1], anchors[:, 2], c="red", marker="^", s=40, label="anchors")
            view.legend(loc="upper left")
    if (a, b, c) == (0, 1, 2):  # metres on every axis: true proportions
        spans = [float(np.ptp(axes[k])) or 1.0 for k in (a, b, c)]
        view.set_box_aspect(spans)
    for axis in (view.xaxis, view.yaxis, view.zaxis):
        axis.set_major_locator(MaxNLocator(5))
    view.set_xlabel(_label(a))
    view.set_ylabel(_label(b))
    view.set_zlabel(_label(c), labelpad=12)  # clear of the tick labels
    view.zaxis.set_tick_params(pad=4)
    figure.colorbar(points, ax=view, shrink=0.6, label=_label(c))
    view.set_title(f"{summary.get('robot', '')}: boundary of the feasible set ({ia.size} grid points)")
    _save(figure, directory, "workspace_boundary")
    return "workspace_boundary"


def run(directory):
    """Draws the figures; returns the names written (without extension)."""
    margin, axes, counts, summary = load(directory)
    written = []
    for make in (figure_slices, figure_boundary):
        name = make(margin, axes, counts, summary, directory)
        if name:
            written.append(name)
    return written
