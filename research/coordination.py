#!/usr/bin/python3
"""Coordination under delay and loss: the flat experiment in realtime mode with the links between
the legs and the simulator impaired (scenario key `impair`, the impaired UDPv4 transport), one run per cell of
a delay x loss grid. Each run's summary.json gives whether a stable gait emerged, when, which, the speed and
whether the robot fell; the table goes to OUT/coordination.csv and OUT/coordination.md, the heat map to
OUT/coordination.png.

Usage (Debian's /usr/bin/python3 with matplotlib):
  research/coordination.py OUT [--delays 0,2,5,10,20,50] [--losses 0,1,5,10] [--set K=V]... [--orchestrator PATH]
                           [--workers 1]

The grid is a sweep file, OUT/coordination.yaml (one case per cell, d<delay>_l<loss>: its `impair`; the default
grid's is sweeps/coordination.yaml), run by `orchestrator sweep` (docs/sweeps.md) into OUT (the runs in OUT/runs/,
its table OUT/results.csv); the tables are made from that table. Runs are one at a time (realtime runs must own the
machine's time; --workers to change it); a completed cell is reused (delete its folder to run it again). It takes
about (duration + 3 s) per cell. For more seeds, run the grid once per seed (`--seed N --set seed=N --set
plant.noise.seed=N`, its own OUT), then
  research/coordination.py OUT --combine A/coordination.csv,B/coordination.csv,...
writes OUT/coordination_seeds.md and OUT/coordination_seeds.png: per cell, how many seeds reached a stable gait,
how many fell, and the median time.
"""
import argparse
import csv
import math
import os
import subprocess
import sys

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
COLUMNS = {"stable": "gait.converged", "convergence_s": "gait.convergence_time_s", "gait": "gait.name",
           "nearest": "gait.nearest.name", "RH": "gait.relative_phase.RH.mean", "LF": "gait.relative_phase.LF.mean",
           "LH": "gait.relative_phase.LH.mean", "speed_mps": "motion.speed_last5_mps", "fell": "stability.fell",
           "late_commands": "timing.late_commands", "overruns": "timing.overruns", "loop_us_p50": "timing.loop_us_p50"}


def sweep_file(delays, losses, sets, seed):
    """The grid as a sweep file (text): one case per cell, its impairment (none for 0 ms and 0 %)."""
    cases = {}
    for loss in losses:
        for delay in delays:
            spec = f"delay_ms={delay:g},loss={loss / 100:g},seed={seed}"
            cases[f"d{delay:g}_l{loss:g}"] = {"impair": "" if delay == 0 and loss == 0 else spec}
    fixed = {"timing": "realtime"}
    fixed.update(kv.split("=", 1) for kv in sets)
    spec = {"base": "scenarios/flat.yaml", "mode": "dds", "set": fixed, "cases": cases}
    return ("# The coordination grid of docs/coordination.md, as research/coordination.py writes it (its default grid:\n"
            "# sweeps/coordination.yaml). One case per cell of delay (ms) x loss (%).\n" +
            yaml.safe_dump(spec, sort_keys=False, width=120))


def value(text):
    """A results.csv cell as the JSON value it was."""
    if text == "":
        return None
    if text in ("True", "False"):
        return text == "True"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def cell_row(delay, loss, r):
    """One cell of the tables from its results.csv row."""
    if r["status"] != "ok":
        print(f"  delay {delay} ms, loss {loss} %: the run failed: {r['log']}", file=sys.stderr)
        return {"delay_ms": delay, "loss_pct": loss, "completed": False}
    return {"delay_ms": delay, "loss_pct": loss, "completed": True, **{k: value(r[c]) for k, c in COLUMNS.items()}}


