#!/usr/bin/env bash
# One experiment on a Docker Swarm, start to end (docker/README.md, "Across hosts with Docker Swarm"):
#
#   docker/swarm_run.sh [SCENARIO] [--fault|--no-fault] [--name NAME] [--set KEY=VALUE]... [--no-build]
#
# The options are compose_run.sh's. Run it on a manager of the swarm. When this engine is in no swarm, a swarm of
# this node alone is made first (`docker swarm init`; NEUROLOCO_SWARM_ADDR is the address it advertises, else
# Docker chooses, else the address of the default route) and kept afterwards, unless NEUROLOCO_SWARM_LEAVE=1,
# which leaves it again at the end (as the test does).
#   1. Builds the image as compose_run.sh does (--no-build skips it). Every node needs the image: with several
#      nodes, load it on each (`docker save neuroloco:latest | ssh NODE docker load`), or set NEUROLOCO_IMAGE
#      to one in a registry the nodes reach.
#   2. Places the legs: each leg runs on the node labelled neuroloco.leg.<LEG>=yes. A leg that no node is
#      labelled for is given one, round robin over the ready nodes by host name, so that each leg has a host of
#      its own when there are four nodes or more; labels already set are kept (a placement chosen by hand).
#   3. Deploys docker/stack.yaml as the stack NEUROLOCO_STACK (default nl_<pid>_<time>), follows the
#      orchestrator's log, with docker/fault.sh when the scenario has `faults:` (kills the process's container at
#      `fault_due`; Swarm starts a new task), until the orchestrator's task has ended.
#   4. Saves each service's log (logs/<process>.log: every task of it), every task's end
#      (logs/exit_codes.txt: `process state exit-code` per task, oldest first) and the tasks' table
#      (logs/tasks.txt) into the run directory, and removes the stack.
# The run directory is runs/NAME (default <scenario>-swarm-<UTC time>; NEUROLOCO_RUNS moves the runs folder), on
# this node. Exits with the orchestrator's status (1 when its task did not run).
set -euo pipefail
source "$(dirname "$0")/lib.sh"

parse_run_args swarm_run.sh "$@"
t0=$(now_s)
say() { echo "swarm_run.sh [+$(elapsed_since "$t0") s]: $*"; }
docker info >/dev/null 2>&1 || { echo "swarm_run.sh: no Docker engine answers (docker info failed)" >&2; exit 2; }

# 1. The swarm.
made_swarm=0
if [ "$(docker info -f '{{.Swarm.LocalNodeState}}')" != active ]; then
  swarm_init
  made_swarm=1
  say "made a swarm of this node alone ($(docker info -f '{{.Swarm.NodeAddr}}'))"
fi
[ "$(docker info -f '{{.Swarm.ControlAvailable}}')" = true ] ||
  { echo "swarm_run.sh: this node is not a manager of its swarm: run it on a manager (docker node ls there)" >&2; exit 2; }

resolve_run_options swarm
[ "$build" -eq 0 ] || build_image

# 2. The legs' nodes.
nodes=$(docker node ls --format '{{.Hostname}} {{.ID}} {{.Status}} {{.Availability}}' | awk '$3 == "Ready" && $4 == "Active" { print $1, $2 }' | sort)
count=$(echo "$nodes" | grep -c . || true)
[ "$count" -gt 0 ] || { echo "swarm_run.sh: the swarm has no ready and active node" >&2; exit 2; }
i=0
for leg in RF RH LF LH; do
  labelled=$(docker node ls -q --filter "node.label=neuroloco.leg.$leg=yes")
  if [ -z "$labelled" ]; then
    node=$(echo "$nodes" | sed -n "$((i % count + 1))p" | cut -d' ' -f2)
    docker node update --label-add "neuroloco.leg.$leg=yes" "$node" >/dev/null
    labelled=$node
  fi
  i=$((i + 1))
  placement+="$leg: $(docker node inspect -f '{{.Description.Hostname}}' $labelled | paste -sd,) "
done
say "$count node(s); the legs on ${placement% }"
[ "$count" -eq 1 ] || say "every node needs the image ${NEUROLOCO_IMAGE:-neuroloco:latest} (docker/README.md)"

# 3. The stack.
stack=${NEUROLOCO_STACK:-nl_$$_$(date +%s)}
export NEUROLOCO_STACK=$stack
export_run_env swarm_run.sh swarm

