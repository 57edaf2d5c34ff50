#!/usr/bin/python3
"""Parameter sweeps for the flat experiment: many in-process runs, at most 2 at a time, summary.json tabulated.

Usage (Debian's /usr/bin/python3: numpy):
  research/tune/sweep.py OUT_DIR [--scenario scenarios/flat.yaml] [--set K=V]... [--grid K=V1,V2,...]...
                      [--seeds 1-10] [--jobs 2] [--extra] [--quiet]

Every combination of the --grid values (cartesian product) is run once per seed; a seed N sets both
`seed=N` and `plant.noise.seed=N`. Each run goes to OUT_DIR/<label>/ (label from the grid values and seed);
an existing run whose summary.json is newer than its scenario is reused (delete the folder to re-run).
The table (one row per run, then one per grid point over its seeds) is printed and written to
OUT_DIR/table.csv and OUT_DIR/groups.csv.

--extra adds figures computed from telemetry.csv (see extra_figures): pitch and roll statistics, stance
pieces, hind-foot load in swing, etc.
"""
import argparse
import csv
import itertools
import json
import math
import os
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
# The orchestrator binary: $TUNE_ORCH if set (a private copy, so a rebuild during a sweep does not break it),
# else the build's, build/bin/orchestrator.
sys.path.insert(0, os.path.join(ROOT, "tools"))
from telemetry import LEGS, read_telemetry  # noqa: E402  (tools/telemetry.py: the one telemetry reader)

ORCH = os.environ.get("TUNE_ORCH", os.path.join(ROOT, "build", "bin", "orchestrator"))



def write_rows_csv(path, rows, first):
    """Rows (dicts) as CSV: the `first` keys, then every other key found, sorted."""
    keys = first + sorted({k for r in rows for k in r if k not in first})
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k) for k in keys})

def parse_seeds(text):
    out = []
    for part in text.split(","):
        if "-" in part:
            a, b = part.split("-")
            out += list(range(int(a), int(b) + 1))
        elif part:
            out.append(int(part))
    return out


def short(key):
    return key.split(".")[-1]


def run_one(scenario, out_dir, sets, quiet):
    summ = os.path.join(out_dir, "summary.json")
    if os.path.exists(summ):
        return out_dir
    for attempt in range(5):  # the binary may be mid-rebuild: retry
        if os.access(ORCH, os.X_OK):
            break
        time.sleep(2)
    os.makedirs(out_dir, exist_ok=True)
    cmd = [ORCH, "run", scenario, "--mode", "inprocess", "--out", out_dir, "--no-figures"]
    for s in sets:
        cmd += ["--set", s]
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    with open(os.path.join(out_dir, "stdout.txt"), "w") as f:
        f.write(" ".join(cmd) + "\n" + r.stdout + r.stderr)
    if r.returncode != 0 and not quiet:
        print("FAILED:", " ".join(cmd), "\n", r.stderr[-2000:], file=sys.stderr)
    return out_dir


def g(d, *path):
    for p in path:
        if d is None:
            return None
        d = d.get(p)
    return d


def figures(run_dir):
    """The summary.json figures of one run, flattened."""
    p = os.path.join(run_dir, "summary.json")
    if not os.path.exists(p):
        return {"ok": False}
    s = json.load(open(p))
    gait = s.get("gait", {})
    f = {"ok": True}
    f["all"] = g(gait, "checks", "all")
    f["conv"] = gait.get("converged")
    f["t_conv"] = gait.get("convergence_time_s")
    f["name"] = gait.get("name")
    near = g(gait, "nearest")
    f["nearest"] = "%s@%.2f" % (near["name"], near["distance"]) if near and near.get("name") else None
    for L in ["RH", "LF", "LH"]:
        f["ph_" + L] = g(gait, "relative_phase", L, "mean")
        f["sd_" + L] = g(gait, "relative_phase", L, "std")
    pd = gait.get("phase_differences", {}) or {}
    for k in ["LF_RF", "LH_RH", "RH_after_RF", "LH_after_LF"]:
        f[k] = pd.get(k)
    for L in LEGS:
        f["duty_" + L] = g(gait, "duty_factor", L)
        c = g(gait, "swing_clearance_m", L)
        f["clr_" + L] = None if c is None else 1000 * c
        f["stride_" + L] = g(gait, "stride_s", L)
        f["pcs_" + L] = g(gait, "stance_pieces_per_stride", L)
        f["gam_" + L] = g(s, "learning", "gamma_mean", L)
        f["gmin_" + L] = g(s, "learning", "gamma_min", L)
        f["gmax_" + L] = g(s, "learning", "gamma_max", L)
    f["speed"] = g(s, "motion", "speed_last5_mps")
    f["dist"] = g(s, "motion", "distance_m")
    f["fell"] = g(s, "stability", "fell")
    f["t_fall"] = g(s, "stability", "fall_time_s")
    f["cause"] = g(s, "stability", "fall_cause")
    f["maxpitch"] = g(s, "stability", "max_abs_pitch")
    f["maxroll"] = g(s, "stability", "max_abs_roll")
    for k, v in (gait.get("checks") or {}).items():
        f["chk_" + k] = v
    return f


