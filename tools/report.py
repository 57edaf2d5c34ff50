#!/usr/bin/python3
"""Figures and a one-page report of one or more run directories (docs/analysis.md).

For each RUN_DIR it draws, as PNG into RUN_DIR/figures/: the gait diagram (stance black, swing white, one row per
leg RF, RH, LF, LH, the drop marked), the feedback gains gamma per leg, the relative phases of RH, LF, LH to RF
over time (from stance onsets, one point per RF stride), roll and pitch, the forward displacement x, the foot paths
in each hip frame over the last 3 s of running (foot_path.png: forward kinematics of the measured joint angles, stance
red, swing blue, the commanded path grey dotted; link lengths from the scenario's robot URDF), and the heading (yaw
against time, and the trunk's path y against x; heading.png); and it writes RUN_DIR/report.md embedding them with
the figures of summary.json (with its locomotion section when there). The foot-path and heading figures need the
telemetry columns L_q1..3, L_q_cmd1..3 and y, yaw: without them (older runs) they are skipped with a note. Given
several runs it also draws the same quantities side by side (compare.png) and overlaid (compare_overlay.png), with
compare.md, into --out (default: the first run's directory).

Each run also gets RUN_DIR/replay.html, its 3-D replay (tools/replay.py, docs/replay.md), and several runs one
replay.html of them all in --out; a run without the page's data (an older telemetry, no robot in scenario.yaml)
gets its figures and a note instead. --video renders each page to an MP4 beside it (headless chromium, ffmpeg).

The gait figures come from the C++ analysis (analyze_run writes summary.json, stance.csv and gait_phases.csv);
when those are missing or older than telemetry.csv this script runs analyze_run first. Run it with Debian's
/usr/bin/python3 (matplotlib and numpy from Debian).
"""
import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.patches  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import replay  # noqa: E402  (tools/replay.py: the 3-D replay page)
import telemetry  # noqa: E402  (tools/telemetry.py: the one telemetry reader)
from robot import RobotError, read_robot, scenario_robot  # noqa: E402

LEGS = telemetry.LEGS
PHASE_LEGS = ["RH", "LF", "LH"]
LEG_COLOURS = {"RF": "tab:blue", "RH": "tab:orange", "LF": "tab:green", "LH": "tab:red"}
REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FIGURES = ["gait_diagram", "gamma", "relative_phase", "attitude", "displacement"]
JOINT_COLUMNS = [f"{leg}_{c}{j}" for leg in LEGS for c in ("q", "q_cmd") for j in (1, 2, 3)]
HEADING_COLUMNS = ["y", "yaw"]
OPTIONAL_COLUMNS = list(dict.fromkeys(HEADING_COLUMNS + JOINT_COLUMNS + replay.COLUMNS + replay.OPTIONAL))
DEFAULT_LINKS = (0.200, 0.275)  # thigh, calf (knee to foot-sphere centre), m: laikago_like.urdf


# ---------------------------------------------------------------- reading a run

def read_telemetry(path):
    """Columns needed for the figures, as numpy arrays (tools/telemetry.py); `phase` is True after the drop."""
    want = ["t", "phase", "x", "z", "roll", "pitch"] + [f"{leg}_{c}" for leg in LEGS for c in ("contact", "gamma1")]
    try:
        cols = telemetry.read_telemetry(path, required=want, columns=want + OPTIONAL_COLUMNS)
    except telemetry.TelemetryError as e:
        sys.exit(f"report: {e}")
    if not len(cols["t"]):
        sys.exit(f"report: {path} has no rows")
    cols["phase"] = cols.pop("running")
    return cols


def read_csv_rows(path):
    if not os.path.exists(path):
        return None
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(v):
    return float("nan") if v in (None, "") else float(v)


def find_analyzer(explicit):
    candidates = [explicit, os.environ.get("NEUROLOCO_ANALYZE_RUN"),
                  os.path.join(REPO, "build", "bin", "analyze_run"),
                  shutil.which("analyze_run")]
    for c in candidates:
        if c and os.path.isfile(c) and os.access(c, os.X_OK):
            return c
    return None


def ensure_analysis(run_dir, analyzer):
    """Runs analyze_run when its outputs are missing or older than the telemetry. Returns False if it could not."""
    tel = os.path.join(run_dir, "telemetry.csv")
    outs = [os.path.join(run_dir, n) for n in ("summary.json", "stance.csv", "gait_phases.csv")]
    fresh = all(os.path.exists(o) and os.path.getmtime(o) >= os.path.getmtime(tel) for o in outs)
    if fresh:
        with open(outs[0]) as f:
            fresh = "gait" in json.load(f)
    if fresh:
        return True
    exe = find_analyzer(analyzer)
    if not exe:
        print(f"report: {run_dir}: no analyze_run found (build it, or pass --analyzer); "
              "drawing from raw contacts without the summary", file=sys.stderr)
        return False
    subprocess.run([exe, run_dir, "--quiet"], check=True)
    return True


