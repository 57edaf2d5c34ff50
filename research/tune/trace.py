#!/usr/bin/python3
"""Print a compact per-tick trace of a run's telemetry.csv between two times.

  research/tune/trace.py RUN_DIR [--from T0] [--to T1] [--every N] [--legs RF,RH] [--cols grf,cmd2,cmd3,rfx3,gamma]

Body columns: t, z, x, pitch, roll; per leg the chosen columns (telemetry names without the leg prefix).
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
    ap.add_argument("--from", dest="t0", type=float, default=0)
    ap.add_argument("--to", dest="t1", type=float, default=1e9)
    ap.add_argument("--every", type=int, default=1)
    ap.add_argument("--legs", default="RF,RH,LF,LH")
    ap.add_argument("--cols", default="grf,foot_height,q_cmd2,q_cmd3,rfx_knee,gamma1")
    a = ap.parse_args()
    d = read_telemetry(os.path.join(a.run, "telemetry.csv"))
    t = d["t"]
    idx = np.where((t >= a.t0) & (t <= a.t1))[0][:: a.every]
    legs = a.legs.split(",")
    cols = a.cols.split(",")
    hdr = "%6s %6s %6s %6s %6s |" % ("t", "z", "x", "pitch", "roll")
    for L in legs:
        hdr += " " + L + ":" + "/".join(cols) + " |"
    print(hdr)
    for i in idx:
        s = "%6.3f %6.3f %6.3f %+6.3f %+6.3f |" % (t[i], d["z"][i], d["x"][i], d["pitch"][i], d["roll"][i])
        for L in legs:
            vals = []
            for c in cols:
                v = d[L + "_" + c][i]
                if c == "grf":
                    vals.append("%4.0f" % v)
                elif c == "foot_height":
                    vals.append("%4.0f" % (1000 * v))
                else:
                    vals.append("%+.2f" % v)
            s += " " + " ".join(vals) + " |"
        print(s)


if __name__ == "__main__":
    main()
