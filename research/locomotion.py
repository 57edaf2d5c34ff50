#!/usr/bin/python3
"""The tables of docs/locomotion.md: the body under an imposed rhythm, measured against its targets.

Usage (Debian's /usr/bin/python3; the build's orchestrator):
  research/locomotion.py OUT_DIR [--seeds 10] [--jobs 2] [--orchestrator build/bin/orchestrator]
                      [--only gaits,halved,drop,obstacle] [--doc docs/locomotion.md]

Every run is in-process lockstep (value for value the DDS lockstep run: tests/system); a seed N sets seed=N and
plant.noise.seed=N. It measures:
  - gaits:    scenarios/trot_imposed.yaml and walk_imposed.yaml, each seed 40 s after the drop (the figures over
              the last 10 s, summary.json's locomotion section) and again 60 s after the drop (falls);
  - halved:   the same 40 s runs with the physics step halved (plant.substeps doubled): speed and stride;
  - drop:     the paper's controller from its in-phase start (scenarios/flat.yaml): a fall, or rearing or
              rolling past 0.5 rad, in the first 5 s after the drop;
  - obstacle: the imposed walk onto a box of 50, 92 and 120 mm (scenarios/obstacle_imposed.yaml), with and
              without the attitude reflexes (reflex.enabled=false), each seed; the same walk with the stumble
              reflex added (scenarios/obstacle_imposed_stumble.yaml; not in the paper); and the imposed trot
              (scenarios/obstacle_trot_imposed.yaml) onto the 50 and 92 mm boxes, for comparison. Each row gives
              how many runs climbed (the hind hips got past the near face) and the hind knees' share of their
              stance time at the torque limit (the largest of a run's stages).
Writes OUT_DIR/locomotion.md (the tables; with --doc, also between the markers of that file) and OUT_DIR/runs/
(one run directory per run; a run made by the same command and build is reused, so a second call only
re-tabulates).
Progress goes to stderr. About 3 minutes on two cores with 10 seeds.
"""
import argparse
import json
import math
import os
import statistics
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(REPO, "tools"))
from doc_markers import write_between_markers  # noqa: E402
from sweep import build_sha256, read_json  # noqa: E402  (runs reused as a sweep reuses them)
from telemetry import LEGS  # noqa: E402  (the project's one leg order)
BEGIN, END = "<!-- research/locomotion.py: begin -->", "<!-- research/locomotion.py: end -->"

# The targets (docs/locomotion.md): min speed over the last 10 s, per gait.
SPEED_TARGET = {"trot": 0.35, "walk": 0.25}
CLEARANCE_TARGET = 0.060   # m, every foot's median swing clearance
DUTY_RANGE = (0.45, 0.75)
HEADING_TARGET = 0.15      # rad over the last 10 s
HALVING_TOLERANCE = 0.10   # relative change of speed and stride
HEIGHTS_MM = (50, 92, 120)
CROSS_TARGET = 8           # of 10 seeds, 92 mm, with the reflexes


class Runner:
    """In-process runs in parallel under OUT/runs/<name>. A run is reused only if it was made by the same command
    with the same build (its request.json), so that a name reused for other settings, or a rebuilt program, makes
    the run again."""

    def __init__(self, out, orchestrator, jobs):
        self.out, self.orch, self.jobs = out, orchestrator, jobs
        self.build = build_sha256(orchestrator)
        self.done = 0
        self.total = 0

    def run_all(self, specs):
        """specs: list of (name, scenario, seed, sets); returns {name: summary dict or None (failed)}."""
        self.total, self.done = len(specs), 0
        with ThreadPoolExecutor(self.jobs) as ex:
            results = list(ex.map(self._run, specs))
        print(file=sys.stderr)
        return {s[0]: r for s, r in zip(specs, results)}

    def _run(self, spec):
        name, scenario, seed, sets = spec
        d = os.path.join(self.out, "runs", name)
        summary = os.path.join(d, "summary.json")
        cmd = [self.orch, "run", os.path.join(REPO, scenario), "--mode", "inprocess", "--no-figures",
               "--out", d, "--set", f"seed={seed}", "--set", f"plant.noise.seed={seed}"]
        for s in sets:
            cmd += ["--set", s]
        request = {"cmd": cmd, "build_sha256": self.build}
        request_path = os.path.join(d, "request.json")
        if not (os.path.exists(summary) and read_json(request_path) == request):
            if os.path.exists(d):
                subprocess.run(["rm", "-rf", d], check=True)
            p = subprocess.run(cmd, capture_output=True, text=True)
            if p.returncode != 0:
                print(f"\nlocomotion: {name} failed: {p.stderr.strip()[-300:]}", file=sys.stderr)
            elif os.path.exists(summary):
                with open(request_path, "w") as f:
                    json.dump(request, f, indent=1)
        self.done += 1
        print(f"\rlocomotion: {self.done}/{self.total} runs", end="", file=sys.stderr, flush=True)
        return read_json(summary)


