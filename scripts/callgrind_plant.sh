#!/usr/bin/env bash
# Instructions per simulated second of the plant alone, under valgrind's callgrind.
# Runs plant_bench for a short and a longer simulated time and takes the difference, so the one-off set-up
# (URDF parsing, building the Simbody system) cancels out.
#   scripts/callgrind_plant.sh [build-dir] [mode: stand|trot]
set -euo pipefail
build="${1:-build}"
mode="${2:-stand}"
bench="$build/bin/plant_bench"
[[ -x "$bench" ]] || { echo "no $bench: build first (cmake --build $build)" >&2; exit 1; }
command -v valgrind >/dev/null || { echo "valgrind is not installed" >&2; exit 1; }
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
instructions() {  # simulated seconds -> total instructions (Ir) of the run
  valgrind --tool=callgrind --callgrind-out-file="$out/cg.$1" "$bench" --mode "$mode" --seconds "$1" --runs 1 \
    >/dev/null 2>"$out/log.$1"
  awk '/^(summary|totals):/ {print $2; exit}' "$out/cg.$1"
}
short=1 long=3
a=$(instructions $short)
b=$(instructions $long)
awk -v a="$a" -v b="$b" -v s="$short" -v l="$long" -v m="$mode" 'BEGIN {
  per = (b - a) / (l - s);
  printf "callgrind, %s: %.0f instructions for %g s, %.0f for %g s\n", m, a, s, b, l;
  printf "instructions per simulated second: %.3g (%.3g per 60 Hz control tick)\n", per, per / 60;
}'
