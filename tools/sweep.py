#!/usr/bin/python3
"""Sweeps on Dask distributed: many runs of one scenario, one Dask task each, tabulated (docs/sweeps.md).

Usage (Debian's /usr/bin/python3 with python3-distributed; `orchestrator sweep` runs this):
  tools/sweep.py SWEEP.yaml --orchestrator build/bin/orchestrator [--workers N] [--scheduler tcp://HOST:8786]
                 [--out DIR]

A sweep file names a base scenario, a mode, the keys to vary (a grid, or `sample` for uniform random points),
optional named `cases` (each its own overrides), the seeds (each sets seed and plant.noise.seed) and fixed
overrides (`set`). Each run is one task running `orchestrator run BASE --mode M --out DIR/runs/<label> --set ...`
in a temporary folder renamed into place once done, so that a killed worker leaves no half run that looks complete.
A run already complete (its summary.json says completed, and it was made from the request it is asked for: the
same base, mode and overrides, resolving to the same scenario, robot and build, each by its SHA-256) is skipped; a
failed run is tried once more, then recorded as failed with its log. The table is DIR/results.csv (one row per
run: its label, status, the resolved value of every key set, the summary.json figures flattened, its folder and
log) and a figure DIR/sweep.png for one or two varied keys. Exit status: 0, 1 if a run failed, 2 for a bad sweep file.
"""
import argparse
import csv
import hashlib
import itertools
import json
import os
import random
import shutil
import subprocess
import sys
import threading
import time
import uuid

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TOPIC = "neuroloco-sweep"  # the tasks' "started" events (Worker.log_event), for the progress bar and the tests
KEYS = {"base", "mode", "vary", "sample", "cases", "seeds", "set", "figure"}
# What the figure shows by default (summary.json's keys, docs/analysis.md): the speed, and the trunk's largest pitch.
FIGURE = ["motion.speed_last5_mps", "stability.max_abs_pitch"]


class SweepError(Exception):
    """A sweep file that cannot be run; the message is meant for the user as it is."""


