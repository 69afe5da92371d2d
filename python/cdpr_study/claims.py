"""The paper's claims (Section 4), measured on cdpr's runs.

Every verdict is a pure function of numbers that the report prints: the metrics of metrics.csv and
the disturbance-response measures defined here (settling time, zero crossings).
"""

from dataclasses import dataclass, field

import numpy as np

from .units import controller_label, sig, with_unit

HOLDS = "holds"
FAILS = "does not hold"
NOT_APPLICABLE = "not applicable"
NOT_GRADED = "not graded"

#: The paper's setup (Section 4): the claims are statements about this robot with these gains, so
#: they are graded only on it. The disturbance may differ (the study also runs a stronger gust).
PAPER_ROBOT = {"num_cables": 8, "mass": 1000.0, "tension_min": 100.0, "tension_max": 14000.0}
PAPER_GAINS = {
    "pid_plus": {"kp": 71400.0, "ki": 71400.0, "kd": 71400.0},
    "smc": {"ce": 2.0e-3, "cd": 36.0, "q": 40.0, "k": 0.2},
    "mpc": {"horizon": 20, "weight_pose": 6.0e9, "weight_velocity": 1.0e-2, "weight_tension": 2.0e-5,
            "max_tension_rate": 8.0e5, "model": "lti", "tension_reference": "zero", "weight_tension_rate": 0.0},
}
PAPER_TOLERANCE = 1e-9  # relative

#: Settling band: a fraction of the disturbance's peak excess error above the pre-disturbance level.
SETTLING_BAND_FRACTION = 0.05
#: Lower limit of the band half-width, m: below it the band would chase tracking ripple and noise.
SETTLING_BAND_FLOOR = 1e-5
#: Length of the window before the disturbance that defines the pre-disturbance level, s.
PRE_WINDOW = 0.2
#: Hysteresis of the zero-crossing count, as a fraction of the axis' peak deviation.
CROSSING_HYSTERESIS_FRACTION = 0.05
#: A response with at least this many zero crossings of its dominant axis is called oscillatory.
OSCILLATORY_CROSSINGS = 2

TAU_MAX_TOLERANCE_MPC = 0.01  # claim 3: |max_tension − τmax| ≤ 1 % of τmax
RATE_CAP_TOLERANCE_MPC = 0.01  # claim 3: |max_tension_rate − cap| ≤ 1 % of cap
TAU_MAX_TOLERANCE_SMC = 0.05  # claim 4: |max_tension − τmax| ≤ 5 % of τmax
ENERGY_SPREAD_TOLERANCE = 0.10  # claim 7: (E_max − E_min) ≤ 10 % of E_max


def _same(value, target):
    """value (a number or a list of numbers) equals target everywhere, within PAPER_TOLERANCE;
    a text target (an MPC variant's name) must be equal."""
    if isinstance(target, str):
        return value == target
    values = value if isinstance(value, list) else [value]
    if not values:
        return False
    try:
        return all(abs(float(v) - target) <= PAPER_TOLERANCE * abs(target) for v in values)
    except (TypeError, ValueError):
        return False


def paper_setup_differences(scenario, controllers):
    """How the scenario differs from the paper's robot and gains (for the controllers that ran):
    a list of short texts, empty on the paper's setup."""
    differences = []
    robot = {
        "num_cables": scenario.num_cables,
        "mass": scenario.mass,
        "tension_min": scenario.tension_min,
        "tension_max": scenario.tension_max,
    }
    units = {"num_cables": "", "mass": " kg", "tension_min": " N", "tension_max": " N"}
    for key, target in PAPER_ROBOT.items():
        value = robot[key]
        if value is None:
            differences.append(f"{key} unknown, the paper's is {target:g}{units[key]}")
        elif not _same(value, target):
            shown = f"{min(value):g}…{max(value):g}" if isinstance(value, list) else f"{value:g}"
            differences.append(f"{key} {shown}{units[key]} where the paper's is {target:g}{units[key]}")
    for name in controllers:
        given = scenario.controllers.get(name)
        if not isinstance(given, dict) or name not in PAPER_GAINS:
            continue
        changed = [key for key, target in PAPER_GAINS[name].items() if key in given and not _same(given[key], target)]
        if "natural_frequency" in given:
            changed.append("natural_frequency")
        # The MPC options that change what the paper's MPC does (scenario.json has them only when set).
        changed += [key for key in ("offset_free", "estimator") if given.get(key) not in (None, False, "none")]
        if changed:
            differences.append(f"{controller_label(name)} gains ({', '.join(changed)}) differ from the paper's")
    return differences


