#!/usr/bin/python3
"""`python3 -m cdpr_study.ladder DIR`: the figure and report.md of `cdpr ladder`.

Reads DIR/ladder.csv (a row per scenario, rung and controller) and DIR/<scenario>/<rung>/
scenario.json (the controller labels and what each rung assumed); writes DIR/fig_ladder.png/.svg
and DIR/report.md, each to a temporary name renamed into place. Exit 1 with one line on error.
"""

import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

from .units import controller_colour, controller_label, set_controller_labels, sig  # noqa: E402

RUNG_LABELS = {
    "ideal": "ideal",
    "delay": "+ delay",
    "noise": "+ noise",
    "winches": "+ winches",
    "model_error": "+ model error",
}
NUMBERS = (
    "stop_time",
    "max_translation_error",
    "rms_translation_error",
    "max_rotation_error",
    "rms_rotation_error",
    "max_tension_rate",
    "max_rms_tension_rate",
    "max_cable_tension",
    "min_cable_tension",
    "control_time_median_us",
    "control_time_p99_us",
    "qp_iterations_mean",
    "qp_iterations_max",
)


class LadderInputError(Exception):
    pass


def load(directory):
    path = os.path.join(directory, "ladder.csv")
    try:
        with open(path, newline="") as handle:
            rows = list(csv.DictReader(handle))
    except OSError as error:
        raise LadderInputError(f"{path}: cannot read ({error.strerror})")
    if not rows:
        raise LadderInputError(f"{path}: no rows")
    for line, row in enumerate(rows, start=2):
        for key in NUMBERS:
            try:
                row[key] = float(row[key])
            except (KeyError, TypeError, ValueError):
                raise LadderInputError(f"{path}: line {line}, column '{key}': not a number")
    scenarios, rungs, controllers = [], [], []
    for row in rows:
        for value, seen in ((row["scenario"], scenarios), (row["rung"], rungs), (row["controller"], controllers)):
            if value not in seen:
                seen.append(value)
    labels = {}
    for scenario in scenarios:
        meta = os.path.join(directory, scenario, rungs[0], "scenario.json")
        try:
            with open(meta) as handle:
                labels.update(json.load(handle).get("controller_labels", {}))
        except (OSError, ValueError):
            pass
    set_controller_labels(labels)
    return rows, scenarios, rungs, controllers


def cell(rows, scenario, rung, controller):
    for row in rows:
        if row["scenario"] == scenario and row["rung"] == rung and row["controller"] == controller:
            return row
    return None


def _temporary(path):
    return f"{path}.tmp-{os.getpid()}"


def draw(directory, rows, scenarios, rungs, controllers):
    panels = (
        ("max_translation_error", 1e3, "max translation error [mm]", True),
        ("rms_translation_error", 1e3, "RMS translation error [mm]", True),
        ("max_rms_tension_rate", 1e-3, "max RMS tension rate [kN/s]", True),
    )
    figure, axes = plt.subplots(len(scenarios), len(panels) + 1, figsize=(15, 3.6 * len(scenarios)), squeeze=False)
    x = list(range(len(rungs)))
    for i, scenario in enumerate(scenarios):
        for j, (key, factor, title, log) in enumerate(panels):
            axis = axes[i][j]
            for controller in controllers:
                ys, xs, failed = [], [], []
                for k, rung in enumerate(rungs):
                    row = cell(rows, scenario, rung, controller)
                    if row is None:
                        continue
                    xs.append(k)
                    ys.append(max(row[key] * factor, 1e-6))
                    if row["status"] != "completed":
                        failed.append((k, ys[-1]))
                colour = controller_colour(controller, controllers)
                axis.plot(xs, ys, "o-", color=colour, label=controller_label(controller))
                for k, y in failed:
                    axis.plot([k], [y], "x", color="#000000", markersize=10, markeredgewidth=2)
            if log:
                axis.set_yscale("log")
            axis.set_xticks(x, [RUNG_LABELS.get(r, r) for r in rungs], fontsize=7, rotation=20)
            axis.set_title(f"{scenario}: {title}", fontsize=9)
        axis = axes[i][len(panels)]
        for controller in controllers:
            ys = []
            for rung in rungs:
                row = cell(rows, scenario, rung, controller)
                ys.append(row["control_time_median_us"] if row else float("nan"))
            axis.plot(x, ys, "o-", color=controller_colour(controller, controllers), label=controller_label(controller))
        axis.set_yscale("log")
        axis.set_xticks(x, [RUNG_LABELS.get(r, r) for r in rungs], fontsize=7, rotation=20)
        axis.set_title(f"{scenario}: median step time [us]", fontsize=9)
        axes[i][0].legend(fontsize=8)
    figure.suptitle("Controllers up the ladder (x: the run diverged and stopped early)", fontsize=11)
    figure.tight_layout()
    for fmt in ("png", "svg"):
        path = os.path.join(directory, f"fig_ladder.{fmt}")
        figure.savefig(_temporary(path), format=fmt, dpi=130)
        os.replace(_temporary(path), path)
    plt.close(figure)


