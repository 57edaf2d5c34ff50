#!/usr/bin/env bash
# The distributed loop against the in-process reference, measured in one session: runs the flat experiment
# N times over DDS (lockstep) and N times in-process, alternating, and prints each run's real-time factor, wall
# time, start-up and loop latency, the medians, and the ratio of the DDS wall time to the in-process one.
#   scripts/bench_loop.sh [build-dir] [runs] [extra orchestrator args...]
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
runs="${2:-3}"
shift $(( $# > 2 ? 2 : $# ))
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
for i in $(seq 1 "$runs"); do
  for mode in dds inprocess; do
    "$build/bin/orchestrator" run scenarios/flat.yaml --mode "$mode" --out "$out/$mode-$i" --no-figures "$@" >/dev/null
  done
done
/usr/bin/python3 - "$out" "$runs" <<'PY'
import json, statistics, sys
out, runs = sys.argv[1], int(sys.argv[2])
t = {m: [json.load(open(f"{out}/{m}-{i}/summary.json"))["timing"] for i in range(1, runs + 1)] for m in ("dds", "inprocess")}
for m in ("dds", "inprocess"):
    for i, x in enumerate(t[m], 1):
        print(f"{m:9s} run {i}: rtf {x['rtf']:6.1f}x  wall {x['wall_s']:6.3f} s  start-up {x['startup_s']:5.2f} s"
              + (f"  loop_us p50 {x['loop_us_p50']:7.0f}  p99 {x['loop_us_p99']:7.0f}  late {x['late_commands']}" if m == "dds" else ""))
med = lambda m, k: statistics.median(x[k] for x in t[m])
print(f"median: dds rtf {med('dds', 'rtf'):.1f}x, in-process rtf {med('inprocess', 'rtf'):.1f}x, "
      f"dds wall / in-process wall {med('dds', 'wall_s') / med('inprocess', 'wall_s'):.2f}, "
      f"loop_us p50 {med('dds', 'loop_us_p50'):.0f} p99 {med('dds', 'loop_us_p99'):.0f}")
PY
