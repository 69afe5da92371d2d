"""Units, display names and colours shared by the figures and the report."""

import math

#: One colour per controller, everywhere (Okabe-Ito palette: distinguishable with colour blindness),
#: given in the order of the C++ controller registry.
_PALETTE = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#F0E442", "#000000")

#: name -> label, in the registry's order: what scenario.json's "controller_labels" says (the C++
#: registry is the one list of controllers; this module lists none).
_LABELS = {}


def set_controller_labels(labels):
    """Takes the registry from a study's scenario.json ({name: label}, in registry order)."""
    _LABELS.clear()
    _LABELS.update(labels)


def controller_label(name):
    return _LABELS.get(name, name)


def controller_colour(name, order):
    """Registry controllers keep their colour in every study; `order` (the study's controllers)
    gives a stable colour to any other name."""
    known = list(_LABELS)
    if name in known:
        return _PALETTE[known.index(name) % len(_PALETTE)]
    unknown = [c for c in order if c not in known]
    if name not in unknown:
        return "#777777"
    return _PALETTE[(len(known) + unknown.index(name)) % len(_PALETTE)]


#: metric key -> (SI unit, display unit, factor from SI to display, description)
METRIC_UNITS = {
    "max_translation_error": ("m", "mm", 1e3, "max translation error"),
    "rms_translation_error": ("m", "mm", 1e3, "RMS translation error"),
    "max_rotation_error": ("rad", "mrad", 1e3, "max rotation error"),
    "rms_rotation_error": ("rad", "mrad", 1e3, "RMS rotation error"),
    "max_tension": ("N", "kN", 1e-3, "max tension"),
    "min_tension": ("N", "kN", 1e-3, "min tension"),
    "max_tension_rate": ("N/s", "kN/s", 1e-3, "max tension rate"),
    "max_rms_tension_rate": ("N/s", "kN/s", 1e-3, "max RMS tension rate"),
    "energy": ("J", "kJ", 1e-3, "energy"),
}


def metric_units(column):
    """Units of a metrics.csv column, also for the control-time columns and unknown ones."""
    if column in METRIC_UNITS:
        return METRIC_UNITS[column]
    if "control_time" in column:
        return ("µs", "µs", 1.0, column.replace("_", " "))
    return ("", "", 1.0, column.replace("_", " "))


def sig(value, digits=4):
    """A number with `digits` significant digits, without an exponent for everyday magnitudes."""
    if value is None:
        return "–"
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    if value == 0:
        return "0"
    magnitude = math.floor(math.log10(abs(value)))
    if -4 <= magnitude < 9:
        decimals = max(digits - 1 - magnitude, 0)
        return f"{value:.{decimals}f}"
    return f"{value:.{digits - 1}e}"


def with_unit(value_si, column, digits=4):
    """`value_si` converted to the display unit of `column`, with the unit: '1.235 mm'."""
    _, unit, factor, _ = metric_units(column)
    text = sig(value_si * factor, digits)
    return f"{text} {unit}" if unit else text