fault_pid=""
log_pid=""
finish() {
  local rc=$?
  trap - EXIT INT TERM
  [ -z "$fault_pid" ] || { kill "$fault_pid" 2>/dev/null || true; wait "$fault_pid" 2>/dev/null || true; }
  [ -z "$log_pid" ] || { kill "$log_pid" 2>/dev/null || true; wait "$log_pid" 2>/dev/null || true; }
  if [ -d "$run" ]; then
    mkdir -p "$run/logs"
    local s i running
    # The six leave on the orchestrator's STOP: give them a moment.
    for i in $(seq 100); do
      running=$(docker ps -q --filter "label=com.docker.stack.namespace=$stack" --filter status=running |
                  xargs -r docker inspect -f '{{index .Config.Labels "com.docker.swarm.service.name"}}' |
                  grep -v "_discovery$" || true)
      [ -z "$running" ] && break
      sleep 0.1
    done
    : >"$run/logs/exit_codes.txt"
    docker stack ps --no-trunc "$stack" >"$run/logs/tasks.txt" 2>&1 || true
    for s in simulator body_reflex leg_rf leg_rh leg_lf leg_lh orchestrator discovery; do
      docker service logs --raw "${stack}_$s" >"$run/logs/$(process_of "$s").log" 2>&1 || true
      docker service ps -q --no-trunc "${stack}_$s" 2>/dev/null |
        xargs -r docker inspect -f "{{.CreatedAt.Format \"2006-01-02T15:04:05.000000000\"}} $(process_of "$s") {{.Status.State}} {{.Status.ContainerStatus.ExitCode}}" |
        sort | cut -d' ' -f2- >>"$run/logs/exit_codes.txt" || true
    done
    say "tasks: $(awk '$1 != "discovery" { printf "%s%s=%s", (NR > 1 ? " " : ""), $1, ($2 == "complete" || $2 == "failed" ? $3 : $2) }' "$run/logs/exit_codes.txt")"
  fi
  docker stack rm "$stack" >/dev/null 2>&1 || true
  # stack rm returns at once: wait (up to 60 s) until its containers and its network are gone.
  for i in $(seq 600); do
    [ -z "$(docker ps -aq --filter "label=com.docker.stack.namespace=$stack")" ] &&
      [ -z "$(docker network ls -q --filter "label=com.docker.stack.namespace=$stack")" ] && break
    sleep 0.1
  done
  say "stack $stack removed"
  if [ "$made_swarm" = 1 ] && [ "${NEUROLOCO_SWARM_LEAVE:-0}" = 1 ]; then
    docker swarm leave --force >/dev/null 2>&1 || true
    say "left the swarm made for this run"
  fi
  exit "$rc"
}
trap finish EXIT
trap 'exit 130' INT TERM

say "stack $stack: $scenario${ORCH_ARGS:+ ($ORCH_ARGS)}, run directory $run$([ "$fault" = yes ] && echo ', with fault.sh')$([ -n "$impair" ] && echo ", links impaired ($impair)")$([ "$secured" = 1 ] && echo ", DDS Security on ($NEUROLOCO_CERTS)" || echo ", DDS Security off")"
docker stack deploy -c "$docker_dir/stack.yaml" "$stack" 2>&1 | grep -v "^Creating\|could not be accessed on a registry\|access the image independently\|possibly leading to different nodes" || true
[ -n "$(task_of orchestrator)" ] || { echo "swarm_run.sh: the stack $stack has no orchestrator service" >&2; exit 1; }
if [ "$fault" = yes ]; then
  bash "$docker_dir/fault.sh" watch --run "$run" --stack "$stack" &
  fault_pid=$!
fi
docker service logs --follow --raw "${stack}_orchestrator" 2>/dev/null &
log_pid=$!

# The orchestrator's task: until it has ended (complete, failed, rejected or shut down).
tr=$(now_s)
state=""
while true; do
  task=$(task_of orchestrator)
  state=$(docker inspect -f '{{.Status.State}}' "$task" 2>/dev/null || echo gone)
  case "$state" in complete|failed|rejected|shutdown|orphaned|remove|gone) break ;; esac
  sleep 0.5
done
rc=$(docker inspect -f '{{.Status.ContainerStatus.ExitCode}}' "$task" 2>/dev/null || echo 1)
case "$state" in complete|failed) ;; *) say "the orchestrator's task ended $state: $(docker inspect -f '{{.Status.Err}}' "$task" 2>/dev/null)"; rc=1 ;; esac
sleep 1  # the log's last lines
say "the orchestrator's task ended $state with status $rc after $(elapsed_since "$tr") s"
if [ -n "$fault_pid" ]; then wait "$fault_pid" 2>/dev/null || true; fault_pid=""; fi
echo "run directory: $run"
exit "$rc"
