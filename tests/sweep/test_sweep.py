#!/usr/bin/python3
"""`orchestrator sweep` (tools/sweep.py, docs/sweeps.md) on Dask distributed, with short in-process runs.

Usage: test_sweep.py --orchestrator build/bin/orchestrator --work DIR CASE
  Table         an 8-run sweep on a 2-worker LocalCluster: results.csv holds, row for row, the summary.json figures
                of the same 8 runs made one after the other by `orchestrator run`
  Resume        (after Table) a second invocation runs nothing and leaves the table as it was; a grid grown by
                one value runs only the new points; another build reruns every run, and so does a change in a file
                the base names as its own base
  WorkerKilled  a worker of the cluster (--scheduler) killed once a task has started: every run completes
  FailedRun     a run that cannot complete is tried twice, recorded as failed with its log, and the sweep goes on
  Sample        `sample` draws n seeded points within the ranges, which the runs resolve as drawn
  BadSweepFile  a sweep file with an unknown key is refused with exit status 2 before anything runs
Exits 77 (skipped) without python3-distributed.
"""
import argparse
import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import threading

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import sweep  # noqa: E402  (tools/sweep.py: its flatten and the topic of its "started" events)

MI = [0.09, 0.107]
REFLEX = [True, False]
SEEDS = [1, 2]
FIXED = {"duration": 4, "hold_until": 1}


def sweep_file(path, mi=MI, fixed=FIXED):
    with open(path, "w") as f:
        json.dump({"base": os.path.join(ROOT, "scenarios", "flat.yaml"), "mode": "inprocess",
                   "vary": {"controller.MI": mi, "reflex.enabled": REFLEX}, "seeds": SEEDS, "set": fixed}, f)
    return path  # JSON is YAML


def run(argv, **kw):
    p = subprocess.run(argv, capture_output=True, text=True, **kw)
    print(f"$ {' '.join(argv)}\nexit {p.returncode}\n{p.stdout}{p.stderr}", flush=True)
    return p


def rows(out):
    with open(os.path.join(out, "results.csv"), newline="") as f:
        return list(csv.DictReader(f))


def cell(v):
    """A JSON value as csv writes it."""
    return "" if v is None else str(v)


def check(ok, what):
    if not ok:
        sys.exit(f"FAILED: {what}")


def table(a):
    out = os.path.join(a.work, "table")
    shutil.rmtree(out, ignore_errors=True)
    p = run([a.orchestrator, "sweep", sweep_file(os.path.join(a.work, "table.yaml")), "--workers", "2", "--out", out])
    check(p.returncode == 0, "the sweep exits 0")
    check("8 runs: 8 ran, 0 already complete, 0 failed" in p.stdout, "the sweep ran 8 runs")
    check("running" in p.stderr and "left" in p.stderr, "a progress bar on stderr")
    check(os.path.exists(os.path.join(out, "sweep.png")), "a figure of the two varied keys")
    table_rows = rows(out)
    check(len(table_rows) == 8, "8 rows")
    compared = 0
    for mi in MI:
        for reflex in REFLEX:
            for seed in SEEDS:
                serial = os.path.join(a.work, "serial", f"MI{mi}_{reflex}_s{seed}")
                shutil.rmtree(serial, ignore_errors=True)
                sets = {**FIXED, "controller.MI": mi, "reflex.enabled": str(reflex).lower(), "seed": seed,
                        "plant.noise.seed": seed}
                argv = [a.orchestrator, "run", os.path.join(ROOT, "scenarios", "flat.yaml"), "--mode", "inprocess",
                        "--out", serial, "--no-figures"]
                for k, v in sets.items():
                    argv += ["--set", f"{k}={v}"]
                check(run(argv).returncode == 0, f"the serial run {serial}")
                match = [r for r in table_rows if float(r["controller.MI"]) == mi and
                         r["reflex.enabled"] == str(reflex) and int(r["seed"]) == seed and
                         int(r["plant.noise.seed"]) == seed]
                check(len(match) == 1, f"one row for MI {mi}, reflex {reflex}, seed {seed}")
                row = match[0]
                check(row["status"] == "ok", f"{row['label']} ok")
                with open(os.path.join(serial, "summary.json")) as f:
                    figures = sweep.flatten(json.load(f))
                for k, v in figures.items():
                    # The wall-clock figures of timing differ from run to run; the rest are the run's own.
                    if k.startswith("timing.") and k != "timing.completed":
                        continue
                    check(k in row, f"{row['label']}: a column {k}")
                    check(row[k] == cell(v), f"{row['label']}: {k} is {row[k]} in the table, {v} in the serial run")
                    compared += 1
    print(f"Table: {compared} figures of 8 runs equal to the serial runs'")


