"""report.md: the scenario in words, the metrics, the figures and the paper's claims."""

import math

from . import claims as claim_rules
from .figures import TENSION_WINDOW_AFTER, TENSION_WINDOW_BEFORE
from .units import controller_label, metric_units, sig

VERDICT_MARKUP = {
    claim_rules.HOLDS: "**holds**",
    claim_rules.FAILS: "**does not hold**",
    claim_rules.NOT_APPLICABLE: "not applicable",
    claim_rules.NOT_GRADED: "not graded",
}

#: A run is flagged as saturated from this share of its steps on; the same threshold as the
#: `cdpr: warning:` line of the command line (sim::kSaturatedShareWarning).
SATURATED_SHARE_WARNING = 0.10
#: The same for commands on τmax or on the rate cap (sim::kOnLimitShareWarning).
ON_LIMIT_SHARE_WARNING = 0.01


def saturation(run):
    """(saturated, fallback, clipped, samples) steps from metrics.json, or None if it does not say."""
    j = run.metrics_json
    keys = ("saturated_steps", "tension_fallback_steps", "clipped_steps", "samples")
    if not all(isinstance(j.get(k), int) and not isinstance(j.get(k), bool) for k in keys):
        return None
    return tuple(j[k] for k in keys)


def _saturation_text(run):
    counts = saturation(run)
    if counts is None:
        return "–"
    saturated, fallback, clipped, samples = counts
    share = saturated / samples if samples else 0.0
    flag = "⚠ " if samples and share >= SATURATED_SHARE_WARNING else ""
    return (
        f"{flag}{saturated} of {samples} steps ({share * 100:.1f} %): tension distribution fell back in {fallback}, "
        f"safety net clipped {clipped}"
    )


def _saturation_warnings(study):
    lines = []
    for name in study.controllers:
        run = study.runs[name]
        counts = saturation(run)
        if counts is None or not counts[3] or counts[0] / counts[3] < SATURATED_SHARE_WARNING:
            continue
        lines.append(
            f"**{controller_label(name)} ran saturated**: {_saturation_text(run)[2:]}. Its tensions sat on their "
            "limits instead of following its gains; its numbers describe the limits, not the controller."
        )
    return lines


def _count(run, key):
    value = run.metrics_json.get(key)
    return value if isinstance(value, int) and not isinstance(value, bool) else None


def _limit_steps_text(run, key):
    """"N of M steps (p %)" for a count of metrics.json (bound_steps, rate_limited_steps, ...)."""
    steps, samples = _count(run, key), _count(run, "samples")
    if steps is None or samples is None:
        return "–"
    share = steps / samples if samples else 0.0
    return f"{steps} of {samples} steps ({share * 100:.1f} %)"


def _cable_tension_text(study, run):
    """The largest tension a cable really carried (elastic plant), flagged beyond τmax."""
    value = run.metrics_json.get("max_cable_tension")
    if not isinstance(value, (int, float)) or isinstance(value, bool):
        return "–"
    tau_max = study.scenario.tension_max_all
    flag = "⚠ " if value > tau_max else ""
    return f"{flag}{sig(value, 4)} N" + (f" (τmax {sig(tau_max, 4)} N)" if value > tau_max else "")


def _limit_warnings(study):
    lines = []
    tau_max = study.scenario.tension_max_all
    for name in study.controllers:
        run = study.runs[name]
        label = controller_label(name)
        samples = _count(run, "samples")
        for key, what in (
            ("tension_max_steps", "sat on τmax"),
            ("rate_limited_steps", "changed its tensions at its rate cap"),
        ):
            steps = _count(run, key)
            if steps is not None and samples and steps / samples >= ON_LIMIT_SHARE_WARNING:
                share = steps / samples * 100
                lines.append(
                    f"**{label} {what}** in {steps} of {samples} steps ({share:.1f} %; `{key}` in metrics.json): "
                    "its commands were on a limit without any fallback or clipping."
                )
        cable = run.metrics_json.get("max_cable_tension")
        if isinstance(cable, (int, float)) and not isinstance(cable, bool) and cable > tau_max:
            lines.append(
                f"**{label}: the cables carried more than τmax**: max_cable_tension {sig(cable, 4)} N against "
                f"τmax {sig(tau_max, 4)} N, while its commands stayed within the limits (elastic plant)."
            )
    return lines


