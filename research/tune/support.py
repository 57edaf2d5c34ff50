#!/usr/bin/python3
"""Which feet carry the robot, and how its heading moves from stride to stride, over runs.

  research/tune/support.py RUN_DIR [RUN_DIR ...] [--from 10] [--window 10]

Per run, from --from seconds after the drop to the end (or to 1 s before a fall):
- the support pattern: the share of ticks on four feet, three, a diagonal pair (RF+LH or LF+RH), a lateral pair
  (RF+RH or LF+LH: the body's weight over one side's line, statically unstable), and anything else (one foot,
  none, or a fore or hind pair);
- the heading from stride to stride: the yaw change over each RF stride (from one RF touchdown to the next), its
  RMS and its lag-1 autocorrelation (near -1: the yaw alternates stride by stride, a period-2 gait; near 0: an
  irregular gait; near +1: a steady turn);
- the heading change over consecutive windows of --window seconds (summary.json's heading change is the last
  such window): their RMS and largest magnitude.
The last line pools the runs. docs/locomotion.md ("Why the walk falls and the trot turns") is measured with it.
"""
import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "tools"))
from telemetry import LEGS, read_telemetry  # noqa: E402  (tools/telemetry.py: the one telemetry reader)


def drop_time(run):
    """The time of the drop: the first tick whose phase is running."""
    return run["t"][np.argmax(run["running"])] if run["running"].any() else run["t"][0]


def analyse(run_dir, start, window):
    d = read_telemetry(os.path.join(run_dir, "telemetry.csv"), ["t", "phase", "yaw"] + [f"{l}_contact" for l in LEGS])
    with open(os.path.join(run_dir, "summary.json")) as f:
        fall = json.load(f).get("stability", {}).get("fall_time_s")
    t = d["t"]
    t0 = drop_time(d) + start
    t1 = t[-1] if fall is None else drop_time(d) + fall - 1.0
    w = (t >= t0) & (t <= t1)
    if w.sum() < 2:
        return None
    c = {l: d[f"{l}_contact"] > 0.5 for l in LEGS}
    n = sum(c[l].astype(int) for l in LEGS)
    diagonal = (n == 2) & ((c["RF"] & c["LH"]) | (c["LF"] & c["RH"]))
    lateral = (n == 2) & ((c["RF"] & c["RH"]) | (c["LF"] & c["LH"]))
    share = {"four": n == 4, "three": n == 3, "diagonal": diagonal, "lateral": lateral}
    share = {k: float(np.mean(v[w])) for k, v in share.items()}
    share["other"] = 1.0 - sum(share.values())
    yaw = np.unwrap(d["yaw"])
    rf = c["RF"]
    touch = np.where(rf[1:] & ~rf[:-1] & w[1:])[0] + 1
    per_stride = np.diff(yaw[touch])
    windows = []
    a = t0
    while a + window <= t1 + 1e-9:
        i, j = np.searchsorted(t, a), min(np.searchsorted(t, a + window), len(t) - 1)
        windows.append(yaw[j] - yaw[i])
        a += window
    return share, per_stride, np.array(windows), fall


def autocorrelation(x):
    if len(x) < 3 or np.std(x) == 0:
        return float("nan")
    x = x - np.mean(x)
    return float(np.sum(x[1:] * x[:-1]) / np.sum(x * x))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+", help="run directories")
    ap.add_argument("--from", dest="start", type=float, default=10.0, help="seconds after the drop (default 10)")
    ap.add_argument("--window", type=float, default=10.0, help="heading window, seconds (default 10)")
    a = ap.parse_args()
    keys = ["four", "three", "diagonal", "lateral", "other"]
    print("run | fell s | support: " + " ".join(keys) + " | per-stride yaw: rms mrad, lag-1 autocorrelation | "
          f"{a.window:g}-s heading: rms, max rad")
    pooled_share, pooled_stride, pooled_windows = [], [], []
    for r in a.runs:
        try:
            res = analyse(r, a.start, a.window)
        except (OSError, ValueError) as e:
            print(f"{r}: {e}", file=sys.stderr)
            continue
        if res is None:
            print(f"{os.path.basename(r.rstrip('/'))} | fell before the window")
            continue
        share, stride, windows, fall = res
        pooled_share.append([share[k] for k in keys])
        pooled_stride.extend(stride)
        pooled_windows.extend(windows)
        hw = f"{np.sqrt(np.mean(windows ** 2)):.3f}, {np.max(np.abs(windows)):.3f}" if len(windows) else "-"
        print(f"{os.path.basename(r.rstrip('/'))} | {'-' if fall is None else f'{fall:.1f}'} | "
              + " ".join(f"{share[k]:.2f}" for k in keys)
              + f" | {1000 * np.sqrt(np.mean(stride ** 2)):.0f}, {autocorrelation(stride):+.2f} | {hw}")
    if pooled_share:
        s = np.mean(pooled_share, axis=0)
        ps, pw = np.array(pooled_stride), np.array(pooled_windows)
        hw = f"{np.sqrt(np.mean(pw ** 2)):.3f}, {np.max(np.abs(pw)):.3f}" if len(pw) else "-"
        print(f"all {len(pooled_share)} | | " + " ".join(f"{x:.2f}" for x in s)
              + f" | {1000 * np.sqrt(np.mean(ps ** 2)):.0f}, {autocorrelation(ps):+.2f} | {hw}")


if __name__ == "__main__":
    main()
