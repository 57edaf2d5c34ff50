#!/usr/bin/python3
"""The tables and figures of docs/experiments.md, from runs made here.

Usage (Debian's /usr/bin/python3; the build's orchestrator, analyze_run and tools/report.py):
  research/experiments.py OUT_DIR [--seeds 1-10] [--orchestrator build/bin/orchestrator] [--workers N]
                       [--only flat,attractor,obstacle,variants,tegotae,steps,split,contact]

Each part is a sweep file of sweeps/ run by `orchestrator sweep` (docs/sweeps.md) with the seeds asked for (a seed N
sets seed=N and plant.noise.seed=N), into OUT_DIR/<part>/ (the sweep file used: OUT_DIR/<part>.yaml); the tables are
made from its results.csv.
Experiment 1 (sweeps/experiments_flat.yaml, scenarios/flat.yaml), every run in-process lockstep (value for value the
DDS lockstep run: tested in tests/system):
  - the defaults from the in-phase start at the physics step as given and halved (plant.substeps 12 and 24);
  - the learner against a fixed gain (controller.learning=0, fixed_gamma 0.15), from in phase and from random
    CPG phases (cpg_start=random, 24 s: 20 s after the drop);
  - MI from 0.04 to 0.12 in steps of 0.02;
  - is the walk an attractor at all (--only attractor, sweeps/experiments_attractor.yaml): open loop (fixed gain 0)
    from patterned CPG starts, and the robot walked in the paper's walk (cpg_start=ds_walk, 4 s open loop after the
    drop, 26 s runs) before a fixed gain from 0 to 0.2, or the learner, comes on.
Experiment 2 (sweeps/experiments_obstacle.yaml, scenarios/obstacle.yaml): each seed with and without the reflexes
(reflex.enabled=false), and the figures of seed 1 side by side (tools/report.py).
The feedback variants (--only variants; sweeps/experiments_variants.yaml and experiments_variants_obstacle.yaml):
controller.feedback paper, lab_code, phase_reset and tegotae, each from the in-phase start and from random CPG
phases, and over the 92 mm box with the reflexes.
Owaki's rule (--only tegotae; sweeps/experiments_tegotae.yaml, experiments_tegotae_steady.yaml and
experiments_tegotae_obstacle.yaml, scenarios/flat_tegotae.yaml and flat_tegotae_steady.yaml): Experiment 1's arms
(both steps, a fixed sigma, random CPG phases, 40 s after the drop, MI 0.04-0.20) and the 92 mm box with and without
the reflexes, stage by stage; OUT_DIR/tegotae_window_std.png.
The physics step (--only steps; sweeps/experiments_steps.yaml and experiments_steps_imposed.yaml): Owaki's walk (the
first 6 seeds) and the imposed open-loop walk (the first 3) at 12, 24, 48 and 96 substeps; OUT_DIR/steps.png.
What sets the time to settle from in phase (--only split; sweeps/experiments_split.yaml): flat_tegotae_steady.yaml
with one change per case (reflex gains, the learner's slow rate, sensor noise, the moment of the drop), the analysis's
convergence and when the left and right CPGs part; OUT_DIR/split.png.
Which part of the plant depends on the step (--only contact; sweeps/experiments_contact.yaml): the imposed walk (the
first 4 seeds) at 12, 48 and 96 substeps with the servo damping integrated implicitly, the contact's normal damping,
its tangential damping or its friction changed: the breaks of each stance (at the touchdown, later).
Writes OUT_DIR/experiments.md (the tables) and the sweeps' folders (a second call reuses their completed runs, so it
only redraws). Takes a few minutes (a 20 s run takes about 1 s).
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(REPO, "tools"))
from telemetry import LEGS, read_telemetry  # noqa: E402  (the project's one leg order and telemetry reader)
PY = "/usr/bin/python3"


def parse_seeds(text):
    """1-10 or 1,3,5."""
    out = []
    for part in text.split(","):
        lo, _, hi = part.partition("-")
        out += list(range(int(lo), int(hi or lo) + 1))
    return out


def sweep(out, part, seeds, orch, workers):
    """sweeps/experiments_<part>.yaml with these seeds, run by `orchestrator sweep` into OUT/<part>; its rows
    (results.csv), each with the names the tables use (legacy)."""
    with open(os.path.join(REPO, "sweeps", f"experiments_{part}.yaml")) as fh:
        spec = yaml.safe_load(fh)
    spec["base"], spec["seeds"] = os.path.join(REPO, spec["base"]), seeds
    path = os.path.join(out, f"{part}.yaml")
    with open(path, "w") as fh:
        yaml.safe_dump(spec, fh, sort_keys=False)
    print(f"experiments: {part} ({path}, seeds {','.join(map(str, seeds))})", flush=True)
    cmd = [orch, "sweep", path, "--out", os.path.join(out, part)] + (["--workers", str(workers)] if workers else [])
    if subprocess.run(cmd, stdout=subprocess.DEVNULL).returncode not in (0, 1):  # 1: a run failed, still tabulated
        sys.exit(f"experiments: {' '.join(cmd)} failed")
    with open(os.path.join(out, part, "results.csv"), newline="") as fh:
        return [legacy(r) for r in csv.DictReader(fh)]


def legacy(r):
    """A results.csv row with the short names of the tables (those of research/tune/sweep.py's table.csv) added."""
    g = {"label": r.get("case", r["label"]), "name": r.get("gait.name", ""), "conv": r.get("gait.converged", ""),
         "t_conv": r.get("gait.convergence_time_s", ""), "stride_RF": r.get("gait.stride_s.RF", ""),
         "speed": r.get("motion.speed_last5_mps", ""), "fell": r.get("stability.fell", ""),
         "t_fall": r.get("stability.fall_time_s", "")}
    for L in ("RH", "LF", "LH"):
        g[f"ph_{L}"] = r.get(f"gait.relative_phase.{L}.mean", "")
        g[f"sd_{L}"] = r.get(f"gait.relative_phase.{L}.std", "")
    for L in LEGS:
        g[f"duty_{L}"] = r.get(f"gait.duty_factor.{L}", "")
        c = num(r.get(f"gait.swing_clearance_m.{L}"))
        g[f"clr_{L}"] = "" if c is None else repr(1000 * c)
        g[f"gam_{L}"] = r.get(f"learning.gamma_mean.{L}", "")
    return {**r, **g}


def num(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return None


def f(v, fmt="{:.2f}"):
    x = num(v)
    return "-" if x is None else fmt.format(x)


def yes(v):
    return str(v) == "True"


def mean(values):
    return sum(values) / len(values) if values else None


def worst_pieces(r):
    """The largest stance pieces per stride over the legs of a results.csv row."""
    return max(num(r.get(f"gait.stance_pieces_per_stride.{L}")) or 0 for L in LEGS)


def pyplot():
    """matplotlib's pyplot, drawing to files only."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def per_seed_table(rows, label_col=None):
    head = ["seed", "gait", "converged (s after drop)", "RH / LF / LH (cycle)", "phase std max", "duty RF/RH/LF/LH",
            "clearance mm", "stride s (RF)", "speed m/s", "gamma RF/RH/LF/LH", "fell"]
    if label_col:
        head.insert(0, label_col)
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        conv = f(r["t_conv"], "{:.1f}") if yes(r["conv"]) else "no"
        sd = max((num(r[k]) or 0) for k in ("sd_RH", "sd_LF", "sd_LH")) if r.get("sd_RH") else None
        cells = [r["seed"], r["name"] or "-", conv,
                 f"{f(r['ph_RH'])} / {f(r['ph_LF'])} / {f(r['ph_LH'])}", f(sd, "{:.3f}"),
                 "/".join(f(r[f"duty_{L}"]) for L in LEGS),
                 "/".join(f(r[f"clr_{L}"], "{:.0f}") for L in LEGS),
                 f(r["stride_RF"]), f(r["speed"], "{:.3f}"),
                 "/".join(f(r[f"gam_{L}"], "{:.3f}") for L in LEGS),
                 f"yes ({f(r['t_fall'], '{:.1f}')} s)" if yes(r["fell"]) else "no"]
        if label_col:
            cells.insert(0, r["label"])
        out.append("| " + " | ".join(cells) + " |")
    return out


def group_row(label, rows, within):
    n = len(rows)
    conv = [r for r in rows if yes(r["conv"])]
    t = sorted(num(r["t_conv"]) for r in conv if num(r["t_conv"]) is not None)
    in_time = [x for x in t if x <= within]
    fell = [r for r in rows if yes(r["fell"])]
    names = sorted({r["name"] for r in conv})
    ok = [r for r in rows if not yes(r["fell"])]
    def mean(k, rs):
        vals = [num(r[k]) for r in rs if num(r[k]) is not None]
        return sum(vals) / len(vals) if vals else None

    def cmean(k, rs):  # phases in cycles: a circular mean (0.98 and 0.02 average to 0, not 0.5)
        vals = [num(r[k]) for r in rs if num(r[k]) is not None]
        if not vals:
            return None
        c = sum(math.cos(2 * math.pi * v) for v in vals)
        s_ = sum(math.sin(2 * math.pi * v) for v in vals)
        return (math.atan2(s_, c) / (2 * math.pi)) % 1.0

    med = f(t[len(t) // 2], "{:.1f}") if t else "-"
    strides = [num(r["stride_RF"]) for r in ok if num(r["stride_RF"]) is not None]
    stride_range = f"{f(min(strides))}-{f(max(strides))}" if strides else "-"
    return (f"| {label} | {len(conv)}/{n} | {len(in_time)}/{n} | {len(fell)}/{n} | {med} | "
            f"{', '.join(names) or '-'} | "
            f"{f(cmean('ph_RH', conv))} / {f(cmean('ph_LF', conv))} / {f(cmean('ph_LH', conv))} | "
            f"{stride_range} | "
            f"{f(mean('speed', ok), '{:.3f}')} |")


GROUP_HEAD = ["| arm | converged | within {w} s | fell | median t_conv (s) | gait of the converged | RH / LF / LH "
              "(mean of the converged) | RF stride s (not fallen) | speed m/s (mean, not fallen) |",
              "|---|---|---|---|---|---|---|---|---|"]


def obstacle(out, part, seeds, orch, workers):
    """The box sweep `part` per seed, with and without the reflexes: (seed, "true"/"false", run folder,
    summary.json)."""
    rows = []
    for r in sweep(out, part, seeds, orch, workers):
        with open(os.path.join(r["run_dir"], "summary.json")) as fh:
            rows.append((int(r["seed"]), r["reflex.enabled"].lower(), r["run_dir"], json.load(fh)))
    return sorted(rows, key=lambda x: (x[0], x[1] != "true"))


def stage_table(rows):
    """The box runs stage by stage (approach, climb, cross), one row per (seed, reflexes, run folder, summary)."""
    md = ["| seed | reflexes | crossed (s after drop) | furthest x (m) | fell | stage reached | approach s | "
          "climb: max abs pitch | climb: pitch mean | climb: max abs yaw |",
          "|---|---|---|---|---|---|---|---|---|---|"]
    for s, reflex, _, sm in rows:
        ob = sm.get("obstacle") or {}
        st = {x["name"]: x for x in ob.get("stages", [])}
        last = ob.get("stages", [{}])[-1] if ob.get("stages") else {}
        ap_ = st.get("approach", {})
        cl = st.get("climb", {})
        fell = f"yes ({f(sm['stability'].get('fall_time_s'), '{:.1f}')} s)" if ob.get("fell") else "no"
        md.append(f"| {s} | {'on' if reflex == 'true' else 'off'} | "
                  f"{f(ob.get('cross_after_drop_s'), '{:.1f}') if ob.get('crossed') else 'no'} | "
                  f"{f(ob.get('x_max'))} | {fell} | "
                  f"{last.get('name', '-')}{'' if last.get('reached', True) else ' (unfinished)'} | "
                  f"{f((ap_.get('end_s') or 0) - (ap_.get('start_s') or 0), '{:.1f}') if ap_ else '-'} | "
                  f"{f(cl.get('pitch_max_abs'))} | {f(cl.get('pitch_mean'))} | {f(cl.get('yaw_max_abs'))} |")
    return md


def drop_time(run_dir):
    """The run's drop: its hold_until (the run's scenario.yaml)."""
    with open(os.path.join(run_dir, "scenario.yaml")) as fh:
        return float(yaml.safe_load(fh)["hold_until"])


def window_stds(run_dir, window=5.0, min_samples=3):
    """Per RF stride of gait_phases.csv after the drop + window: (time after the drop, the largest circular std of
    RH, LF and LH over the window ending there), as the analysis's stable window (docs/analysis.md); None where a
    leg has fewer than min_samples phases in it."""
    drop = drop_time(run_dir)
    with open(os.path.join(run_dir, "gait_phases.csv"), newline="") as fh:
        rows = [(float(r["t_rf_onset"]), {L: num(r[L]) for L in ("RH", "LF", "LH")}) for r in csv.DictReader(fh)]
    out = []
    for t, _ in rows:
        if t < drop + window:
            continue
        worst = 0.0
        for L in ("RH", "LF", "LH"):
            v = [p[L] for tt, p in rows if t - window <= tt <= t and p[L] is not None]
            if len(v) < min_samples:
                worst = None
                break
            c = sum(math.cos(2 * math.pi * x) for x in v) / len(v)
            s_ = sum(math.sin(2 * math.pi * x) for x in v) / len(v)
            R = min(1.0, math.hypot(c, s_))
            worst = max(worst, math.sqrt(-2 * math.log(R)) / (2 * math.pi) if R > 0 else 1.0)
        out.append((t - drop, worst))
    return out


def window_std_figure(groups, path):
    """One panel per group (label: rows with run_dir): each seed's window_stds against time, the 0.05 limit."""
    plt = pyplot()
    cols = min(2, len(groups))
    rows_n = (len(groups) + cols - 1) // cols
    fig, axes = plt.subplots(rows_n, cols, figsize=(6 * cols, 3.4 * rows_n), sharex=True, sharey=True, squeeze=False)
    for ax, (label, rows) in zip(axes.flat, groups.items()):
        for r in rows:
            pts = [(t, v) for t, v in window_stds(r["run_dir"]) if v is not None]
            if pts:
                ax.plot(*zip(*pts), lw=0.8, alpha=0.7)
        ax.axhline(0.05, color="k", ls="--", lw=1)
        ax.set_title(label)
        ax.set_ylim(0, 0.15)
    for ax in axes[-1]:
        ax.set_xlabel("s after the drop (end of the 5 s window)")
    for ax in axes[:, 0]:
        ax.set_ylabel("largest phase std (cycle)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


VARIANTS = ("paper", "lab_code", "phase_reset", "tegotae")


def variants(out, seeds, orch, workers):
    """The feedback variants' table: per variant and start, the arm's figures and the box crossed."""
    flat = sweep(out, "variants", seeds, orch, workers)
    box = {}
    for r in sweep(out, "variants_obstacle", seeds, orch, workers):
        box.setdefault(r["label"], []).append(yes(r.get("obstacle.crossed")))
    md = ["## Feedback variants", "",
          "| variant, start | converged | within 10 s (in phase) / 20 s (random) | fell | median t_conv (s) | "
          "gait of the converged | RH / LF / LH (mean of the converged) | RF stride s (not fallen) | "
          "speed m/s (mean, not fallen) | 92 mm box crossed (in phase, reflexes on) |",
          "|---|---|---|---|---|---|---|---|---|---|"]
    for v in VARIANTS:
        for start, within in (("in_phase", 10), ("random", 20)):
            rows = [r for r in flat if r["label"] == f"{v}/{start}"]
            crossed = box.get(v, [])
            cell = f"{sum(crossed)}/{len(crossed)}" if start == "in_phase" and crossed else ""
            md.append(group_row(f"{v}, {start.replace('_', ' ')}", rows, within) + f" {cell} |")
    return md + [""]


# Owaki's rule's arms (the cases of sweeps/experiments_tegotae*.yaml): table label, case, convergence limit (s).
TEGOTAE_ARMS = (("in phase, step 1.39 ms (substeps 12)", "substeps=12", 10),
                ("in phase, step halved (substeps 24)", "substeps=24", 10),
                ("fixed sigma 3.0, in phase", "fixed", 10),
                ("random CPG phases (20 s after the drop)", "random", 20),
                ("fixed sigma 3.0, random CPG phases", "fixed_random", 20),
                ("in phase, 40 s after the drop", "long", 10),
                ("in phase, 40 s after the drop, step halved", "long_substeps=24", 10))


def arm_rows(rows):
    """The group rows of every arm of TEGOTAE_ARMS that the sweep ran, then one per MI case, by MI."""
    labels = {r["label"] for r in rows}
    out = [group_row(title, [r for r in rows if r["label"] == case], within)
           for title, case, within in TEGOTAE_ARMS if case in labels]
    for case in sorted((c for c in labels if c.startswith("MI=")), key=lambda c: float(c[3:])):
        out.append(group_row(f"MI {case[3:]}", [r for r in rows if r["label"] == case], 10))
    return out


def tegotae(out, seeds, orch, workers):
    """Experiment 1's arms and Experiment 2 with Owaki's rule (scenarios/flat_tegotae.yaml)."""
    flat = sweep(out, "tegotae", seeds, orch, workers)
    box = obstacle(out, "tegotae_obstacle", seeds, orch, workers)
    pick = lambda rows, label: [r for r in rows if r["label"] == label]  # noqa: E731
    steady = sweep(out, "tegotae_steady", seeds, orch, workers)
    md = ["## Owaki's rule (scenarios/flat_tegotae.yaml)", "", GROUP_HEAD[0].format(w=10), GROUP_HEAD[1]]
    md += arm_rows(flat)
    md += ["", "### The steadier settings (scenarios/flat_tegotae_steady.yaml)", "", GROUP_HEAD[0].format(w=10),
           GROUP_HEAD[1]] + arm_rows(steady)
    md += ["", "#### Per seed: in phase, step 1.39 ms", ""] + per_seed_table(pick(steady, "substeps=12"))
    md += ["", "### Per seed: in phase, both steps", ""] + per_seed_table(
        [r for r in flat if r["label"].startswith("substeps=")], "step") + [""]
    md += ["### Per seed: random CPG phases", ""] + per_seed_table(pick(flat, "random")) + [""]
    long_runs = {"flat_tegotae, step 1.39 ms": pick(flat, "long"),
                 "flat_tegotae, step halved": pick(flat, "long_substeps=24"),
                 "flat_tegotae_steady, step 1.39 ms": pick(steady, "long"),
                 "flat_tegotae_steady, step halved": pick(steady, "long_substeps=24")}
    window_std_figure(long_runs, os.path.join(out, "tegotae_window_std.png"))
    md += ["### 40 s after the drop: each 5 s window's largest phase std", "",
           f"`{os.path.join(out, 'tegotae_window_std.png')}`: per seed, the largest circular std of RH, LF and LH "
           "over the 5 s window ending at each RF stride; a window is stable at or below 0.05.", ""]
    md += ["### The 92 mm box (scenarios/obstacle_tegotae.yaml), stage by stage", ""] + stage_table(box)
    return md + [""]


STEPS = ("12", "24", "48", "96")


def step_study(out, seeds, orch, workers):
    """The physics step's part: Owaki's walk and the imposed walk at 12-96 substeps (sweeps/experiments_steps*.yaml);
    a table and OUT/steps.png (the walk's window std and both walks' stance pieces against the step)."""
    walk = sweep(out, "steps", seeds, orch, workers)
    imposed = sweep(out, "steps_imposed", seeds[:3], orch, workers)
    md = ["## The physics step (sweeps/experiments_steps.yaml, experiments_steps_imposed.yaml)", "",
          "| substeps (step ms) | Owaki's walk: converged / fell | its 5 s windows' largest phase std, median "
          "(90th percentile), from 15 s after the drop | its stance pieces per stride (largest leg, mean) | "
          "imposed walk: stance pieces (largest leg, mean) | imposed walk: speed m/s |",
          "|---|---|---|---|---|---|"]
    figs = {"median": [], "p90": [], "pieces": [], "imposed": []}
    for n in STEPS:
        rows = [r for r in walk if r["label"] == f"substeps={n}"]
        up = [r for r in rows if not yes(r["fell"])]
        stds = sorted(v for r in up for t, v in window_stds(r["run_dir"]) if t > 15 and v is not None)
        med, p90 = (stds[len(stds) // 2], stds[int(0.9 * len(stds))]) if stds else (None, None)
        pc = [worst_pieces(r) for r in up]
        imp = [r for r in imposed if r["label"] == f"substeps={n}"]
        ipc = [worst_pieces(r) for r in imp]
        isp = [num(r["speed"]) for r in imp if num(r["speed"]) is not None]
        figs["median"].append(med)
        figs["p90"].append(p90)
        figs["pieces"].append(mean(pc))
        figs["imposed"].append(mean(ipc))
        md.append(f"| {n} ({1000 / 60 / int(n):.2f}) | {sum(yes(r['conv']) for r in rows)}/{len(rows)} / "
                  f"{len(rows) - len(up)}/{len(rows)} | {f(med, '{:.3f}')} ({f(p90, '{:.3f}')}) | "
                  f"{f(mean(pc))} | {f(mean(ipc))} | {f(mean(isp), '{:.3f}')} |")
    plt = pyplot()
    import matplotlib.ticker
    x = [1000 / 60 / int(n) for n in STEPS]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 3.6))
    a1.plot(x, figs["median"], "o-", label="median")
    a1.plot(x, figs["p90"], "s--", label="90th percentile")
    a1.axhline(0.05, color="k", ls=":", lw=1)
    a1.set_title("Owaki's walk: 5 s windows' largest phase std")
    a1.set_ylabel("cycle")
    a2.plot(x, figs["pieces"], "o-", label="Owaki's walk")
    a2.plot(x, figs["imposed"], "s--", label="imposed walk (open loop)")
    a2.axhline(1.0, color="k", ls=":", lw=1)
    a2.set_title("stance pieces per stride (largest leg)")
    for ax in (a1, a2):
        ax.set_xscale("log")
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_xticks(x)
        ax.set_xticklabels([f"{v:.2f}" for v in x])
        ax.set_xlabel("physics step (ms)")
        ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "steps.png"), dpi=110)
    plt.close(fig)
    return md + ["", f"`{os.path.join(out, 'steps.png')}`: the same against the step.", ""]