def extra_figures(run_dir, t0=None):
    """Figures from telemetry.csv over the final 5 s (or from t0): attitude, hind load in swing, etc."""
    import numpy as np
    p = os.path.join(run_dir, "telemetry.csv")
    if not os.path.exists(p):
        return {}
    d = read_telemetry(p)
    t = d["t"]
    tend = t[-1]
    m = t >= (tend - 5 if t0 is None else t0)
    f = {}
    f["pitch_mean"] = float(np.mean(d["pitch"][m]))
    f["pitch_std"] = float(np.std(d["pitch"][m]))
    f["roll_std"] = float(np.std(d["roll"][m]))
    f["z_mean"] = float(np.mean(d["z"][m]))
    for L in LEGS:
        c = d[L + "_contact"][m] > 0.5
        f["stance_" + L] = float(np.mean(c))
        f["grf_" + L] = float(np.mean(d[L + "_grf"][m]))
    f.update(drop_phase(d))
    return f


def drop_phase(d):
    """Each leg's CPG phase at the drop (the first running tick): atan2(o2, o1) in cycles [0, 1), and whether
    its knee was lifted then (command above its lowest value over the held phase + 0.01 rad). The CPG runs
    clockwise (the angle decreases); on the default point the stance stall sits near 0.37 (+135 deg) and the
    knee is lifted over about 0.12-0.8 (+45 to -75 deg)."""
    import numpy as np
    held = ~d["running"]
    run = np.where(~held)[0]
    if len(run) == 0:
        return {}
    i = run[0]
    f = {}
    for L in LEGS:
        f["drop_ph_" + L] = round(float(np.arctan2(d[L + "_o2"][i], d[L + "_o1"][i]) / (2 * np.pi)) % 1.0, 3)
        k = d[L + "_q_cmd3"]
        f["drop_lift_" + L] = bool(k[i] > np.min(k[held]) + 0.01) if held.any() else None
    return f


def fmt(v):
    if v is None:
        return "-"
    if isinstance(v, bool):
        return "Y" if v else "n"
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        return "%.3g" % v
    return str(v)


