"""Cross-checks of the inputs against each other: metrics.csv against metrics.json, and the metrics
against what timeseries.csv implies. Disagreements become warnings in the report, not errors: the
report must still show what the C++ side wrote."""

import numpy as np

from .data import SCALAR_METRICS
from .units import controller_label, sig

#: Relative tolerance between metrics.csv and metrics.json (both printed by the same writer).
CSV_JSON_TOLERANCE = 1e-12
#: Relative tolerance of the extrema recomputed from timeseries.csv (its numbers may be rounded).
EXTREMA_TOLERANCE = 1e-6
#: Relative tolerance of the rates and RMS values recomputed from timeseries.csv: differences of
#: rounded numbers, and the RMS denominators N or N − 1.
RATE_TOLERANCE = 1e-3


def _close(a, b, tolerance):
    return abs(a - b) <= tolerance * max(abs(a), abs(b), 1e-300)


def recomputed_metrics(run, control_period):
    """The metrics that timeseries.csv alone determines (energy needs the length rates: not here)."""
    e_trans, e_rot, tau = run.columns["e_trans"], run.columns["e_rot"], run.tensions
    values = {
        "max_translation_error": float(np.max(e_trans)),
        "rms_translation_error": float(np.sqrt(np.mean(e_trans**2))),
        "max_rotation_error": float(np.max(e_rot)),
        "rms_rotation_error": float(np.sqrt(np.mean(e_rot**2))),
        "max_tension": float(np.max(tau)),
        "min_tension": float(np.min(tau)),
    }
    if tau.shape[0] >= 2:
        rate = np.abs(np.diff(tau, axis=0)) / control_period
        values["max_tension_rate"] = float(np.max(rate))
        values["max_rms_tension_rate"] = float(np.max(np.sqrt(np.mean(rate**2, axis=0))))
    return values


def cross_check(study):
    """Returns a list of one-line warnings (Markdown)."""
    warnings = []
    period = study.scenario.control_period
    for name, run in study.runs.items():
        label = controller_label(name)
        for key in SCALAR_METRICS:
            in_csv, in_json = run.metrics[key], float(run.metrics_json[key])
            if not _close(in_csv, in_json, CSV_JSON_TOLERANCE):
                warnings.append(f"{label}: {key} is {in_csv!r} in metrics.csv but {in_json!r} in {name}/metrics.json.")
        if not np.all(np.isfinite(run.tensions)) or not np.all(np.isfinite(run.columns["e_trans"])):
            warnings.append(f"{label}: {name}/timeseries.csv contains non-finite values; not recomputed.")
            continue
        for key, value in recomputed_metrics(run, period).items():
            tolerance = RATE_TOLERANCE if ("rate" in key or "rms" in key) else EXTREMA_TOLERANCE
            if not _close(run.metrics[key], value, tolerance):
                warnings.append(
                    f"{label}: {key} = {sig(run.metrics[key], 7)} in metrics.csv, but {sig(value, 7)} "
                    f"recomputed from {name}/timeseries.csv (tolerance {tolerance:g} relative)."
                )
    return warnings
