#!/usr/bin/python3
"""Random search over parameter ranges: which parameters decide falling, stepping and convergence?

  research/tune/random_search.py OUT_DIR --n 400 [--set K=V]... [--range K=LO:HI]... [--choice K=A,B,...]...
                               [--seed 0] [--seeds-per-point 1]

Each sample draws every --range uniformly (an integer-looking range 'LO:HI:int' draws integers) and every
--choice uniformly, runs the flat scenario in-process (at most 2 at a time) and writes OUT_DIR/samples.csv with
the drawn values and the summary figures (see sweep.figures). Then it prints, per parameter, the mean of a few
outcomes in the lower and upper half of its range (a crude sensitivity table).
"""
import argparse
import os
import random
import sys
from concurrent.futures import ThreadPoolExecutor

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sweep  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--n", type=int, default=200)
    ap.add_argument("--scenario", default="scenarios/flat.yaml")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--range", action="append", default=[])
    ap.add_argument("--choice", action="append", default=[])
    ap.add_argument("--expr", action="append", default=[],
                    help="K=EXPR: a derived value, a Python expression of the drawn ones ('.' in names -> '__'); "
                         "ranges whose key starts with '_' are drawn but not passed to the run")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--seeds", type=int, default=1, help="run every sample with seeds 1..N (seed and noise seed)")
    a = ap.parse_args()
    rng = random.Random(a.seed)
    ranges = []
    for r in a.range:
        k, v = r.split("=", 1)
        parts = v.split(":")
        ranges.append((k, float(parts[0]), float(parts[1]), len(parts) > 2 and parts[2] == "int"))
    choices = [(c.split("=", 1)[0], c.split("=", 1)[1].split(",")) for c in a.choice]
    samples = []
    for i in range(a.n):
        vals = {}
        for k, lo, hi, isint in ranges:
            vals[k] = rng.randint(int(lo), int(hi)) if isint else round(rng.uniform(lo, hi), 4)
        for k, opts in choices:
            vals[k] = rng.choice(opts)
        env = {kk.replace(".", "__"): vv for kk, vv in vals.items()}
        for e in a.expr:
            k, ex = e.split("=", 1)
            vals[k] = round(eval(ex, {}, env), 4)
            env[k.replace(".", "__")] = vals[k]
        samples.append((i, vals))
    scen = os.path.join(sweep.ROOT, a.scenario)
    os.makedirs(a.out, exist_ok=True)

    def rdir(i, sd):
        return os.path.join(a.out, "r%04d" % i) + ("" if a.seeds == 1 else "_s%d" % sd)

    def job(s):
        i, vals, sd = s
        sets = list(a.set) + ["%s=%s" % kv for kv in vals.items() if not kv[0].startswith("_")]
        if a.seeds > 1:
            sets += ["seed=%d" % sd, "plant.noise.seed=%d" % sd]
        return sweep.run_one(scen, rdir(i, sd), sets, True)

    jobs = [(i, vals, sd) for i, vals in samples for sd in range(1, a.seeds + 1)]
    with ThreadPoolExecutor(max_workers=min(2, a.jobs)) as ex:
        list(ex.map(job, jobs))
    rows = []
    for i, vals, sd in jobs:
        f = sweep.figures(rdir(i, sd))
        f.update(sweep.extra_figures(rdir(i, sd)))
        f.update({"p:" + k: v for k, v in vals.items()})
        f["id"] = i
        f["seed"] = sd
        rows.append(f)
    sweep.write_rows_csv(os.path.join(a.out, "samples.csv"), rows, ["id", "seed"])
    # Sensitivity: outcome means in lower / upper half of each range.
    def outcome(r):
        fell = 1.0 if r.get("fell") else 0.0
        tf = r.get("t_fall") or 20.0
        conv = 1.0 if r.get("conv") else 0.0
        return fell, tf, conv

    print("param\tlow-half fell/t_fall/conv\thigh-half fell/t_fall/conv")
    for k, lo, hi, _ in ranges:
        mid = (lo + hi) / 2
        for half in (0, 1):
            pass
        lows = [outcome(r) for r in rows if float(r["p:" + k]) < mid]
        highs = [outcome(r) for r in rows if float(r["p:" + k]) >= mid]

        def m(xs):
            if not xs:
                return "-"
            return "%.2f/%.1f/%.2f" % tuple(sum(x[j] for x in xs) / len(xs) for j in range(3))

        print("%s\t%s\t%s" % (k, m(lows), m(highs)))
    for k, opts in choices:
        print(k, " ".join("%s:%s" % (o, "%.2f" % (sum(outcome(r)[0] for r in rows if r["p:" + k] == o) /
                                                  max(1, sum(1 for r in rows if r["p:" + k] == o)))) for o in opts))
    nf = sum(1 for r in rows if not r.get("fell"))
    print("not fallen: %d of %d" % (nf, len(rows)))


if __name__ == "__main__":
    main()