def fmt(v, f="{:.2f}"):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "-"
    return f.format(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else str(v)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--delays", default="0,2,5,10,20,50")
    ap.add_argument("--losses", default="0,1,5,10")
    ap.add_argument("--set", action="append", default=[], dest="sets")
    ap.add_argument("--seed", type=int, default=1, help="seed of the impairment schedule")
    ap.add_argument("--orchestrator", default=os.path.join(ROOT, "build", "bin", "orchestrator"))
    ap.add_argument("--workers", type=int, default=1, help="runs at a time (realtime runs must own the machine)")
    ap.add_argument("--combine", help="comma-separated coordination.csv files of one grid run with several seeds")
    a = ap.parse_args()
    if a.combine:
        return combine(a.combine.split(","), a.out)
    delays = [float(x) for x in a.delays.split(",")]
    losses = [float(x) for x in a.losses.split(",")]
    os.makedirs(a.out, exist_ok=True)
    path = os.path.join(a.out, "coordination.yaml")
    with open(path, "w") as f:
        f.write(sweep_file(delays, losses, a.sets, a.seed))
    cmd = [a.orchestrator, "sweep", path, "--out", a.out, "--workers", str(a.workers)]
    if subprocess.run(cmd, stdout=subprocess.DEVNULL).returncode not in (0, 1):  # 1: a run failed, still tabulated
        sys.exit(f"coordination: {' '.join(cmd)} failed")
    with open(os.path.join(a.out, "results.csv"), newline="") as f:
        by_case = {r["case"]: r for r in csv.DictReader(f)}
    rows = [cell_row(delay, loss, by_case[f"d{delay:g}_l{loss:g}"]) for loss in losses for delay in delays]
    keys = ["delay_ms", "loss_pct", "completed", "stable", "convergence_s", "gait", "nearest", "RH", "LF", "LH",
            "speed_mps", "fell", "late_commands", "overruns", "loop_us_p50"]
    with open(os.path.join(a.out, "coordination.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k) for k in keys})
    with open(os.path.join(a.out, "coordination.md"), "w") as f:
        f.write("| delay (ms) | loss (%) | stable | after drop (s) | gait (nearest) | RH / LF / LH | speed (m/s) "
                "| fell | late commands |\n|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            if not r["completed"]:
                f.write(f"| {fmt(r['delay_ms'], '{:g}')} | {fmt(r['loss_pct'], '{:g}')} | run failed |||||||\n")
                continue
            f.write(f"| {r['delay_ms']:g} | {r['loss_pct']:g} | {'yes' if r['stable'] else 'no'} | "
                    f"{fmt(r['convergence_s'], '{:.1f}')} | {r['gait']} ({r['nearest']}) | "
                    f"{fmt(r['RH'])} / {fmt(r['LF'])} / {fmt(r['LH'])} | {fmt(r['speed_mps'], '{:.3f}')} | "
                    f"{'yes' if r['fell'] else 'no'} | {r['late_commands']} |\n")
    draw(rows, delays, losses, os.path.join(a.out, "coordination.png"))
    print(open(os.path.join(a.out, "coordination.md")).read())


def heat_map(values, labels, delays, losses, title, colour_label, path, **imshow):
    """A loss x delay grid of `values` (rows: losses, columns: delays) with a text label in every cell."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(1.4 * len(delays) + 2, 1.1 * len(losses) + 1.5))
    im = ax.imshow(values, aspect="auto", **imshow)
    for i in range(len(losses)):
        for j in range(len(delays)):
            ax.text(j, i, labels[i][j], ha="center", va="center", fontsize=7, color="black",
                    bbox=dict(boxstyle="round", facecolor="white", alpha=0.7, linewidth=0))
    ax.set_xticks(range(len(delays)), [f"{d:g}" for d in delays])
    ax.set_yticks(range(len(losses)), [f"{l:g}" for l in losses])
    ax.set_xlabel("one-way delay, legs <-> simulator (ms)")
    ax.set_ylabel("datagram loss (%)")
    ax.set_title(title)
    fig.colorbar(im, ax=ax, label=colour_label)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def draw(rows, delays, losses, path):
    import numpy as np
    conv = np.full((len(losses), len(delays)), np.nan)
    label = [["" for _ in delays] for _ in losses]
    for r in rows:
        i, j = losses.index(r["loss_pct"]), delays.index(r["delay_ms"])
        if not r["completed"]:
            label[i][j] = "failed"
            continue
        c = r["convergence_s"]
        conv[i, j] = c if (r["stable"] and c is not None) else np.nan
        label[i][j] = ("FELL\n" if r["fell"] else "") + (f"{r['gait']}\n{c:.1f} s" if r["stable"] and c is not None
                                                          else "no stable\ngait")
    heat_map(conv, label, delays, losses, "Time to a stable gait after the drop (s), realtime 60 Hz; blank: none",
             "s after the drop", path, cmap="viridis_r")


def combine(paths, out):
    """Per cell over the seeds' grids: stable count, fell count, median convergence time, gaits."""
    import statistics
    cells = {}
    for p in paths:
        with open(p) as f:
            for r in csv.DictReader(f):
                key = (float(r["delay_ms"]), float(r["loss_pct"]))
                cells.setdefault(key, []).append(r)
    n = len(paths)
    delays = sorted({d for d, _ in cells})
    losses = sorted({l for _, l in cells})
    os.makedirs(out, exist_ok=True)
    lines = [f"| delay (ms) | loss (%) | stable (of {n}) | fell (of {n}) | median after drop (s) | gaits of the stable "
             "| speed m/s (mean, not fallen) |", "|---|---|---|---|---|---|---|"]
    grid_stable = [[0] * len(delays) for _ in losses]
    grid_label = [[""] * len(delays) for _ in losses]
    for (d, l), rs in sorted(cells.items(), key=lambda kv: (kv[0][1], kv[0][0])):
        stable = [r for r in rs if r["stable"] == "True"]
        fell = [r for r in rs if r["fell"] == "True"]
        t = [float(r["convergence_s"]) for r in stable if r["convergence_s"]]
        sp = [float(r["speed_mps"]) for r in rs if r["fell"] != "True" and r["speed_mps"]]
        gaits = sorted({r["gait"] for r in stable})
        median = f"{statistics.median(t):.1f}" if t else "-"
        speed = fmt(sum(sp) / len(sp), "{:.3f}") if sp else "-"
        lines.append(f"| {d:g} | {l:g} | {len(stable)} | {len(fell)} | {median} | {', '.join(gaits) or '-'} | {speed} |")
        i, j = losses.index(l), delays.index(d)
        grid_stable[i][j] = len(stable)
        grid_label[i][j] = f"{len(stable)}/{len(rs)} stable" + (f"\n{len(fell)} fell" if fell else "")
    with open(os.path.join(out, "coordination_seeds.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    heat_map(grid_stable, grid_label, delays, losses, f"Seeds (of {n}) reaching a stable gait, realtime 60 Hz",
             "stable seeds", os.path.join(out, "coordination_seeds.png"), cmap="Greens", vmin=0, vmax=n)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
