"""Figures of `cdpr prediction` from DIR/prediction.csv, DIR/samples.csv and DIR/summary.json
(and DIR/sweep/ when the command was given --sweep).

- fig_error_vs_stage.png/.svg: e_trans and e_rot against the stage (1 … N, i.e. k·Δt ahead),
  LTI and LTV: the mean over the samples (line) and the band up to the max.
- fig_error_vs_speed.png/.svg: the last-stage errors of each sample against the platform's speed
  (e_trans) and angular speed (e_rot), both models.
- fig_error_vs_position.png/.svg: the last-stage e_trans and e_rot of each sample at its position,
  projected on the plane of the two position axes the run spans most (y-z, the facade, for the
  stand-in's sweep), LTI and LTV on one colour scale, on the sweep's run when there is one, else
  on the run's.
"""

import json
import os

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

MODELS = ("lti", "ltv")
COLOURS = {"lti": "tab:red", "ltv": "tab:blue"}
LABELS = {"lti": "LTI (model at y0 held)", "ltv": "LTV (models along the reference)"}


class PredictionInputError(Exception):
    """A missing or malformed input file (one-line message)."""


def _read_csv(path, text_columns=()):
    try:
        with open(path, encoding="utf-8") as handle:
            header = handle.readline().strip().split(",")
            rows = [line.rstrip("\n").split(",") for line in handle if line.strip()]
    except OSError as error:
        raise PredictionInputError(f"{path}: cannot read ({error.strerror})") from error
    table = {}
    for k, name in enumerate(header):
        column = [row[k] for row in rows]
        try:
            table[name] = np.array(column) if name in text_columns else np.array(column, dtype=float)
        except (ValueError, IndexError) as error:
            raise PredictionInputError(f"{path}: column {name} is not numeric") from error
    return table


def load(directory):
    """(summary, errors, samples) of a `cdpr prediction` folder; errors[model] = (e_trans, e_rot),
    arrays of shape (samples, N)."""
    try:
        with open(os.path.join(directory, "summary.json"), encoding="utf-8") as handle:
            summary = json.load(handle)
    except (OSError, ValueError) as error:
        raise PredictionInputError(f"{directory}/summary.json: cannot read ({error})") from error
    return load_with_summary(directory, summary)


def load_with_summary(directory, summary):
    """load() for a folder whose summary is given (the sweep's sub-folder has none)."""
    table = _read_csv(os.path.join(directory, "prediction.csv"), text_columns=("model",))
    for name in ("t", "model", "stage", "e_trans", "e_rot"):
        if name not in table:
            raise PredictionInputError(f"{directory}/prediction.csv: no column {name}")
    samples = _read_csv(os.path.join(directory, "samples.csv"))
    horizon, count = int(summary["horizon"]), samples["t"].size
    errors = {}
    for model in MODELS:
        rows = table["model"] == model
        if rows.sum() != count * horizon:
            raise PredictionInputError(
                f"{directory}/prediction.csv: {rows.sum()} {model} rows, expected {count} samples x {horizon} stages"
            )
        errors[model] = (table["e_trans"][rows].reshape(count, horizon), table["e_rot"][rows].reshape(count, horizon))
    return summary, errors, samples


def _save(figure, directory, name):
    for fmt in ("png", "svg"):
        final = os.path.join(directory, f"{name}.{fmt}")
        temporary = final + ".tmp." + fmt
        figure.savefig(temporary, format=fmt, bbox_inches="tight", dpi=120)
        os.replace(temporary, final)
    plt.close(figure)


def figure_stage(summary, errors, directory):
    horizon, dt = int(summary["horizon"]), float(summary["time_step"])
    ahead = dt * np.arange(1, horizon + 1) * 1e3  # ms
    figure, panels = plt.subplots(1, 2, figsize=(11, 4.2), layout="constrained")
    for panel, index, scale, unit, what in ((panels[0], 0, 1e6, "µm", "e_trans"), (panels[1], 1, 1e6, "µrad", "e_rot")):
        for model in MODELS:
            values = errors[model][index] * scale
            mean, peak = values.mean(axis=0), values.max(axis=0)
            panel.plot(ahead, mean, color=COLOURS[model], label=f"{LABELS[model]}: mean")
            panel.fill_between(ahead, mean, peak, color=COLOURS[model], alpha=0.18, label=f"{model.upper()}: mean to max")
        panel.set_xlabel("prediction time ahead k·Δt [ms]")
        panel.set_ylabel(f"{what} [{unit}]")
        panel.grid(alpha=0.3)
    panels[0].legend(fontsize=8, loc="upper left")
    run = summary["run"]
    figure.suptitle(
        f"{os.path.basename(run['scenario'])}: open-loop prediction error over the horizon "
        f"({run['samples']} samples, N = {horizon}, Δt = {dt * 1e3:g} ms)",
        fontsize=10,
    )
    _save(figure, directory, "fig_error_vs_stage")
    return "fig_error_vs_stage"