class Run:
    def __init__(self, run_dir, analyzer):
        self.dir = run_dir
        self.name = os.path.basename(os.path.normpath(run_dir))
        tel = os.path.join(run_dir, "telemetry.csv")
        if not os.path.exists(tel):
            sys.exit(f"report: {tel} does not exist")
        self.analysed = ensure_analysis(run_dir, analyzer)
        self.tel = read_telemetry(tel)
        self.summary = {}
        sp = os.path.join(run_dir, "summary.json")
        if os.path.exists(sp):
            with open(sp) as f:
                self.summary = json.load(f)
        self.stance = self._stance()
        self.phases = read_csv_rows(os.path.join(run_dir, "gait_phases.csv")) or []
        self.events = read_csv_rows(os.path.join(run_dir, "events.csv")) or []
        t, running = self.tel["t"], self.tel["phase"]
        self.drop = float(t[running][0]) if running.any() else None

    def _stance(self):
        """{leg: [(start, duration), ...]}: the analysis's debounced stance, or raw L_contact as a fallback."""
        rows = read_csv_rows(os.path.join(self.dir, "stance.csv")) if self.analysed else None
        out = {leg: [] for leg in LEGS}
        if rows is not None:
            for r in rows:
                s, e = float(r["start_s"]), float(r["end_s"])
                out[r["leg"]].append((s, e - s))
            self.stance_source = "debounced stance (analysis)"
            return out
        t = self.tel["t"]
        dt = float(np.median(np.diff(t))) if len(t) > 1 else 0.0
        for leg in LEGS:
            c = self.tel[f"{leg}_contact"] >= 0.5
            edges = np.flatnonzero(np.diff(np.concatenate([[0], c.astype(int), [0]])))
            for b, e in zip(edges[::2], edges[1::2]):
                out[leg].append((t[b], (t[e - 1] - t[b]) + dt))
        self.stance_source = "raw L_contact (no analysis)"
        return out

    def gait(self, key, default=None):
        return self.summary.get("gait", {}).get(key, default)

    def window(self):
        w = self.gait("convergence_window") or {}
        s, e = w.get("start_s"), w.get("end_s")
        return (s, e) if s is not None and e is not None else None


# ---------------------------------------------------------------- drawing

def mark_events(ax, run, label=True):
    if run.drop is not None:
        ax.axvline(run.drop, color="tab:purple", ls="--", lw=1.2, label="drop" if label else None)
    w = run.window()
    if w:
        ax.axvspan(w[0], w[1], color="tab:green", alpha=0.08, lw=0,
                   label="convergence window" if label else None)
    st = run.summary.get("stability", {})
    if st.get("fell") and st.get("fall_time_s") is not None:
        ax.axvline(st["fall_time_s"], color="k", ls=":", lw=1.5, label="fall" if label else None)


def draw_gait_diagram(ax, run, label=True):
    for row, leg in enumerate(LEGS):
        y = len(LEGS) - 1 - row
        ax.broken_barh(run.stance[leg], (y + 0.1, 0.8), facecolors="black", edgecolor="none")
    ax.set_yticks([i + 0.5 for i in range(len(LEGS))])
    ax.set_yticklabels(list(reversed(LEGS)))
    ax.set_ylim(0, len(LEGS))
    ax.set_facecolor("white")
    mark_events(ax, run, label)
    ax.set_xlim(run.tel["t"][0], run.tel["t"][-1])


def draw_gamma(ax, run, label=True):
    for leg in LEGS:
        ax.plot(run.tel["t"], run.tel[f"{leg}_gamma1"], lw=1, color=LEG_COLOURS[leg], label=leg if label else None)
    ax.set_ylabel("gamma1")
    mark_events(ax, run, False)


def phase_lines(t, p):
    """Breaks a phase trace where it wraps between 0 and 1, so that no line crosses the plot."""
    t, p = np.asarray(t, float), np.asarray(p, float)
    keep = ~np.isnan(p)
    t, p = t[keep], p[keep]
    if len(p) < 2:
        return t, p
    jumps = np.flatnonzero(np.abs(np.diff(p)) > 0.5) + 1
    return np.insert(t, jumps, np.nan), np.insert(p, jumps, np.nan)


def draw_relative_phase(ax, run, label=True):
    t = [num(r["t_rf_onset"]) for r in run.phases]
    for leg in PHASE_LEGS:
        p = [num(r[leg]) for r in run.phases]
        lt, lp = phase_lines(t, p)
        ax.plot(lt, lp, "-", lw=0.8, color=LEG_COLOURS[leg], alpha=0.6)
        ax.plot(t, p, "o", ms=3, color=LEG_COLOURS[leg], label=f"{leg} - RF" if label else None)
    for y in (0.25, 0.5, 0.75):
        ax.axhline(y, color="0.8", lw=0.6, zorder=0)
    ax.set_ylim(-0.02, 1.02)
    ax.set_yticks([0, 0.25, 0.5, 0.75, 1])
    ax.set_ylabel("phase to RF (cycle)")
    mark_events(ax, run, False)
    ax.set_xlim(run.tel["t"][0], run.tel["t"][-1])