# ---------------------------------------------------------------- figures of one run

def num(v):
    return float("nan") if v is None else float(v)


def loco(s):
    return s.get("locomotion", {}) if s else {}


def gait_section(s):
    return s.get("gait", {}) if s else {}


def legs(s, key):
    return [num(loco(s).get(key, {}).get(leg)) for leg in LEGS]


def fell(s):
    return s is None or bool(s.get("stability", {}).get("fell"))


def rng(values, f="{:.2f}"):
    v = [x for x in values if not math.isnan(x)]
    if not v:
        return "-"
    return f"{f.format(min(v))}-{f.format(max(v))}" if len(v) > 1 else f.format(v[0])


def med(values):
    v = [x for x in values if not math.isnan(x)]
    return statistics.median(v) if v else float("nan")


def mark(ok):
    return "yes" if ok else "**no**"


def fmt(v, f="{:.2f}"):
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else f.format(v)


# ---------------------------------------------------------------- the measurements

GAITS = [("trot", "scenarios/trot_imposed.yaml"), ("walk", "scenarios/walk_imposed.yaml")]
# The footfall pattern each imposed gait shows (a name of summary.json's gait.distance), and the analysis's
# gait_match_tol for a named gait (docs/analysis.md).
FOOTFALLS = {"trot": "trot", "walk": "diagonal_sequence_walk"}
GAIT_MATCH_TOL = 0.10


def nearest(s):
    """The analysis's nearest named gait of a run, or None."""
    return gait_section(s).get("nearest", {}).get("name")


def footfall_distance(s, gait):
    """The largest circular distance (cycles) of a run's mean relative phases to the gait's pattern (nan: none)."""
    return num(gait_section(s).get("distance", {}).get(FOOTFALLS[gait]))


def footfall_lags(s):
    """The mean relative phases (lags behind RF of RH, LF, LH, cycles) of a run, nan where missing."""
    rp = gait_section(s).get("relative_phase", {})
    return [num(rp.get(leg, {}).get("mean")) for leg in ("RH", "LF", "LH")]


def measure_gaits(runner, seeds, halved):
    specs = []
    for g, scn in GAITS:
        for s in seeds:
            specs.append((f"{g}_s{s}", scn, s, []))
            specs.append((f"{g}_60s_s{s}", scn, s, ["duration=64"]))
            if halved:
                specs.append((f"{g}_halved_s{s}", scn, s, ["plant.substeps=24"]))
    res = runner.run_all(specs)
    rows, detail = [], []
    for g, _ in GAITS:
        runs = [res[f"{g}_s{s}"] for s in seeds]
        long = [res[f"{g}_60s_s{s}"] for s in seeds]
        speed = [num(loco(r).get("speed_mps")) for r in runs]
        heading = [abs(num(loco(r).get("heading_change_rad"))) for r in runs]
        clear = [min(legs(r, "swing_clearance_m")) for r in runs]
        duty = [d for r in runs for d in legs(r, "duty_factor")]
        pieces = [max(legs(r, "stance_pieces_per_stride")) for r in runs]
        cot = [num(loco(r).get("cost_of_transport")) for r in runs if not fell(r)]  # a fallen robot has none
        falls40 = sum(fell(r) for r in runs)
        falls60 = sum(fell(r) for r in long)
        dist = [footfall_distance(r, g) for r in runs if not fell(r)]
        row = {
            "gait": g, "n": len(seeds), "speed": speed, "heading": heading, "clear": clear, "duty": duty,
            "pieces": pieces, "cot": cot, "falls40": falls40, "falls60": falls60,
            "ok_speed": min(speed) >= SPEED_TARGET[g], "ok_clear": min(clear) >= CLEARANCE_TARGET,
            "ok_duty": DUTY_RANGE[0] <= min(duty) and max(duty) <= DUTY_RANGE[1],
            "ok_pieces": max(pieces) <= 1.0 + 1e-9, "ok_heading": max(heading) <= HEADING_TARGET,
            "ok_falls": falls60 == 0 and falls40 == 0,
            "footfall_distance": max(dist, default=float("nan")),
            "ok_footfalls": len(dist) == len(runs) and all(d <= GAIT_MATCH_TOL for d in dist),
        }
        if halved:
            h = [res[f"{g}_halved_s{s}"] for s in seeds]
            sp_h = [num(loco(r).get("speed_mps")) for r in h]
            st = [med(legs(r, "stride_s")) for r in runs]
            st_h = [med(legs(r, "stride_s")) for r in h]
            row["speed_change"] = (med(sp_h) - med(speed)) / med(speed)
            row["stride_change"] = (med(st_h) - med(st)) / med(st)
            row["ok_halved"] = (abs(row["speed_change"]) <= HALVING_TOLERANCE and
                                abs(row["stride_change"]) <= HALVING_TOLERANCE)
        rows.append(row)
        for s, r in zip(seeds, runs):
            detail.append((g, s, r))
    return rows, detail


