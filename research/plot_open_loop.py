#!/usr/bin/python3
"""Figures of one leg's circuit run open-loop (leg_open_loop's CSV): CPG, PCPG, motor neurons, set points,
and the feedback signals (real and expected GRF, learned gain)."""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"plot_open_loop: {path} has no rows")
    cols = {k: [] for k in rows[0] if k != "phase"}
    for r in rows:
        for k in cols:
            cols[k].append(float(r[k]))
    cols["held"] = [r["phase"] == "held" for r in rows]
    return cols


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("csv", help="open_loop.csv written by leg_open_loop")
    ap.add_argument("--out", help="PNG to write (default: figures/open_loop.png beside the CSV)")
    a = ap.parse_args()
    d = load(a.csv)
    out = a.out or os.path.join(os.path.dirname(os.path.abspath(a.csv)), "figures", "open_loop.png")
    os.makedirs(os.path.dirname(out), exist_ok=True)
    t = d["t"]
    drop = next((t[i] for i, h in enumerate(d["held"]) if not h), None)

    fig, ax = plt.subplots(5, 1, figsize=(10, 11), sharex=True)
    ax[0].plot(t, d["o1"], label="CPG o1")
    ax[0].plot(t, d["o2"], label="CPG o2")
    ax[0].set_ylabel("CPG (Eq. 1)")
    ax[1].plot(t, d["pcpg1"], label="PCPG of o1")
    ax[1].plot(t, d["pcpg2"], label="PCPG of o2")
    ax[1].set_ylabel("PCPG (Eq. 2)")
    for k, name in (("mn1", "hip1"), ("mn2", "hip2"), ("mn3", "knee")):
        ax[2].plot(t, d[k], label=name)
    ax[2].set_ylabel("motor neurons (Eq. 3)")
    for k, name in (("q_cmd1", "hip1"), ("q_cmd2", "hip2"), ("q_cmd3", "knee")):
        ax[3].plot(t, d[k], label=name)
    ax[3].set_ylabel("set point (rad)")
    ax[4].plot(t, d["F"], label="F (real, normalised)", lw=0.8)
    ax[4].plot(t, d["fe"], label="F_e (expected, Eq. 4)", lw=0.8)
    ax[4].plot(t, d["gamma1"], label="gamma1 (Eq. 5)", lw=2)
    ax[4].set_ylabel("feedback")
    ax[4].set_xlabel("time (s)")
    for x in ax:
        x.legend(loc="upper right", fontsize=8)
        x.grid(alpha=0.3)
        if drop is not None:
            x.axvline(drop, color="k", ls="--", lw=0.8)
    fig.suptitle("One leg's neural circuit, open loop: held until the dashed line, then loaded by a\n"
                 "synthetic periodic ground force (not physics: the CPG entrains to it)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"plot_open_loop: wrote {out}")


if __name__ == "__main__":
    main()
