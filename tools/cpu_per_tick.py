#!/usr/bin/python3
"""CPU time per lockstep tick of each process of a DDS run (docs/performance.md, "A tick's CPU, process by process").

    tools/cpu_per_tick.py [--bin build/bin] [--duration 600] [--set KEY=VALUE]...

Runs `orchestrator run scenarios/flat.yaml` (unsecured unless a --set says otherwise, no figures) and samples, every
0.2 s until it ends, utime + stime of every thread of the orchestrator and of each process it started
(/proc/PID/task/*/stat). Prints each process's CPU time over the run divided by the run's ticks, their sum, and the
run's wall time per tick (summary.json): a sum above the wall time means the processes kept more than one core
busy. The start-up (discovery) is counted too; a long run makes it small.
"""
import argparse
import glob
import json
import os
import subprocess
import sys
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def cpu_ticks(pid):
    """utime + stime of every thread of pid, in clock ticks (0 once it is gone)."""
    total = 0
    for stat in glob.glob(f"/proc/{pid}/task/*/stat"):
        try:
            with open(stat) as f:
                fields = f.read().rsplit(")", 1)[1].split()
            total += int(fields[11]) + int(fields[12])
        except (OSError, IndexError, ValueError):
            pass
    return total


def name_of(pid):
    try:
        with open(f"/proc/{pid}/cmdline") as f:
            argv = f.read().split("\0")
    except OSError:
        return None
    name = os.path.basename(argv[0])
    return name + ("_" + argv[argv.index("--leg") + 1] if "--leg" in argv[:-1] else "")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--bin", default=os.path.join(REPO, "build", "bin"), help="the folder of the executables")
    ap.add_argument("--duration", type=float, default=600, help="simulated seconds of the run")
    ap.add_argument("--set", action="append", default=[], help="a scenario key, as for orchestrator run")
    a = ap.parse_args()
    orc = os.path.join(a.bin, "orchestrator")
    if not os.access(orc, os.X_OK):
        sys.exit(f"cpu_per_tick: no orchestrator in {a.bin} (build first, or give --bin)")
    out = os.path.join(tempfile.mkdtemp(prefix="neuroloco_cpu_"), "run")
    sets = ["security.enabled=false", f"duration={a.duration:g}"] + a.set
    argv = [orc, "run", os.path.join(REPO, "scenarios", "flat.yaml"), "--out", out, "--no-figures"]
    for s in sets:
        argv += ["--set", s]
    p = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    used = {}  # process name -> the most CPU seen (clock ticks)
    while p.poll() is None:
        children = subprocess.run(["pgrep", "-P", str(p.pid)], capture_output=True, text=True).stdout.split()
        for pid in [p.pid] + [int(c) for c in children]:
            name = name_of(pid)
            if name:
                used[name] = max(used.get(name, 0), cpu_ticks(pid))
        time.sleep(0.2)
    if p.returncode != 0:
        sys.exit(f"cpu_per_tick: the run failed ({p.returncode}): {p.stderr.read()[-1000:]}")
    with open(os.path.join(out, "summary.json")) as f:
        timing = json.load(f)["timing"]
    ticks = timing["ticks"]
    hz = os.sysconf("SC_CLK_TCK")
    print(f"{ticks} ticks; wall time per tick {1e6 * timing['wall_s'] / ticks:.1f} us; CPU per tick:")
    total = 0.0
    for name, t in sorted(used.items()):
        us = 1e6 * t / hz / ticks
        total += us
        print(f"  {name:24s} {us:8.1f} us")
    print(f"  {'all':24s} {total:8.1f} us")
    print(f"(run directory {out})")


if __name__ == "__main__":
    main()
