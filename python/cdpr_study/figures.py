"""The paper's Figs. 3-5 from cdpr's runs, as PNG and SVG."""

import matplotlib

matplotlib.use("Agg")  # files only, no display

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

from .units import controller_colour, controller_label, sig  # noqa: E402

STYLE = {
    "font.size": 10,
    "axes.titlesize": 11,
    "axes.labelsize": 10,
    "legend.fontsize": 9,
    "axes.grid": True,
    "grid.alpha": 0.35,
    "grid.linewidth": 0.6,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "svg.hashsalt": "cdpr-study",  # reproducible SVG ids
    "svg.fonttype": "path",
}
PNG_DPI = 150
DISTURBANCE_COLOUR = "#BBBBBB"
LIMIT_COLOUR = "#B2182B"
#: Window of Fig. 5 around the first disturbance's start, s.
TENSION_WINDOW_BEFORE = 0.5
TENSION_WINDOW_AFTER = 1.5
#: Zoom window of Fig. 3 around the first disturbance's start, s.
ERROR_ZOOM_BEFORE = 0.2
ERROR_ZOOM_AFTER = 1.5


def _save(figure, staging, name):
    for fmt in ("png", "svg"):
        path = staging.temporary_path(f"{name}.{fmt}")
        kwargs = {"dpi": PNG_DPI} if fmt == "png" else {"metadata": {"Date": None}}
        figure.savefig(path, format=fmt, bbox_inches="tight", **kwargs)
    plt.close(figure)


def _shade_disturbances(axis, disturbances, label=True):
    for i, d in enumerate(disturbances):
        axis.axvspan(
            d.start,
            d.start + max(d.duration, 1e-9),
            color=DISTURBANCE_COLOUR,
            alpha=0.45,
            lw=0,
            zorder=0,
            label="disturbance" if (label and i == 0) else None,
        )


def _line_label(run):
    label = controller_label(run.controller)
    return label if run.complete else f"{label} (diverged at {sig(run.stop_time, 3)} s)"


def _mark_divergence(axis, run, values, colour):
    if not run.complete and values.size:
        axis.plot(run.time[-1], values[-1], marker="X", ms=9, color=colour, mec="black", mew=0.6, zorder=5)


#: A diverged run whose error exceeds this multiple of the others' is drawn off scale.
OFF_SCALE_RATIO = 3.0


def _finite_max(values):
    values = values[np.isfinite(values)]
    return float(values.max()) if values.size else 0.0


