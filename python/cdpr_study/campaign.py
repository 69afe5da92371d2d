#!/usr/bin/python3
"""`python3 -m cdpr_study.campaign DIR`: summary.md and figures of a `cdpr campaign` folder.

Reads DIR/runs.csv only (the rows are the same whatever the jobs, processes or shards). Per
controller: the distributions of max/RMS translation error and peak tension (box plots), the
failure rate, and the max error against each varied quantity. Exit status 0, or 1 with one line.
"""

import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .units import controller_colour, set_controller_labels  # noqa: E402

#: The CLI hands the controller registry over (a "name<TAB>label" line each, in registry order):
#: runs.csv has no scenario.json, and the colours must be those of `cdpr compare`.
REGISTRY_VARIABLE = "CDPR_CONTROLLER_LABELS"


def registry_from_environment(environment=None):
    """{name: label} in registry order from REGISTRY_VARIABLE, or {} when it is not set."""
    text = (os.environ if environment is None else environment).get(REGISTRY_VARIABLE, "")
    labels = {}
    for line in text.splitlines():
        name, _, label = line.partition("\t")
        if name:
            labels[name] = label or name
    return labels

METRICS = [  # column, label, scale to the unit shown
    ("max_translation_error", "max e_trans [mm]", 1e3),
    ("rms_translation_error", "RMS e_trans [mm]", 1e3),
    ("max_tension", "peak tension command [N]", 1.0),
]
FIXED = {
    "run", "controller", "sample", "max_translation_error", "rms_translation_error",
    "max_rotation_error", "rms_rotation_error", "max_tension", "min_tension", "max_tension_rate",
    "max_rms_tension_rate", "energy", "status", "max_cable_tension", "min_cable_tension",
    "stop_time", "message", "bound_steps", "rate_limited_steps",
}
def colours(controllers):
    """The colours of `cdpr compare` (units.controller_colour): one colour table for every figure."""
    return [controller_colour(c, controllers) for c in controllers]


class CampaignInputError(Exception):
    pass


def read_runs(directory):
    path = os.path.join(directory, "runs.csv")
    if not os.path.isfile(path):
        raise CampaignInputError(f"{path}: no such file; expected the runs of `cdpr campaign`")
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        rows = [r for r in reader]
        header = reader.fieldnames or []
    if not rows:
        raise CampaignInputError(f"{path}: no runs; expected at least one row")
    varied = [h for h in header if h not in FIXED]
    rows.sort(key=lambda r: int(r["run"]))
    return rows, varied


def number(text):
    try:
        v = float(text)
    except (TypeError, ValueError):
        return math.nan
    return v


def quantile_text(values, scale):
    v = np.asarray([x for x in values if math.isfinite(x)]) * scale
    if v.size == 0:
        return "-", "-", "-"
    return (f"{np.median(v):.4g}", f"{np.quantile(v, 0.9):.4g}", f"{v.max():.4g}")


def write_atomic(path, text):
    tmp = f"{path}.tmp-{os.getpid()}"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def save(figure, directory, name):
    tmp = os.path.join(directory, f".{name}.tmp-{os.getpid()}.png")
    figure.savefig(tmp, dpi=130, bbox_inches="tight")
    plt.close(figure)
    os.replace(tmp, os.path.join(directory, f"{name}.png"))
    return f"{name}.png"


def controllers_of(rows):
    seen = []
    for r in rows:
        if r["controller"] not in seen:
            seen.append(r["controller"])
    return seen


def completed(rows):
    return [r for r in rows if r["status"] == "completed"]


def distributions_figure(rows, controllers, directory):
    figure, axes = plt.subplots(1, len(METRICS) + 1, figsize=(4.0 * (len(METRICS) + 1), 3.6))
    for axis, (column, label, scale) in zip(axes, METRICS):
        data = [[number(r[column]) * scale for r in completed(rows) if r["controller"] == c]
                for c in controllers]
        data = [[x for x in d if math.isfinite(x)] or [math.nan] for d in data]
        parts = axis.boxplot(data, patch_artist=True, showfliers=True)
        for patch, colour in zip(parts["boxes"], colours(controllers)):
            patch.set_facecolor(colour)
            patch.set_alpha(0.55)
        axis.set_xticks(range(1, len(controllers) + 1), controllers)
        axis.set_ylabel(label)
        axis.set_title(label.split(" [")[0] + " (completed runs)")
        axis.grid(True, alpha=0.35)
    rates = [100.0 * sum(1 for r in rows if r["controller"] == c and r["status"] != "completed")
             / max(1, sum(1 for r in rows if r["controller"] == c)) for c in controllers]
    axes[-1].bar(controllers, rates, color=colours(controllers), alpha=0.8)
    for i, rate in enumerate(rates):
        axes[-1].text(i, rate + 2, f"{rate:.0f} %", ha="center", fontsize=9)
    axes[-1].set_ylim(0, 100)
    axes[-1].set_ylabel("failure rate [%]")
    axes[-1].set_title("runs not completed")
    figure.suptitle(f"{len(rows)} runs over {len(controllers)} controllers")
    figure.tight_layout()
    return save(figure, directory, "campaign_distributions")