def circ_mean(vals):
    vals = [v for v in vals if v is not None]
    if not vals:
        return None
    c = sum(math.cos(2 * math.pi * v) for v in vals) / len(vals)
    s = sum(math.sin(2 * math.pi * v) for v in vals) / len(vals)
    return (math.atan2(s, c) / (2 * math.pi)) % 1.0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--scenario", default="scenarios/flat.yaml")
    ap.add_argument("--set", action="append", default=[], help="fixed override K=V (every run)")
    ap.add_argument("--grid", action="append", default=[], help="K=V1,V2,...: swept override")
    ap.add_argument("--zip", action="append", default=[],
                    help="K1=a,b;K2=c,d: keys varied together (a with c, b with d), one grid axis")
    ap.add_argument("--seeds", default="1", help="e.g. 1-10 or 1,3,5")
    ap.add_argument("--no-noise-seed", action="store_true", help="seed sets only seed=N, not plant.noise.seed")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--extra", action="store_true")
    ap.add_argument("--cols", default="all,conv,t_conv,ph_RH,ph_LF,ph_LH,sd_RH,sd_LF,sd_LH,duty,clr,speed,gam,fell,t_fall")
    ap.add_argument("--quiet", action="store_true")
    a = ap.parse_args()

    axes = []  # each axis: list of (label, [sets])
    for gdef in a.grid:
        k, vs = gdef.split("=", 1)
        axes.append([("%s=%s" % (short(k), v), ["%s=%s" % (k, v)]) for v in vs.split(",")])
    for z in a.zip:
        parts = [p.split("=", 1) for p in z.split(";")]
        n = len(parts[0][1].split(","))
        axis = []
        for i in range(n):
            sets, lab = [], []
            for k, vs in parts:
                v = vs.split(",")[i]
                sets.append("%s=%s" % (k, v))
                lab.append("%s=%s" % (short(k), v))
            axis.append(("+".join(lab), sets))
        axes.append(axis)
    points = list(itertools.product(*axes)) if axes else [()]
    seeds = parse_seeds(a.seeds)
    jobs = []
    for pt in points:
        label = ",".join(l for l, _ in pt) or "base"
        sets = list(a.set) + [s for _, ss in pt for s in ss]
        for sd in seeds:
            ss = sets + ["seed=%d" % sd] + ([] if a.no_noise_seed else ["plant.noise.seed=%d" % sd])
            rd = os.path.join(a.out, label.replace("/", "_"), "s%d" % sd)
            jobs.append((label, sd, rd, ss))
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "sweep_args.txt"), "w") as f:
        f.write(" ".join(sys.argv) + "\n")
    scen = os.path.join(ROOT, a.scenario) if not os.path.isabs(a.scenario) else a.scenario
    with ThreadPoolExecutor(max_workers=min(a.jobs, 2)) as ex:
        list(ex.map(lambda j: run_one(scen, j[2], j[3], a.quiet), jobs))

    rows = []
    for label, sd, rd, ss in jobs:
        f = figures(rd)
        if a.extra:
            f.update(extra_figures(rd))
        f["label"], f["seed"] = label, sd
        rows.append(f)
    write_rows_csv(os.path.join(a.out, "table.csv"), rows, ["label", "seed"])

    # Printed table: compact, per-leg columns folded.
    cols = a.cols.split(",")
    if a.extra:
        cols += ["pitch_mean", "pitch_std", "roll_std"]

    def cell(r, c):
        if c in ("duty", "clr", "gam", "stride", "pcs"):
            return "/".join(fmt(r.get(c + "_" + L)) for L in LEGS)
        return fmt(r.get(c))

    print("\t".join(["label", "seed"] + cols))
    for r in rows:
        print("\t".join([r["label"], str(r["seed"])] + [cell(r, c) for c in cols]))
    # Per grid point over seeds.
    groups = {}
    for r in rows:
        groups.setdefault(r["label"], []).append(r)
    print("\nlabel\tn\tall\tconverged\tconv<=10\tfell\tmed_tconv\tRH/LF/LH\tspeed\tmin_clr\tmax_duty")
    with open(os.path.join(a.out, "groups.csv"), "w") as fh:
        fh.write("label,n,all,converged,conv_in_time,fell,median_tconv,RH,LF,LH,speed,min_clr_mm,max_duty\n")
        for lab, rs in groups.items():
            n = len(rs)
            nall = sum(1 for r in rs if r.get("all"))
            nconv = sum(1 for r in rs if r.get("conv"))
            nin = sum(1 for r in rs if r.get("chk_converged_in_time"))
            nfell = sum(1 for r in rs if r.get("fell"))
            tc = sorted(r["t_conv"] for r in rs if r.get("t_conv") is not None)
            med = tc[len(tc) // 2] if tc else None
            phs = [circ_mean([r.get("ph_" + L) for r in rs]) for L in ["RH", "LF", "LH"]]
            sp = [r["speed"] for r in rs if r.get("speed") is not None]
            spm = sum(sp) / len(sp) if sp else None
            clr = [min([r.get("clr_" + L) if r.get("clr_" + L) is not None else 0 for L in LEGS]) for r in rs]
            dty = [max([r.get("duty_" + L) if r.get("duty_" + L) is not None else 1 for L in LEGS]) for r in rs]
            vals = [lab, n, nall, nconv, nin, nfell, med] + phs + [spm, min(clr), max(dty)]
            print("\t".join(fmt(v) for v in vals))
            fh.write(",".join(fmt(v) for v in vals) + "\n")


if __name__ == "__main__":
    main()