def _error_ylim(axis, study, column, factor, lo, hi, unit):
    """y from 0 to just above the largest visible error; a diverged run that would flatten the
    others runs off the top instead, with its maximum written in the corner."""
    tops = {}
    for name, run in study.runs.items():
        mask = (run.time >= lo) & (run.time <= hi)
        tops[name] = _finite_max(run.columns[column][mask] * factor)
    complete_top = max((v for n, v in tops.items() if study.runs[n].complete), default=0.0)
    off_scale = [n for n, v in tops.items() if not study.runs[n].complete and complete_top > 0 and v > OFF_SCALE_RATIO * complete_top]
    top = complete_top if off_scale else max(tops.values(), default=0.0)
    axis.set_ylim(0.0, 1.08 * top if top > 0 else 1.0)
    if off_scale:
        text = "off scale: " + ", ".join(f"{controller_label(n)} up to {sig(tops[n], 3)} {unit}" for n in off_scale)
        axis.text(0.99, 0.97, text, transform=axis.transAxes, ha="right", va="top", fontsize=9,
                  bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": "#999999"})


#: Lowest decade shown on the log-scale zoom, relative to its largest error.
LOG_ZOOM_DECADES = 6


def _log_error_ylim(axis, study, column, factor, lo, hi):
    """Log scale from the smallest positive error in the window (at most LOG_ZOOM_DECADES below the
    largest) to the largest: a 0.016 mm response stays readable beside a 5 mm one."""
    positive = []
    for run in study.runs.values():
        mask = (run.time >= lo) & (run.time <= hi)
        values = run.columns[column][mask] * factor
        values = values[np.isfinite(values) & (values > 0)]
        if values.size:
            positive.append(values)
    if not positive:
        return
    values = np.concatenate(positive)
    top = float(values.max())
    bottom = max(float(values.min()), top * 10.0**-LOG_ZOOM_DECADES)
    axis.set_yscale("log")
    axis.set_ylim(bottom / 1.3, top * 1.3)


def figure_errors(study, staging, responses):
    """Fig. 3: (a) e_trans [mm] and (b) e_rot [mrad] versus time; full run and a zoom on the
    disturbance, where dotted lines mark each controller's settling instant."""
    disturbances = study.scenario.disturbances
    order = study.controllers
    zoom = bool(disturbances)
    with plt.rc_context(STYLE):
        figure, axes = plt.subplots(
            2,
            2 if zoom else 1,
            figsize=(12.5, 7.0) if zoom else (9.0, 7.0),
            squeeze=False,
            gridspec_kw={"width_ratios": [3, 2]} if zoom else None,
            constrained_layout=True,
        )
        quantities = (
            ("e_trans", 1e3, "translation error ‖p_ref − p‖ [mm]", "(a) translation error norm"),
            ("e_rot", 1e3, "rotation error ∠(R_ref Rᵀ) [mrad]", "(b) rotation error norm"),
        )
        for row, (column, factor, ylabel, title) in enumerate(quantities):
            for col in range(axes.shape[1]):
                axis = axes[row, col]
                _shade_disturbances(axis, disturbances, label=(row == 0 and col == 0))
                for name in order:
                    run = study.runs[name]
                    colour = controller_colour(name, order)
                    values = run.columns[column] * factor
                    axis.plot(run.time, values, color=colour, lw=1.4, label=_line_label(run) if row == 0 and col == 0 else None)
                    _mark_divergence(axis, run, values, colour)
                axis.set_xlabel("time t [s]")
                axis.set_ylabel(ylabel)
                if col == 0:
                    axis.set_title(title, loc="left")
                    lo = min(r.time[0] for r in study.runs.values())
                    hi = max(r.time[-1] for r in study.runs.values())
                    axis.set_xlim(lo, hi)
                else:
                    t0 = disturbances[0].start
                    lo, hi = t0 - ERROR_ZOOM_BEFORE, t0 + ERROR_ZOOM_AFTER
                    axis.set_xlim(lo, hi)
                unit = ylabel.rsplit("[", 1)[-1].rstrip("]")
                if col == 0:
                    _error_ylim(axis, study, column, factor, lo, hi, unit=unit)
                else:
                    _log_error_ylim(axis, study, column, factor, lo, hi)
                if col == 1:
                    axis.set_title(f"zoom: {sig(lo, 3)} s to {sig(hi, 3)} s (log scale)", loc="left")
                    for name in order:
                        response = responses.get(name)
                        if row == 0 and response is not None and response.settling_time is not None:
                            axis.axvline(t0 + response.settling_time, color=controller_colour(name, order), ls=":", lw=1.4)
        figure.suptitle(f"Tracking errors, scenario {study.scenario.name}", fontsize=12, y=1.075)
        handles, labels = axes[0, 0].get_legend_handles_labels()
        if zoom:
            handles.append(Line2D([], [], color="#555555", ls=":", lw=1.4))
            labels.append("settling instant (see report)")
        figure.legend(
            handles,
            labels,
            loc="lower center",
            bbox_to_anchor=(0.5, 1.0),
            ncol=len(labels),
            frameon=False,
        )
        _save(figure, staging, "fig3_errors")


def _bar_panel(axis, study, metric, factor, ylabel, title, limit=None, limit_label=None, value=None):
    """`value(run)` replaces the metrics.csv column `metric` when given."""
    order = study.controllers
    runs = [study.runs[n] for n in order]
    values = np.array([(value(r) if value else r.metrics[metric]) * factor for r in runs])
    x = np.arange(len(runs))
    bars = axis.bar(
        x,
        values,
        width=0.62,
        color=[controller_colour(n, order) for n in order],
        edgecolor="black",
        linewidth=0.6,
        zorder=3,
    )
    for bar, run in zip(bars, runs):
        if not run.complete:
            bar.set_hatch("///")
    complete_values = [v for v, r in zip(values, runs) if r.complete]
    complete_top = max(complete_values, default=0.0)
    off_scale = [not r.complete and complete_top > 0 and v > OFF_SCALE_RATIO * complete_top for v, r in zip(values, runs)]
    top = complete_top if any(off_scale) else (float(np.max(values)) if values.size else 1.0)
    if limit is not None:
        axis.axhline(limit, color=LIMIT_COLOUR, ls="--", lw=1.3, zorder=4, label=limit_label)
        axis.legend(loc="upper left", framealpha=0.9, fontsize=8.5)
        top = max(top, limit)
    headroom = 1.34 if limit is not None else 1.18  # room for the value labels and the legend
    axis.set_ylim(0.0, headroom * top if top > 0 else 1.0)
    y_top = axis.get_ylim()[1]
    for bar, value, run, clipped in zip(bars, values, runs, off_scale):
        text = sig(float(value), 3) + ("" if run.complete else "\n(diverged)")
        height = bar.get_height()
        if clipped:  # the bar runs off the top; its value is written inside, below the edge
            text = sig(float(value), 3) + "\n(diverged,\noff scale)"
            height = 0.62 * y_top
        axis.annotate(
            text,
            (bar.get_x() + bar.get_width() / 2, height),
            xytext=(0, 3),
            textcoords="offset points",
            ha="center",
            va="bottom",
            fontsize=9,
            zorder=5,
            bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.85},
        )
    axis.set_xticks(x, [controller_label(n) for n in order])
    axis.set_ylabel(ylabel)
    axis.set_title(title, loc="left")
    axis.grid(axis="x", visible=False)