def unwrapped(angle):
    """An attitude angle made continuous for display: a robot on its back reads roll +pi and -pi in turn (the same
    orientation); unwrapping draws it as one line near pi instead of a comb."""
    return np.unwrap(np.angle(np.exp(1j * np.asarray(angle, float))))


def draw_angle(ax, run, key, label=True):
    a = unwrapped(run.tel[key])
    ax.plot(run.tel["t"], a, lw=1, color="tab:blue" if key == "roll" else "tab:red", label=key if label else None)
    ax.axhline(0.5, color="0.6", ls=":", lw=0.8)
    ax.axhline(-0.5, color="0.6", ls=":", lw=0.8)
    ax.set_ylabel(f"{key} (rad)")
    mark_events(ax, run, False)


def draw_x(ax, run, label=True):
    ax.plot(run.tel["t"], run.tel["x"], lw=1.2, color="tab:blue", label="trunk x" if label else None)
    ax.set_ylabel("x (m)")
    mark_events(ax, run, False)


STAGE_COLOURS = {"approach": "tab:blue", "climb": "tab:orange", "cross": "tab:green"}


def mark_stages(ax, run, label=True):
    """Shades the obstacle stages (summary.json "obstacle"; obstacle_analysis.hpp) of a run that has a box."""
    ob = run.summary.get("obstacle") or {}
    for st in ob.get("stages", []):
        if st.get("start_s") is None or st.get("end_s") is None:
            continue
        name = st["name"] + ("" if st.get("reached") else " (unfinished)")
        ax.axvspan(st["start_s"], st["end_s"], color=STAGE_COLOURS.get(st["name"], "0.5"), alpha=0.10, lw=0,
                   label=name if label else None)


def obstacle_title(run):
    ob = run.summary.get("obstacle") or {}
    box = ob.get("box", {})
    head = f"{fmt(box.get('height_m', 0) * 1000, '{:.0f}')} mm box, x {fmt(box.get('near_x'), '{:.2f}')}-" \
           f"{fmt(box.get('far_x'), '{:.2f}')} m: "
    if ob.get("crossed"):
        return head + f"crossed {fmt(ob.get('cross_after_drop_s'), '{:.1f}')} s after the drop"
    return head + f"not crossed (furthest x {fmt(ob.get('x_max'), '{:.2f}')} m, target {fmt(ob.get('target_x'), '{:.2f}')} m)"


def draw_obstacle(run, path):
    """x with the box and the target, pitch and roll, the stages shaded: the paper's Fig. 6 quantities."""
    ob = run.summary["obstacle"]
    box = ob.get("box", {})
    fig, axs = plt.subplots(3, 1, figsize=(11, 6.5), sharex=True)
    draw_x(axs[0], run)
    axs[0].axhspan(box.get("near_x"), box.get("far_x"), color="0.5", alpha=0.2, lw=0, label="box (x extent)")
    axs[0].axhline(ob.get("target_x"), color="k", ls="--", lw=0.8, label="target: far face + margin")
    draw_angle(axs[1], run, "pitch")
    draw_angle(axs[2], run, "roll")
    for a in axs:
        mark_stages(a, run, a is axs[0])
        a.grid(alpha=0.3)
    axs[0].legend(loc="upper left", bbox_to_anchor=(1.005, 1.0), fontsize=7, frameon=False)
    axs[0].set_title(f"Obstacle: {obstacle_title(run)}", fontsize=9)
    axs[2].set_xlabel("time (s)")
    return finish(fig, path)


def obstacle_rows(run, with_name=False):
    ob = run.summary.get("obstacle") or {}
    rows = []
    for st in ob.get("stages", []):
        rows.append(("| " + run.name + " " if with_name else "") +
                    f"| {st['name']}{'' if st.get('reached') else ' (unfinished)'} | "
                    f"{fmt(st.get('start_s'), '{:.1f}')}-{fmt(st.get('end_s'), '{:.1f}')} | {fmt(st.get('dx_m'), '{:.2f}')} | "
                    f"{fmt(st.get('roll_mean'))} +- {fmt(st.get('roll_std'))} ({fmt(st.get('roll_max_abs'))}) | "
                    f"{fmt(st.get('pitch_mean'))} +- {fmt(st.get('pitch_std'))} ({fmt(st.get('pitch_max_abs'))}) | "
                    f"{fmt(st.get('yaw_max_abs'), '{:.2f}')} | {fmt(st.get('z_min'))}-{fmt(st.get('z_max'))} |")
    return rows


OBSTACLE_HEADER = ("| stage | t (s) | dx (m) | roll mean +- std (max abs) | pitch mean +- std (max abs) | max abs yaw "
                   "| trunk z (m) |", "|---|---|---|---|---|---|---|")