def _measured_section(study):
    """What the run measured, first, when the scenario is not the paper's setup."""
    lines = ["## What this run measured", ""]
    rows = []
    for name in study.controllers:
        run = study.runs[name]
        rows.append(
            [
                controller_label(name),
                "completed" if run.complete else f"⚠ {run.status} at {sig(run.stop_time)} s",
                sig(run.metrics["max_translation_error"] * 1e3) if "max_translation_error" in run.metrics else "–",
                sig(run.metrics["rms_translation_error"] * 1e3) if "rms_translation_error" in run.metrics else "–",
                sig(run.metrics["max_rotation_error"] * 1e3) if "max_rotation_error" in run.metrics else "–",
                _limit_steps_text(run, "bound_steps"),
                _limit_steps_text(run, "rate_limited_steps"),
                _cable_tension_text(study, run),
            ]
        )
    header = ["controller", "run", "max e_trans [mm]", "RMS e_trans [mm]", "max e_rot [mrad]", "on a tension bound",
              "on the rate cap", "max cable tension"]
    lines.append(_table(header, rows))
    return lines + [""]


def _missing_response_reason(study, name):
    """Why a run has no disturbance response: it stopped first, or the disturbance comes after its end."""
    run = study.runs[name]
    t_d = study.scenario.disturbances[0].start
    end = float(run.time[-1]) if run.time.size else 0.0
    if run.complete:
        return f"disturbance starts at {_num(t_d)} s, after the run's end at {sig(end)} s"
    return f"run stopped at {sig(end)} s, before t_d"


def _cell(text):
    return str(text).replace("|", "\\|").replace("\n", " ")


def _row(cells):
    return "| " + " | ".join(_cell(c) for c in cells) + " |"


def _table(header, rows, align=None):
    align = align or ["---"] * len(header)
    return "\n".join([_row(header), "| " + " | ".join(align) + " |", *(_row(r) for r in rows)])


def _num(value):
    """A scenario number as given (shortest round-trip form, no trailing '.0')."""
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if value.is_integer() and abs(value) < 1e15:
            return str(int(value))
        return repr(value)
    if isinstance(value, list):
        return "[" + ", ".join(_num(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}: {_num(v)}" for k, v in value.items()) + "}"
    return str(value)


def _gain_text(value):
    """A gain for a human: 6 significant digits (the files keep every digit), a list of equal
    values once with its count (PID+ gains converted from a response are 8 equal 17-digit numbers)."""
    if isinstance(value, float) and not value.is_integer():
        return f"{value:.6g}"
    if isinstance(value, list) and value and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
        if all(v == value[0] for v in value) and len(value) > 1:
            return f"{_gain_text(value[0])} (each of {len(value)})"
        return "[" + ", ".join(_gain_text(v) for v in value) + "]"
    return _num(value)


def _bound_text(bound):
    if isinstance(bound, list):
        if len(set(bound)) == 1:
            return f"{_num(bound[0])} N (every cable)"
        return f"{_num(bound)} N (cables 1 … {len(bound)})"
    return f"{_num(bound)} N"