def versus_figure(rows, controllers, varied, directory):
    """One panel per quantity that takes more than one value (a constant shows nothing)."""
    varied = [v for v in varied if len({r[v] for r in rows}) > 1]
    if not varied:
        return None
    columns = min(3, len(varied))
    lines = (len(varied) + columns - 1) // columns
    figure, axes = plt.subplots(lines, columns, figsize=(4.4 * columns, 3.4 * lines),
                                squeeze=False)
    for axis in axes.flat[len(varied):]:
        axis.set_visible(False)
    for axis, column in zip(axes.flat, varied):
        values = [r[column] for r in rows]
        numeric = all(math.isfinite(number(v)) for v in values)
        labels = sorted(set(values), key=lambda v: (number(v), v)) if not numeric else None
        for c, colour in zip(controllers, colours(controllers)):
            sel = [r for r in completed(rows) if r["controller"] == c]
            x = [number(r[column]) if numeric else labels.index(r[column]) for r in sel]
            y = [number(r["max_translation_error"]) * 1e3 for r in sel]
            axis.scatter(x, y, s=16, color=colour, alpha=0.75, label=c)
        if not numeric:
            axis.set_xticks(range(len(labels)), labels, rotation=20, fontsize=7)
        axis.set_xlabel(column)
        axis.set_ylabel("max e_trans [mm]")
        axis.grid(True, alpha=0.35)
    axes[0][0].legend()
    figure.suptitle("max translation error against each varied quantity (completed runs)")
    figure.tight_layout()
    return save(figure, directory, "campaign_versus")


def summary(rows, controllers, varied, figures):
    lines = ["# Campaign summary", "",
             f"{len(rows)} runs, {len(controllers)} controllers; varied: "
             + (", ".join(f"`{v}`" for v in varied) or "nothing") + ".", "",
             "| controller | runs | failed | max e_trans median / p90 / max [mm] "
             "| RMS e_trans median / p90 / max [mm] | peak tension median / p90 / max [N] |",
             "|---|---|---|---|---|---|"]
    for c in controllers:
        mine = [r for r in rows if r["controller"] == c]
        done = completed(mine)
        cells = []
        for column, _, scale in METRICS:
            cells.append(" / ".join(quantile_text([number(r[column]) for r in done], scale)))
        failed = len(mine) - len(done)
        lines.append(f"| {c} | {len(mine)} | {failed} ({100.0 * failed / len(mine):.0f} %) | "
                     + " | ".join(cells) + " |")
    statuses = sorted({r["status"] for r in rows if r["status"] != "completed"})
    if statuses:
        lines += ["", "Runs not completed, by status: " + ", ".join(
            f"{s}: {sum(1 for r in rows if r['status'] == s)}" for s in statuses) + "."]
    lines += ["", "Statistics are over the completed runs; a run that stopped early counts as a "
              "failure only.", ""]
    lines += [f"![{f}]({f})" for f in figures] + [""]
    return "\n".join(lines)


def run(directory):
    rows, varied = read_runs(directory)
    controllers = controllers_of(rows)
    figures = [distributions_figure(rows, controllers, directory)]
    versus = versus_figure(rows, controllers, varied, directory)
    if versus:
        figures.append(versus)
    path = os.path.join(directory, "summary.md")
    write_atomic(path, summary(rows, controllers, varied, figures))
    return path


def main(argv):
    if len(argv) != 1 or argv[0].startswith("-"):
        print("cdpr_study.campaign: usage: python3 -m cdpr_study.campaign DIR", file=sys.stderr)
        return 1
    registry = registry_from_environment()
    if registry:
        set_controller_labels(registry)
    try:
        print(f"summary: {run(argv[0])}")
    except CampaignInputError as error:
        print(f"cdpr_study.campaign: {error}", file=sys.stderr)
        return 1
    except Exception as error:  # one line, whatever went wrong
        message = " ".join(str(error).split()) or error.__class__.__name__
        print(f"cdpr_study.campaign: internal error ({error.__class__.__name__}): {message}",
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
