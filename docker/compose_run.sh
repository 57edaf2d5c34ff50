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
# container, each process taking its own identity (on by default; --set security.enabled=false runs unsecured).
# SCENARIO is a path relative to the repository (default scenarios/flat.yaml); the run directory is
# runs/NAME (default <scenario>-compose-<UTC time>; NEUROLOCO_RUNS moves the runs folder). Exits with the
# orchestrator's status.
set -euo pipefail
source "$(dirname "$0")/lib.sh"

parse_run_args compose_run.sh "$@"
[ ${#compose_cmd[@]} -gt 0 ] || { echo "compose_run.sh: neither docker-compose nor the docker compose plugin is installed" >&2; exit 2; }

t0=$(now_s)
say() { echo "compose_run.sh [+$(elapsed_since "$t0") s]: $*"; }

resolve_run_options compose

[ "$build" -eq 0 ] || build_image

# A project of its own (COMPOSE_PROJECT_NAME if the caller chose one): its containers, network and volumes are
# named after it and taken down with it.
if [ -z "${COMPOSE_PROJECT_NAME:-}" ]; then
  COMPOSE_PROJECT_NAME=$(echo "neuroloco_${name:-run}_$$_$(date +%s)" | tr 'A-Z' 'a-z' | tr -c 'a-z0-9_\n-' '_')
fi
export COMPOSE_PROJECT_NAME
project=$COMPOSE_PROJECT_NAME
export_run_env compose_run.sh compose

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