def telemetry_columns(run_dir, names):
    """These columns of the run's telemetry.csv (tools/telemetry.py's reader), and its drop time."""
    return read_telemetry(os.path.join(run_dir, "telemetry.csv"), required=names, columns=names), drop_time(run_dir)


def left_right_phases(run_dir):
    """Per tick after the drop: (seconds after it, LF's CPG phase less RF's, LH's less RH's), in cycles within
    [-0.5, 0.5), the phases atan2(o2, o1) from telemetry."""
    names = ["t"] + [f"{L}_{o}" for L in LEGS for o in ("o1", "o2")]
    c, drop = telemetry_columns(run_dir, names)
    out = []
    for i, t in enumerate(c["t"]):
        if t <= drop:
            continue
        rel = []
        for a, b in (("LF", "RF"), ("LH", "RH")):
            d = math.atan2(c[f"{a}_o2"][i], c[f"{a}_o1"][i]) - math.atan2(c[f"{b}_o2"][i], c[f"{b}_o1"][i])
            rel.append(math.atan2(math.sin(d), math.cos(d)) / (2 * math.pi))
        out.append((t - drop, *rel))
    return out


def left_right_split(phases, threshold=0.1):
    """Seconds after the drop at which a left CPG first parts from its right one by more than `threshold` cycle
    (left_right_phases), None if they never do."""
    return next((t for t, fore, hind in phases if max(abs(fore), abs(hind)) > threshold), None)