def link_lengths(run_dir):
    """(L1, L2, note) of the run's robot: L1 = |z| of joint RF_knee's origin; L2 = the |z| of the joint origins from the
    knee down to RF_foot, plus its sphere's own origin (0 in laikago_like). DEFAULT_LINKS when the URDF cannot be
    read."""
    urdf = scenario_robot(run_dir)
    try:
        leg = read_robot(urdf)["legs"]["RF"]
    except RobotError:
        return DEFAULT_LINKS + (f"(DEFAULTS: URDF not read, {urdf or 'no robot in scenario.yaml'})",)
    knee = next(k for k, j in enumerate(leg["chain"]) if j["q"] == 2)
    l2 = sum(abs(j["xyz"][2]) for j in leg["chain"][knee + 1:]) + abs(leg["foot"]["xyz"][2])
    return abs(leg["chain"][knee]["xyz"][2]), l2, f"from {os.path.basename(urdf)}"


def foot_xz(q1, q2, q3, l1, l2):
    """The foot in the hip frame (x forward, z up) from hip1, hip2 (+ forward) and knee (+ flexes): the chain in the
    leg's sagittal plane, that plane tilted by the abduction hip1."""
    x = l1 * np.sin(q2) + l2 * np.sin(q2 + q3)
    z = -(l1 * np.cos(q2) + l2 * np.cos(q2 + q3)) * np.cos(q1)
    return x, z


FOOT_GRID = [["LF", "RF"], ["LH", "RH"]]  # the robot seen from the side: fore legs on top


def draw_foot_path(run, path):
    """Per leg, the foot in its hip frame over the last 3 s of the running phase: measured (red stance, blue swing)
    and commanded (grey dotted), by forward kinematics of the joint angles."""
    tel = run.tel
    l1, l2, note = link_lengths(run.dir)
    t, keep = tel["t"], tel["phase"] if tel["phase"].any() else np.ones(len(tel["t"]), bool)
    keep = keep & (t >= t[keep][-1] - 3.0)
    loc = run.summary.get("locomotion") or {}
    fig, axs = plt.subplots(2, 2, figsize=(9, 7), sharex=True, sharey=True)
    for r, row in enumerate(FOOT_GRID):
        for c, leg in enumerate(row):
            ax = axs[r][c]
            x, z = foot_xz(*(tel[f"{leg}_q{j}"][keep] for j in (1, 2, 3)), l1, l2)
            cx, cz = foot_xz(*(tel[f"{leg}_q_cmd{j}"][keep] for j in (1, 2, 3)), l1, l2)
            stance = tel[f"{leg}_contact"][keep] >= 0.5
            ax.plot(cx, cz, ":", color="0.45", lw=1, label="commanded")
            ax.plot(x[stance], z[stance], ".", ms=4, color="tab:red", label="stance (measured)")
            ax.plot(x[~stance], z[~stance], ".", ms=4, color="tab:blue", label="swing (measured)")
            cl = (loc.get("swing_clearance_m") or {}).get(leg)
            ax.set_title(f"{leg}: swing clearance {fmt(cl * 1000 if cl is not None else None, '{:.1f}')} mm, "
                         f"duty factor {fmt((loc.get('duty_factor') or {}).get(leg), '{:.2f}')}", fontsize=9)
            ax.set_aspect("equal")
            ax.grid(alpha=0.3)
        axs[r][0].set_ylabel("z up (m)")
    for ax in axs[1]:
        ax.set_xlabel("x forward (m)")
    axs[0][1].legend(loc="upper right", fontsize=7, framealpha=0.9)
    (x0, x1), (z0, z1) = axs[0][0].get_xlim(), axs[0][0].get_ylim()
    fig.set_size_inches(9, min(10, max(4, 2 * 4 * (z1 - z0) / (x1 - x0) + 1.8)))  # equal aspect: fit the height
    fig.suptitle(f"Foot paths in the hip frame, {t[keep][0]:.1f}-{t[keep][-1]:.1f} s, by forward kinematics of the "
                 f"joint angles\nL1 {l1:.3f} m, L2 {l2:.3f} m {note}", fontsize=9)
    return finish(fig, path)


def draw_heading(run, path):
    """Yaw against time with the locomotion window shaded, and the trunk's path y against x."""
    tel, loc = run.tel, run.summary.get("locomotion") or {}
    w = loc.get("window") or {}
    fig, axs = plt.subplots(1, 2, figsize=(11, 3.8), gridspec_kw={"width_ratios": [3, 2]})
    axs[0].plot(tel["t"], unwrapped(tel["yaw"]), lw=1, color="tab:blue", label="yaw")
    mark_events(axs[0], run)
    axs[1].plot(tel["x"], tel["y"], lw=1, color="tab:blue", label="trunk path")
    if w.get("start_s") is not None and w.get("end_s") is not None:
        axs[0].axvspan(w["start_s"], w["end_s"], color="tab:orange", alpha=0.12, lw=0, label="locomotion window")
        inw = (tel["t"] >= w["start_s"]) & (tel["t"] <= w["end_s"])
        axs[1].plot(tel["x"][inw], tel["y"][inw], lw=4, color="tab:orange", alpha=0.4, label="locomotion window")
    if run.drop is not None:
        i = min(np.searchsorted(tel["t"], run.drop), len(tel["t"]) - 1)
        axs[1].plot(tel["x"][i], tel["y"][i], "v", color="tab:purple", label="drop")
    axs[0].set_xlabel("time (s)")
    axs[0].set_ylabel("yaw, unwrapped (rad)")
    axs[1].set_xlabel("x (m)")
    axs[1].set_ylabel("y (m)")
    axs[1].set_aspect("equal", adjustable="datalim")
    for a in axs:
        a.grid(alpha=0.3)
        a.legend(fontsize=7, framealpha=0.9)
    fig.suptitle(f"Heading change {fmt(loc.get('heading_change_rad'))} rad, lateral drift "
                 f"{fmt(loc.get('lateral_drift_m'))} m over the locomotion window {fmt(w.get('start_s'), '{:.1f}')}-"
                 f"{fmt(w.get('end_s'), '{:.1f}')} s" if loc else "Heading and path (no locomotion section in "
                 "summary.json)", fontsize=9)
    return finish(fig, path)


