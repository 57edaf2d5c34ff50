#!/usr/bin/env bash
# The test command: installs what is needed (Debian packages), builds, and runs the whole suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
ctest --test-dir build --output-on-failure --timeout 600 -j"$(nproc)"
