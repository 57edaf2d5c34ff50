#!/usr/bin/env bash
# Fault injection from the host into a compose run (docker/compose.yaml).
#
#   docker/fault.sh [watch] [--run DIR] [--project NAME]
#       Follows the run directory's events.csv (DIR, or else the first run directory that appears under the
#       runs folder after this starts) and acts on the simulator's events: `fault_due,<process>` kills the
#       service's container (SIGKILL, as `docker-compose kill` does), `restart_due,<process>` starts it again
#       (as `docker-compose start`: a fresh process in the same container). Ends when the orchestrator's
#       container has exited.
#       With --stack NAME (or NEUROLOCO_STACK) the containers are the tasks of a Docker Swarm stack
#       (docker/stack.yaml): the kill is the same, and the start is Swarm's own: at `restart_due` this waits for
#       the new task's container that Swarm started in place of the killed one and records it as `rescheduled`.
#       The container must run on this node (a kill on another node is reported, not done).
#   docker/fault.sh kill SERVICE [--at T] [--restart-after S] [--run DIR] [--project NAME]
#       Kills SERVICE (leg_rf, body_reflex, or a process name, leg_RF) now, or once the simulated time of the
#       run (DIR, else the newest run directory; its telemetry.csv) reaches T; starts it again S simulated
#       seconds later. In lockstep the simulator does not wait for such a kill, so it lands later in simulated
#       time than asked: a scenario's `faults:` is exact.
#
# Each action appends `wall_ns,action,process` (action kill, restart or rescheduled; wall_ns CLOCK_REALTIME in ns, the
# engine's time of the container's death or start) to DIR/injections.csv.
# The project is COMPOSE_PROJECT_NAME (or --project), as for docker-compose itself; the runs folder is
# NEUROLOCO_RUNS (default runs/ of the repository), as compose.yaml mounts it.
set -euo pipefail
source "$(dirname "$0")/lib.sh"

mode=watch
case "${1:-}" in watch|kill) mode=$1; shift ;; esac
run=""
target=""
at=""
restart_after=""
while [ $# -gt 0 ]; do
  case "$1" in
    --run) run=$2; shift ;;
    --project) project=$2; shift ;;
    --stack) stack=$2; shift ;;
    --at) at=$2; shift ;;
    --restart-after) restart_after=$2; shift ;;
    -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
    -*) echo "fault.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *) [ "$mode" = kill ] && [ -z "$target" ] || { echo "fault.sh: unexpected argument '$1'" >&2; exit 2; }
       target=$1 ;;
  esac
  shift
done

say() { echo "fault.sh: $*" >&2; }
started_at=$(date +%s)

# Whether the orchestrator is still running; it waits (up to 5 min) for its container, or task, to be created.
# Under Swarm the answer is the orchestrator's task state, as the manager keeps it (the state swarm_run.sh waits
# on). Reading the container's state instead once ended the watch before the run began (which state it read is
# not known).
orchestrator_id=""
not_created_yet() {
  [ $(($(date +%s) - started_at)) -lt 300 ] && return 0
  say "no orchestrator ${stack:+task in stack '$stack'}${stack:-container in project '$project'} after 300 s"
  return 1
}
orchestrator_running() {
  if [ -n "$stack" ]; then
    local task state
    task=$(task_of orchestrator)
    if [ -z "$task" ]; then  # none yet, or none any more (the stack was removed)
      [ -z "$orchestrator_id" ] || return 1
      not_created_yet
      return
    fi
    orchestrator_id=$task
    state=$(docker inspect -f '{{.Status.State}}' "$task" 2>/dev/null || echo unknown)
    case "$state" in
      new|pending|assigned|accepted|preparing|ready|starting|running|unknown) return 0 ;;
    esac
    return 1
  fi
  if [ -z "$orchestrator_id" ]; then
    orchestrator_id=$(container_of orchestrator)
    [ -n "$orchestrator_id" ] || { not_created_yet; return; }
  fi
  # One read of the state: two reads (Running, then Status) race a container going from created to running.
  case "$(docker inspect -f '{{.State.Status}}' "$orchestrator_id" 2>/dev/null)" in
    created|running|restarting) return 0 ;;
  esac
  return 1
}

