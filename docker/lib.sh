# Shared by docker/compose_run.sh, docker/fault.sh and tests/docker/test_compose.sh (sourced, not run).
# shellcheck shell=bash

docker_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo_dir=$(dirname "$docker_dir")
compose_file="$docker_dir/compose.yaml"

# The compose project: COMPOSE_PROJECT_NAME, else compose's own default for this file (its folder's name).
project=${COMPOSE_PROJECT_NAME:-docker}

# The compose command: docker-compose (Debian's 1.29) where it is installed, else the `docker compose` plugin.
compose_cmd=()
if command -v docker-compose >/dev/null 2>&1; then
  compose_cmd=(docker-compose)
elif docker compose version >/dev/null 2>&1; then
  compose_cmd=(docker compose)
fi

compose() {
  if [ ${#compose_cmd[@]} -eq 0 ]; then
    echo "neither docker-compose nor the docker compose plugin is installed" >&2
    return 127
  fi
  "${compose_cmd[@]}" -f "$compose_file" -p "$project" "$@"
}

# A Docker Swarm stack's name (docker/stack.yaml, docker/swarm_run.sh), when the containers are its tasks rather
# than a compose project's.
stack=${NEUROLOCO_STACK:-}

# The container of a service of the project (running or not), by the labels both compose versions set; of a
# stack's service, its running task's container on this node, else its newest.
container_of() {
  if [ -n "$stack" ]; then
    local f=(--filter "label=com.docker.stack.namespace=$stack" --filter "label=com.docker.swarm.service.name=${stack}_$1")
    local ids
    ids=$(docker ps -q "${f[@]}")
    [ -n "$ids" ] || ids=$(docker ps -aq "${f[@]}")
    echo "${ids%%$'\n'*}"
    return
  fi
  docker ps -aq --filter "label=com.docker.compose.project=$project" --filter "label=com.docker.compose.service=$1" |
    head -n 1
}
# A stack's service: its newest task's id ("" if it has none yet).
task_of() { docker service ps -q --no-trunc "${stack}_$1" 2>/dev/null | head -n 1; }
# The project's running containers.
running_containers() { docker ps -q --filter "label=com.docker.compose.project=$project"; }

# The host folder of the run directories, as compose.yaml mounts it: NEUROLOCO_RUNS (a relative path is
# relative to docker/, as compose reads it), else the repository's runs/.
runs_dir() {
  local d=${NEUROLOCO_RUNS:-../runs}
  case "$d" in /*) ;; *) d="$docker_dir/$d" ;; esac
  mkdir -p "$d"
  (cd "$d" && pwd)
}

# Process names (events.csv, run/status) to compose services and back: leg_RF <-> leg_rf.
service_of() {
  case "$1" in
    simulator|body_reflex) echo "$1" ;;
    leg_RF|leg_RH|leg_LF|leg_LH) echo "${1,,}" ;;
    RF|RH|LF|LH) echo "leg_${1,,}" ;;
    leg_rf|leg_rh|leg_lf|leg_lh) echo "$1" ;;
    *) return 1 ;;
  esac
}
process_of() {
  case "$1" in
    leg_rf|leg_rh|leg_lf|leg_lh) echo "leg_${1#leg_}" | sed 's/_\(..\)$/_\U\1/' ;;
    *) echo "$1" ;;
  esac
}

# Seconds since the epoch with a fraction, for elapsed times.
now_s() { date +%s.%N; }
elapsed_since() { awk -v a="$1" -v b="$(now_s)" 'BEGIN { printf "%.1f", b - a }'; }

# The options compose_run.sh and swarm_run.sh share (their --help): sets scenario, fault (auto, yes or no), name,
# build (1 or 0) and orch_args (the --set options for the orchestrator).
parse_run_args() {  # script name, arguments...
  local me=$1
  shift
  scenario=scenarios/flat.yaml
  fault=auto
  name=""
  build=1
  orch_args=()
  while [ $# -gt 0 ]; do
    case "$1" in
      --fault) fault=yes ;;
      --no-fault) fault=no ;;
      --name) name=$2; shift ;;
      --set) orch_args+=(--set "$2"); shift ;;
      --no-build) build=0 ;;
      -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
      -*) echo "$me: unknown option '$1' (see --help)" >&2; exit 2 ;;
      *) scenario=$1 ;;
    esac
    shift
  done
  [ -f "$repo_dir/$scenario" ] || { echo "$me: no scenario file $scenario in $repo_dir" >&2; exit 2; }
}

# The scenario's faults (a `faults:` key with at least one entry, in the file or the files it builds on) decide
# whether fault.sh runs; the orchestrator resolves the scenario itself.
has_faults() {
  local f=$1 base
  grep -Eq '^faults:[[:space:]]*($|\[[[:space:]]*[^][:space:]])' "$f" && return 0
  grep -Eq '^faults:' "$f" && return 1  # faults: [] (or null) overrides any base
  base=$(sed -n 's/^base:[[:space:]]*\([^#[:space:]]*\).*/\1/p' "$f")
  [ -n "$base" ] && [ -f "$(dirname "$f")/$base" ] && has_faults "$(dirname "$f")/$base"
}
# The scenario's impair spec (--set impair= wins over the file, the file over its base): the containers of the
# simulator and the legs are started with it, as a native run starts those processes.
impair_of() {
  local f=$1 base line
  line=$(grep -E '^impair:' "$f" | tail -1 || true)
  if [ -n "$line" ]; then
    line=${line#impair:}
    line=${line%%#*}
    echo "$line" | sed -e 's/^[[:space:]]*//' -e 's/[[:space:]]*$//' -e "s/^[\"']//" -e "s/[\"']\$//"
    return
  fi
  base=$(sed -n 's/^base:[[:space:]]*\([^#[:space:]]*\).*/\1/p' "$f")
  [ -n "$base" ] && [ -f "$(dirname "$f")/$base" ] && impair_of "$(dirname "$f")/$base"
  return 0
}

# What a run in containers needs besides the orchestrator's options, from the scenario and --set: the impaired
# links (impair, NEUROLOCO_LINK_TRANSPORT and NEUROLOCO_IMPAIR), whether docker/fault.sh follows the run (fault),
# and DDS Security (secured, NEUROLOCO_CERTS, NEUROLOCO_CONTAINER_SECURITY_DIR). The argument is the kind of run:
# compose (secured by default) or swarm (never secured: see below).
resolve_run_options() {  # compose or swarm
  local a
  impair=$(impair_of "$repo_dir/$scenario")
  for a in "${orch_args[@]:-}"; do
    case "$a" in impair=*) impair=${a#impair=} ;; esac
  done
  if [ -n "$impair" ]; then
    export NEUROLOCO_LINK_TRANSPORT=impaired NEUROLOCO_IMPAIR=$impair
  else
    export NEUROLOCO_LINK_TRANSPORT="" NEUROLOCO_IMPAIR=""
  fi

  if [ "$fault" = auto ]; then
    if has_faults "$repo_dir/$scenario" || printf '%s\n' "${orch_args[@]:-}" | grep -q '^faults='; then fault=yes; else fault=no; fi
  fi

  # DDS Security: on unless --set security.enabled=false (or 0, no, off), as natively (docs/security.md).
  secured=1
  for a in "${orch_args[@]:-}"; do
    case "$a" in security.enabled=false|security.enabled=0|security.enabled=no|security.enabled=off) secured=0 ;;
                 security.enabled=*) secured=1 ;; esac
  done
  # A Swarm's processes discover one another through a Discovery Server (docker/stack.yaml), which Fast DDS
  # secures only since 2.10.0 (Debian bookworm has 2.9.1; docker/README.md): a Swarm run is not secured.
  if [ "${1:-compose}" = swarm ] && [ "$secured" = 1 ]; then
    secured=0
    orch_args+=(--set security.enabled=false)
  fi
  # A run that restarts a process (docker/fault.sh) is secured too: the containers discover by unicast alone
  # (docker/compose.yaml), with which a process restarted into a secured run survives (docs/security.md).
  export NEUROLOCO_CERTS=${NEUROLOCO_CERTS:-$repo_dir/build/security}
  if [ "$secured" = 1 ]; then
    bash "$repo_dir/scripts/make_certs.sh" "$NEUROLOCO_CERTS"
    export NEUROLOCO_CONTAINER_SECURITY_DIR=/certs
  else
    mkdir -p "$NEUROLOCO_CERTS"  # mounted all the same, unused
    export NEUROLOCO_CONTAINER_SECURITY_DIR=""
  fi
}

# The base image (docker/make_base_image.sh) and the image (cached), as compose builds it; say() is the caller's.
build_image() {
  local tb
  bash "$docker_dir/make_base_image.sh" --tag "${BASE_IMAGE:-debian:bookworm}"
  say "building the image ${NEUROLOCO_IMAGE:-neuroloco:latest} (docker/Dockerfile)"
  tb=$(now_s)
  compose build -q simulator
  say "image built in $(elapsed_since "$tb") s"
}

# The run directory (run, under runs) and what the orchestrator's container is given of it: SCENARIO,
# RUN_NAME, NEUROLOCO_RUNS, NEUROLOCO_USER (this user, so that the run directory is this user's) and ORCH_ARGS
# (orch_args as shell words). The name defaults to <scenario>-<kind>-<UTC time>.
export_run_env() {  # script name, kind (compose or swarm)
  [ -n "$name" ] || name="$(basename "$scenario" .yaml)-$2-$(date -u +%Y%m%d-%H%M%S)"
  runs=$(runs_dir)
  run="$runs/$name"
  if [ -e "$run" ]; then echo "$1: $run exists already" >&2; exit 2; fi
  export SCENARIO=$scenario RUN_NAME=$name NEUROLOCO_RUNS=$runs NEUROLOCO_USER="$(id -u):$(id -g)"
  ORCH_ARGS=$(printf '%q ' "${orch_args[@]:-}")
  ORCH_ARGS=${ORCH_ARGS% }
  [ ${#orch_args[@]} -gt 0 ] || ORCH_ARGS=""
  export ORCH_ARGS
}

# A swarm of this node alone (docker swarm init), advertised on NEUROLOCO_SWARM_ADDR, else where Docker chooses,
# else on the address of the default route (Docker refuses to choose between several interfaces).
swarm_init() {
  local addr=${NEUROLOCO_SWARM_ADDR:-}
  if [ -z "$addr" ]; then
    docker swarm init >/dev/null 2>&1 && return 0
    addr=$(ip -4 route show default 2>/dev/null | sed -n 's/.* dev \([^ ]*\).*/\1/p' | head -n 1 |
             xargs -r ip -4 -o addr show dev | awk '{ sub(/\/.*/, "", $4); print $4; exit }')
    [ -n "$addr" ] || addr=$(ip -4 -o addr show scope global | awk '{ sub(/\/.*/, "", $4); print $4; exit }')
    [ -n "$addr" ] || { echo "no address to advertise a swarm on: set NEUROLOCO_SWARM_ADDR" >&2; return 1; }
  fi
  docker swarm init --advertise-addr "$addr" >/dev/null
}