def measure_drop(runner, seeds):
    specs = [(f"drop_s{s}", "scenarios/flat.yaml", s, ["duration=12"]) for s in seeds]
    res = runner.run_all(specs)
    out = []
    for s in seeds:
        r = res[f"drop_s{s}"]
        st = r.get("stability", {}) if r else {}
        drop = r.get("analysis", {}).get("drop_s") if r else None
        ft = st.get("fall_time_s")
        early = bool(st.get("fell")) and drop is not None and ft is not None and ft - drop <= 5.0
        out.append({"seed": s, "fell": bool(st.get("fell")), "early": early, "fall_after": (ft - drop) if ft else None,
                    "cause": st.get("fall_cause"), "roll": num(st.get("max_abs_roll")),
                    "pitch": num(st.get("max_abs_pitch"))})
    return out


# The box under the imposed walk (the target), and under the imposed trot for comparison.
# "walk, stumble reflex" is the imposed walk with the stumble reflex (not in the paper) added.
BOX_SCENARIO = {"walk": "scenarios/obstacle_imposed.yaml", "walk, stumble reflex": "scenarios/obstacle_imposed_stumble.yaml",
                "trot": "scenarios/obstacle_trot_imposed.yaml"}
BOX_CASES = ([("walk", h, rf) for h in HEIGHTS_MM for rf in (True, False)]
             + [("walk, stumble reflex", h, True) for h in HEIGHTS_MM] + [("walk, stumble reflex", 92, False)]
             + [("trot", h, rf) for h in (50, 92) for rf in (True, False)])


def hind_knee_limited(ob):
    """The largest share, over a run's obstacle stages, of a hind knee's stance time at its torque limit."""
    shares = [num(((st.get("torque_limited_stance") or {}).get(leg) or {}).get("knee"))
              for st in ob.get("stages", []) for leg in ("RH", "LH")]
    shares = [x for x in shares if not math.isnan(x)]
    return max(shares) if shares else float("nan")


def box_run_name(gait, h, reflex, seed):
    return f"box{h}_{gait.replace(', ', '_').replace(' ', '_')}_{'reflex' if reflex else 'none'}_s{seed}"


