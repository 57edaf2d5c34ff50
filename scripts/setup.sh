#!/usr/bin/env bash
# Installs every build, test and run dependency from Debian bookworm's packages. Safe to run twice.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools   # Fast DDS 2.9, its IDL generator and CLI
  libeigen3-dev
  libsimbody-dev                                             # Simbody 3.7 (physics)
  liburdfdom-dev                                             # URDF parser
  libgtest-dev                                               # tests
  libyaml-cpp-dev libcli11-dev                               # scenario files, command lines
  python3 python3-matplotlib python3-numpy python3-yaml      # analysis and figures
  python3-distributed                                        # Dask distributed: orchestrator sweep (docs/sweeps.md)
  libjs-three                                                # three.js, inlined into the 3-D replay page
  valgrind                                                   # instruction counts (callgrind)
  openssl                                                    # DDS Security certificates (scripts/make_certs.sh)
)
# The replay page's tests and its video: a headless browser and an encoder. NEUROLOCO_NO_BROWSER=1 leaves them
# out (docker/Dockerfile: the image runs experiments, and writes the pages without them).
if [ "${NEUROLOCO_NO_BROWSER:-0}" != 1 ]; then packages+=(chromium python3-websocket ffmpeg); fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi

echo "setup: apt-get update, then installing ${#packages[@]} packages (already installed ones are kept)"
"${sudo_cmd[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${packages[@]}" >/dev/null
echo "setup: done"
