#!/usr/bin/env bash
# swarm_e2e (tests/docker/CMakeLists.txt): the Docker Swarm deployment (docker/stack.yaml) end to end.
#
#   bash tests/docker/test_swarm.sh BIN_DIR [WORK_DIR]
#
# Makes the base image and the image (cached), a swarm of this node alone when the engine is in none (left again
# at the end), and runs through docker/swarm_run.sh
#   1. the flat experiment shortened to 6 s: every process a task of its own, discovering the others through the
#      Fast DDS Discovery Server on an overlay network that has no multicast;
#   2. tests/docker/fault_short.yaml: RF's container killed at 6 s by docker/fault.sh, its task started again by
#      Swarm (not by the script), 12 s in all;
# and checks each run directory (scenario.yaml, telemetry.csv with duration x control_rate rows, summary.json,
# figures), that each process's last task ended complete with status 0, that the flat run's telemetry is the
# compose run's (docker/compose_run.sh) and the in-process run's (BIN_DIR/orchestrator) of the same scenario, value
# for value but the loop_us column, that each leg was placed on a node labelled for it; for the fault run leg_lost and then leg_rejoined of RF in
# events.csv, the kill and then Swarm's new task of leg_RF in injections.csv, and leg_RF's two tasks, the killed
# one failed (137) and the new one complete (0). It leaves the swarm as it found it: one it made is left again,
# and the leg labels it added to the nodes of an existing swarm are removed. Exits 77 (skipped) without a Docker
# engine, when the engine is in a swarm it does not manage, or when swarm mode cannot start. The stacks it makes are named nl_test_<its pid>_... and removed at its exit.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
source "$here/../../docker/lib.sh"
bin=${1:?usage: test_swarm.sh BIN_DIR [WORK_DIR]}
work=${2:-$(mktemp -d /tmp/swarm_e2e.XXXXXX)}

t0=$(now_s)
step() { echo "swarm_e2e [+$(elapsed_since "$t0") s]: $*"; }
skip() { echo "swarm_e2e: SKIPPED: $*"; exit 77; }
say() { step "$*"; }
source "$here/checks.sh"

docker info >/dev/null 2>&1 || skip "no Docker engine answers (docker info failed); this test needs one (docker/README.md)"
[ ${#compose_cmd[@]} -gt 0 ] || skip "neither docker-compose nor the docker compose plugin is installed (it builds the image)"
made_swarm=0
case "$(docker info -f '{{.Swarm.LocalNodeState}}')" in
  inactive) made_swarm=1 ;;  # made below, and left at the end
  active) [ "$(docker info -f '{{.Swarm.ControlAvailable}}')" = true ] || skip "this engine is a worker of a swarm, not a manager" ;;
  *) skip "this engine's swarm is $(docker info -f '{{.Swarm.LocalNodeState}}')" ;;
esac
base=${BASE_IMAGE:-debian:bookworm}
if ! docker image inspect "$base" >/dev/null 2>&1 && [ "$(id -u)" -ne 0 ]; then
  skip "the base image $base is missing and making it (debootstrap) needs root"
fi

# Stacks of this test: named after its pid; those of an earlier run of it whose process is gone are removed too.
prefix="nl_test_$$"
stacks_of_tests() { docker stack ls --format '{{.Name}}' 2>/dev/null | grep '^nl_test_[0-9]*_' || true; }
for s in $(stacks_of_tests); do
  pid=${s#nl_test_}
  pid=${pid%%_*}
  kill -0 "$pid" 2>/dev/null || { echo "swarm_e2e: removing $s, left by an earlier run"; docker stack rm "$s" >/dev/null || true; }
done
cleanup() {
  local s
  for s in $(stacks_of_tests); do
    case "$s" in "${prefix}"_*) docker stack rm "$s" >/dev/null 2>&1 || true ;; esac
  done
}
# The swarm as the test found it: none (one is made here and left at the end), or one whose nodes' leg labels
# (neuroloco.leg.*) are put back as they were (swarm_run.sh labels the nodes of legs that have none).
leg_labels() {  # node id and its neuroloco.leg.* labels, a line per node
  docker node ls -q | xargs -r docker node inspect -f \
    '{{.ID}}{{range $k, $v := .Spec.Labels}} {{$k}}={{$v}}{{end}}' |
    awk '{ for (i = 2; i <= NF; i++) if ($i ~ /^neuroloco\.leg\./) print $1, $i }'
}
labels_before=""
leave() {
  cleanup
  if [ "$made_swarm" = 1 ]; then
    docker swarm leave --force >/dev/null 2>&1 || true
  else
    local id label
    leg_labels | while read -r id label; do
      grep -qxF "$id $label" <<<"$labels_before" || docker node update --label-rm "${label%%=*}" "$id" >/dev/null 2>&1 || true
    done
  fi
}
trap leave EXIT
if [ "$made_swarm" = 1 ]; then
  swarm_init || skip "swarm mode cannot start on this engine (docker swarm init failed)"
  step "made a swarm of this node alone ($(docker info -f '{{.Swarm.NodeAddr}}')); left at the end"
