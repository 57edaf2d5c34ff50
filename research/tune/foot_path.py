#!/usr/bin/python3
"""Foot path relative to the hip over one CPG cycle in the held phase (legs in the air), from a run's telemetry.

  research/tune/foot_path.py RUN_DIR [--leg RF] [--from 2.0] [--to 4.0] [--src cmd|q]

Planar forward kinematics in the leg's sagittal plane (thigh 0.200 m, calf 0.275 m; hip2 + swings the leg
forward, knee + flexes, q = 0 straight down): x forward of the hip, z below it (positive down, so the
leg length is z). Prints per tick: t, hip2, knee, foot x, foot z, dx/dt (negative = foot moving back, as in
stance), and a summary: the share of the cycle the foot is within 10 mm of its lowest point ('low'), and
what the hip is doing while the foot is lifted.
"""
import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "tools"))
from telemetry import read_telemetry  # noqa: E402  (tools/telemetry.py: the one telemetry reader)

L1, L2 = 0.200, 0.275


def fk(h, k):
    x = L1 * math.sin(h) + L2 * math.sin(h + k)
    z = L1 * math.cos(h) + L2 * math.cos(h + k)
    return x, z


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run")
    ap.add_argument("--leg", default="RF")
    ap.add_argument("--from", dest="t0", type=float, default=2.0)
    ap.add_argument("--to", dest="t1", type=float, default=4.0)
    ap.add_argument("--src", default="q_cmd", choices=["q_cmd", "q"])
    ap.add_argument("--quiet", action="store_true")
    a = ap.parse_args()
    d = read_telemetry(os.path.join(a.run, "telemetry.csv"))
    t = d["t"]
    m = (t >= a.t0) & (t <= a.t1)
    h = d["%s_%s2" % (a.leg, a.src)][m]
    k = d["%s_%s3" % (a.leg, a.src)][m]
    tt = t[m]
    xs, zs = zip(*[fk(hh, kk) for hh, kk in zip(h, k)])
    xs, zs = np.array(xs), np.array(zs)
    dx = np.gradient(xs, tt)
    zmax = zs.max()
    low = zs > zmax - 0.010
    if not a.quiet:
        print("     t   hip2   knee  foot_x  foot_z   dx/dt  low")
        for i in range(len(tt)):
            print("%6.3f %+6.3f %+6.3f %+7.3f %7.3f %+7.3f %s" % (tt[i], h[i], k[i], xs[i], zs[i], dx[i], "*" if low[i] else ""))
    print("leg length range %.3f-%.3f m (lift %.0f mm); foot x range %+.3f..%+.3f m" %
          (zs.min(), zmax, 1000 * (zmax - zs.min()), xs.min(), xs.max()))
    print("share of time within 10 mm of lowest: %.2f; foot moving back while low: %.2f of the low time" %
          (low.mean(), (dx[low] < 0).mean() if low.any() else float("nan")))
    lifted = ~low
    if lifted.any():
        print("while lifted (>10 mm): foot moving forward %.2f of the time; mean dx/dt %+.3f m/s; while low: mean dx/dt %+.3f m/s" %
              ((dx[lifted] > 0).mean(), dx[lifted].mean(), dx[low].mean()))


if __name__ == "__main__":
    main()