def lacking(run, cols, what):
    """The columns of cols the telemetry lacks, with a one-line note on stderr when there are any."""
    missing = [c for c in cols if c not in run.tel]
    if missing:
        print(f"report: {run.name}: telemetry lacks {', '.join(missing[:4])}{' ...' if len(missing) > 4 else ''}; "
              f"no {what} figure", file=sys.stderr)
    return missing


def finish(fig, path, layout=True):
    if layout:
        fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def fmt(v, f="{:.3f}"):
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else f.format(v)


def title(run):
    g = run.summary.get("gait", {})
    if not g:
        return run.name
    conv = (f"converged {fmt(g.get('convergence_time_s'), '{:.1f}')} s after the drop" if g.get("converged")
            else "not converged")
    return f"{run.name}: {g.get('name', '?')}, {conv}"


def draw_run(run):
    fig_dir = os.path.join(run.dir, "figures")
    os.makedirs(fig_dir, exist_ok=True)
    out = {}

    fig, ax = plt.subplots(figsize=(11, 2.8))
    draw_gait_diagram(ax, run)
    ax.set_xlabel("time (s)")
    ax.set_title(f"Gait diagram, {run.stance_source}: stance black, swing white. {title(run)}", fontsize=9)
    ax.legend(loc="upper left", bbox_to_anchor=(1.005, 1.0), fontsize=7, frameon=False)
    out["gait_diagram"] = finish(fig, os.path.join(fig_dir, "gait_diagram.png"))
    # A zoom on the last 5 s makes single steps readable in long runs.
    end = run.tel["t"][-1]
    fig, ax = plt.subplots(figsize=(11, 2.4))
    draw_gait_diagram(ax, run, label=False)
    ax.set_xlim(max(run.tel["t"][0], end - 5), end)
    ax.set_xlabel("time (s)")
    ax.set_title("Gait diagram, last 5 s", fontsize=9)
    out["gait_diagram_last5"] = finish(fig, os.path.join(fig_dir, "gait_diagram_last5.png"))

    fig, ax = plt.subplots(figsize=(11, 3))
    draw_gamma(ax, run)
    ax.set_xlabel("time (s)")
    ax.set_title("Feedback gain gamma1 per leg (dual-rate learner, Eq. 5)", fontsize=9)
    ax.legend(loc="lower right", fontsize=7, ncol=4)
    ax.grid(alpha=0.3)
    out["gamma"] = finish(fig, os.path.join(fig_dir, "gamma.png"))

    fig, ax = plt.subplots(figsize=(11, 3.2))
    draw_relative_phase(ax, run)
    ax.set_xlabel("time of the RF stance onset (s)")
    ax.set_title("Relative phases from stance onsets, one point per RF stride", fontsize=9)
    ax.legend(loc="upper right", fontsize=7, ncol=3, framealpha=0.9)
    out["relative_phase"] = finish(fig, os.path.join(fig_dir, "relative_phase.png"))

    fig, axs = plt.subplots(2, 1, figsize=(11, 4.2), sharex=True)
    draw_angle(axs[0], run, "roll")
    draw_angle(axs[1], run, "pitch")
    mark_events(axs[0], run, True)
    axs[0].legend(loc="upper left", bbox_to_anchor=(1.005, 1.0), fontsize=7, frameon=False)
    axs[0].set_title("Body attitude, unwrapped for display (grey dotted: the 0.5 rad fall limit)", fontsize=9)
    axs[1].set_xlabel("time (s)")
    for a in axs:
        a.grid(alpha=0.3)
    out["attitude"] = finish(fig, os.path.join(fig_dir, "attitude.png"))

    fig, ax = plt.subplots(figsize=(11, 3))
    draw_x(ax, run)
    m = run.summary.get("motion", {})
    ax.set_title(f"Forward displacement: {fmt(m.get('distance_m'))} m after the drop, "
                 f"{fmt(m.get('speed_last5_mps'))} m/s over the last {fmt(m.get('speed_window_s'), '{:.0f}')} s",
                 fontsize=9)
    ax.set_xlabel("time (s)")
    ax.grid(alpha=0.3)
    out["displacement"] = finish(fig, os.path.join(fig_dir, "displacement.png"))
    if not lacking(run, JOINT_COLUMNS, "foot-path"):
        out["foot_path"] = draw_foot_path(run, os.path.join(fig_dir, "foot_path.png"))
    if not lacking(run, HEADING_COLUMNS, "heading"):
        out["heading"] = draw_heading(run, os.path.join(fig_dir, "heading.png"))
    if run.summary.get("obstacle"):
        out["obstacle"] = draw_obstacle(run, os.path.join(fig_dir, "obstacle.png"))
    return out


