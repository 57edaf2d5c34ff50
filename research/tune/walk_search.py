#!/usr/bin/python3
"""Random search scored by closeness to the paper's walk, one run at a time.

  research/tune/walk_search.py OUT_DIR --n 300 [--set K=V]... [--range K=LO:HI]... [--seeds 3] [--seed 0]
                            [--duration 20] [--expr K=EXPR]...

Each sample draws every --range uniformly, runs the flat scenario in-process for seeds 1..N (seed and
plant.noise.seed) and scores each run (lower is better, see walk_error): a fall costs 3; otherwise the
largest distance of the four phase figures from the paper's band (LF-RF and LH-RH within 0.15 of 0.5, each
hind leg following its fore by 0.15-0.5 cycle) plus the largest circular std of the relative phases, plus
small penalties for a short clearance, a high duty factor and a low speed. OUT_DIR/samples.csv gets the drawn
values, the mean score and how many runs passed which checks; the best samples are printed at the end.
Run it under `nice -n 10`; TUNE_ORCH as for sweep.py.
"""
import argparse
import csv
import math
import os
import random
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sweep  # noqa: E402


def band_dist(v, lo, hi):
    """Circular distance (cycles) of v from the band [lo, hi] (all in [0, 1))."""
    if v is None:
        return 0.5
    v %= 1.0
    if lo <= v <= hi:
        return 0.0
    return min(min((v - e) % 1.0, (e - v) % 1.0) for e in (lo, hi))


def walk_error(f):
    """Score of one run (see the module doc). Returns (score, phase_error)."""
    if not f.get("ok") or f.get("fell"):
        return 3.0, 0.5
    ph = max(band_dist(f.get("LF_RF"), 0.35, 0.65), band_dist(f.get("LH_RH"), 0.35, 0.65),
             band_dist(f.get("RH_after_RF"), 0.15, 0.5), band_dist(f.get("LH_after_LF"), 0.15, 0.5))
    sds = [f.get("sd_" + L) for L in ("RH", "LF", "LH")]
    sd = max((s if s is not None else 0.5) for s in sds)
    score = ph + sd
    clr = [f.get("clr_" + L) for L in sweep.LEGS]
    score += 0.1 * sum(1 for c in clr if c is None or c < 30)
    duty = [f.get("duty_" + L) or 1.0 for L in sweep.LEGS]
    score += 0.1 * sum(1 for d in duty if d > 0.85)
    sp = f.get("speed") or 0.0
    score += max(0.0, 0.1 - sp)
    return score, ph


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--n", type=int, default=100)
    ap.add_argument("--scenario", default="scenarios/flat.yaml")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--range", action="append", default=[])
    ap.add_argument("--expr", action="append", default=[],
                    help="K=EXPR: a derived value, a Python expression of the drawn ones ('.' in names -> '__'); "
                         "ranges whose key starts with '_' are drawn but not passed to the run")
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--duration", type=float, default=20.0)
    a = ap.parse_args()
    rng = random.Random(a.seed)
    ranges = []
    for r in a.range:
        k, v = r.split("=", 1)
        lo, hi = v.split(":")
        ranges.append((k, float(lo), float(hi)))
    os.makedirs(a.out, exist_ok=True)
    rows = []
    for i in range(a.n):
        drawn = {k: round(rng.uniform(lo, hi), 4) for k, lo, hi in ranges}
        env = {k.replace(".", "__"): v for k, v in drawn.items()}
        for e in a.expr:
            k, x = e.split("=", 1)
            drawn[k] = round(eval(x, {"math": math}, env), 4)
        sets = list(a.set) + ["duration=%g" % a.duration] + [
            "%s=%s" % (k, v) for k, v in drawn.items() if not k.startswith("_")]
        scores, phs, nwalk, nfell, nconv = [], [], 0, 0, 0
        for sd in range(1, a.seeds + 1):
            rd = os.path.join(a.out, "p%04d" % i, "s%d" % sd)
            sweep.run_one(a.scenario, rd, sets + ["seed=%d" % sd, "plant.noise.seed=%d" % sd], True)
            f = sweep.figures(rd)
            s, ph = walk_error(f)
            scores.append(s)
            phs.append(ph)
            nfell += bool(f.get("fell")) or not f.get("ok")
            nconv += bool(f.get("conv"))
            nwalk += bool(f.get("conv")) and ph == 0.0
        row = {"i": i, "score": round(sum(scores) / len(scores), 4), "phase_err": round(sum(phs) / len(phs), 3),
               "walks": nwalk, "conv": nconv, "fell": nfell}
        row.update(drawn)
        rows.append(row)
        print("%4d score %.3f ph %.3f walks %d conv %d fell %d  %s" % (
            i, row["score"], row["phase_err"], nwalk, nconv, nfell,
            " ".join("%s=%s" % (sweep.short(k), v) for k, v in drawn.items())), flush=True)
        sweep.write_rows_csv(os.path.join(a.out, "samples.csv"), rows, ["i", "score", "phase_err", "walks", "conv",
                                                                          "fell"])
    rows.sort(key=lambda r: r["score"])
    print("\nbest:")
    for r in rows[:10]:
        print(r)


if __name__ == "__main__":
    main()