def _scenario_section(study):
    s = study.scenario
    lines = ["## Scenario", ""]
    robot = f"**{s.robot_name}**" if s.robot_name else "(unnamed)"
    robot += f" (`{s.robot_path}`)" if s.robot_path else ""
    lines.append(f"- **Robot:** {robot}, driven by {s.num_cables} cables.")
    lines.append(
        f"- **Tension limits:** τmin = {_bound_text(s.tension_min)}, τmax = {_bound_text(s.tension_max)}"
        + (
            f"; MPC tension-rate cap {_num(s.max_tension_rate)} N/s ({sig(s.max_tension_rate * 1e-3)} kN/s)."
            if s.max_tension_rate is not None
            else "; no tension-rate cap (no MPC in the scenario)."
        )
    )
    lines.append(
        f"- **Control period:** T = {_num(s.control_period)} s ({sig(1.0 / s.control_period)} Hz), the sample time "
        "of every controller and the MPC prediction step."
    )
    tr = s.trajectory
    if tr:
        start, goal = tr.get("start"), tr.get("goal")
        waypoints, csv = tr.get("waypoints"), tr.get("csv")
        if isinstance(waypoints, list):
            text = (
                f"- **Trajectory:** rest-to-rest legs through {len(waypoints)} waypoints, each time-optimal "
                "under the bounds"
            )
        elif csv is not None:
            text = f"- **Trajectory:** recorded, from `{csv}` (clamped cubic spline through its timed poses)"
        else:
            text = "- **Trajectory:** a straight line, time-optimal under the bounds, rest to rest"
        if waypoints is None and csv is None and isinstance(start, list) and isinstance(goal, list) and len(start) >= 3 and len(goal) >= 3:
            try:
                distance = math.dist([float(v) for v in start[:3]], [float(v) for v in goal[:3]])
                text += (
                    f", from pose {_num(start)} to {_num(goal)} (x, y, z in m, roll, pitch, yaw in rad; "
                    f"{sig(distance)} m of travel)"
                )
            except (TypeError, ValueError):
                text += f", from {_num(start)} to {_num(goal)}"
        bounds = [
            (key, unit)
            for key, unit in (("max_velocity", "m/s"), ("max_acceleration", "m/s²"), ("max_jerk", "m/s³"))
            if key in tr
        ]
        if bounds:
            text += "; bounds " + ", ".join(f"{key.replace('_', ' ')} {_num(tr[key])} {unit}" for key, unit in bounds)
        if "hold" in tr:
            text += f"; then {_num(tr['hold'])} s at rest at the goal"
        if "duration" in tr:
            duration = tr["duration"]
            duration = sig(float(duration)) if isinstance(duration, (int, float)) else _num(duration)
            text += f"; {duration} s simulated in all"
        lines.append(text + ".")
    if s.disturbances:
        for i, d in enumerate(s.disturbances, start=1):
            force = d.wrench[:3]
            moment = d.wrench[3:]
            magnitude = math.sqrt(sum(f * f for f in force))
            lines.append(
                f"- **Disturbance {i}:** force {_num(force)} N (‖f‖ = {sig(magnitude)} N) and moment {_num(moment)} N·m "
                f"at the platform reference point, world frame, from t = {_num(d.start)} s for {_num(d.duration)} s "
                f"(impulse {sig(magnitude * d.duration)} N·s)."
            )
    else:
        lines.append("- **Disturbances:** none.")
    if s.controllers:
        lines += ["", "Controllers and their gains (scalars mean that value times the identity):", ""]
        rows = []
        for name, gains in s.controllers.items():
            if isinstance(gains, dict):
                text = ", ".join(f"{k} = {_gain_text(v)}" for k, v in gains.items())
            else:
                text = _num(gains)
            ran = "yes" if name in study.runs else "no"
            saturated = _saturation_text(study.runs[name]) if name in study.runs else "–"
            rows.append([controller_label(name), f"`{name}`", text, ran, saturated])
        lines.append(_table(["controller", "key", "gains", "in this comparison", "saturated steps"], rows))
    lines += ["", "Assumptions (where the paper is silent or the stand-in differs):", ""]
    if s.assumptions:
        lines += [f"- {a}" for a in s.assumptions]
    else:
        lines.append("- none stated in scenario.json.")
    return lines


def _metrics_section(study):
    order = study.controllers
    lines = [
        "## Metrics",
        "",
        "The numbers of `metrics.csv`, exactly as written there (SI units), with the value in a handier unit "
        "in parentheses. Definitions (cdpr's contract, \"metrics.json\"), over all samples k and cables i, "
        "with T the control period:",
        "",
        "- e_trans = ‖p_ref − p‖ and e_rot = the angle of R_ref·Rᵀ; max and RMS over the samples;",
        "- max_tension_rate = max over k ≥ 1 and i of |τ_i(k) − τ_i(k−1)| / T; max_rms_tension_rate = max over i "
        "of the RMS over k of that rate;",
        "- energy = Σ_k |l̇(k)ᵀ τ(k)| · T, l̇ the cable length rates;",
        "- control_time: wall time of one controller step.",
        "",
    ]
    header = ["metric [SI unit]"] + [controller_label(n) for n in order]
    rows = []
    status_row = ["run"]
    for name in order:
        run = study.runs[name]
        status_row.append(
            "completed" if run.complete else f"⚠ **{run.status}**, stopped at t = {sig(run.stop_time)} s (complete = false)"
        )
    rows.append(status_row)
    rows.append(["saturated steps"] + [_saturation_text(study.runs[name]) for name in order])
    rows.append(["steps on a tension bound (bound_steps)"] + [_limit_steps_text(study.runs[n], "bound_steps") for n in order])
    rows.append(
        ["steps on the rate cap (rate_limited_steps)"] + [_limit_steps_text(study.runs[n], "rate_limited_steps") for n in order]
    )
    if any("max_cable_tension" in study.runs[n].metrics_json for n in order):
        rows.append(["max_cable_tension (elastic plant) [N]"] + [_cable_tension_text(study, study.runs[n]) for n in order])
    for column in study.metrics_columns:
        si, display, factor, description = metric_units(column)
        first = f"{column} [{si}]" if si else column
        cells = [first]
        for name in order:
            raw = study.runs[name].metrics_row[column]
            value = float(raw)
            if display != si and math.isfinite(value):
                cells.append(f"{raw} ({sig(value * factor)} {display})")
            else:
                cells.append(raw)
        rows.append(cells)
    lines.append(_table(header, rows, ["---"] + ["---:"] * len(order)))
    return lines