# The run directory: --run, else the first one that appears under the runs folder after this started.
find_run() {
  [ -n "$run" ] && return 0
  local d
  for d in $(ls -td "$(runs_dir)"/*/ 2>/dev/null | head -n 3); do
    if [ "$(stat -c %Y "$d")" -ge "$started_at" ] || [ "$(stat -c %W "$d" 2>/dev/null || echo 0)" -ge "$started_at" ]; then
      run=${d%/}
      say "following $run"
      return 0
    fi
  done
  return 1
}

record() {  # wall_ns action process
  local f="$run/injections.csv"
  [ -s "$f" ] || echo "wall_ns,action,process" >"$f"
  echo "$1,$2,$3" >>"$f"
}

# The action on the service's container, as `docker-compose kill -s SIGKILL` and `docker-compose start` do it,
# but by the container's id (found by the compose labels): docker-compose 1.29 takes about 1.3 s to load the
# project for each command here, docker kill about 0.3 s. The time recorded is the engine's own: when the
# container's processes died (State.FinishedAt), or when it started again (State.StartedAt).
act() {  # kill|restart process
  local service id when
  if ! service=$(service_of "$2"); then
    say "no service for process '$2': ignored"
    return 0
  fi
  id=$(container_of "$service")
  if [ -z "$id" ]; then
    if [ -n "$stack" ]; then
      say "stack '$stack' has no container of $service on this node ($(docker service ps --filter desired-state=running \
        --format '{{.Node}}' "${stack}_$service" 2>/dev/null | head -n 1 || true)): kill it on its own node"
    else
      say "project '$project' has no container for $service"
    fi
    return 1
  fi
  local action=$1
  case "$1" in
    kill) docker kill --signal KILL "$id" >/dev/null || { say "docker kill $service failed"; return 1; }
          when=$(docker inspect -f '{{.State.FinishedAt}}' "$id")
          killed_id=$id ;;
    restart)
      if [ -n "$stack" ]; then  # Swarm starts a new task after the service's restart delay: wait for it
        action=rescheduled
        local waited=0
        while [ "$id" = "${killed_id:-}" ] || [ "$(docker inspect -f '{{.State.Running}}' "$id" 2>/dev/null)" != true ]; do
          [ "$waited" -lt 1200 ] || { say "Swarm started no new task of $service within 120 s"; return 1; }
          sleep 0.1
          waited=$((waited + 1))
          id=$(container_of "$service")
        done
      else
        docker start "$id" >/dev/null || { say "docker start $service failed"; return 1; }
      fi
      when=$(docker inspect -f '{{.State.StartedAt}}' "$id") ;;
  esac
  record "$(date -d "$when" +%s%N)" "$action" "$(process_of "$service")"
  say "$action $service ($(process_of "$service")) at $when"
}

if [ "$mode" = kill ]; then
  [ -n "$target" ] || { echo "fault.sh kill: which service? (leg_rf, ..., body_reflex)" >&2; exit 2; }
  service_of "$target" >/dev/null || { echo "fault.sh: unknown service '$target'" >&2; exit 2; }
  # The run's simulated time: the t of telemetry.csv's last complete row.
  sim_time() { tail -n 2 "$run/telemetry.csv" 2>/dev/null | head -n 1 | cut -d, -f2 | grep -E '^[0-9.eE+-]+$' || echo -1; }
  wait_sim() {  # until the simulated time reaches $1
    while awk -v t="$(sim_time)" -v x="$1" 'BEGIN { exit !(t < x) }'; do
      orchestrator_running || { say "the orchestrator has exited before t = $1 s"; exit 1; }
      sleep 0.05
    done
  }
  if [ -z "$run" ]; then  # the newest run directory: the one going on
    run=$(ls -td "$(runs_dir)"/*/ 2>/dev/null | head -n 1)
    run=${run%/}
    [ -n "$run" ] || { say "no run directory under $(runs_dir): give one with --run"; exit 1; }
  fi
  [ -z "$at" ] || wait_sim "$at"
  act kill "$target"
  if [ -n "$restart_after" ]; then
    wait_sim "$(awk -v a="$(sim_time)" -v b="$restart_after" 'BEGIN { print a + b }')"
    act restart "$target"
  fi
  exit 0
fi

# watch: follow events.csv line by line (a last line still without its newline is read on the next pass).
until find_run && [ -f "$run/events.csv" ]; do
  orchestrator_running || { say "the orchestrator has exited before a run's events.csv appeared"; exit 1; }
  sleep 0.2
done
done_lines=0
last_check=0
while true; do
  while IFS= read -r line; do
    done_lines=$((done_lines + 1))
    IFS=, read -r _t kind detail _more <<<"$line"  # t,kind,detail[,wall_ns]
    case "$kind" in
      fault_due) act kill "$detail" ;;
      restart_due) act restart "$detail" ;;
    esac
  done < <(tail -n "+$((done_lines + 1))" "$run/events.csv")
  if [ "$(date +%s)" -ne "$last_check" ]; then  # the container check costs a docker call: once a second
    last_check=$(date +%s)
    orchestrator_running || break
  fi
  sleep 0.1
done
say "the orchestrator has exited; done"
