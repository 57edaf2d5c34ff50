"""Whether runs wrote the same telemetry, value for value, but the loop_us column (the tick's wall time).

    python3 tests/docker/same_telemetry.py LABEL=RUN_DIR LABEL=RUN_DIR [LABEL=RUN_DIR]...

Compares the first run with each of the others; prints one line per comparison (line counts, the first line that
differs, each run's loop_us p50 where its summary.json has it) and exits 0 if every one is equal, 1 if not.
"""
import csv
import json
import os
import sys


def rows(d):
    if not os.path.exists(f"{d}/telemetry.csv"):
        return []
    r = list(csv.reader(open(f"{d}/telemetry.csv")))
    keep = [i for i, c in enumerate(r[0]) if c != "loop_us"]
    return [[row[i] for i in keep] for row in r]


def loop_p50(d):
    try:
        return f", loop_us p50 {json.load(open(f'{d}/summary.json'))['timing']['loop_us_p50']:.0f}"
    except (OSError, KeyError, TypeError, ValueError):
        return ""


def main(args):
    if len(args) < 2 or any("=" not in a for a in args):
        print(__doc__, file=sys.stderr)
        return 2
    runs = [a.split("=", 1) for a in args]
    (first, first_dir), others = runs[0], runs[1:]
    base = rows(first_dir)
    ok = len(base) > 1
    for label, d in others:
        other = rows(d)
        diff = next((i for i, (x, y) in enumerate(zip(base, other)) if x != y), None)
        print(f"    {first} {len(base)} lines{loop_p50(first_dir)}; {label} {len(other)} lines{loop_p50(d)}" +
              ("" if diff is None else f"; first difference at line {diff + 1}"))
        ok &= len(other) == len(base) and diff is None
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