def resume(a):
    out = os.path.join(a.work, "table")
    before = open(os.path.join(out, "results.csv")).read()
    stamps = {d: os.stat(os.path.join(out, "runs", d, "summary.json")).st_mtime_ns for d in os.listdir(os.path.join(out, "runs"))}
    p = run([a.orchestrator, "sweep", os.path.join(a.work, "table.yaml"), "--workers", "2", "--out", out])
    check(p.returncode == 0, "the second invocation exits 0")
    check("8 runs: 0 ran, 8 already complete, 0 failed" in p.stdout, "the second invocation ran nothing")
    with open(os.path.join(out, "sweep.log")) as f:
        check("0 ran, 8 already complete" in f.read().splitlines()[-1], "sweep.log says it ran nothing")
    check(open(os.path.join(out, "results.csv")).read() == before, "the same table")
    check(all(os.stat(os.path.join(out, "runs", d, "summary.json")).st_mtime_ns == t for d, t in stamps.items()),
          "no run directory rewritten")
    # One more MI value: only its four runs are new.
    p = run([a.orchestrator, "sweep", sweep_file(os.path.join(a.work, "grown.yaml"), MI + [0.1]), "--workers", "2",
             "--out", out])
    check(p.returncode == 0 and "12 runs: 4 ran, 8 already complete, 0 failed" in p.stdout, "only the new points ran")
    check(len(rows(out)) == 12, "12 rows")
    # Another build (here the same programs with one byte added to the orchestrator): every run is made again.
    bin2 = os.path.join(a.work, "bin2")
    shutil.rmtree(bin2, ignore_errors=True)
    shutil.copytree(os.path.dirname(os.path.abspath(a.orchestrator)), bin2)
    with open(os.path.join(bin2, "orchestrator"), "ab") as f:
        f.write(b"\0")
    p = run([os.path.join(bin2, "orchestrator"), "sweep", os.path.join(a.work, "table.yaml"), "--workers", "2",
             "--out", out])
    check(p.returncode == 0 and "8 runs: 8 ran, 0 already complete, 0 failed" in p.stdout,
          "a changed build reruns every run")
    check(open(os.path.join(out, "results.csv")).read().count("\n") == before.count("\n"), "the same rows")
    # A file the base names as its own base changes: the runs it resolves differently are made again.
    chain = os.path.join(a.work, "chain")
    shutil.rmtree(chain, ignore_errors=True)
    os.makedirs(chain)
    mid, top = os.path.join(chain, "mid.yaml"), os.path.join(chain, "top.yaml")
    with open(mid, "w") as f:
        f.write(f"base: {os.path.join(ROOT, 'scenarios', 'flat.yaml')}\ncontroller:\n  MI: 0.09\n")
    with open(top, "w") as f:
        f.write("base: mid.yaml\nname: chain\n")
    chain_yaml = os.path.join(chain, "chain.yaml")
    with open(chain_yaml, "w") as f:
        json.dump({"base": top, "mode": "inprocess", "seeds": SEEDS, "set": FIXED}, f)
    chain_out = os.path.join(chain, "out")
    sweep_chain = [a.orchestrator, "sweep", chain_yaml, "--workers", "2", "--out", chain_out]
    p = run(sweep_chain)
    check(p.returncode == 0 and "2 runs: 2 ran" in p.stdout, "the chained sweep ran")
    p = run(sweep_chain)
    check(p.returncode == 0 and "2 runs: 0 ran, 2 already complete" in p.stdout, "and then nothing")
    with open(mid, "w") as f:
        f.write(f"base: {os.path.join(ROOT, 'scenarios', 'flat.yaml')}\ncontroller:\n  MI: 0.1\n")
    p = run(sweep_chain)
    check(p.returncode == 0 and "2 runs: 2 ran, 0 already complete" in p.stdout,
          "a change in the base's own base reruns its runs")
    made = [os.path.join(chain_out, "runs", d, "scenario.yaml") for d in os.listdir(os.path.join(chain_out, "runs"))]
    check(len(made) == 2 and all("MI: 0.1\n" in open(m).read() for m in made), "made with the changed file")


