#!/usr/bin/env bash
# Runs the built test suite again and again under load, to show it has no flaky test: RUNS times in a row
# (default 10) `ctest -j2`, while a CPU-bound process keeps one core busy. Stops at the first failing run and
# keeps its log; prints how many runs passed in a row. Extra arguments go to ctest (for example -E compose_e2e
# to leave out the Docker test, or -L replay).
#
#   bash scripts/build.sh && bash scripts/test_loop.sh [RUNS] [CTEST_ARGS...]
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-10}
shift || true
[ -f build/CTestTestfile.cmake ] || { echo "test_loop: no build/; run scripts/build.sh first" >&2; exit 1; }
case $runs in '' | *[!0-9]*) echo "test_loop: RUNS must be a number, not '$runs'" >&2; exit 2 ;; esac
logs=build/test_loop
mkdir -p "$logs"

# The load: one busy process, started here and stopped by its pid however the script ends.
/usr/bin/python3 -c 'while True: pass' &
load=$!
trap 'kill "$load" 2>/dev/null || true' EXIT

passed=0
for ((i = 1; i <= runs; i++)); do
  start=$(date +%s)
  if ctest --test-dir build --output-on-failure --timeout 600 -j2 "$@" > "$logs/run_$i.log" 2>&1; then
    passed=$((passed + 1))
    echo "test_loop: run $i of $runs passed ($(($(date +%s) - start)) s; $(grep -oE '[0-9]+% tests passed, [0-9]+ tests failed out of [0-9]+' "$logs/run_$i.log" || true))"
  else
    echo "test_loop: run $i of $runs FAILED ($(($(date +%s) - start)) s); log: $logs/run_$i.log" >&2
    grep -E '^\s*[0-9]+ - |\*\*\*Failed|Failed  ' "$logs/run_$i.log" >&2 || true
    echo "test_loop: $passed of $runs passed in a row" >&2
    exit 1
  fi
done
echo "test_loop: $passed of $runs passed in a row, with one core kept busy"