def value_text(v):
    """A YAML value as --set writes it."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if v is None:
        return ""
    return repr(v) if isinstance(v, float) else str(v)


def load_sweep(path):
    """The sweep file, checked: a dict with the base as an absolute path."""
    try:
        with open(path) as f:
            s = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as e:
        raise SweepError(f"{path}: {e}")
    if not isinstance(s, dict):
        raise SweepError(f"{path}: not a mapping of sweep keys")
    unknown = sorted(set(s) - KEYS)
    if unknown:
        raise SweepError(f"{path}: unknown key(s) {', '.join(unknown)} (known: {', '.join(sorted(KEYS))})")
    if "base" not in s:
        raise SweepError(f"{path}: no base scenario (base: scenarios/flat.yaml)")
    # The base: relative to the sweep file's folder, else to the repository's root.
    here = os.path.join(os.path.dirname(os.path.abspath(path)), s["base"])
    s["base"] = here if os.path.exists(here) else os.path.join(ROOT, s["base"])
    if not os.path.exists(s["base"]):
        raise SweepError(f"{path}: no base scenario {s['base']}")
    s.setdefault("mode", "inprocess")
    if s["mode"] not in ("inprocess", "dds"):
        raise SweepError(f"{path}: mode {s['mode']} (inprocess or dds)")
    if "vary" in s and "sample" in s:
        raise SweepError(f"{path}: vary (a grid) or sample (random points), not both")
    for k, vs in (s.get("vary") or {}).items():
        if not isinstance(vs, list) or not vs:
            raise SweepError(f"{path}: vary: {k}: expected a list of values")
    if "sample" in s:
        sm = s["sample"]
        if not isinstance(sm, dict) or not isinstance(sm.get("n"), int) or not isinstance(sm.get("ranges"), dict):
            raise SweepError(f"{path}: sample: expected {{n: N, seed: S, ranges: {{KEY: [LO, HI]}}}}")
        for k, r in sm["ranges"].items():
            if not (isinstance(r, list) and len(r) == 2 and all(isinstance(x, (int, float)) for x in r)):
                raise SweepError(f"{path}: sample: ranges: {k}: expected [LO, HI]")
    for k in ("set", "cases"):
        if not isinstance(s.get(k) or {}, dict):
            raise SweepError(f"{path}: {k}: expected a mapping")
    for name, c in (s.get("cases") or {}).items():
        if not isinstance(c or {}, dict):
            raise SweepError(f"{path}: cases: {name}: expected a mapping of overrides")
    seeds = s.get("seeds")
    if seeds is not None and not (isinstance(seeds, list) and all(isinstance(x, int) for x in seeds)):
        raise SweepError(f"{path}: seeds: expected a list of integers")
    return s


def plan(s):
    """Every run of the sweep: its label, case, varied values, seed and --set overrides (KEY=VALUE, in order)."""
    # Each point: the values of its varied keys, and its part of the runs' labels.
    if "sample" in s:
        rng = random.Random(s["sample"].get("seed", 1))
        points = []
        for i in range(s["sample"]["n"]):
            values = {k: rng.uniform(lo, hi) for k, (lo, hi) in s["sample"]["ranges"].items()}
            # A sampled value is shortened in the label (the sample's number keeps labels apart).
            points.append((values, [f"sample={i:03d}"] + [f"{k}={v:.4g}" for k, v in values.items()]))
    else:
        vary = s.get("vary") or {}
        points = [(values, [f"{k}={value_text(v)}" for k, v in values.items()])
                  for values in (dict(zip(vary, combo)) for combo in itertools.product(*vary.values()))]
    runs = []
    for case, overrides in (s.get("cases") or {None: {}}).items():
        for values, names in points:
            for seed in s.get("seeds") or [None]:
                sets = {**(s.get("set") or {}), **(overrides or {}), **values}
                if seed is not None:
                    sets.update({"seed": seed, "plant.noise.seed": seed})
                parts = ([str(case)] if case is not None else []) + names + ([f"s{seed}"] if seed is not None else [])
                label = "".join(c if c.isalnum() or c in "._=,+-" else "_" for c in ",".join(parts) or "base")
                runs.append({"label": label, "case": case, "seed": seed, "vary": values,
                             "sets": [f"{k}={value_text(v)}" for k, v in sets.items()]})
    labels = [r["label"] for r in runs]
    if len(set(labels)) != len(labels):
        raise SweepError("two runs of the sweep would have the same label: " +
                         ", ".join(sorted({x for x in labels if labels.count(x) > 1})))
    return runs


def sha256_of(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def build_sha256(orchestrator):
    """The build a run is made with: the SHA-256 of every program in the orchestrator's folder (the orchestrator,
    and the processes it starts in a DDS run), so that a rebuilt program reruns the runs made with the old one."""
    h = hashlib.sha256()
    folder = os.path.dirname(orchestrator)
    for name in sorted(os.listdir(folder)):
        path = os.path.join(folder, name)
        if os.path.isfile(path) and os.access(path, os.X_OK):
            h.update(name.encode() + b"\0" + sha256_of(path).encode() + b"\0")
    return h.hexdigest()


def resolve(s, run, orchestrator):
    """The run's scenario as the orchestrator resolves it (`orchestrator run --print-scenario`): the files its base
    names in turn and the robot's parameter file included; None if it refuses it (the run then fails, with its log,
    as every run that cannot complete does)."""
    argv = [orchestrator, "run", s["base"], "--mode", s["mode"], "--print-scenario"]
    for kv in run["sets"]:
        argv += ["--set", kv]
    p = subprocess.run(argv, cwd=ROOT, capture_output=True, text=True, stdin=subprocess.DEVNULL)
    return p.stdout if p.returncode == 0 else None


def request(s, run, orchestrator, shared):
    """What a run directory is made from; a run is reused only if it was made from this: the base, the mode and the
    overrides as asked, the scenario they resolve to and the robot's URDF (each by its SHA-256), and `shared`, what
    every run of the sweep shares (the base's and the build's SHA-256)."""
    resolved = resolve(s, run, orchestrator)
    robot = (yaml.safe_load(resolved) or {}).get("robot") if resolved else None
    robot_path = os.path.join(ROOT, robot) if robot else ""
    return {"base": s["base"], "mode": s["mode"], "set": run["sets"],
            "scenario_sha256": hashlib.sha256(resolved.encode()).hexdigest() if resolved else None,
            "robot_sha256": sha256_of(robot_path) if os.path.isfile(robot_path) else None, **shared}


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def completed(run_dir):
    """The run directory's summary.json says the run completed."""
    return ((read_json(os.path.join(run_dir, "summary.json")) or {}).get("timing") or {}).get("completed") is True


