#!/usr/bin/python3
"""Every performance goal beside its measured value, in one table (`orchestrator bench all`; docs/performance.md).

The goals are issue 17's:
  1. realtime at the paper's 60 Hz: no late command in a long run without a real-time priority; none with
     --rt-priority and a process spinning on one core; the tick start's jitter p99 under 1 ms; `bench rate`
     clean at 250 Hz or more;
  2. lockstep over DDS at 25x real time or more, and its wall time at most 2.2 times the in-process run's;
  3. the full lockstep tick at most 1.3 times its floor (the UDPv4 fan-out to four legs and back plus the
     in-process tick);
  4. the plant alone at 100x real time.

Each row is measured by a command of this project (printed beside it), one after the other in this invocation, so
that the ratios compare runs made on the same machine. Every run's share of the host's CPU stolen by the
hypervisor (`timing.host_cpu.steal_share` of its summary.json) is given beside it: on a virtual machine it, not
our code, decides whether a realtime run is clean (docs/performance.md, "Late commands follow the hypervisor's
steal").

The figures are recorded, never asserted: the exit status says only whether every row was measured (a row that
needs a privilege this process lacks, the real-time priority, says so and does not count as a failure).
"""
import argparse
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from doc_markers import write_between_markers  # noqa: E402

BEGIN, END = "<!-- bench all: begin -->", "<!-- bench all: end -->"


class Bench:
    def __init__(self, args):
        self.orc = args.orchestrator
        self.plant_bench = os.path.join(os.path.dirname(self.orc), "plant_bench")
        self.scenario = os.path.join(REPO, "scenarios", "flat.yaml")
        self.tmp = tempfile.mkdtemp(prefix="neuroloco_bench_all_")
        self.args = args
        self.missing = []  # rows that could not be measured

    def say(self, text):
        print(text, file=sys.stderr, flush=True)

    def command(self, argv, what):
        """Runs argv (progress on stderr), returns its stdout, or None if it failed."""
        self.say(f"bench all: {what}: {' '.join(os.path.relpath(a, REPO) if a.startswith(REPO) else a for a in argv)}")
        t0 = time.monotonic()
        p = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.say(f"bench all:   {time.monotonic() - t0:.0f} s, exit {p.returncode}")
        if p.returncode != 0:
            self.say(p.stdout[-2000:] + p.stderr[-2000:])
            return None
        return p.stdout

    def run(self, name, sets, timing="lockstep", mode="dds", rt_priority=0):
        """An `orchestrator run` of the flat scenario; its summary's timing section, or None."""
        out = os.path.join(self.tmp, name)
        argv = [self.orc, "run", self.scenario, "--mode", mode, "--timing", timing, "--out", out, "--no-figures"]
        if rt_priority:
            argv += ["--rt-priority", str(rt_priority)]
        for s in sets:
            argv += ["--set", s]
        if self.command(argv, name) is None:
            return None
        with open(os.path.join(out, "summary.json")) as f:
            timing_section = json.load(f)["timing"]
        shutil.rmtree(out, ignore_errors=True)
        return timing_section

    def realtime(self, name, duration, rt_priority=0, load=False):
        spinner = None
        if load:  # an ordinary process keeping one core busy, stopped by its id at the end
            spinner = subprocess.Popen([sys.executable, "-c", "while True: pass"])
        try:
            return self.run(name, [f"duration={duration}", f"hold_until={min(4.0, duration / 2)}"], "realtime",
                            rt_priority=rt_priority)
        finally:
            if spinner is not None:
                spinner.send_signal(signal.SIGKILL)
                spinner.wait()

    def latency(self):
        out = self.command([self.orc, "bench", "latency", "--samples", str(self.args.samples)], "bench latency")
        if out is None:
            return None

        def value(name):  # the number after a row's name (for the round trips, their p50)
            at = out.find(name)
            if at < 0:
                return None
            m = re.match(r"\s*([-+0-9.eE]+)", out[at + len(name):])
            return float(m.group(1)) if m else None
        return {"fan_udp": value("Fast DDS fan-out to 4 echoes, UDPv4"),
                "plant": value("in-process tick: the plant and the circuits"),
                "floor": value("floor: fan-out to 4 over UDPv4 (p50) + plant tick"),
                "full": value("full lockstep tick over DDS"),
                "ratio": value("full tick / floor")}

    def rate(self, rt_priority=0):
        argv = [self.orc, "bench", "rate", "--duration", str(self.args.rate_duration), "--steps", str(self.args.rate_steps)]
        if rt_priority:
            argv += ["--rt-priority", str(rt_priority)]
        out = self.command(argv, "bench rate" + (f" --rt-priority {rt_priority}" if rt_priority else ""))
        if out is None:
            return None
        m = re.search(r"highest rate without a late command: (\d+) Hz", out)
        if m:
            return float(m.group(1))
        return 0.0 if "no rate from" in out else None

    def plant(self):
        argv = [self.plant_bench, "--mode", "trot", "--seconds", str(self.args.plant_seconds), "--runs",
                str(self.args.plant_runs)]
        out = self.command(argv, "plant_bench")
        m = re.search(r"RTF median ([0-9.]+)x", out or "")
        return float(m.group(1)) if m else None

    def can_use_rt_priority(self):
        try:
            old = os.sched_getscheduler(0), os.sched_getparam(0)
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(1))
            os.sched_setscheduler(0, old[0], old[1])
            return True
        except PermissionError:
            return False