def measure_obstacle(runner, seeds):
    specs = []
    for g, h, rf in BOX_CASES:
        for s in seeds:
            sets = [f"terrain.obstacle.height={h / 1000:.3f}"]
            if not rf:
                sets.append("reflex.enabled=false")
            specs.append((box_run_name(g, h, rf, s), BOX_SCENARIO[g], s, sets))
    res = runner.run_all(specs)
    rows = []
    for g, h, rf in BOX_CASES:
        runs = [res[box_run_name(g, h, rf, s)] for s in seeds]
        ob = [(r or {}).get("obstacle") or {} for r in runs]
        crossed = sum(bool(o.get("crossed")) for o in ob)
        times = [num(o.get("cross_after_drop_s")) for o in ob if o.get("crossed")]
        xmax = [num(o.get("x_max")) for o in ob]
        pitch = [max((num(st.get("pitch_max_abs")) for st in o.get("stages", [])), default=float("nan"))
                 for o in ob]
        # Climbed: the hind hips got past the box's near face (the analysis's climb stage reached its end).
        climbed = sum(any(st.get("name") == "climb" and st.get("reached") for st in o.get("stages", [])) for o in ob)
        rows.append({"gait": g, "h": h, "reflex": rf, "n": len(seeds), "crossed": crossed, "climbed": climbed,
                     "times": times,
                     "falls": sum(fell(r) for r in runs), "xmax": xmax, "pitch": pitch,
                     "knee_limited": [hind_knee_limited(o) for o in ob],
                     "around": sum(bool(o.get("went_around")) for o in ob)})
    return rows


# ---------------------------------------------------------------- tables

def gait_table(rows, halved):
    head = ["gait (10 s window, 40 s after the drop)", "footfalls: largest distance to the gait's, cycle", "speed m/s",
            "min clearance mm", "duty", "stance pieces", "abs heading change rad", "cost of transport (runs without a fall)", "falls in 40 s / 60 s"]
    if halved:
        head.append("step halved: speed / stride change")
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        cells = [f"{r['gait']} ({r['n']} seeds)",
                 f"{fmt(r['footfall_distance'])} (<= {GAIT_MATCH_TOL}: {mark(r['ok_footfalls'])})",
                 f"{rng(r['speed'], '{:.3f}')} (>= {SPEED_TARGET[r['gait']]}: {mark(r['ok_speed'])})",
                 f"{rng([c * 1000 for c in r['clear']], '{:.0f}')} (>= {CLEARANCE_TARGET * 1000:.0f}: "
                 f"{mark(r['ok_clear'])})",
                 f"{rng(r['duty'])} ({DUTY_RANGE[0]}-{DUTY_RANGE[1]}: {mark(r['ok_duty'])})",
                 f"max {fmt(max(r['pieces']), '{:.2f}')} (1: {mark(r['ok_pieces'])})",
                 f"max {fmt(max(r['heading']), '{:.3f}')} (<= {HEADING_TARGET}: {mark(r['ok_heading'])})",
                 f"{rng(r['cot'])}",
                 f"{r['falls40']} / {r['falls60']} ({mark(r['ok_falls'])})"]
        if halved:
            cells.append(f"{r['speed_change'] * 100:+.1f}% / {r['stride_change'] * 100:+.1f}% "
                         f"(<= {HALVING_TOLERANCE * 100:.0f}%: {mark(r['ok_halved'])})")
        out.append("| " + " | ".join(cells) + " |")
    return out