def figure_metrics(study, staging):
    """Fig. 4: six bar charts of the metrics."""
    s = study.scenario
    with plt.rc_context(STYLE):
        figure, axes = plt.subplots(2, 3, figsize=(12.5, 7.0), constrained_layout=True)
        _bar_panel(axes[0, 0], study, "max_translation_error", 1e3, "max e_trans [mm]", "(a) maximum translation error")
        _bar_panel(axes[0, 1], study, "rms_translation_error", 1e3, "RMS e_trans [mm]", "(b) RMS translation error")
        # With an elastic plant: what the cables carried (metrics.json's max_cable_tension), which
        # can be far above the commands and τmax.
        cables = all(isinstance(r.metrics_json.get("max_cable_tension"), (int, float)) for r in study.runs.values())
        _bar_panel(
            axes[0, 2],
            study,
            "max_tension",
            1e-3,
            "max cable tension [kN]" if cables else "max τ [kN]",
            "(c) maximum tension the cables carried" if cables else "(c) maximum cable tension",
            limit=s.tension_max_all * 1e-3,
            limit_label=f"τmax = {sig(s.tension_max_all * 1e-3, 4)} kN",
            value=(lambda r: float(r.metrics_json["max_cable_tension"])) if cables else None,
        )
        rate_cap = s.max_tension_rate if "mpc" in study.runs else None
        _bar_panel(
            axes[1, 0],
            study,
            "max_tension_rate",
            1e-3,
            "max |dτ/dt| [kN/s]",
            "(d) maximum tension rate",
            limit=None if rate_cap is None else rate_cap * 1e-3,
            limit_label=None if rate_cap is None else f"MPC rate cap = {sig(rate_cap * 1e-3, 4)} kN/s",
        )
        _bar_panel(
            axes[1, 1], study, "max_rms_tension_rate", 1e-3, "max over cables of RMS(dτ/dt) [kN/s]", "(e) max RMS tension rate"
        )
        _bar_panel(axes[1, 2], study, "energy", 1e-3, "energy [kJ]", "(f) consumed energy")
        if any(not r.complete for r in study.runs.values()):
            figure.legend(
                handles=[Patch(facecolor="white", edgecolor="black", hatch="///", label="diverged run (partial metrics)")],
                loc="upper center",
                bbox_to_anchor=(0.5, 0.0),
                frameon=False,
            )
        figure.suptitle(f"Comparative metrics, scenario {s.name}", fontsize=12)
        _save(figure, staging, "fig4_metrics")


def tension_window(study):
    """Fig. 5's time window, s: around the first disturbance, else the whole run."""
    disturbances = study.scenario.disturbances
    if disturbances:
        t0 = disturbances[0].start
        return t0 - TENSION_WINDOW_BEFORE, t0 + TENSION_WINDOW_AFTER
    return (min(r.time[0] for r in study.runs.values()), max(r.time[-1] for r in study.runs.values()))


def _reference_index(run, t_ref):
    """Index of the last sample at or before t_ref (the first sample if none is)."""
    before = np.nonzero(run.time <= t_ref)[0]
    return int(before[-1]) if before.size else 0


def _padded(lo, hi, fraction=0.08, minimum=1e-6):
    span = hi - lo if hi > lo else max(abs(hi), minimum)
    return lo - fraction * span, hi + fraction * span