def steal_reported():
    """Whether this kernel accounts steal time at all: some guests (a paravirtualized kernel without a steal clock)
    report none, ever, and a run's 0 % then says nothing."""
    with open("/proc/stat") as f:
        fields = f.readline().split()
    return len(fields) > 8 and int(fields[8]) > 0


STEAL_REPORTED = steal_reported()


def steal(t):
    s = ((t or {}).get("host_cpu") or {}).get("steal_share")
    if s is None:
        return "-"
    return f"{100 * s:.0f} %" if STEAL_REPORTED or s > 0 else "not reported (no steal since boot)"


def mark(ok):
    return "-" if ok is None else ("yes" if ok else "**no**")


def measure(b):
    a = b.args
    rows = []  # (goal, target, measured, met, steal, how)

    def row(goal, target, value, ok, st, how, f="{:.0f}"):
        """value: the measured number (None: not measured), printed with f, or a string already formatted."""
        if value is None:
            b.missing.append(goal)
        text = "not measured" if value is None else (value if isinstance(value, str) else f.format(value))
        rows.append((goal, target, text, mark(ok), st, how))

    rt = b.realtime("realtime", a.realtime_duration)
    late = None if rt is None else rt.get("late_commands")
    row(f"realtime 60 Hz, {a.realtime_duration:.0f} s, no real-time priority: late commands", "0", late,
        None if late is None else late == 0, steal(rt),
        f"`orchestrator run scenarios/flat.yaml --timing realtime --set duration={a.realtime_duration:.0f}`")
    jit = None if rt is None else rt.get("tick_jitter_us_p99")
    row("realtime 60 Hz: tick start jitter p99", "< 1000 us", None if jit is None else f"{jit:.0f} us",
        None if jit is None else jit < 1000, steal(rt), "the same run")
    if b.can_use_rt_priority():
        rtl = b.realtime("realtime_fifo_load", a.realtime_duration, rt_priority=20, load=True)
        late = None if rtl is None else rtl.get("late_commands")
        row(f"realtime 60 Hz, {a.realtime_duration:.0f} s, `--rt-priority 20`, one core kept busy: late commands",
            "0", late, None if late is None else late == 0, steal(rtl),
            "the same with `--rt-priority 20`, beside a process spinning on one core")
    else:
        rows.append(("realtime 60 Hz, `--rt-priority 20`, one core kept busy: late commands", "0",
                     "not measured: SCHED_FIFO needs root or CAP_SYS_NICE", "-", "-", "-"))
    clean = b.rate()
    row("highest realtime rate without a late command", ">= 250 Hz", None if clean is None else f"{clean:.0f} Hz",
        None if clean is None else clean >= 250, "-", f"`orchestrator bench rate --duration {a.rate_duration:.0f}`")
    if a.smoke:
        # Not in the smoke run: under SCHED_FIFO the search's fastest runs (480-960 Hz, 41 s in all) keep both
        # cores busy, and in two suite runs (-j2) with it a test running beside it had a process's liveliness
        # lapse (a leg lost for a tick; a leg never alive at the simulator before tick 0).
        rows.append(("the same with `--rt-priority 20`", ">= 250 Hz", "not measured in --smoke", "-", "-", "-"))
    elif b.can_use_rt_priority():
        clean = b.rate(rt_priority=20)
        row("the same with `--rt-priority 20`", ">= 250 Hz", None if clean is None else f"{clean:.0f} Hz",
            None if clean is None else clean >= 250, "-",
            f"`orchestrator bench rate --duration {a.rate_duration:.0f} --rt-priority 20`")
    else:
        rows.append(("the same with `--rt-priority 20`", ">= 250 Hz",
                     "not measured: SCHED_FIFO needs root or CAP_SYS_NICE", "-", "-", "-"))

    d = f"duration={a.lockstep_duration:g}"
    held = f"hold_until={min(4.0, a.lockstep_duration / 2):g}"
    dds = b.run("lockstep_dds", [d, held])
    dds_off = b.run("lockstep_dds_unsecured", [d, held, "security.enabled=false"])
    inp = b.run("lockstep_inprocess", [d, held], mode="inprocess")
    rtf = lambda t: None if t is None else t.get("rtf")
    for t, what in ((dds, "secured (the default)"), (dds_off, "unsecured")):
        r = rtf(t)
        row(f"lockstep over DDS, {what}: real-time factor", ">= 25x", r, None if r is None else r >= 25, steal(t),
            f"`orchestrator run scenarios/flat.yaml --set {d}" + ("`" if t is dds else " --set security.enabled=false`"),
            "{:.1f}x")
        ratio = None if r is None or rtf(inp) is None else rtf(inp) / r
        row(f"lockstep over DDS, {what}: wall time / in-process wall time", "<= 2.2", ratio,
            None if ratio is None else ratio <= 2.2, steal(inp), "the same with `--mode inprocess`", "{:.2f}")
    lat = b.latency()
    ok = lat is not None and all(v is not None for v in lat.values())
    row("full lockstep tick / (UDPv4 fan-out to 4 + in-process tick)", "<= 1.3",
        f"{lat['ratio']:.2f} ({lat['full']:.0f} / ({lat['fan_udp']:.0f} + {lat['plant']:.0f}) us)" if ok else None,
        lat["ratio"] <= 1.3 if ok else None, "-", "`orchestrator bench latency` (unsecured 10 s runs)")
    p = b.plant()
    row("the plant alone, in one process: real-time factor", ">= 100x", p, None if p is None else p >= 100, "-",
        f"`plant_bench --mode trot --seconds {a.plant_seconds:g} --runs {a.plant_runs}`", "{:.1f}x")
    r = rtf(inp)
    row("the plant and the four circuits in one process: real-time factor", "(for scale)", r, None, steal(inp),
        f"`orchestrator run scenarios/flat.yaml --mode inprocess --set {d}`", "{:.1f}x")
    return rows