def draw_compare(runs, out_dir):
    os.makedirs(out_dir, exist_ok=True)
    n = len(runs)
    rows = [("gait diagram", draw_gait_diagram), ("gamma1", draw_gamma), ("relative phase", draw_relative_phase),
            ("roll", lambda a, r, label: draw_angle(a, r, "roll", label)),
            ("pitch", lambda a, r, label: draw_angle(a, r, "pitch", label)), ("x", draw_x)]
    fig, axs = plt.subplots(len(rows), n, figsize=(5.2 * n, 2.0 * len(rows)), sharex="col", sharey="row",
                            squeeze=False)
    for c, run in enumerate(runs):
        for r, (_, draw) in enumerate(rows):
            draw(axs[r][c], run, label=False)
            axs[r][c].grid(alpha=0.25)
        axs[0][c].set_title(title(run), fontsize=8)
        axs[-1][c].set_xlabel("time (s)")
    for r, (name, _) in enumerate(rows):
        for c in range(1, n):
            axs[r][c].set_ylabel("")
        if name != "gait diagram":
            axs[r][0].set_ylabel(name)
    handles = [plt.Line2D([], [], color=LEG_COLOURS[leg], lw=2, label=leg) for leg in LEGS]
    handles += [plt.Line2D([], [], color="tab:purple", ls="--", label="drop"),
                plt.Line2D([], [], color="k", ls=":", label="fall"),
                matplotlib.patches.Patch(color="tab:green", alpha=0.15, label="convergence window")]
    fig.legend(handles=handles, loc="upper center", ncol=len(handles), fontsize=8, frameon=False,
               bbox_to_anchor=(0.5, 1.0))
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    paths = {"compare": finish(fig, os.path.join(out_dir, "compare.png"), layout=False)}

    fig, axs = plt.subplots(3, 1, figsize=(11, 7), sharex=True)
    for run in runs:
        line, = axs[0].plot(run.tel["t"], unwrapped(run.tel["roll"]), lw=1, label=run.name)
        axs[1].plot(run.tel["t"], unwrapped(run.tel["pitch"]), lw=1, color=line.get_color())
        axs[2].plot(run.tel["t"], run.tel["x"], lw=1.2, color=line.get_color())
        if run.drop is not None:
            for a in axs:
                a.axvline(run.drop, color=line.get_color(), ls="--", lw=0.8)
    for a, lab in zip(axs, ("roll (rad)", "pitch (rad)", "x (m)")):
        a.set_ylabel(lab)
        a.grid(alpha=0.3)
    axs[0].legend(fontsize=8)
    axs[0].set_title("Runs overlaid (dashed: drops)", fontsize=9)
    axs[2].set_xlabel("time (s)")
    paths["compare_overlay"] = finish(fig, os.path.join(out_dir, "compare_overlay.png"))
    return paths


# ---------------------------------------------------------------- the one-page report

def yes(b):
    return "yes" if b else "**no**"


def locomotion_rows(lo):
    """Rows of the main table from summary.json "locomotion" (none for runs analysed before it existed)."""
    if not lo:
        return []
    w = lo.get("window") or {}
    return [f"| locomotion window | {fmt(w.get('start_s'), '{:.2f}')}-{fmt(w.get('end_s'), '{:.2f}')} s |",
            f"| speed (window) | {fmt(lo.get('speed_mps'))} m/s |",
            f"| heading change (window) | {fmt(lo.get('heading_change_rad'))} rad |",
            f"| lateral drift (window) | {fmt(lo.get('lateral_drift_m'))} m |",
            f"| cost of transport (window) | {fmt(lo.get('cost_of_transport'), '{:.2f}')} |",
            f"| energy, mass (window) | {fmt(lo.get('energy_j'), '{:.1f}')} J, {fmt(lo.get('mass_kg'), '{:.1f}')} kg |"]


def locomotion_leg_rows(lo):
    if not lo:
        return []
    w = lo.get("window") or {}
    out = ["", f"Per leg over the locomotion window {fmt(w.get('start_s'), '{:.2f}')}-{fmt(w.get('end_s'), '{:.2f}')} "
           "s:", "", "| leg | strides | stride (s) | duty factor | swing clearance (mm) | stance pieces / stride | "
           "energy (J) |", "|---|---|---|---|---|---|---|"]
    for leg in LEGS:
        cl = (lo.get("swing_clearance_m") or {}).get(leg)
        out.append(f"| {leg} | {(lo.get('strides') or {}).get(leg)} | {fmt((lo.get('stride_s') or {}).get(leg))} | "
                   f"{fmt((lo.get('duty_factor') or {}).get(leg), '{:.2f}')} | "
                   f"{fmt(cl * 1000 if cl is not None else None, '{:.1f}')} | "
                   f"{fmt((lo.get('stance_pieces_per_stride') or {}).get(leg), '{:.2f}')} | "
                   f"{fmt((lo.get('energy_leg_j') or {}).get(leg), '{:.1f}')} |")
    return out