def complete(run_dir, req):
    """The run directory holds a completed run made from `req`."""
    return completed(run_dir) and read_json(os.path.join(run_dir, "sweep_request.json")) == req


def run_task(task):
    """One run, as a Dask task: idempotent (a rerun after a lost worker starts over in its own folder)."""
    final, req = task["dir"], task["request"]
    if complete(final, req):
        return {"label": task["label"], "ran": False, "ok": True}
    try:
        from distributed import get_worker
        worker = get_worker()
        worker.log_event(TOPIC, {"label": task["label"], "pid": os.getpid(),
                                 "slot": f"{worker.address}/{threading.get_ident()}"})
    except ValueError:  # not on a worker (called directly)
        pass
    tmp = os.path.join(os.path.dirname(final), f".{task['label']}.{uuid.uuid4().hex[:8]}.tmp")
    log = []
    for attempt in (1, 2):
        shutil.rmtree(tmp, ignore_errors=True)
        argv = [task["orchestrator"], "run", req["base"], "--mode", req["mode"], "--out", tmp, "--no-figures"]
        for kv in req["set"]:
            argv += ["--set", kv]
        # setpriv: the run dies with its worker, so that a killed worker leaves nothing running.
        p = subprocess.run(["setpriv", "--pdeathsig", "KILL"] + argv, cwd=ROOT, capture_output=True, text=True,
                           stdin=subprocess.DEVNULL)
        log.append(f"attempt {attempt}: {' '.join(argv)}\nexit status {p.returncode}\n{p.stdout}{p.stderr}")
        ok = p.returncode == 0 and completed(tmp)
        if ok:
            break
    os.makedirs(tmp, exist_ok=True)
    with open(os.path.join(tmp, "sweep.log"), "w") as f:
        f.write("\n".join(log))
    if ok:
        with open(os.path.join(tmp, "sweep_request.json"), "w") as f:
            json.dump(req, f, indent=1)
    shutil.rmtree(final, ignore_errors=True)
    os.rename(tmp, final)
    return {"label": task["label"], "ran": True, "ok": ok}


def flatten(d, prefix=""):
    """A JSON object's leaves as {"a.b.0.c": value}."""
    out = {}
    items = d.items() if isinstance(d, dict) else enumerate(d)
    for k, v in items:
        key = f"{prefix}{k}"
        if isinstance(v, (dict, list)) and v:
            out.update(flatten(v, key + "."))
        else:
            out[key] = v
    return out


def lookup(tree, key):
    """A dotted key's value in a nested scenario, or KeyError."""
    for part in key.split("."):
        if not isinstance(tree, dict) or part not in tree:
            raise KeyError(key)
        tree = tree[part]
    return tree


def table(out, s, runs, requests):
    """results.csv: one row per run (requests: each run's, by label); returns the rows."""
    rows, figure_keys = [], {}
    # The columns of the keys set: the varied ones, the seeds, then the fixed ones.
    set_keys = dict.fromkeys([k for r in runs for k in r["vary"]] + (["seed", "plant.noise.seed"] if s.get("seeds")
                                                                     else []))
    for run in runs:
        d = os.path.join(out, "runs", run["label"])
        ok = complete(d, requests[run["label"]])
        try:
            with open(os.path.join(d, "scenario.yaml")) as f:
                resolved = yaml.safe_load(f) or {}
        except OSError:
            resolved = {}
        row = {"label": run["label"], "status": "ok" if ok else "failed"}
        if run["case"] is not None:
            row["case"] = run["case"]
        for kv in run["sets"]:
            k, _, v = kv.partition("=")
            set_keys.setdefault(k)
            try:
                row[k] = lookup(resolved, k)
            except KeyError:
                row[k] = v
        figures = flatten(read_json(os.path.join(d, "summary.json")) or {}) if ok else {}
        figure_keys.update(dict.fromkeys(figures))
        row.update(figures)
        row["run_dir"], row["log"] = d, os.path.join(d, "sweep.log")
        rows.append(row)
    keys = ["label", "status"] + (["case"] if s.get("cases") else []) + list(set_keys) + \
        [k for k in figure_keys if k not in set_keys] + ["run_dir", "log"]
    path = os.path.join(out, "results.csv")
    with open(path + ".tmp", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k) for k in keys})
    os.replace(path + ".tmp", path)
    return rows