@dataclass
class Response:
    """A run's response to the first disturbance, over [t_d, end of window]."""

    pre_level: float  # m, max e_trans over [t_d − PRE_WINDOW, t_d)
    peak: float  # m, max e_trans over the window
    peak_time: float  # s, absolute
    threshold: float  # m, the settling band's upper edge
    settling_time: object  # s after t_d, or None when e_trans is still above the band at the end
    axis: str  # the translation axis with the largest deviation
    crossings: int  # zero crossings of that axis' deviation (with hysteresis)
    window_end: float  # s, absolute

    @property
    def oscillatory(self):
        return self.crossings >= OSCILLATORY_CROSSINGS


def disturbance_response(run, disturbances):
    """Settling time and zero crossings after the first disturbance; None without disturbance or
    when the run stopped before it."""
    if not disturbances:
        return None
    t = run.time
    t_d = disturbances[0].start
    window_end = disturbances[1].start if len(disturbances) > 1 else float(t[-1])
    after = (t >= t_d) & (t <= window_end)
    if not np.any(after):
        return None
    before = (t < t_d) & (t >= t_d - PRE_WINDOW)
    e = run.columns["e_trans"]
    pre_level = float(np.max(e[before])) if np.any(before) else float(e[after][0])
    e_after = e[after]
    t_after = t[after]
    peak_index = int(np.argmax(e_after))
    peak = float(e_after[peak_index])
    excess = max(peak - pre_level, 0.0)
    threshold = pre_level + max(SETTLING_BAND_FRACTION * excess, SETTLING_BAND_FLOOR)
    above = np.nonzero(e_after > threshold)[0]
    if above.size == 0:
        settling_time = 0.0
    elif above[-1] == e_after.size - 1 or not run.complete:
        settling_time = None  # still outside the band when the record ends
    else:
        settling_time = float(t_after[above[-1]] - t_d)

    best_axis, best_dev = "x", np.zeros(e_after.size)
    for axis in ("x", "y", "z"):
        deviation = run.columns[axis] - run.columns[f"{axis}_ref"]
        offset = float(np.mean(deviation[before])) if np.any(before) else float(deviation[after][0])
        dev = deviation[after] - offset
        if np.max(np.abs(dev)) > np.max(np.abs(best_dev)):
            best_axis, best_dev = axis, dev
    return Response(
        pre_level=pre_level,
        peak=peak,
        peak_time=float(t_after[peak_index]),
        threshold=threshold,
        settling_time=settling_time,
        axis=best_axis,
        crossings=count_crossings(best_dev, CROSSING_HYSTERESIS_FRACTION),
        window_end=window_end,
    )


def count_crossings(signal, hysteresis_fraction):
    """Sign changes of `signal` between +h and −h, h = hysteresis_fraction · max|signal|."""
    signal = np.asarray(signal, dtype=float)
    peak = float(np.max(np.abs(signal))) if signal.size else 0.0
    if peak == 0.0:
        return 0
    h = hysteresis_fraction * peak
    state, crossings = 0, 0
    for value in signal:
        if value > h:
            crossings += state == -1
            state = 1
        elif value < -h:
            crossings += state == 1
            state = -1
    return int(crossings)


@dataclass
class Claim:
    number: int
    statement: str  # the paper's claim
    measured: str  # what cdpr measured, with the numbers the verdict uses (Markdown)
    verdict: str  # HOLDS, FAILS or NOT_APPLICABLE
    controllers: list = field(default_factory=list)  # the runs the verdict uses


def _label(name):
    return controller_label(name)


def _incomplete_note(study, names):
    bad = [n for n in names if n in study.runs and not study.runs[n].complete]
    if not bad:
        return ""
    parts = ", ".join(f"{_label(n)} diverged at t = {sig(study.runs[n].stop_time)} s" for n in bad)
    return f" ⚠ incomplete run ({parts}): its metrics cover only the part before it stopped."


def _missing(study, required, minimum_others=0):
    missing = [n for n in required if n not in study.runs]
    others = [n for n in study.runs if n not in required]
    if missing:
        return "no " + " / ".join(_label(n) for n in missing) + " run"
    if len(others) < minimum_others:
        return "no other controller to compare with"
    return ""