def _figures_section(study):
    s = study.scenario
    lines = ["## Figures", ""]
    window = (
        f"from {_num(TENSION_WINDOW_BEFORE)} s before to {_num(TENSION_WINDOW_AFTER)} s after the start of the disturbance"
        if s.disturbances
        else "over the whole run"
    )
    figures = [
        (
            "fig3_errors",
            "Fig. 3 — tracking errors",
            "(a) translation error norm e_trans [mm] and (b) rotation error norm e_rot [mrad] versus time, every "
            "controller; the grey band is the disturbance. Right: zoom on the disturbance, on a log scale so that "
            "sub-millimetre errors read beside large ones.",
        ),
        (
            "fig4_metrics",
            "Fig. 4 — comparative metrics",
            "(a) maximum and (b) RMS translation error, (c) maximum cable tension with τmax (with an elastic plant: "
            "what the cables carried, `max_cable_tension`), (d) maximum tension rate "
            "with the MPC rate cap, (e) maximum over cables of the RMS tension rate, (f) consumed energy.",
        ),
        (
            "fig5_tensions",
            "Fig. 5 — cable tensions",
            f"The {s.num_cables} cable tensions [kN] of each controller {window}"
            + (" (the tensions the elastic cables carried, not the commands)"
               if any(study.runs[n].cable_tensions is not None for n in study.controllers) else "")
            + ": left on an axis fitted to them "
            "(τmin and τmax dashed when in view, otherwise named in the corner), right each cable's change since the "
            "disturbance starts.",
        ),
    ]
    for name, title, caption in figures:
        lines += [f"### {title}", "", f"![{title}]({name}.png)", "", f"{caption} Vector version: [{name}.svg]({name}.svg).", ""]
    return lines


def _response_section(study, responses):
    s = study.scenario
    lines = ["## Response to the disturbance", ""]
    if not s.disturbances:
        return lines + ["The scenario has no disturbance.", ""]
    t_d = s.disturbances[0].start
    lines += [
        f"Measured after the first disturbance (t_d = {_num(t_d)} s) until "
        + ("the next disturbance." if len(s.disturbances) > 1 else "the end of the run.")
        + " Definitions:",
        "",
        f"- *pre-disturbance level* e_pre: the largest e_trans over [t_d − {_num(claim_rules.PRE_WINDOW)} s, t_d);",
        "- *peak* e_peak: the largest e_trans after t_d;",
        f"- *settling band*: e_trans ≤ e_pre + max({_num(claim_rules.SETTLING_BAND_FRACTION * 100)} % · (e_peak − e_pre), "
        f"{sig(claim_rules.SETTLING_BAND_FLOOR * 1e3)} mm);",
        "- *settling time*: the time of the last sample above the band, minus t_d (0 if e_trans never leaves it; "
        "\"not settled\" if it is still above the band at the end of the record);",
        "- *dominant axis*: the translation axis whose deviation d = (p − p_ref) − (its mean over the "
        "pre-disturbance window) has the largest magnitude after t_d;",
        f"- *zero crossings*: sign changes of that d between +h and −h, h = "
        f"{_num(claim_rules.CROSSING_HYSTERESIS_FRACTION * 100)} % of max|d| (the hysteresis ignores ripple); the "
        f"response is *oscillatory* with {claim_rules.OSCILLATORY_CROSSINGS} or more crossings (it overshoots and swings "
        "back past the equilibrium).",
        "",
    ]
    rows = []
    for name in study.controllers:
        r = responses.get(name)
        if r is None:
            rows.append([controller_label(name), "–", "–", "–", _missing_response_reason(study, name), "–", "–", "–"])
            continue
        settle = "not settled" if r.settling_time is None else sig(r.settling_time)
        rows.append(
            [
                controller_label(name),
                sig(r.pre_level * 1e3),
                f"{sig(r.peak * 1e3)} at {sig(r.peak_time)} s",
                sig(r.threshold * 1e3),
                settle,
                r.axis,
                str(r.crossings),
                "yes" if r.oscillatory else "no",
            ]
        )
    header = [
        "controller",
        "e_pre [mm]",
        "e_peak [mm]",
        "band edge [mm]",
        "settling time [s]",
        "dominant axis",
        "zero crossings",
        "oscillatory",
    ]
    lines.append(_table(header, rows, ["---", "---:", "---:", "---:", "---:", "---", "---:", "---"]))
    return lines + [""]


