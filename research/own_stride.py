#!/usr/bin/python3
"""The paper's controller with the body's own stride: how its feedback couples the legs (docs/experiments.md).

Usage: /usr/bin/python3 research/own_stride.py OUT_DIR [--seeds 10] [--jobs 2] [--doc docs/experiments.md]

scenarios/flat.yaml (the paper's controller, feedback and learner on from the drop) with the CPG and VRN settings of
the imposed gaits (docs/locomotion.md), which give the body its full stride, in five arms: the trot's and the
walk's settings from the paper's start (in phase, the legs swinging while held); the same from standing (the stride
grown over 2 s after the drop, controller.start_ramp_steps 120, or over 5 s, 300); the trot's from standing with
seven times the load-cell noise; and the trot's from standing and random CPG phases. Each 24-s run (20 s after the drop) gives
whether and when it fell, and how, and the phase difference between the left and the right leg of the fore pair
and of the hind pair (each CPG's phase atan2(-o2, o1), in cycles) 0.5 s before the fall, or at the end.
Writes OUT_DIR/own_stride.md (with --doc, also between the markers of that file) and OUT_DIR/runs/ (a run made by
the same command and build is reused). About 20 s on two cores with 10 seeds.
"""
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(REPO, "tools"))
from locomotion import Runner, arguments, publish  # noqa: E402  (in-process runs in parallel, reused when done)
from telemetry import read_telemetry  # noqa: E402

BEGIN, END = "<!-- research/own_stride.py: begin -->", "<!-- research/own_stride.py: end -->"
TROT = ["controller.MI=0.1461", "controller.beta=0.747", "controller.v=0.1156"]  # scenarios/trot_imposed.yaml
WALK = ["controller.MI=0.168", "controller.beta=0.475", "controller.v=0.0938",  # scenarios/walk_imposed.yaml
        "joint_map.knee_gain=3.89", "joint_map.knee_floor=-0.0288", "joint_map.hind_knee_gain_delta=-0.4",
        "joint_map.hip1_offset=0.0792"]
RAMP = ["controller.start_ramp_steps=120"]
SLOW = ["controller.start_ramp_steps=300"]
ARMS = [("the trot's, the paper's start", TROT), ("the walk's, the paper's start", WALK),
        ("the walk's, from standing", WALK + RAMP), ("the trot's, from standing", TROT + RAMP),
        ("the walk's, from standing, the stride grown over 5 s", WALK + SLOW),
        ("the trot's, from standing, the stride grown over 5 s", TROT + SLOW),
        ("the trot's, from standing, load-cell noise 5 N (0.72 by default)", TROT + RAMP + ["plant.noise.grf=5"]),
        ("the trot's, from standing and random CPG phases", TROT + RAMP + ["cpg_start=random"])]


def left_right(run_dir, until):
    """The fore and the hind pair's left-right phase differences (cycles, 0-0.5) at the last tick before `until`."""
    cols = [f"{L}_{o}" for L in ("RF", "RH", "LF", "LH") for o in ("o1", "o2")]
    d = read_telemetry(os.path.join(run_dir, "telemetry.csv"), required=["t"] + cols)
    i = int(np.searchsorted(d["t"], until)) - 1
    ph = {L: math.atan2(-d[f"{L}_o2"][i], d[f"{L}_o1"][i]) for L in ("RF", "RH", "LF", "LH")}
    diff = lambda a, b: abs(((ph[a] - ph[b]) / (2 * math.pi) + 0.5) % 1 - 0.5)
    return diff("LF", "RF"), diff("LH", "RH")


def rng(xs, fmt="{:.2f}"):
    xs = [x for x in xs if x is not None]
    if not xs:
        return "-"
    lo, hi = fmt.format(min(xs)), fmt.format(max(xs))
    return lo if lo == hi else lo + "-" + hi


def main():
    a = arguments("own_stride", __doc__)
    seeds = list(range(1, a.seeds + 1))
    name_of = lambda k, s: f"arm{k}_s{s}"
    specs = [(name_of(k, s), "scenarios/flat.yaml", s, ["duration=24"] + sets)
             for k, (_, sets) in enumerate(ARMS) for s in seeds]
    res = Runner(a.out, a.orchestrator, a.jobs).run_all(specs)
    rows = ["| settings (the imposed gait's CPG and VRNs), start | falls, s after the drop | left-right phase "
            "difference 0.5 s before the fall: fore pair / hind pair, cycles | within 0.1 cycle: fore / hind | "
            "how it fell |", "|---|---|---|---|---|"]
    for k, (name, _) in enumerate(ARMS):
        falls, after, fore, hind, causes = 0, [], [], [], {}
        for s in seeds:
            run = name_of(k, s)
            summary = res[run]
            if summary is None:
                sys.exit(f"own_stride: run {run} failed (see {a.out}/runs)")
            st = summary["stability"]
            drop = summary["analysis"]["drop_s"]
            end = st["fall_time_s"] if st.get("fell") else summary["timing"]["simulated_s"]
            if st.get("fell"):
                falls += 1
                after.append(st["fall_time_s"] - drop)
                causes[st["fall_cause"]] = causes.get(st["fall_cause"], 0) + 1
            f, h = left_right(os.path.join(a.out, "runs", run), end - 0.5)
            fore.append(f)
            hind.append(h)
        n = len(seeds)
        rows.append(f"| {name} | {falls} of {n}, {rng(after, '{:.1f}')} | {rng(fore)} / {rng(hind)} | "
                    f"{sum(x <= 0.1 for x in fore)} / {sum(x <= 0.1 for x in hind)} of {n} | "
                    + ", ".join(f"{c} {causes[c]}" for c in sorted(causes)) + " |")
    text = "\n".join([f"Measured by `research/own_stride.py OUT --seeds {a.seeds}` (in-process runs of "
                      "`scenarios/flat.yaml`, 20 s after the drop; a seed sets `seed` and `plant.noise.seed`).", ""]
                     + rows)
    publish("own_stride", text, os.path.join(a.out, "own_stride.md"), a.doc, BEGIN, END)


if __name__ == "__main__":
    main()
