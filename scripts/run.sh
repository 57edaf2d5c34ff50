#!/usr/bin/env bash
# The main job: installs what is needed (Debian packages), builds, and runs the main experiment, writing a run
# directory with figures under runs/.
#
# Until the distributed loop exists (issue 4) the main job runs what exists: one leg's neural circuit
# open-loop (no robot, no DDS), held and then loaded by a synthetic rhythm, with its figure.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
run_dir="runs/open_loop-$(date -u +%Y%m%d-%H%M%S)"
build/bin/leg_open_loop --out "$run_dir" "$@"
/usr/bin/python3 tools/plot_open_loop.py "$run_dir/open_loop.csv"
echo "main job: run directory $run_dir (figure: $run_dir/figures/open_loop.png)"