def _extreme_claim(study, number, statement, subject, metric, largest):
    """`subject` has the strictly largest (or smallest) value of `metric` among all runs."""
    reason = _missing(study, [subject], minimum_others=1)
    if reason:
        return Claim(number, statement, reason + ".", NOT_APPLICABLE)
    values = {n: r.metrics[metric] for n, r in study.runs.items()}
    others = [v for n, v in values.items() if n != subject]
    ok = values[subject] > max(others) if largest else values[subject] < min(others)
    listing = ", ".join(f"{_label(n)} {with_unit(v, metric)}" for n, v in values.items())
    measured = f"{metric}: {listing}." + _incomplete_note(study, list(values))
    return Claim(number, statement, measured, HOLDS if ok else FAILS, list(values))


def _relative_gap(value, target):
    return (value - target) / target


def evaluate_claims(study, responses):
    """The seven claims; `responses` maps controller -> Response or None."""
    s = study.scenario
    runs = study.runs
    claims = []

    # (1) MPC has the smallest max and RMS translation errors.
    statement = "MPC has the smallest maximum and RMS translation errors."
    reason = _missing(study, ["mpc"], minimum_others=1)
    if reason:
        claims.append(Claim(1, statement, reason + ".", NOT_APPLICABLE))
    else:
        ok = True
        parts = []
        for metric in ("max_translation_error", "rms_translation_error"):
            values = {n: r.metrics[metric] for n, r in runs.items()}
            ok &= values["mpc"] < min(v for n, v in values.items() if n != "mpc")
            parts.append(f"{metric}: " + ", ".join(f"{_label(n)} {with_unit(v, metric)}" for n, v in values.items()))
        claims.append(
            Claim(1, statement, "; ".join(parts) + "." + _incomplete_note(study, list(runs)), HOLDS if ok else FAILS, list(runs))
        )

    # (2) PID+ is oscillatory and the slowest to settle after the disturbance.
    statement = "PID+ is oscillatory and the slowest to settle after the disturbance."
    reason = _missing(study, ["pid_plus"], minimum_others=1)
    if not reason and not s.disturbances:
        reason = "the scenario has no disturbance"
    if not reason and any(responses.get(n) is None for n in runs):
        reason = (
            "the disturbance starts after the end of a run"
            if all(runs[n].complete for n in runs if responses.get(n) is None)
            else "a run stopped before the disturbance"
        )
    if reason:
        claims.append(Claim(2, statement, reason + ".", NOT_APPLICABLE))
    else:

        def settle_key(name):
            value = responses[name].settling_time
            return float("inf") if value is None else value

        pid = responses["pid_plus"]
        slowest = all(settle_key("pid_plus") > settle_key(n) for n in runs if n != "pid_plus")
        ok = pid.oscillatory and slowest
        settle_text = ", ".join(
            f"{_label(n)} " + ("not settled" if responses[n].settling_time is None else f"{sig(responses[n].settling_time)} s")
            for n in runs
        )
        cross_text = ", ".join(f"{_label(n)} {responses[n].crossings} ({responses[n].axis})" for n in runs)
        measured = (
            f"settling time: {settle_text}; zero crossings of the dominant axis' deviation: {cross_text}; "
            f"PID+ is {'' if pid.oscillatory else 'not '}oscillatory (≥ {OSCILLATORY_CROSSINGS} crossings) "
            f"and {'' if slowest else 'not '}the slowest to settle." + _incomplete_note(study, list(runs))
        )
        claims.append(Claim(2, statement, measured, HOLDS if ok else FAILS, list(runs)))

    # (3) MPC reaches τmax and its rate cap.
    statement = "MPC reaches τmax (within 1 %) and its tension-rate cap (within 1 %)."
    tau_max = s.tension_max_all
    if "mpc" not in runs:
        claims.append(Claim(3, statement, "no MPC run.", NOT_APPLICABLE))
    elif s.max_tension_rate is None:
        claims.append(Claim(3, statement, "scenario.json gives no max_tension_rate for MPC.", NOT_APPLICABLE))
    else:
        mpc = runs["mpc"].metrics
        gap_tau = _relative_gap(mpc["max_tension"], tau_max)
        gap_rate = _relative_gap(mpc["max_tension_rate"], s.max_tension_rate)
        ok_tau = abs(gap_tau) <= TAU_MAX_TOLERANCE_MPC
        ok_rate = abs(gap_rate) <= RATE_CAP_TOLERANCE_MPC
        measured = (
            f"max_tension {with_unit(mpc['max_tension'], 'max_tension', 6)} vs τmax "
            f"{with_unit(tau_max, 'max_tension', 6)} ({gap_tau * 100:+.3f} %); max_tension_rate "
            f"{with_unit(mpc['max_tension_rate'], 'max_tension_rate', 6)} vs cap "
            f"{with_unit(s.max_tension_rate, 'max_tension_rate', 6)} ({gap_rate * 100:+.3f} %)."
            + _incomplete_note(study, ["mpc"])
        )
        claims.append(Claim(3, statement, measured, HOLDS if ok_tau and ok_rate else FAILS, ["mpc"]))

    # (4) SMC's max tension is near τmax.
    statement = "SMC's maximum tension is near τmax (within 5 %; the paper: 13.7 of 14 kN)."
    if "smc" not in runs:
        claims.append(Claim(4, statement, "no SMC run.", NOT_APPLICABLE))
    else:
        value = runs["smc"].metrics["max_tension"]
        gap = _relative_gap(value, tau_max)
        measured = (
            f"max_tension {with_unit(value, 'max_tension', 6)} vs τmax {with_unit(tau_max, 'max_tension', 6)} "
            f"({gap * 100:+.3f} %)." + _incomplete_note(study, ["smc"])
        )
        claims.append(Claim(4, statement, measured, HOLDS if abs(gap) <= TAU_MAX_TOLERANCE_SMC else FAILS, ["smc"]))

    # (5) SMC has the largest max tension rate; (6) MPC the largest max RMS tension rate.
    claims.append(
        _extreme_claim(study, 5, "SMC has the largest maximum tension rate.", "smc", "max_tension_rate", largest=True)
    )
    claims.append(
        _extreme_claim(
            study, 6, "MPC has the largest maximum RMS tension rate.", "mpc", "max_rms_tension_rate", largest=True
        )
    )

    # (7) Energies close, MPC highest.
    statement = "The energies are close (within 10 % of each other) and MPC's is the highest."
    reason = _missing(study, ["mpc"], minimum_others=1)
    if reason:
        claims.append(Claim(7, statement, reason + ".", NOT_APPLICABLE))
    else:
        energies = {n: r.metrics["energy"] for n, r in runs.items()}
        e_max, e_min = max(energies.values()), min(energies.values())
        spread = (e_max - e_min) / e_max if e_max > 0 else float("inf")
        highest = energies["mpc"] > max(v for n, v in energies.items() if n != "mpc")
        listing = ", ".join(f"{_label(n)} {with_unit(v, 'energy', 6)}" for n, v in energies.items())
        measured = (
            f"energy: {listing}; spread (E_max − E_min)/E_max = {spread * 100:.3f} %; MPC "
            f"{'is' if highest else 'is not'} the highest." + _incomplete_note(study, list(energies))
        )
        ok = spread <= ENERGY_SPREAD_TOLERANCE and highest
        claims.append(Claim(7, statement, measured, HOLDS if ok else FAILS, list(energies)))
    return claims


#: Claims that hold a controller against the limits the scenario itself sets (its τmax, its rate
#: cap), not against the other controllers or the paper's robot: they apply to any robot.
ROBOT_INDEPENDENT_CLAIMS = (3, 4)


def grade_only_the_papers_setup(study, claims):
    """On a scenario that is not the paper's setup a ranking of the controllers would mean nothing
    ("2 of 7 hold" on another robot): every applicable claim that compares controllers becomes
    NOT_GRADED, its measured text stays; the claims of ROBOT_INDEPENDENT_CLAIMS stay graded."""
    differences = paper_setup_differences(study.scenario, study.controllers)
    if differences:
        for claim in claims:
            if claim.verdict != NOT_APPLICABLE and claim.number not in ROBOT_INDEPENDENT_CLAIMS:
                claim.verdict = NOT_GRADED
    return differences


def analyse(study):
    """Disturbance responses of every run, then the claims (graded only on the paper's setup)."""
    responses = {n: disturbance_response(r, study.scenario.disturbances) for n, r in study.runs.items()}
    claims = evaluate_claims(study, responses)
    grade_only_the_papers_setup(study, claims)
    return responses, claims
