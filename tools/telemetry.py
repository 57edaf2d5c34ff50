"""A run's telemetry.csv, read by header name: the one reader of the Python tools (tools/report.py and the
scripts in research/). The columns are declared in scenario/include/scenario/telemetry.hpp and explained in
docs/architecture.md; as in the C++ reader, a last line cut mid-write (a killed run) is ignored.

    from telemetry import LEGS, read_telemetry
    d = read_telemetry("RUN_DIR/telemetry.csv", required=["t", "RF_grf"])
    d["RF_grf"]        # numpy array, one value per tick
    d["running"]       # numpy bool array: the phase column is "running" (after the drop)
"""
import csv
import os

import numpy as np

LEGS = ["RF", "RH", "LF", "LH"]  # the project's one leg order (common/include/common/legs.hpp)


class TelemetryError(Exception):
    """A file that cannot be read as telemetry; the message is meant for the user as it is."""


def read_telemetry(path, required=(), columns=None):
    """The columns of `path` as numpy float arrays, with `running` from the phase column.

    `required`: names that must be there (TelemetryError names every one missing). `columns`: the names to read
    (None: every column); names in `columns` but not in the file are left out."""
    if not os.path.exists(path):
        raise TelemetryError(f"{path}: no such file")
    with open(path, newline="") as f:
        lines = f.read().split("\n")
    if lines and lines[-1] == "":
        lines.pop()  # the file ended with a newline
    elif lines:
        lines.pop()  # the last line was cut mid-write
    if not lines:
        raise TelemetryError(f"{path}: empty (no header row)")
    header = [h.strip() for h in lines[0].rstrip("\r").split(",")]
    missing = [c for c in required if c not in header]
    if missing:
        raise TelemetryError(f"{path} lacks column(s) {', '.join(missing)}")
    rows = [r for r in csv.reader(line.rstrip("\r") for line in lines[1:] if line.strip()) if len(r) == len(header)]
    want = header if columns is None else [c for c in dict.fromkeys(list(columns) + list(required)) if c in header]
    out = {}
    for c in want:
        i = header.index(c)
        if c == "phase":
            out["running"] = np.array([r[i].strip() == "running" for r in rows], dtype=bool)
        else:
            out[c] = np.array([_number(r[i]) for r in rows])
    return out


def _number(text):
    try:
        return float(text)
    except ValueError:
        return float("nan")