def figure_speed(summary, errors, samples, directory):
    figure, panels = plt.subplots(1, 2, figsize=(11, 4.2), layout="constrained")
    for panel, index, key, scale, unit, what, xunit in (
        (panels[0], 0, "speed", 1e6, "µm", "e_trans", "m/s"),
        (panels[1], 1, "angular_speed", 1e6, "µrad", "e_rot", "rad/s"),
    ):
        for model in MODELS:
            panel.scatter(samples[key], errors[model][index][:, -1] * scale, s=6, alpha=0.6, color=COLOURS[model], label=LABELS[model])
        panel.set_xlabel(f"platform {key.replace('_', ' ')} [{xunit}]")
        panel.set_ylabel(f"last-stage {what} [{unit}]")
        panel.grid(alpha=0.3)
    panels[0].legend(fontsize=8, loc="upper left", markerscale=2)
    horizon, dt = int(summary["horizon"]), float(summary["time_step"])
    figure.suptitle(
        f"{os.path.basename(summary['run']['scenario'])}: error {horizon * dt * 1e3:g} ms ahead against the platform's speed",
        fontsize=10,
    )
    _save(figure, directory, "fig_error_vs_speed")
    return "fig_error_vs_speed"


def figure_position(summary, errors, samples, directory, source):
    spans = {axis: float(np.ptp(samples[axis])) for axis in ("x", "y", "z")}
    across, up = sorted(sorted(spans, key=spans.get, reverse=True)[:2], key="xyz".index)
    figure, panels = plt.subplots(2, 2, figsize=(11, 8), layout="constrained", sharex=True, sharey=True)
    for row, (index, scale, unit, what) in enumerate(((0, 1e6, "µm", "e_trans"), (1, 1e6, "µrad", "e_rot"))):
        values = [errors[model][index][:, -1] * scale for model in MODELS]
        low, high = min(v.min() for v in values), max(v.max() for v in values)
        image = None
        for column, (model, v) in enumerate(zip(MODELS, values)):
            panel = panels[row][column]
            order = np.argsort(v)  # the largest on top
            image = panel.scatter(samples[across][order], samples[up][order], c=v[order], s=8, cmap="viridis", vmin=low, vmax=high)
            panel.set_title(f"{model.upper()}: last-stage {what}", fontsize=9)
            panel.set_aspect("equal")
            panel.grid(alpha=0.3)
            if row == 1:
                panel.set_xlabel(f"{across} [m]")
            if column == 0:
                panel.set_ylabel(f"{up} [m]")
        figure.colorbar(image, ax=list(panels[row]), shrink=0.9, label=f"{what} [{unit}]")
    figure.suptitle(
        f"{os.path.basename(source['scenario'])}: error {int(summary['horizon']) * float(summary['time_step']) * 1e3:g} ms "
        f"ahead over the positions ({across}-{up} plane)",
        fontsize=10,
    )
    _save(figure, directory, "fig_error_vs_position")
    return "fig_error_vs_position"


def run(directory):
    """Draws the figures; returns the names written (without extension)."""
    summary, errors, samples = load(directory)
    written = [figure_stage(summary, errors, directory), figure_speed(summary, errors, samples, directory)]
    if summary.get("sweep"):
        sweep_dir = os.path.join(directory, "sweep")
        _, sweep_errors, sweep_samples = load_with_summary(sweep_dir, summary)
        written.append(figure_position(summary, sweep_errors, sweep_samples, directory, summary["sweep"]))
    else:
        written.append(figure_position(summary, errors, samples, directory, summary["run"]))
    return written
