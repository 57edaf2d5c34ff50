#!/usr/bin/python3
"""Per-leg figures binned by the leg's CPG phase angle atan2(o2, o1) over a time window of a run.

  research/tune/cpg_bins.py RUN_DIR [--from 15] [--to 20] [--legs RF,RH] [--bins 12]

Per bin (in the CPG's direction of travel: the angle decreases): share of ticks in contact, mean GRF (N),
hip2 and knee commands (rad), knee angle, foot height (mm), knee reflex input, and the CPG's mean angular speed
(deg/tick; near 0 where a loaded oscillator stalls). Shows where in the cycle the stance, the stall, the
hip's sweep and the knee's lift fall (docs/tuning.md, "The loaded CPG stalls at the front of the stroke").
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "tools"))
from telemetry import read_telemetry  # noqa: E402  (tools/telemetry.py: the one telemetry reader)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run")
    ap.add_argument("--from", dest="t0", type=float, default=15)
    ap.add_argument("--to", dest="t1", type=float, default=20)
    ap.add_argument("--legs", default="RF,RH,LF,LH")
    ap.add_argument("--bins", type=int, default=12)
    a = ap.parse_args()
    d = read_telemetry(os.path.join(a.run, "telemetry.csv"))
    m = (d["t"] >= a.t0) & (d["t"] <= a.t1)
    edges = np.linspace(-np.pi, np.pi, a.bins + 1)
    for L in a.legs.split(","):
        th = np.arctan2(d[L + "_o2"], d[L + "_o1"])
        om = np.append(np.angle(np.exp(1j * (th[1:] - th[:-1]))), np.nan)
        idx = np.clip(np.digitize(th, edges) - 1, 0, a.bins - 1)
        print(L + ": angle(deg) contact grf q_cmd2 q_cmd3 q3 foot_height(mm) rfx_knee speed(deg/tick)")
        for b in range(a.bins - 1, -1, -1):
            s = m & (idx == b)
            if not s.any():
                continue
            print("  %+5.0f %4.2f %5.0f %+6.3f %6.3f %6.3f %6.1f %+6.3f %+6.1f" % (
                np.degrees((edges[b] + edges[b + 1]) / 2), d[L + "_contact"][s].mean(), d[L + "_grf"][s].mean(),
                d[L + "_q_cmd2"][s].mean(), d[L + "_q_cmd3"][s].mean(), d[L + "_q3"][s].mean(),
                1000 * d[L + "_foot_height"][s].mean(), d[L + "_rfx_knee"][s].mean(), np.degrees(np.nanmean(om[s]))))


if __name__ == "__main__":
    main()
