#!/usr/bin/env bash
# Configures and builds everything into build/ (executables in build/bin/). Warnings are errors here.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DNEUROLOCO_WERROR=ON
cmake --build build -j"$(nproc)"