def table(rows, header):
    out = [header, "", "| goal | target | measured | met | CPU stolen by the host | measured with |",
           "|---|---|---|---|---|---|"]
    out += [f"| {g} | {t} | {v} | {m} | {s} | {h} |" for g, t, v, m, s, h in rows]
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--orchestrator", default=os.path.join(REPO, "build", "bin", "orchestrator"))
    ap.add_argument("--realtime-duration", type=float, default=600, help="seconds of each 60 Hz realtime run")
    ap.add_argument("--rate-duration", type=float, default=20, help="seconds of each run of `bench rate`")
    ap.add_argument("--rate-steps", type=int, default=3, help="`bench rate --steps`")
    ap.add_argument("--lockstep-duration", type=float, default=20, help="simulated seconds of each lockstep run")
    ap.add_argument("--samples", type=int, default=2000, help="round trips of each `bench latency` measurement")
    ap.add_argument("--plant-seconds", type=float, default=10)
    ap.add_argument("--plant-runs", type=int, default=3)
    ap.add_argument("--smoke", action="store_true", help="every row, from the shortest runs (a check that it runs)")
    ap.add_argument("--doc", help="also write the table between the markers of this markdown file")
    a = ap.parse_args()
    if a.smoke:
        a.realtime_duration, a.rate_duration, a.rate_steps, a.lockstep_duration = 6, 5, 0, 6
        a.samples, a.plant_seconds, a.plant_runs = 200, 1, 1
    if not os.access(a.orchestrator, os.X_OK):
        raise SystemExit(f"bench all: no orchestrator at {a.orchestrator} (build first: bash scripts/build.sh)")
    b = Bench(a)
    started = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    try:
        rows = measure(b)
    finally:
        shutil.rmtree(b.tmp, ignore_errors=True)
    header = (f"`orchestrator bench all{' --smoke' if a.smoke else ''}`, {started}, {os.cpu_count()} cores "
              f"({os.uname().release}):")
    lines = table(rows, header)
    print("\n".join(lines))
    if a.doc:
        # A blank line on each side of the table, as markdown wants it after the marker comment.
        write_between_markers(a.doc, BEGIN, END, "\n" + "\n".join(lines) + "\n", "bench all")
    if b.missing:
        print("bench all: not measured: " + "; ".join(b.missing), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