def worker_killed(a):
    from distributed import Client, LocalCluster
    out = os.path.join(a.work, "killed")
    shutil.rmtree(out, ignore_errors=True)
    started = threading.Event()
    victim, starts = {}, []

    def on_start(event):  # a task has started on a worker: the first one's worker is the one to kill
        starts.append(event[1]["label"])
        if not started.is_set():
            victim.update(event[1])
            started.set()

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster, Client(cluster) as client:
        client.subscribe_topic(sweep.TOPIC, on_start)
        pids = set(client.run(os.getpid).values())
        # Runs of 30 s (about 1 s each here), so that the kill lands while the first one runs.
        killed_yaml = sweep_file(os.path.join(a.work, "killed.yaml"), fixed={"duration": 30, "hold_until": 1})
        proc = subprocess.Popen([a.orchestrator, "sweep", killed_yaml,
                                 "--scheduler", cluster.scheduler_address, "--out", out],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            check(started.wait(timeout=120), "a task started")
            check(victim["pid"] in pids, "the task runs in a worker of the cluster")
            os.kill(victim["pid"], signal.SIGKILL)
            stdout, stderr = proc.communicate(timeout=600)
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
        print(f"killed worker {victim['pid']} while it ran {victim['label']}, which started "
              f"{starts.count(victim['label'])} time(s) in all\n{stdout}{stderr}")
        check(victim["pid"] not in set(client.run(os.getpid).values()), "the killed worker is gone")
    check(proc.returncode == 0, "the sweep exits 0")
    check("8 runs: " in stdout and "0 failed" in stdout, "no run failed")
    table_rows = rows(out)
    check(len(table_rows) == 8 and all(r["status"] == "ok" for r in table_rows), "8 rows, every run ok")
    check(all(r["motion.distance_m"] != "" for r in table_rows), "every row has its figures")
    check(not [d for d in os.listdir(os.path.join(out, "runs")) if d.endswith(".tmp")], "no partial run left")
    print(f"WorkerKilled: 8 of 8 runs complete after killing worker {victim['pid']}")


def failed_run(a):
    out = os.path.join(a.work, "failed")
    shutil.rmtree(out, ignore_errors=True)
    path = os.path.join(a.work, "failed.yaml")
    with open(path, "w") as f:  # MI 5 is refused by the scenario's range check: that run cannot complete
        json.dump({"base": os.path.join(ROOT, "scenarios", "flat.yaml"), "vary": {"controller.MI": [0.1, 5]},
                   "set": FIXED}, f)
    p = run([a.orchestrator, "sweep", path, "--workers", "1", "--out", out])
    check(p.returncode == 1, "the sweep exits 1")
    check("2 runs: 2 ran, 0 already complete, 1 failed" in p.stdout, "one run failed, the other ran")
    by = {r["controller.MI"]: r for r in rows(out)}
    check(by["0.1"]["status"] == "ok" and by["5"]["status"] == "failed", "statuses ok and failed")
    log = open(by["5"]["log"]).read()
    check("attempt 1:" in log and "attempt 2:" in log and "bad scenario" in log, "the log holds both attempts")
    check(by["5"]["log"] in p.stderr, "the failed run's log is named")


def sample(a):
    out = os.path.join(a.work, "sample")
    shutil.rmtree(out, ignore_errors=True)
    ranges = {"controller.MI": [0.08, 0.12], "reflex.roll_gain": [0.0, 0.3]}
    path = os.path.join(a.work, "sample.yaml")
    with open(path, "w") as f:
        json.dump({"base": os.path.join(ROOT, "scenarios", "flat.yaml"), "sample": {"n": 3, "seed": 4, "ranges": ranges},
                   "seeds": [1], "set": FIXED}, f)
    p = run([a.orchestrator, "sweep", path, "--workers", "1", "--out", out])
    check(p.returncode == 0 and "3 runs: 3 ran" in p.stdout, "3 runs ran")
    table_rows = rows(out)
    check(len(table_rows) == 3 and all(r["status"] == "ok" for r in table_rows), "3 rows, ok")
    drawn = [[float(r[k]) for k in ranges] for r in table_rows]
    check(all(lo <= v <= hi for point in drawn for v, (lo, hi) in zip(point, ranges.values())), "within the ranges")
    check(len({tuple(x) for x in drawn}) == 3, "three points apart")
    planned = [[r["vary"][k] for k in ranges] for r in sweep.plan(sweep.load_sweep(path))]
    check(planned == drawn, "the points the seed draws, as the runs resolved them")


def bad_sweep_file(a):
    path = os.path.join(a.work, "bad.yaml")
    with open(path, "w") as f:
        f.write("base: scenarios/flat.yaml\nvary: {controller.MI: [0.1]}\nrepeat: 3\n")
    out = os.path.join(a.work, "bad")
    shutil.rmtree(out, ignore_errors=True)
    p = run([a.orchestrator, "sweep", path, "--out", out])
    check(p.returncode == 2 and "unknown key(s) repeat" in p.stderr, "refused with exit status 2")
    check(not os.path.exists(out), "no sweep folder made")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--orchestrator", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("case", choices=["Table", "Resume", "WorkerKilled", "FailedRun", "Sample", "BadSweepFile"])
    a = ap.parse_args()
    try:
        import distributed  # noqa: F401
    except ImportError:
        print("python3-distributed is not installed (scripts/setup.sh)")
        return 77
    os.makedirs(a.work, exist_ok=True)
    {"Table": table, "Resume": resume, "WorkerKilled": worker_killed, "FailedRun": failed_run, "Sample": sample,
     "BadSweepFile": bad_sweep_file}[a.case](a)
    return 0


if __name__ == "__main__":
    sys.exit(main())
