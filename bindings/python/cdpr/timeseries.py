"""Columns of a timeseries.csv text as numpy arrays (numbers as float64, the two text columns
``tension_case`` and ``qp_status`` as str arrays)."""
import numpy as np

TEXT_COLUMNS = ("tension_case", "qp_status")


def parse_timeseries(csv_text):
    """dict column name -> numpy array, in the file's column order."""
    lines = csv_text.splitlines()
    names = lines[0].split(",")
    cells = [line.split(",") for line in lines[1:]]
    columns = list(zip(*cells)) if cells else [()] * len(names)
    out = {}
    for name, values in zip(names, columns):
        if name in TEXT_COLUMNS:
            out[name] = np.array(values, dtype=str)
        else:
            out[name] = np.array(values, dtype=np.float64)
    return out