def draw(out, s, runs, rows):
    """sweep.png: for one varied key, lines of each figure against it; for two, a heat map of each; means over the
    seeds (and cases) of the completed runs. Nothing for a sample or more keys."""
    vary = list(s.get("vary") or {})
    if len(vary) not in (1, 2):
        return None
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    names = s.get("figure") or FIGURE
    axes_values = [s["vary"][k] for k in vary]
    fig, axs = plt.subplots(1, len(names), figsize=(5.2 * len(names), 4), squeeze=False)
    for ax, name in zip(axs[0], names):
        grid = np.full([len(v) for v in axes_values], np.nan)
        for idx in itertools.product(*[range(len(v)) for v in axes_values]):
            vals = [r.get(name) for run, r in zip(runs, rows) if r["status"] == "ok" and
                    all(run["vary"][k] == axes_values[i][j] for i, (k, j) in enumerate(zip(vary, idx)))]
            vals = [float(v) for v in vals if isinstance(v, (int, float)) and not isinstance(v, bool)]
            grid[idx] = np.mean(vals) if vals else np.nan
        ticks = [[value_text(v) for v in vs] for vs in axes_values]
        if len(vary) == 1:
            ax.plot(range(len(ticks[0])), grid, "o-")
            ax.set_xticks(range(len(ticks[0])), ticks[0])
            ax.set_xlabel(vary[0])
            ax.set_ylabel(name)
        else:
            im = ax.imshow(grid.T, origin="lower", aspect="auto", cmap="viridis")
            for i, j in itertools.product(range(grid.shape[0]), range(grid.shape[1])):
                ax.text(i, j, "-" if np.isnan(grid[i, j]) else f"{grid[i, j]:.3g}", ha="center", va="center",
                        fontsize=7, bbox=dict(boxstyle="round", facecolor="white", alpha=0.7, linewidth=0))
            ax.set_xticks(range(len(ticks[0])), ticks[0])
            ax.set_yticks(range(len(ticks[1])), ticks[1])
            ax.set_xlabel(vary[0])
            ax.set_ylabel(vary[1])
            fig.colorbar(im, ax=ax, label=name)
        ax.set_title(f"{name} (mean over seeds)", fontsize=9)
    fig.tight_layout()
    path = os.path.join(out, "sweep.png")
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