def _claims_section(study, claims):
    differences = claim_rules.paper_setup_differences(study.scenario, study.controllers)
    lines = ["## The paper's claims", ""]
    if differences:
        lines += [
            "This is not the paper's setup (" + "; ".join(differences) + "), so the paper's claims that rank the "
            "controllers are **not graded**: they are statements about its 1000 kg robot with its gains. Claims "
            + ", ".join(str(n) for n in claim_rules.ROBOT_INDEPENDENT_CLAIMS)
            + " hold a controller against this scenario's own limits (τmax, the rate cap) and are graded. The table "
            "describes what cdpr measured here, claim by claim.",
            "",
        ]
    else:
        lines += [
            "Section 4 of the paper, claim by claim, against the numbers above (this scenario uses the paper's robot "
            "and gains). A claim is *not applicable* when a controller it names did not run. \"Largest\" and "
            "\"smallest\" are strict, over all controllers in this comparison; a tolerance \"within x %\" means "
            "|value − target| ≤ x % of the target.",
            "",
        ]
    rows = [[str(c.number), c.statement, c.measured, VERDICT_MARKUP[c.verdict]] for c in claims]
    lines.append(_table(["#", "claim of the paper", "measured by cdpr", "verdict"], rows))
    counts = {v: sum(c.verdict == v for c in claims) for v in VERDICT_MARKUP}
    if differences:
        summary = (
            f"Summary: {counts[claim_rules.NOT_GRADED]} of {len(claims)} not graded (not the paper's setup); of the "
            f"others {counts[claim_rules.HOLDS]} hold, {counts[claim_rules.FAILS]} do not hold, "
            f"{counts[claim_rules.NOT_APPLICABLE]} not applicable."
        )
    else:
        summary = (
            f"Summary: {counts[claim_rules.HOLDS]} of {len(claims)} claims hold, {counts[claim_rules.FAILS]} do not "
            f"hold, {counts[claim_rules.NOT_APPLICABLE]} not applicable."
        )
    lines += ["", summary, ""]
    return lines


def render_report(study, responses, claims, warnings):
    s = study.scenario
    lines = [f"# cdpr compare — {s.name}", ""]
    source = f"scenario `{s.path}`" if s.path else "the scenario"
    lines += [
        f"Disturbance-rejection comparison of {', '.join(controller_label(n) for n in study.controllers)} on {source}, "
        "after Section 4 of \"Model Predictive Control of Large-Dimension Cable-Driven Parallel Robots\". "
        "Every number comes from the files in this folder.",
        "",
    ]
    incomplete = [n for n in study.controllers if not study.runs[n].complete]
    warnings = _saturation_warnings(study) + _limit_warnings(study) + list(warnings)
    if incomplete or warnings:
        lines += ["## ⚠ Warnings", ""]
        for name in incomplete:
            run = study.runs[name]
            lines.append(
                f"- **{controller_label(name)} did not complete** (status \"{run.status}\", stopped at "
                f"t = {sig(run.stop_time)} s): its metrics cover only the samples before it stopped."
            )
        lines += [f"- {w}" for w in warnings]
        lines.append("")
    if claim_rules.paper_setup_differences(s, study.controllers):
        lines += _measured_section(study)  # another robot: what it measured comes first
    lines += _scenario_section(study) + [""]
    lines += _metrics_section(study) + [""]
    lines += _figures_section(study)
    lines += _response_section(study, responses)
    lines += _claims_section(study, claims)
    return "\n".join(lines)