def figure_tensions(study, staging):
    """Fig. 5: one row per controller, the m cable tensions [kN] around the disturbance. Left: the
    tensions on an axis fitted to them (τmin/τmax drawn when in view, else named in the corner), so
    a 0.3 kN move reads on a 14 kN robot; right: each cable's change since the disturbance starts.
    With an elastic plant these are the tensions the cables carried (cable_tension_i), not the
    commands: the two differ, and the cables are what can break."""
    s = study.scenario
    order = study.controllers
    lo, hi = tension_window(study)
    t_ref = s.disturbances[0].start if s.disturbances else lo
    m = s.num_cables
    palette = plt.get_cmap("tab10" if m <= 10 else "tab20")
    tau_min, tau_max = s.tension_min_all * 1e-3, s.tension_max_all * 1e-3
    with plt.rc_context(STYLE):
        figure, axes = plt.subplots(
            len(order),
            2,
            figsize=(13.0, max(4.2, 0.6 + 2.6 * len(order))),
            sharex=True,
            squeeze=False,
            gridspec_kw={"width_ratios": [1, 1]},
            constrained_layout=True,
        )
        for index, name in enumerate(order):
            run = study.runs[name]
            colour = controller_colour(name, order)
            mask = (run.time >= lo) & (run.time <= hi)
            shown = run.shown_tensions
            window = shown[mask] * 1e-3
            finite = window[np.isfinite(window)]
            reference = shown[_reference_index(run, t_ref)] * 1e-3
            change = window - reference
            finite_change = change[np.isfinite(change)]
            for col, (values, data) in enumerate(((window, finite), (change, finite_change))):
                axis = axes[index, col]
                _shade_disturbances(axis, s.disturbances, label=False)
                for cable in range(m):
                    axis.plot(
                        run.time[mask],
                        values[:, cable] if values.size else [],
                        color=palette(cable % palette.N),
                        lw=1.2,
                        label=f"cable {cable + 1}",
                    )
                axis.set_xlim(lo, hi)
                letter = "abcdefghij"[index % 10]
                if col == 0:  # before any early exit: a run that stopped early keeps its name
                    axis.set_title(f"({letter}) {_line_label(run)}", loc="left", color=colour, fontweight="bold")
                if not np.any(mask):
                    axis.text(0.5, 0.5, "no samples in this window (run stopped earlier)", transform=axis.transAxes, ha="center")
                    continue
                y_lo, y_hi = _padded(float(data.min()), float(data.max())) if data.size else (tau_min, tau_max)
                if col == 0:
                    off_view = []
                    for limit, text in ((tau_max, "τmax"), (tau_min, "τmin")):
                        if y_lo <= limit <= y_hi:
                            axis.axhline(limit, color=LIMIT_COLOUR, ls="--", lw=1.2)
                        else:
                            off_view.append(f"{text} = {sig(limit, 3)} kN")
                    if off_view:  # in the title's line, where it cannot hide a tension
                        axis.set_title("off this scale: " + ", ".join(off_view), loc="right", fontsize=8.5,
                                       color=LIMIT_COLOUR)
                    axis.set_ylabel("cable tension [kN]" if run.cable_tensions is not None else "tension τ [kN]")
                else:
                    axis.axhline(0.0, color="#555555", lw=0.8)
                    axis.set_ylabel(f"τ − τ(t = {sig(t_ref, 3)} s) [kN]")
                    axis.set_title("change since the disturbance" if s.disturbances else "change since the window's start",
                                   loc="left", color=colour)
                axis.set_ylim(y_lo, y_hi)
                if not run.complete and run.time[-1] <= hi:
                    axis.axvline(run.time[-1], color="black", lw=1.0, ls=":")
                    axis.text(run.time[-1], y_hi, " diverged", va="top", fontsize=9)
                for side in ("left", "bottom"):
                    axis.spines[side].set_color(colour)
                    axis.spines[side].set_linewidth(1.6)
        for col in range(2):
            axes[-1, col].set_xlabel("time t [s]")
        handles, labels = axes[0, 0].get_legend_handles_labels()
        handles.append(Line2D([], [], color=LIMIT_COLOUR, ls="--", lw=1.2))
        labels.append("τmax / τmin")
        if s.disturbances:
            handles.append(Patch(color=DISTURBANCE_COLOUR, alpha=0.45, lw=0))
            labels.append("disturbance")
        figure.legend(handles, labels, loc="upper left", bbox_to_anchor=(1.0, 0.97), frameon=False)
        measured = any(study.runs[n].cable_tensions is not None for n in order)
        what = "Tensions the cables carried (elastic plant)" if measured else "Cable tensions"
        figure.suptitle(
            f"{what} around the disturbance, scenario {s.name} "
            f"(τmin = {sig(tau_min, 3)} kN, τmax = {sig(tau_max, 3)} kN; each axis fitted to its data)",
            fontsize=12,
        )
        _save(figure, staging, "fig5_tensions")


def make_figures(study, staging, responses):
    figure_errors(study, staging, responses)
    figure_metrics(study, staging)
    figure_tensions(study, staging)