else
  labels_before=$(leg_labels)
  step "the engine's swarm: $(docker node ls -q | wc -l) node(s); leg labels it has are kept, those added are removed at the end"
fi

rm -rf "$work"
mkdir -p "$work"
export NEUROLOCO_RUNS="$work/runs"
step "base image and image"
build_image

check_run_dir() {  # dir, processes whose runs end by a kill and a new task (space separated)
  local d=$1
  check_run_files "$d"
  check "each process's tasks: one complete with status 0${2:+, after a failed (137) one for $2}" \
    /usr/bin/python3 - "$d/logs/exit_codes.txt" "$2" <<'EOF'
import sys
tasks = {}
for line in open(sys.argv[1]):
    if line.strip():
        p, state, code = line.split()
        tasks.setdefault(p, []).append((state, code))
print("    tasks: " + "; ".join(f"{p} " + ", ".join(f"{s} {c}" for s, c in t) for p, t in sorted(tasks.items())))
killed = set(sys.argv[2].split())
ok = True
for p in ("simulator", "body_reflex", "leg_RF", "leg_RH", "leg_LF", "leg_LH", "orchestrator"):
    want = ([("failed", "137")] if p in killed else []) + [("complete", "0")]
    ok &= tasks.get(p) == want
sys.exit(0 if ok else 1)
EOF
}

step "flat experiment, 6 s"
tr=$(now_s)
rc=0
NEUROLOCO_STACK="${prefix}_flat" bash "$docker_dir/swarm_run.sh" scenarios/flat.yaml --no-build --name flat --set duration=6 || rc=$?
step "flat run: status $rc, $(elapsed_since "$tr") s"
check "the flat run's status is 0" test "$rc" -eq 0
d="$NEUROLOCO_RUNS/flat"
check_run_dir "$d" ""
check "each leg on a node labelled for it" bash -c '
  for leg in RF RH LF LH; do
    [ -n "$(docker node ls -q --filter "node.label=neuroloco.leg.$leg=yes")" ] || { echo "    no node for $leg"; exit 1; }
  done'
step "the same flat run under compose, and in-process"
tr=$(now_s)
COMPOSE_PROJECT_NAME="${prefix}_compose" bash "$docker_dir/compose_run.sh" scenarios/flat.yaml --no-build \
  --name flat_compose --set duration=6 >"$work/flat_compose.log" 2>&1 || true
"$bin/orchestrator" run "$repo_dir/scenarios/flat.yaml" --mode inprocess --no-figures --set duration=6 \
  --out "$work/flat_inprocess" >"$work/flat_inprocess.log" 2>&1 || true
step "compose and in-process runs: $(elapsed_since "$tr") s"
check "the swarm run's telemetry is the compose run's and the in-process run's (but loop_us)" \
  /usr/bin/python3 "$here/same_telemetry.py" swarm="$d" compose="$NEUROLOCO_RUNS/flat_compose" \
  in-process="$work/flat_inprocess"

step "fault experiment (tests/docker/fault_short.yaml)"
tr=$(now_s)
rc=0
NEUROLOCO_STACK="${prefix}_fault" bash "$docker_dir/swarm_run.sh" tests/docker/fault_short.yaml --no-build --name fault || rc=$?
step "fault run: status $rc, $(elapsed_since "$tr") s"
check "the fault run's status is 0" test "$rc" -eq 0
d="$NEUROLOCO_RUNS/fault"
check_run_dir "$d" "leg_RF"
check_fault_run "$d" rescheduled

cleanup
left=$(docker ps -aq --filter "label=com.docker.stack.namespace=${prefix}_flat"; docker ps -aq --filter "label=com.docker.stack.namespace=${prefix}_fault")
check "no container of the test's stacks left" test -z "$left"
step "done: $failures check(s) failed (run directories in $NEUROLOCO_RUNS)"
[ "$failures" -eq 0 ]
