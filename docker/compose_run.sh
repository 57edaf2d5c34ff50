#!/usr/bin/env bash
# One experiment in containers, start to end (docker/README.md):
#
#   docker/compose_run.sh [SCENARIO] [--fault|--no-fault] [--name NAME] [--set KEY=VALUE]... [--no-build]
#
# Makes the base image if it is missing (docker/make_base_image.sh), builds the image (cached), runs
# docker/compose.yaml under a compose project of its own (so that runs at the same time do not meet) with
#   up --abort-on-container-exit --exit-code-from orchestrator orchestrator
# with docker/fault.sh following the run when the scenario has `faults:` (--fault forces it, --no-fault
# leaves it out), with the links of the simulator and the legs impaired when the scenario (or --set impair=)
# has an `impair:` spec (NEUROLOCO_LINK_TRANSPORT=impaired and NEUROLOCO_IMPAIR in their containers), saves
# each container's log (and logs/exit_codes.txt: how each ended) into the run directory's logs/, and takes the project down (COMPOSE_PROJECT_NAME chooses the project's name).
# DDS Security (docs/security.md): the certificates are made with scripts/make_certs.sh into build/security
# (NEUROLOCO_CERTS chooses another folder), the same script as a native run's, and mounted read-only into every
# container, each process taking its own identity, with --set security.enabled=true (off by default).
# SCENARIO is a path relative to the repository (default scenarios/flat.yaml); the run directory is
# runs/NAME (default <scenario>-compose-<UTC time>; NEUROLOCO_RUNS moves the runs folder). Exits with the
# orchestrator's status.
set -euo pipefail
source "$(dirname "$0")/lib.sh"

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
    -*) echo "compose_run.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *) scenario=$1 ;;
  esac
  shift
done
[ -f "$repo_dir/$scenario" ] || { echo "compose_run.sh: no scenario file $scenario in $repo_dir" >&2; exit 2; }
[ ${#compose_cmd[@]} -gt 0 ] || { echo "compose_run.sh: neither docker-compose nor the docker compose plugin is installed" >&2; exit 2; }

t0=$(now_s)
say() { echo "compose_run.sh [+$(elapsed_since "$t0") s]: $*"; }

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

# DDS Security: off unless --set security.enabled=true (or 1, yes, on), as natively (docs/security.md).
secured=0
for a in "${orch_args[@]:-}"; do
  case "$a" in security.enabled=true|security.enabled=1|security.enabled=yes|security.enabled=on) secured=1 ;;
               security.enabled=*) secured=0 ;; esac
done
# A run that restarts a process (docker/fault.sh) runs unsecured, as natively (docs/security.md): a process
# restarted into a running secured run stalled it in Fast DDS 2.9.1.
if [ "$fault" = yes ] && [ "$secured" = 1 ]; then
  secured=0
  orch_args+=(--set security.enabled=false)
fi
export NEUROLOCO_CERTS=${NEUROLOCO_CERTS:-$repo_dir/build/security}
if [ "$secured" = 1 ]; then
  bash "$repo_dir/scripts/make_certs.sh" "$NEUROLOCO_CERTS"
  export NEUROLOCO_CONTAINER_SECURITY_DIR=/certs
else
  mkdir -p "$NEUROLOCO_CERTS"  # mounted all the same, unused
  export NEUROLOCO_CONTAINER_SECURITY_DIR=""
fi

if [ "$build" -eq 1 ]; then
  bash "$docker_dir/make_base_image.sh" --tag "${BASE_IMAGE:-debian:bookworm}"
  say "building the image ${NEUROLOCO_IMAGE:-neuroloco:latest} (docker/Dockerfile)"
  tb=$(now_s)
  compose build -q simulator
  say "image built in $(elapsed_since "$tb") s"
fi

# A project of its own (COMPOSE_PROJECT_NAME if the caller chose one): its containers, network and volumes are
# named after it and taken down with it.
if [ -z "${COMPOSE_PROJECT_NAME:-}" ]; then
  COMPOSE_PROJECT_NAME=$(echo "neuroloco_${name:-run}_$$_$(date +%s)" | tr 'A-Z' 'a-z' | tr -c 'a-z0-9_\n-' '_')
fi
export COMPOSE_PROJECT_NAME
project=$COMPOSE_PROJECT_NAME
[ -n "$name" ] || name="$(basename "$scenario" .yaml)-compose-$(date -u +%Y%m%d-%H%M%S)"
runs=$(runs_dir)
run="$runs/$name"
if [ -e "$run" ]; then echo "compose_run.sh: $run exists already" >&2; exit 2; fi
export SCENARIO=$scenario RUN_NAME=$name NEUROLOCO_RUNS=$runs NEUROLOCO_USER="$(id -u):$(id -g)"
ORCH_ARGS=$(printf '%q ' "${orch_args[@]:-}")
ORCH_ARGS=${ORCH_ARGS% }
[ ${#orch_args[@]} -gt 0 ] || ORCH_ARGS=""
export ORCH_ARGS

fault_pid=""
finish() {
  local rc=$?
  trap - EXIT INT TERM
  if [ -n "$fault_pid" ]; then kill "$fault_pid" 2>/dev/null || true; wait "$fault_pid" 2>/dev/null || true; fi
  if [ -d "$run" ]; then
    # Each container's log, named as a native run names its children's, and how each container ended (the six
    # leave on the orchestrator's STOP: give them a moment).
    mkdir -p "$run/logs"
    local s id i
    for i in $(seq 50); do [ -z "$(running_containers)" ] && break; sleep 0.1; done
    : >"$run/logs/exit_codes.txt"
    for s in simulator body_reflex leg_rf leg_rh leg_lf leg_lh orchestrator; do
      id=$(container_of "$s")
      [ -n "$id" ] || continue
      docker logs "$id" >"$run/logs/$(process_of "$s").log" 2>&1 || true
      docker inspect -f "$(process_of "$s") {{.State.Status}} {{.State.ExitCode}}" "$id" \
        >>"$run/logs/exit_codes.txt" 2>/dev/null || true
    done
    say "containers: $(awk '{ printf "%s%s=%s", (NR > 1 ? " " : ""), $1, ($2 == "exited" ? $3 : $2) }' "$run/logs/exit_codes.txt")"
  fi
  compose down --volumes --remove-orphans --timeout 5 >/dev/null 2>&1 || true
  say "project $project taken down"
  exit "$rc"
}
trap finish EXIT
trap 'exit 130' INT TERM

say "project $project: $scenario${ORCH_ARGS:+ ($ORCH_ARGS)}, run directory $run$([ "$fault" = yes ] && echo ', with fault.sh')$([ -n "$impair" ] && echo ", links impaired ($impair)")$([ "$secured" = 1 ] && echo ", DDS Security on ($NEUROLOCO_CERTS)" || echo ", DDS Security off")"
if [ "$fault" = yes ]; then
  bash "$docker_dir/fault.sh" watch --run "$run" &
  fault_pid=$!
fi
tr=$(now_s)
set +e
up_options=()
[ -t 1 ] || up_options+=(--no-color)
compose up "${up_options[@]}" --abort-on-container-exit --exit-code-from orchestrator orchestrator
rc=$?
set -e
say "compose run ended with status $rc after $(elapsed_since "$tr") s"
if [ -n "$fault_pid" ]; then wait "$fault_pid" 2>/dev/null || true; fault_pid=""; fi
echo "run directory: $run"
exit "$rc"
