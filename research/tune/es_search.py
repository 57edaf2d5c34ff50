#!/usr/bin/python3
"""An evolution strategy over an imposed gait's settings, scored on the locomotion targets (docs/locomotion.md).

  research/tune/es_search.py OUT_DIR --scenario scenarios/walk_imposed.yaml --speed 0.25 \\
      --range controller.MI=0.09:0.18:0.13 --range controller.v=0.07:0.14:0.09 ... \\
      [--set KEY=VALUE]... [--objective gait|box|both] [--box-scenario SCENARIO] [--gait GAIT] [--pieces-weight 1]
      [--seeds 1,2,3,4,5] [--gens 12] [--pop 10] [--sigma 0.12] [--rng 1] [--orchestrator build/bin/orchestrator]

Each --range K=LO:HI:START is searched between LO and HI from START. A (mu/mu, lambda) strategy (mu = pop / 2,
log weights, the step shrinking by 7 % a generation) runs each candidate in-process over the seeds (the landing
phases) and scores it by the mean over seeds of its shortfalls against the targets: 5 for a fall; otherwise
2 (speed short of --speed + 0.02) / --speed, (65 mm - the lowest foot's median clearance) / 60 mm, twice each
foot's duty outside 0.47-0.73, stance pieces above 1 (times --pieces-weight), (|heading change| - 0.12) / 0.15
(each counted where positive), and with --gait G 10 x (the largest circular distance of the relative phases to
G's - 0.08).
With --objective box the scenario has a box (terrain.obstacle) and a seed scores 0 if the trunk crossed it
without a fall, else 1 plus the share of the way to the crossing target not covered (the obstacle section of
summary.json). With --objective both, each seed's score is the gait's on --scenario plus the box's on
--box-scenario, the same settings in both (a gait that walks the flat and climbs). With --objective selforg the
scenario runs the paper's mode (or a feedback variant) and a seed is scored against the paper's Experiment 1
(selforg_shortfall: the relative phases' distance to the paper's band, the phase std, the convergence time, the
speed, duty and clearance, with a 5 mm margin; 12 for a fall); --hind-lag LO:HI sets the band of each hind leg's
lag after its fore leg (0.15:0.5, the diagonal-sequence side of the trot; 0.35:0.65, a walk near the trot on either
side), --late-weight the weight of the convergence time, and --pieces-weight (0 unless given) that of the worst
leg's stance pieces per stride above 1.1. Each --arm (a list of KEY=VALUE, e.g. plant.substeps=24 or
cpg_start=random) runs every seed again with its overrides, and the score is the mean over arms and seeds: a setting
that only works at one physics step or from the in-phase start alone then scores as it should. Writes
OUT_DIR/log.jsonl (one line per candidate: score, settings, per-case figures, the cases as [arm, seed]) and prints
the best candidate each generation. The margins inside the targets keep the search off their edges.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from walk_search import band_dist  # noqa: E402  (the circular distance to the paper's band)

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def figures(summary):
    """The per-seed figures the score uses, or None for a run that fell or has no locomotion section."""
    if summary is None or summary.get("stability", {}).get("fell") or "locomotion" not in summary:
        return None
    lo = summary["locomotion"]
    clear = [x if x is not None else 0.0 for x in lo["swing_clearance_m"].values()]
    duty = [x if x is not None else 1.0 for x in lo["duty_factor"].values()]
    pieces = [x if x is not None else 3.0 for x in lo["stance_pieces_per_stride"].values()]
    return dict(v=lo["speed_mps"], h=abs(lo["heading_change_rad"]), cl=min(clear), dmin=min(duty), dmax=max(duty),
                pc=max(pieces), gait_distance=summary["gait"]["distance"])


# The named gaits --gait can name (summary.json's gait.distance).
GAITS = ("trot", "pace", "bound", "pronk", "lateral_sequence_walk", "diagonal_sequence_walk")


def gait_distance(f, gait):
    """The largest circular distance of the run's mean relative phases to the named gait's (1 if it has none)."""
    d = f["gait_distance"].get(gait)
    return 1.0 if d is None else d


def selforg_figures(summary):
    """The per-seed figures of a self-organisation run (the paper's Experiment 1, gait.checks in summary.json), or
    None for a failed run. A run that fell keeps only that it fell."""
    if summary is None or "gait" not in summary:
        return None
    if summary.get("stability", {}).get("fell"):
        return dict(fell=True)
    g = summary["gait"]
    stds = [g["relative_phase"][leg]["std"] for leg in ("RH", "LF", "LH")]
    duty = [x if x is not None else 1.0 for x in g["duty_factor"].values()]
    clear = [x if x is not None else 0.0 for x in g["swing_clearance_m"].values()]
    pieces = [x if x is not None else 3.0 for x in g["stance_pieces_per_stride"].values()]
    return dict(fell=False, converged=bool(g["converged"]), t_conv=g["convergence_time_s"],
                phases=g["phase_differences"], std=None if None in stds else max(stds),
                v=summary["motion"]["speed_last5_mps"] or 0.0, dmax=max(duty), cl=min(clear), pc=max(pieces),
                name=g["name"])


def selforg_shortfall(f, speed, hind_lag=(0.15, 0.5), late_weight=1.0, pieces_weight=0.0):
    """How far a seed is from the paper's Experiment 1: 12 for a fall or a failed run (above any run that stands);
    otherwise the sum of the relative phases' distance to the paper's band (LF-RF and LH-RH within 0.15 of 0.5, each
    hind leg 0.15-0.5 cycle after its fore leg, or the --hind-lag band) times 4, the final window's largest phase std
    beyond 0.05, the convergence time beyond 10 s after the drop (1 if not converged) times --late-weight, the speed
    short of --speed, duty above 0.85, three times the lowest foot's clearance under 35 mm over 30 mm (the
    target's 30 mm with a margin: a search scored at 30 mm settled its feet at 24-34 mm), and --pieces-weight times
    the worst leg's stance pieces per stride above 1.1 (0 unless given: a foot that lands in two pieces)."""
    if f is None or f["fell"]:
        return 12.0
    p = f["phases"]
    if None in p.values():
        band = 2.0
    else:
        band = (band_dist(p["LF_RF"], 0.35, 0.65) + band_dist(p["LH_RH"], 0.35, 0.65)
                + band_dist(p["RH_after_RF"], *hind_lag) + band_dist(p["LH_after_LF"], *hind_lag))
    stable = 3.0 if f["std"] is None else min(3.0, max(0.0, f["std"] - 0.05) / 0.05)
    late = 1.0 if not f["converged"] else max(0.0, f["t_conv"] - 10.0) / 10.0
    slow = max(0.0, speed - max(0.0, f["v"])) / speed
    return (4 * band + stable + late_weight * late + 2 * slow + 5 * max(0.0, f["dmax"] - 0.85)
            + 3 * max(0.0, 0.035 - f["cl"]) / 0.03 + pieces_weight * max(0.0, f["pc"] - 1.1))


def box_figures(summary):
    """The per-seed figures of a box run: crossed, fell, furthest x and the crossing target; None for a failed run."""
    if summary is None or "obstacle" not in summary:
        return None
    o = summary["obstacle"]
    return dict(crossed=bool(o["crossed"]), fell=bool(summary["stability"]["fell"]), x_max=o["x_max"],
                target_x=o["target_x"])


def box_shortfall(f):
    if f is None:
        return 2.0
    if f["crossed"] and not f["fell"]:
        return 0.0
    return 1.0 + max(0.0, f["target_x"] - f["x_max"]) / f["target_x"]


def shortfall(f, speed, pieces_weight=1.0, gait=None):
    if f is None:
        return 5.0
    footfalls = 10 * max(0.0, gait_distance(f, gait) - 0.08) if gait else 0.0
    return (footfalls + 2 * max(0.0, speed + 0.02 - f["v"]) / speed + max(0.0, 0.065 - f["cl"]) / 0.06
            + 2 * (max(0.0, 0.47 - f["dmin"]) + max(0.0, f["dmax"] - 0.73))
            + pieces_weight * max(0.0, f["pc"] - 1.0) + max(0.0, f["h"] - 0.12) / 0.15)


class Search:
    def __init__(self, a):
        self.a = a
        self.ranges = []
        for r in a.range:
            key, _, spec = r.partition("=")
            try:
                lo, hi, start = (float(x) for x in spec.split(":"))
            except ValueError:
                sys.exit(f"es_search: --range {r}: expected KEY=LO:HI:START")
            if not lo < hi or not lo <= start <= hi:
                sys.exit(f"es_search: --range {r}: needs LO < HI and START within them")
            self.ranges.append((key, lo, hi, start))
        if not self.ranges:
            sys.exit("es_search: give at least one --range")
        self.seeds = [int(s) for s in a.seeds.split(",")]
        # Each arm runs every seed: (arm's overrides, seed), the scenario as is when no --arm is given.
        arms = [[kv for kv in arm.split(",") if kv] for arm in (a.arm or [""])]
        for arm in arms:
            for kv in arm:
                if "=" not in kv:
                    sys.exit(f"es_search: --arm {','.join(arm)}: expected KEY=VALUE[,KEY=VALUE...]")
        self.cases = [(arm, seed) for arm in arms for seed in self.seeds]
        self.count = 0
        os.makedirs(a.out, exist_ok=True)

    def settings(self, x):
        return [f"{k}={lo + (hi - lo) * xi:.5g}" for (k, lo, hi, _), xi in zip(self.ranges, x)]

    def run(self, job):
        sets, (arm, seed), d, kind = job
        scenario = self.a.box_scenario if kind == "box" else self.a.scenario
        cmd = [self.a.orchestrator, "run", scenario, "--mode", "inprocess", "--no-figures", "--out", d,
               "--set", f"seed={seed}", "--set", f"plant.noise.seed={seed}"]
        for s in self.a.set + arm + sets:
            cmd += ["--set", s]
        shutil.rmtree(d, ignore_errors=True)
        p = subprocess.run(cmd, capture_output=True, text=True)
        summary = None
        if p.returncode == 0:
            with open(os.path.join(d, "summary.json")) as f:
                summary = json.load(f)
        elif "bad scenario" in p.stderr and "unknown key" in p.stderr:
            sys.exit(p.stderr.strip())  # a mistyped key: every candidate would fail alike
        # Any other refusal (a value or a combination of the ranges outside the scenario's checks) scores the
        # candidate's run as failed, as a fall.
        shutil.rmtree(d, ignore_errors=True)
        return {"gait": figures, "box": box_figures, "selforg": selforg_figures}[kind](summary)

    def shortfall(self, kind, f):
        if kind == "box":
            return box_shortfall(f)
        if kind == "selforg":
            return selforg_shortfall(f, self.a.speed, self.a.hind_lag, self.a.late_weight, self.a.pieces_weight or 0.0)
        return shortfall(f, self.a.speed, 1.0 if self.a.pieces_weight is None else self.a.pieces_weight, self.a.gait)

    def score(self, x, pool):
        self.count += 1
        sets = self.settings(x)
        kinds = {"gait": ["gait"], "box": ["box"], "both": ["gait", "box"], "selforg": ["selforg"]}[self.a.objective]
        jobs = [(sets, c, os.path.join(self.a.out, "runs", f"{self.count}-{k}-{i}"), k)
                for k in kinds for i, c in enumerate(self.cases)]
        results = list(pool.map(self.run, jobs))
        per_seed = [dict(zip(kinds, results[i::len(self.cases)])) for i in range(len(self.cases))]
        total = float(np.mean([sum(self.shortfall(k, f[k]) for k in kinds) for f in per_seed]))
        if len(kinds) == 1:
            per_seed = [f[kinds[0]] for f in per_seed]
        with open(os.path.join(self.a.out, "log.jsonl"), "a") as f:
            cases = [[",".join(arm), seed] for arm, seed in self.cases]
            f.write(json.dumps(dict(score=total, sets=sets, seeds=self.seeds, cases=cases, figures=per_seed)) + "\n")
        return total


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out")
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--objective", choices=["gait", "box", "both", "selforg"], default="gait",
                    help="gait: the locomotion targets; box: crossing the scenario's box without a fall; both: "
                         "the gait's targets on --scenario and the crossing of --box-scenario; selforg: the paper's "
                         "Experiment 1 (a run of the paper's mode or a feedback variant)")
    ap.add_argument("--box-scenario", help="the box scenario of --objective both")
    ap.add_argument("--speed", type=float, default=0.25, help="the speed target of --objective gait, m/s")
    ap.add_argument("--pieces-weight", type=float,
                    help="the weight of the stance pieces above 1 in the gait's score (default 1), or above 1.1 in "
                         "the selforg score (default 0)")
    ap.add_argument("--gait", choices=GAITS,
                    help="the gait's footfalls must be this one: 10 times each relative phase's circular distance "
                         "to it beyond 0.08 cycle is added to the score")
    ap.add_argument("--hind-lag", default="0.15:0.5", metavar="LO:HI",
                    help="--objective selforg: the band of each hind leg's lag after its fore leg, cycles (the "
                         "paper's walk: 0.15:0.5; a walk near the trot on either side: 0.35:0.65)")
    ap.add_argument("--late-weight", type=float, default=1.0,
                    help="--objective selforg: the weight of the convergence time beyond 10 s after the drop")
    ap.add_argument("--range", action="append", default=[], metavar="KEY=LO:HI:START")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="a fixed override of every run")
    ap.add_argument("--seeds", default="1,2,3,4,5")
    ap.add_argument("--arm", action="append", metavar="KEY=VALUE[,KEY=VALUE...]",
                    help="an arm of every candidate: these overrides, run over every seed, the score the mean over "
                         "arms and seeds (repeatable; an empty one is the scenario as is; default: one such arm), "
                         "e.g. --arm '' --arm plant.substeps=24 --arm cpg_start=random")
    ap.add_argument("--gens", type=int, default=12)
    ap.add_argument("--pop", type=int, default=10)
    ap.add_argument("--sigma", type=float, default=0.12, help="the first step, in units of each range")
    ap.add_argument("--rng", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--orchestrator", default=os.path.join(REPO, "build", "bin", "orchestrator"))
    a = ap.parse_args()
    if a.objective == "both" and not a.box_scenario:
        sys.exit("es_search: --objective both needs --box-scenario")
    if a.objective == "box":
        a.box_scenario = a.scenario
    spec = a.hind_lag
    try:
        a.hind_lag = tuple(float(x) for x in spec.split(":"))
        if len(a.hind_lag) != 2 or not 0 <= a.hind_lag[0] < a.hind_lag[1] <= 1:
            raise ValueError
    except ValueError:
        sys.exit(f"es_search: --hind-lag {spec}: expected LO:HI with 0 <= LO < HI <= 1")
    search = Search(a)
    n = len(search.ranges)
    mu = max(1, a.pop // 2)
    w = np.log(mu + 0.5) - np.log(np.arange(1, mu + 1))
    w /= w.sum()
    rng = np.random.default_rng(a.rng)
    mean = np.array([(s - lo) / (hi - lo) for _, lo, hi, s in search.ranges])
    sigma = a.sigma
    with ThreadPoolExecutor(a.jobs) as pool:
        best = (search.score(mean, pool), mean)
        print(f"start: {best[0]:.3f}", flush=True)
        for g in range(a.gens):
            xs = np.clip(mean + sigma * rng.standard_normal((a.pop, n)), 0, 1)
            scores = [search.score(x, pool) for x in xs]
            order = np.argsort(scores)
            mean = np.sum(w[:, None] * xs[order[:mu]], axis=0)
            if scores[order[0]] < best[0]:
                best = (scores[order[0]], xs[order[0]])
            sigma *= 0.93
            print(f"generation {g + 1}/{a.gens}: best of it {scores[order[0]]:.3f}, best {best[0]:.3f}: "
                  + " ".join(search.settings(best[1])), flush=True)


if __name__ == "__main__":
    main()