def summary_tables(run):
    s = run.summary
    g, m, st, ln = s.get("gait", {}), s.get("motion", {}), s.get("stability", {}), s.get("learning", {})
    out = []
    if not g:
        return ["No gait analysis (run analyze_run on this directory)."]
    rp = g.get("relative_phase", {})
    conv = (f"yes, {fmt(g.get('convergence_time_s'), '{:.2f}')} s after the drop (window "
            f"{fmt(g.get('convergence_window', {}).get('start_s'), '{:.2f}')}-"
            f"{fmt(g.get('convergence_window', {}).get('end_s'), '{:.2f}')} s)" if g.get("converged") else "**no**")
    near = g.get("nearest", {})
    out += ["| figure | value |", "|---|---|",
            f"| gait | {g.get('name')} (nearest pattern {near.get('name')}, {fmt(near.get('distance'))} cycle) |",
            f"| converged | {conv} |"]
    for leg in PHASE_LEGS:
        p = rp.get(leg, {})
        out.append(f"| phase {leg} - RF (final window) | {fmt(p.get('mean'))} +- {fmt(p.get('std'))} "
                   f"cycle (n {p.get('n')}) |")
    out += [f"| distance after the drop | {fmt(m.get('distance_m'))} m |",
            f"| speed, last {fmt(m.get('speed_window_s'), '{:.0f}')} s | {fmt(m.get('speed_last5_mps'))} m/s |"]
    out += locomotion_rows(s.get("locomotion"))
    out += [f"| max abs roll / pitch | {fmt(st.get('max_abs_roll'))} / {fmt(st.get('max_abs_pitch'))} rad |",
            f"| fell | {'**yes** at ' + fmt(st.get('fall_time_s'), '{:.2f}') + ' s (' + str(st.get('fall_cause')) + ')' if st.get('fell') else 'no'} |",
            ""]
    out += ["| leg | stride (s) | duty factor | swing clearance (mm) | stance pieces / stride | strides | "
            "flickers ignored | gamma mean [min, max], final window |", "|---|---|---|---|---|---|---|---|"]
    for leg in LEGS:
        cl = g.get("swing_clearance_m", {}).get(leg)
        out.append(
            f"| {leg} | {fmt(g.get('stride_s', {}).get(leg))} | {fmt(g.get('duty_factor', {}).get(leg), '{:.2f}')} | "
            f"{fmt(cl * 1000 if cl is not None else None, '{:.1f}')} | "
            f"{fmt(g.get('stance_pieces_per_stride', {}).get(leg), '{:.2f}')} | "
            f"{g.get('strides_in_window', {}).get(leg)} | {g.get('contact_flickers_ignored', {}).get(leg)} | "
            f"{fmt(ln.get('gamma_mean', {}).get(leg))} [{fmt(ln.get('gamma_min', {}).get(leg))}, "
            f"{fmt(ln.get('gamma_max', {}).get(leg))}] |")
    out += locomotion_leg_rows(s.get("locomotion"))
    if s.get("obstacle"):
        out += ["", f"Obstacle: {obstacle_title(run)}.", ""] + list(OBSTACLE_HEADER) + obstacle_rows(run)
    ck = g.get("checks", {})
    if ck:
        out += ["", "The paper's requirements (Experiment 1): " + ", ".join(f"{k} {yes(v)}" for k, v in ck.items()) + "."]
    timing = s.get("timing")
    if isinstance(timing, dict) and timing:
        out += ["", "Timing: " + ", ".join(f"{k} {v}" for k, v in timing.items()) + "."]
    opts = s.get("analysis", {}).get("options", {})
    if opts:
        out += ["", "Analysis options (docs/analysis.md): " + ", ".join(f"{k} = {v}" for k, v in opts.items()) + "."]
    return out


def replay_of(run):
    """The replay page's data of a run (tools/replay.py), or None with the reason (also on stderr)."""
    try:
        return replay.run_data(run), None
    except replay.ReplayError as e:
        print(f"report: {run.name}: no 3-D replay: {e}", file=sys.stderr)
        return None, str(e)


def write_replay(datas, path, title):
    """replay.html of the runs' data at path; (path, None), or (None, why not)."""
    try:
        return replay.write_page(path, datas, title), None
    except replay.ReplayError as e:
        print(f"report: no 3-D replay: {e}", file=sys.stderr)
        return None, str(e)


def replay_line(page, note, base):
    if page:
        return (f"3-D replay: [{os.path.relpath(page, base)}]({os.path.relpath(page, base)}) (open it in a browser; "
                "docs/replay.md).")
    return f"No 3-D replay page: {note}."


