#!/usr/bin/env bash
# The main job: installs what is needed (Debian packages), builds, and runs the flat-terrain experiment
# (scenarios/flat.yaml) distributed over DDS: the simulator, the body reflex and four leg controllers as six
# processes, started and recorded by the orchestrator. The run directory, with its figures, is written under
# runs/. Extra arguments go to `orchestrator run` (for example --set controller.MI=0.05, --mode inprocess).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
exec build/bin/orchestrator run scenarios/flat.yaml "$@"