def split_figure(runs, path, until=12.0):
    """One panel per case (label: its runs' left_right_phases): each seed's |LF - RF| CPG phase (0 in phase, 0.5 in
    anti-phase) over the first `until` s after the drop."""
    plt = pyplot()
    fig, axes = plt.subplots(1, len(runs), figsize=(5.5 * len(runs), 3.4), sharey=True, squeeze=False)
    for ax, (label, seeds) in zip(axes[0], runs.items()):
        for phases in seeds:
            pts = [(t, abs(fore)) for t, fore, _ in phases if t <= until]
            ax.plot([p[0] for p in pts], [p[1] for p in pts], lw=0.7, alpha=0.8)
        ax.axhspan(0, 0.1, color="0.9", zorder=0)
        ax.set_title(label)
        ax.set_xlabel("s after the drop")
        ax.set_ylim(0, 0.5)
    axes[0][0].set_ylabel("|LF - RF| CPG phase (cycle)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def split_study(out, seeds, orch, workers):
    """What sets the time to settle from in phase (sweeps/experiments_split.yaml): per case, the analysis's
    convergence and the time the left and right CPGs part."""
    rows = sweep(out, "split", seeds, orch, workers)
    md = ["## The time to settle from in phase (sweeps/experiments_split.yaml, scenarios/flat_tegotae_steady.yaml)",
          "", "| change | settled | within 10 s | fell | median t_conv (s) | left and right part after (s): median "
          "(range) |", "|---|---|---|---|---|---|"]
    figure = {}
    for case in dict.fromkeys(r["label"] for r in rows):
        rs = [r for r in rows if r["label"] == case]
        t = sorted(num(r["t_conv"]) for r in rs if yes(r["conv"]) and num(r["t_conv"]) is not None)
        phases = [left_right_phases(r["run_dir"]) for r in rs]
        if case in ("as is", "pitch reflex 0"):
            figure[case] = phases
        split = sorted(x for x in (left_right_split(p) for p in phases) if x is not None)
        part = (f"{split[len(split) // 2]:.1f} ({split[0]:.1f}-{split[-1]:.1f})" if split else "-") + \
            (f", {len(rs) - len(split)} never" if len(split) < len(rs) else "")
        md.append(f"| {case} | {len(t)}/{len(rs)} | {sum(x <= 10 for x in t)}/{len(rs)} | "
                  f"{sum(yes(r['fell']) for r in rs)}/{len(rs)} | {f(t[len(t) // 2], '{:.1f}') if t else '-'} | "
                  f"{part} |")
    split_figure(figure, os.path.join(out, "split.png"))
    return md + ["", f"`{os.path.join(out, 'split.png')}`: |LF - RF| CPG phase after the drop (0 in phase, 0.5 in "
                 "anti-phase), as is and without the pitch reflex, each seed a line; the band is the 0.1 cycle of the "
                 "split.", ""]


def contact_breaks(run_dir, after=10.0, gap=0.12, early=0.1):
    """Each foot's stances from `after` s past the drop (telemetry L_contact; contact pieces closer than `gap` s are
    one stance) and their breaks: (stances, breaks within `early` s of the stance's first touch, later breaks)."""
    c, drop = telemetry_columns(run_dir, ["t"] + [f"{L}_contact" for L in LEGS])
    stances = touch = late = 0
    for L in LEGS:
        pieces, start = [], None  # (first, last) time of each contact piece
        for t, on in zip(c["t"], c[f"{L}_contact"]):
            if t < drop + after:
                continue
            if on > 0.5:
                start = t if start is None else start
                last = t
            elif start is not None:
                pieces.append((start, last))
                start = None
        begin = None
        for i, (a, b) in enumerate(pieces):
            begin = a if begin is None else begin
            if i + 1 < len(pieces) and pieces[i + 1][0] - b <= gap:
                if b - begin < early:
                    touch += 1
                else:
                    late += 1
                continue
            stances += 1
            begin = None
    return stances, touch, late


def contact_study(out, seeds, orch, workers):
    """The imposed walk at 12-96 substeps with one part of the contact or servo model changed
    (sweeps/experiments_contact.yaml): the breaks of its stances, its stance pieces, phase spread and speed."""
    rows = sweep(out, "contact", seeds, orch, workers)
    spread = lambda r: max(num(r[f"sd_{L}"]) or 0 for L in ("RH", "LF", "LH"))  # noqa: E731
    md = ["## The plant's step and the contact (sweeps/experiments_contact.yaml, scenarios/walk_imposed.yaml)", "",
          "| change | substeps | breaks per stance: at touchdown / later | stance pieces per stride (largest leg) | "
          "footfall phase std (largest) | speed m/s | RF stride s |", "|---|---|---|---|---|---|---|"]
    for case in dict.fromkeys(r["label"] for r in rows):
        change, _, n = case.rpartition(" / ")
        rs = [r for r in rows if r["label"] == case]
        b = [contact_breaks(r["run_dir"]) for r in rs]
        st = sum(x[0] for x in b) or 1
        md.append(f"| {change} | {n} | {sum(x[1] for x in b) / st:.3f} / {sum(x[2] for x in b) / st:.3f} | "
                  f"{f(mean([worst_pieces(r) for r in rs]))} | {f(mean([spread(r) for r in rs]), '{:.3f}')} | "
                  f"{f(mean([num(r['speed']) for r in rs if num(r['speed']) is not None]), '{:.3f}')} | "
                  f"{f(mean([num(r['stride_RF']) for r in rs if num(r['stride_RF']) is not None]), '{:.3f}')} |")
    return md + [""]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--seeds", default="1-10")
    ap.add_argument("--orchestrator", default=os.path.join(REPO, "build", "bin", "orchestrator"))
    ap.add_argument("--workers", type=int, help="local workers of each sweep (default: one per core)")
    ap.add_argument("--only", default="flat,attractor,obstacle,variants,tegotae,steps,split,contact")
    a = ap.parse_args()
    if not os.access(a.orchestrator, os.X_OK):
        sys.exit(f"experiments: no orchestrator at {a.orchestrator} (build first: bash scripts/build.sh)")
    os.makedirs(a.out, exist_ok=True)
    md = ["# Experiments (generated by research/experiments.py)", ""]
    only = set(a.only.split(","))
    seeds = parse_seeds(a.seeds)
    if "flat" in only:
        flat = sweep(a.out, "flat", seeds, a.orchestrator, a.workers)
        steps = [r for r in flat if r["label"].startswith("substeps=")]
        rnd = [r for r in flat if r["label"] == "random"]
        fixed = [r for r in flat if r["label"] == "fixed"]
        fixed_rnd = [r for r in flat if r["label"] == "fixed_random"]
        mi = [r for r in flat if r["label"].startswith("MI=")]
        s12 = [r for r in steps if r["label"] == "substeps=12"]
        s24 = [r for r in steps if r["label"] == "substeps=24"]
        md += ["## Experiment 1: arms", "", GROUP_HEAD[0].format(w=10), GROUP_HEAD[1],
               group_row("defaults, in phase, step 1.39 ms (substeps 12)", s12, 10),
               group_row("defaults, in phase, step halved (substeps 24)", s24, 10),
               group_row("fixed gamma 0.15, in phase", fixed, 10),
               group_row("defaults, random CPG phases (20 s after the drop)", rnd, 20),
               group_row("fixed gamma 0.15, random CPG phases", fixed_rnd, 20), ""]
        md += ["## MI", "", GROUP_HEAD[0].format(w=10), GROUP_HEAD[1]]
        for v in ("0.04", "0.06", "0.08", "0.10", "0.12"):
            md.append(group_row(f"MI {v}", [r for r in mi if r["label"] == f"MI={v}"], 10))
        md.append("")
        for title, rows, label in (("defaults, in phase, both steps", steps, "step"),
                                   ("defaults, random CPG phases", rnd, None),
                                   ("fixed gamma 0.15, in phase", fixed, None),
                                   ("MI sweep", mi, "MI")):
            md += [f"### Per seed: {title}", ""] + per_seed_table(rows, label) + [""]
    if "attractor" in only:
        attractor = sweep(a.out, "attractor", seeds, a.orchestrator, a.workers)
        open_loop = [r for r in attractor if r["label"].startswith("cpg_start=")]
        gains = ("0", "0.02", "0.05", "0.08", "0.12", "0.15", "0.2")
        fixed_in = [r for r in attractor if r["label"].startswith("fixed_gamma=")]
        learner_in = [r for r in attractor if r["label"] == "learner"]
        md += ["## Is the walk an attractor? (started in it)", "", GROUP_HEAD[0].format(w=10), GROUP_HEAD[1]]
        for start in ("in_phase", "trot", "pace", "ds_walk"):
            md.append(group_row(f"open loop (gain 0), start {start}",
                                [r for r in open_loop if r["label"] == f"cpg_start={start}"], 10))
        for g in gains:
            md.append(group_row(f"walked in the walk, then fixed gain {g}",
                                [r for r in fixed_in if r["label"] == f"fixed_gamma={g}"], 10))
        md += [group_row("walked in the walk, then the learner", learner_in, 10), ""]
    if "obstacle" in only:
        rows = obstacle(a.out, "obstacle", seeds, a.orchestrator, a.workers)
        md += ["## Experiment 2: obstacle", ""] + stage_table(rows)
        pair = [d for s, r, d, _ in rows if s == seeds[0]]
        subprocess.run([PY, os.path.join(REPO, "tools", "report.py"), *pair, "--out", os.path.join(a.out, "obstacle")],
                       check=True, stdout=subprocess.DEVNULL)
        md += ["", f"Seed {seeds[0]} side by side: `{os.path.join(a.out, 'obstacle', 'compare.md')}`.", ""]
    if "variants" in only:
        md += variants(a.out, seeds, a.orchestrator, a.workers)
    if "tegotae" in only:
        md += tegotae(a.out, seeds, a.orchestrator, a.workers)
    if "steps" in only:
        md += step_study(a.out, seeds[:6], a.orchestrator, a.workers)
    if "split" in only:
        md += split_study(a.out, seeds, a.orchestrator, a.workers)
    if "contact" in only:
        md += contact_study(a.out, seeds[:4], a.orchestrator, a.workers)
    path = os.path.join(a.out, "experiments.md")
    with open(path, "w") as fh:
        fh.write("\n".join(md) + "\n")
    print(f"experiments: wrote {path}")


if __name__ == "__main__":
    main()