def write_report(run, figs, replay_note):
    lines = [f"# Run {run.name}", "",
             f"{title(run)}. Drop at {fmt(run.drop, '{:.2f}')} s; figures from `telemetry.csv`, gait figures from "
             f"`summary.json` (analyze_run; definitions in docs/analysis.md).", ""]
    lines += [replay_note, ""]
    lines += summary_tables(run)
    lines.append("")
    captions = {"gait_diagram": "Gait diagram (stance black)", "gait_diagram_last5": "Gait diagram, last 5 s",
                "gamma": "Feedback gains", "relative_phase": "Relative phases",
                "attitude": "Roll and pitch", "displacement": "Forward displacement",
                "foot_path": "Foot paths in the hip frame", "heading": "Heading and path",
                "obstacle": "Obstacle stages"}
    for key, path in figs.items():
        lines.append(f"![{captions.get(key, key)}]({os.path.relpath(path, run.dir)})")
        lines.append("")
    path = os.path.join(run.dir, "report.md")
    with open(path, "w") as f:
        f.write("\n".join(lines))
    return path


def write_compare_report(runs, paths, out_dir, replay_note):
    lines = ["# Runs side by side", "", replay_note, "",
             "| run | gait | converged after drop (s) | LF-RF | LH-RH | speed (m/s) | distance (m) | max roll | "
             "max pitch | fell |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in runs:
        g, m, st = r.summary.get("gait", {}), r.summary.get("motion", {}), r.summary.get("stability", {})
        d = g.get("phase_differences", {})
        lines.append(f"| {r.name} | {g.get('name')} | {fmt(g.get('convergence_time_s'), '{:.2f}')} | "
                     f"{fmt(d.get('LF_RF'))} | {fmt(d.get('LH_RH'))} | {fmt(m.get('speed_last5_mps'))} | "
                     f"{fmt(m.get('distance_m'))} | {fmt(st.get('max_abs_roll'))} | {fmt(st.get('max_abs_pitch'))} | "
                     f"{'yes' if st.get('fell') else 'no'} |")
    lines.append("")
    with_box = [r for r in runs if r.summary.get("obstacle")]
    if with_box:
        lines += ["Obstacle, stage by stage (approach: until the fore hips reach the box; climb: until the hind hips "
                  "pass its near face; cross: until the trunk is past the far face by the margin):", "",
                  "| run " + OBSTACLE_HEADER[0], "|---" + OBSTACLE_HEADER[1]]
        for r in with_box:
            lines += obstacle_rows(r, with_name=True)
        lines += [""] + [f"- {r.name}: {obstacle_title(r)}" for r in with_box] + [""]
    for key, p in paths.items():
        lines += [f"![{key}]({os.path.relpath(p, out_dir)})", ""]
    path = os.path.join(out_dir, "compare.md")
    with open(path, "w") as f:
        f.write("\n".join(lines))
    return path


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", metavar="RUN_DIR", help="run directories (each with telemetry.csv)")
    ap.add_argument("--out", help="directory for the side-by-side figures (default: the first run's directory)")
    ap.add_argument("--analyzer", help="path of analyze_run (default: the repo's build/bin, then PATH)")
    ap.add_argument("--check", action="store_true", help="fail unless every figure was written and is non-empty")
    ap.add_argument("--video", action="store_true",
                    help="also render each replay page to an MP4 beside it (headless chromium and ffmpeg)")
    a = ap.parse_args()

    runs = [Run(d, a.analyzer) for d in a.runs]
    written, datas, pages = [], [], []
    for run in runs:
        figs = draw_run(run)
        written += list(figs.values())
        data, note = replay_of(run)
        page = None
        if data:
            datas.append(data)
            page, note = write_replay([data], os.path.join(run.dir, "replay.html"), f"Replay of {run.name}")
        written += [p for p in (page, write_report(run, figs, replay_line(page, note, run.dir))) if p]
        print(f"{run.dir}: {title(run)}; wrote {os.path.join(run.dir, 'report.md')} and figures/")
        if page:
            pages.append(page)
            print(f"{run.dir}: 3-D replay {os.path.abspath(page)}")
    if len(runs) > 1:
        out_dir = a.out or runs[0].dir
        paths = draw_compare(runs, os.path.join(out_dir, "figures"))
        written += list(paths.values())
        page, note = (write_replay(datas, os.path.join(out_dir, "replay.html"), "Replay of " + ", ".join(
            d["name"] for d in datas)) if len(datas) > 1 else (None, "fewer than two of the runs have its data"))
        written.append(write_compare_report(runs, paths, out_dir, replay_line(page, note, out_dir)))
        written += [page] if page else []
        print(f"side by side: {os.path.join(out_dir, 'compare.md')}")
        if page:
            pages.append(page)
            print(f"side by side: 3-D replay {os.path.abspath(page)}")
    for page in pages if a.video else []:
        try:
            print(f"video: {replay.render_video(page, os.path.splitext(page)[0] + '.mp4')}")
        except replay.ReplayError as e:
            print(f"report: no video of {page}: {e}", file=sys.stderr)
    if a.check:
        bad = [p for p in written if not os.path.exists(p) or os.path.getsize(p) == 0]
        if bad:
            sys.exit("report: not written: " + ", ".join(bad))


if __name__ == "__main__":
    main()