def _winner(rows, scenario, rung, controllers, key):
    best = None
    for controller in controllers:
        row = cell(rows, scenario, rung, controller)
        if row is None or row["status"] != "completed":
            continue
        if best is None or row[key] < best[1]:
            best = (controller, row[key])
    return best


def _count(row, key):
    """An integer column of newer ladder.csv files (slack_cable_steps, ...); 0 when absent."""
    try:
        return int(row.get(key) or 0)
    except ValueError:
        return 0


def report(directory, rows, scenarios, rungs, controllers):
    lines = ["# The ladder: the controllers on the robot as built", ""]
    lines.append(
        "Each rung adds one departure from the paper's world to the rung below it (the rungs are "
        "cumulative). Errors are of the true pose. Tension rates are of the command. "
        "Regenerate with `cdpr ladder` (see the README); the numbers below are read from `ladder.csv`."
    )
    lines.append("")
    lines.append("![ladder](fig_ladder.png)")
    lines.append("")
    for scenario in scenarios:
        lines.append(f"## {scenario}")
        lines.append("")
        header = ["rung", "controller", "outcome", "max e [mm]", "RMS e [mm]", "max rot [mrad]",
                  "max dtau/dt [kN/s]", "max RMS dtau/dt [kN/s]", "cable tension [kN]", "median step [us]",
                  "p99 step [us]", "QP iterations mean / max"]
        lines.append("| " + " | ".join(header) + " |")
        lines.append("|" + "---|" * len(header))
        for rung in rungs:
            for controller in controllers:
                row = cell(rows, scenario, rung, controller)
                if row is None:
                    continue
                outcome = "completed" if row["status"] == "completed" else f"**diverged** at {sig(row['stop_time'], 3)} s"
                cable = "–" if row["max_cable_tension"] == 0 else f"{sig(row['min_cable_tension'] / 1e3, 3)} … {sig(row['max_cable_tension'] / 1e3, 3)}"
                # Slack cables (tension <= 0) flagged beside the numbers (ladder.csv since it has the column).
                slack = _count(row, "slack_cable_steps")
                if slack:
                    cable += f" ⚠ slack in {slack} steps"
                qp = "–" if row["qp_iterations_max"] == 0 else f"{sig(row['qp_iterations_mean'], 3)} / {int(row['qp_iterations_max'])}"
                lines.append(
                    "| "
                    + " | ".join(
                        [
                            RUNG_LABELS.get(rung, rung).replace("\n", " "),
                            controller_label(controller),
                            outcome,
                            sig(row["max_translation_error"] * 1e3, 3),
                            sig(row["rms_translation_error"] * 1e3, 3),
                            sig(row["max_rotation_error"] * 1e3, 3),
                            sig(row["max_tension_rate"] / 1e3, 3),
                            sig(row["max_rms_tension_rate"] / 1e3, 3),
                            cable,
                            sig(row["control_time_median_us"], 3),
                            sig(row["control_time_p99_us"], 3),
                            qp,
                        ]
                    )
                    + " |"
                )
        lines.append("")
        lines.append("**Who wins where** (lowest RMS translation error among the runs that completed):")
        lines.append("")
        for rung in rungs:
            best = _winner(rows, scenario, rung, controllers, "rms_translation_error")
            smooth = _winner(rows, scenario, rung, controllers, "max_rms_tension_rate")
            diverged = [controller_label(c) for c in controllers
                        if (cell(rows, scenario, rung, c) or {}).get("status", "completed") != "completed"]
            text = f"- {RUNG_LABELS.get(rung, rung).replace(chr(10), ' ')}: "
            text += f"{controller_label(best[0])} tracks best ({sig(best[1] * 1e3, 3)} mm RMS)" if best else "no controller completed"
            if smooth:
                text += f"; {controller_label(smooth[0])} has the smoothest tensions ({sig(smooth[1] / 1e3, 3)} kN/s RMS rate)"
            if diverged:
                text += f"; diverged: {', '.join(diverged)}"
            lines.append(text + ".")
        lines.append("")
    path = os.path.join(directory, "report.md")
    with open(_temporary(path), "w") as handle:
        handle.write("\n".join(lines) + "\n")
    os.replace(_temporary(path), path)
    return path


def main(argv):
    if len(argv) != 1 or argv[0].startswith("-"):
        print("cdpr_study.ladder: usage: python3 -m cdpr_study.ladder DIR", file=sys.stderr)
        return 1
    directory = argv[0]
    try:
        rows, scenarios, rungs, controllers = load(directory)
        draw(directory, rows, scenarios, rungs, controllers)
        path = report(directory, rows, scenarios, rungs, controllers)
    except LadderInputError as error:
        print(f"cdpr_study.ladder: {error}", file=sys.stderr)
        return 1
    print(f"cdpr: ladder report: {path}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