class Progress:
    """done / running / failed and the time left, on stderr: one line redrawn on a terminal as runs start and end,
    else a line per run ended. Updated from the Dask client's event thread (a task started) and its main thread (a
    task ended)."""

    def __init__(self, total, skipped):
        self.total, self.skipped, self.done, self.failed = total, skipped, 0, 0
        self.running = {}  # worker thread: the label it runs (a start may be told before the previous end)
        self.t0 = time.monotonic()
        self.tty = sys.stderr.isatty()
        self.lock = threading.Lock()

    def started(self, event):
        with self.lock:
            self.running[event[1]["slot"]] = event[1]["label"]
            if self.tty:
                self.show()

    def ended(self, label, ok):
        with self.lock:
            self.running = {k: v for k, v in self.running.items() if v != label}
            self.done += ok
            self.failed += not ok
            self.show()

    def show(self):
        todo = self.total - self.skipped
        finished = self.done + self.failed
        elapsed = time.monotonic() - self.t0
        left = f"{elapsed / finished * (todo - finished):.0f} s" if finished else "?"
        width = 30
        bar = "#" * (width * finished // max(todo, 1))
        line = (f"sweep [{bar:<{width}}] {finished}/{todo}: {self.done} done, {len(self.running)} running, "
                f"{self.failed} failed; {elapsed:.0f} s, about {left} left")
        sys.stderr.write(("\r" + line + "\033[K") if self.tty else line + "\n")
        sys.stderr.flush()


def execute(tasks, workers, scheduler, progress):
    """The tasks on a Dask cluster: the one at `scheduler`, else a LocalCluster of `workers` processes; returns
    each task's result (or its error as a failed run)."""
    from distributed import Client, LocalCluster, as_completed
    cluster = None
    if scheduler:
        client = Client(scheduler)
    else:
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                               dashboard_address=None)
        client = Client(cluster)
    try:
        client.subscribe_topic(TOPIC, progress.started)
        futures = {client.submit(run_task, t, pure=False): t["label"] for t in tasks}
        results = []
        for fut in as_completed(futures):
            if fut.status == "finished":
                r = fut.result()
            else:  # e.g. KilledWorker: its workers died too often
                r = {"label": futures[fut], "ran": True, "ok": False, "error": repr(fut.exception())}
            progress.ended(r["label"], r["ok"])
            results.append(r)
        return results
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sweep")
    ap.add_argument("--orchestrator", default=os.path.join(ROOT, "build", "bin", "orchestrator"))
    ap.add_argument("--workers", type=int, default=os.cpu_count())
    ap.add_argument("--scheduler", help="a Dask scheduler's address, tcp://HOST:8786 (its workers share --out)")
    ap.add_argument("--out", help="the sweep's folder (default: runs/sweep-<name of the sweep file>)")
    a = ap.parse_args()
    try:
        s = load_sweep(a.sweep)
        runs = plan(s)
    except SweepError as e:
        print(f"sweep: bad sweep file: {e}", file=sys.stderr)
        return 2
    if a.workers < 1:
        ap.error("--workers: at least 1")
    name = os.path.splitext(os.path.basename(a.sweep))[0]
    out = os.path.abspath(a.out or os.path.join("runs", "sweep-" + name))
    os.makedirs(os.path.join(out, "runs"), exist_ok=True)
    orch = os.path.abspath(a.orchestrator)
    if not os.access(orch, os.X_OK):
        print(f"sweep: no orchestrator at {orch} (build first: bash scripts/build.sh)", file=sys.stderr)
        return 2
    shared = {"base_sha256": sha256_of(s["base"]), "build_sha256": build_sha256(orch)}
    requests = {r["label"]: request(s, r, orch, shared) for r in runs}
    tasks = [{"label": r["label"], "dir": os.path.join(out, "runs", r["label"]), "request": requests[r["label"]],
              "orchestrator": orch} for r in runs]
    todo = [t for t in tasks if not complete(t["dir"], t["request"])]
    progress = Progress(len(tasks), len(tasks) - len(todo))
    t0 = time.monotonic()
    results = execute(todo, a.workers, a.scheduler, progress) if todo else []
    if progress.tty and todo:
        sys.stderr.write("\n")
    for stale in os.listdir(os.path.join(out, "runs")):  # a killed worker's folder: no task runs any more
        if stale.startswith(".") and stale.endswith(".tmp"):
            shutil.rmtree(os.path.join(out, "runs", stale), ignore_errors=True)
    rows = table(out, s, runs, requests)
    figure = draw(out, s, runs, rows)
    failed = [r for r in rows if r["status"] != "ok"]
    ran = sum(1 for r in results if r["ran"])
    where = f"scheduler {a.scheduler}" if a.scheduler else f"{a.workers} local worker(s)"
    line = (f"sweep: {len(runs)} runs: {ran} ran, {len(runs) - len(todo)} already complete, {len(failed)} failed "
            f"({where}, {time.monotonic() - t0:.1f} s); table {os.path.join(out, 'results.csv')}"
            + (f", figure {figure}" if figure else ""))
    print(line)
    for r in failed:
        print(f"sweep: {r['label']} failed: {r['log']}", file=sys.stderr)
    with open(os.path.join(out, "sweep.log"), "a") as f:
        f.write(f"{time.strftime('%Y-%m-%d %H:%M:%S')} {' '.join(sys.argv[1:])}\n{line}\n")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