def detail_table(detail):
    out = ["| gait | seed | footfalls: RH/LF/LH after RF, cycle (the analysis's nearest gait) | speed m/s | "
           "clearance mm RF/RH/LF/LH | duty RF/RH/LF/LH | pieces RF/RH/LF/LH | heading rad | lateral drift m | "
           "cost of transport | fell |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for g, s, r in detail:
        lo = loco(r)
        lags = "-" if fell(r) else f"{'/'.join(fmt(x) for x in footfall_lags(r))} ({nearest(r)})"
        out.append(f"| {g} | {s} | {lags} | {fmt(num(lo.get('speed_mps')), '{:.3f}')} | "
                   f"{'/'.join(fmt(c * 1000, '{:.0f}') for c in legs(r, 'swing_clearance_m'))} | "
                   f"{'/'.join(fmt(c) for c in legs(r, 'duty_factor'))} | "
                   f"{'/'.join(fmt(c, '{:.1f}') for c in legs(r, 'stance_pieces_per_stride'))} | "
                   f"{fmt(num(lo.get('heading_change_rad')), '{:+.3f}')} | "
                   f"{fmt(num(lo.get('lateral_drift_m')), '{:+.2f}')} | "
                   f"{'-' if fell(r) else fmt(num(lo.get('cost_of_transport')))} | "
                   f"{'yes' if fell(r) else 'no'} |")
    return out


def drop_table(rows):
    early = sum(r["early"] for r in rows)
    out = [f"The paper's controller from its in-phase start (`scenarios/flat.yaml`, 8 s after the drop): "
           f"{early} of {len(rows)} seeds fell within 5 s of the drop ({mark(early == 0)}).", "",
           "| seed | fell (s after the drop, cause) | max abs roll rad | max abs pitch rad |", "|---|---|---|---|"]
    for r in rows:
        f = f"yes ({fmt(r['fall_after'], '{:.1f}')} s, {r['cause']})" if r["fell"] else "no"
        out.append(f"| {r['seed']} | {f} | {fmt(r['roll'])} | {fmt(r['pitch'])} |")
    return out


def obstacle_table(rows):
    out = ["| imposed gait | box | reflexes | climbed (hind hips past the near face) | crossed | time after the drop s "
           "| falls | went around | furthest x m | max abs pitch rad | hind knee at its torque limit, % of stance |",
           "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        target = ""
        if r["gait"] == "walk" and r["h"] == 92 and r["reflex"]:
            ok = r["crossed"] >= CROSS_TARGET * r["n"] / 10 and r["falls"] == 0
            target = f" (>= {CROSS_TARGET} of 10: {mark(ok)})"
        out.append(f"| {r['gait']} | {r['h']} mm | {'on' if r['reflex'] else 'off'} | {r['climbed']} of {r['n']} | "
                   f"{r['crossed']} of {r['n']}{target} | "
                   f"{rng(r['times'], '{:.1f}')} | {r['falls']} | {r['around']} | {rng(r['xmax'])} | "
                   f"{rng(r['pitch'])} | {rng([x * 100 for x in r['knee_limited']], '{:.0f}')} |")
    return out


def arguments(tool, doc, more=None):
    """The research scripts' common arguments: OUT, --seeds, --jobs, --orchestrator, --doc (and `more`'s)."""
    ap = argparse.ArgumentParser(description=doc.split("\n")[0])
    ap.add_argument("out")
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--orchestrator", default=os.path.join(REPO, "build", "bin", "orchestrator"))
    ap.add_argument("--doc", help="also write the tables between the markers of this markdown file")
    if more:
        more(ap)
    a = ap.parse_args()
    if not os.access(a.orchestrator, os.X_OK):
        sys.exit(f"{tool}: no orchestrator at {a.orchestrator} (build first: bash scripts/build.sh)")
    return a


def main():
    a = arguments("locomotion", __doc__, lambda ap: ap.add_argument("--only", default="gaits,halved,drop,obstacle"))
    only = set(a.only.split(","))
    unknown = only - {"gaits", "halved", "drop", "obstacle"}
    if unknown:
        sys.exit(f"locomotion: --only: unknown part(s) {', '.join(sorted(unknown))}")
    os.makedirs(a.out, exist_ok=True)
    runner = Runner(a.out, a.orchestrator, a.jobs)
    seeds = list(range(1, a.seeds + 1))
    md = [f"Measured by `research/locomotion.py OUT --seeds {a.seeds}` (in-process lockstep runs; a seed sets the "
          "sensor noise and the phase of the cycle at which the imposed gait lands).", ""]
    if "gaits" in only or "halved" in only:
        rows, detail = measure_gaits(runner, seeds, "halved" in only)
        md += ["### Imposed trot and walk", ""] + gait_table(rows, "halved" in only) + ["", "Per seed:", ""]
        md += detail_table(detail) + [""]
    if "drop" in only:
        md += ["### The drop, with the paper's controller", ""] + drop_table(measure_drop(runner, seeds)) + [""]
    if "obstacle" in only:
        md += ["### The box (scenarios/obstacle_imposed.yaml, obstacle_imposed_stumble.yaml, obstacle_trot_imposed.yaml)", ""]
        md += obstacle_table(measure_obstacle(runner, seeds)) + [""]
    publish("locomotion", "\n".join(md), os.path.join(a.out, "locomotion.md"), a.doc, BEGIN, END)


def publish(tool, text, path, doc, begin, end):
    """Writes `text` to `path`, prints it, and with `doc` also puts it between the markers begin ... end there."""
    with open(path, "w") as f:
        f.write(text + "\n")
    print(text)
    if not doc:
        return
    write_between_markers(doc, begin, end, text, tool)
    print(f"{tool}: wrote the tables into {doc}", file=sys.stderr)


if __name__ == "__main__":
    main()
