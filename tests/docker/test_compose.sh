#!/usr/bin/env bash
# compose_e2e (tests/docker/CMakeLists.txt): the docker-compose deployment end to end.
#
#   bash tests/docker/test_compose.sh [WORK_DIR]
#
# Makes the base image (docker/make_base_image.sh) and the image, then runs through docker/compose_run.sh
#   1. the flat experiment shortened to 6 s (hold_until is 4 s), secured (the default), then the same unsecured,
#   2. tests/docker/fault_short.yaml, secured: RF killed at 6 s by docker/fault.sh, started again at 8 s, 12 s in all,
#   3. the flat experiment shortened to 6 s, unsecured, with the links impaired (--set
#      impair=delay_ms=4,loss=0.05,seed=7),
# and checks each run directory: scenario.yaml, telemetry.csv with duration x control_rate rows, events.csv,
# summary.json, figures/*.png, every container's exit status 0 (the six leave on the orchestrator's STOP); for
# the secured run that every process took its own identity and discovered by unicast alone, and that its
# telemetry is the unsecured run's (but loop_us); for the fault run that every process was secured (leg_RF at both
# its starts), and leg_lost and then leg_rejoined of RF in
# events.csv, and the kill and the restart of leg_RF in injections.csv; for the impaired run that the tick's round
# trip (loop_us p50) grew by at least twice the delay over the plain unsecured run's, that the containers'
# transports dropped the configured share of datagrams, and that the body reflex's was not impaired. Exits 77 (skipped) when no Docker engine or no compose command is there. Every compose
# project it makes is named neuroloco_test_<its pid>_... and taken down at its exit, whatever happens.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
source "$here/../../docker/lib.sh"
work=${1:-$(mktemp -d /tmp/compose_e2e.XXXXXX)}

t0=$(now_s)
step() { echo "compose_e2e [+$(elapsed_since "$t0") s]: $*"; }
skip() { echo "compose_e2e: SKIPPED: $*"; exit 77; }
source "$here/checks.sh"

docker info >/dev/null 2>&1 || skip "no Docker engine answers (docker info failed); this test needs one (docker/README.md)"
[ ${#compose_cmd[@]} -gt 0 ] || skip "neither docker-compose nor the docker compose plugin is installed"
base=${BASE_IMAGE:-debian:bookworm}
if ! docker image inspect "$base" >/dev/null 2>&1 && [ "$(id -u)" -ne 0 ]; then
  skip "the base image $base is missing and making it (debootstrap) needs root"
fi

# Projects of this test: named after its pid. Projects of an earlier run of it whose process is gone (killed by
# a timeout, say) are taken down too.
prefix="neuroloco_test_$$"
take_down() {  # project
  COMPOSE_PROJECT_NAME=$1 compose down --volumes --remove-orphans --timeout 5 >/dev/null 2>&1 || true
  local left
  left=$(docker ps -aq --filter "label=com.docker.compose.project=$1")
  [ -z "$left" ] || docker rm -f $left >/dev/null 2>&1 || true
}
projects_of_tests() {
  docker ps -a --format '{{.Label "com.docker.compose.project"}}' | grep '^neuroloco_test_[0-9]*_' | sort -u || true
}
for p in $(projects_of_tests); do
  pid=${p#neuroloco_test_}
  pid=${pid%%_*}
  kill -0 "$pid" 2>/dev/null || { echo "compose_e2e: taking down $p, left by an earlier run"; take_down "$p"; }
done
cleanup() {
  local p
  for p in $(projects_of_tests); do
    case "$p" in "${prefix}"_*) take_down "$p" ;; esac
  done
  # No network of ours may stay behind either (a project whose containers were all removed).
  docker network ls --format '{{.Name}}' | grep "^${prefix}_" | xargs -r docker network rm >/dev/null 2>&1 || true
}
trap cleanup EXIT

rm -rf "$work"
mkdir -p "$work"
export NEUROLOCO_RUNS="$work/runs"

say() { step "$*"; }  # build_image's messages
step "base image and image"
build_image
step "the image is $(docker image inspect -f '{{.Size}}' "${NEUROLOCO_IMAGE:-neuroloco:latest}" | awk '{ printf "%.2f GB", $1 / 1e9 }')"

# The checks every run directory passes.
check_run_dir() {  # dir
  local d=$1
  check_run_files "$d"
  check "every container exited 0" /usr/bin/python3 - "$d/logs/exit_codes.txt" <<'EOF'
import sys
lines = [l.split() for l in open(sys.argv[1]) if l.strip()]
print("    containers: " + ", ".join(" ".join(l[:1] + l[2:]) for l in lines))
names = {"simulator", "body_reflex", "leg_RF", "leg_RH", "leg_LF", "leg_LH", "orchestrator"}
sys.exit(0 if {l[0] for l in lines} == names and all(l[1:] == ["exited", "0"] for l in lines) else 1)
EOF
}

step "flat experiment, 6 s"
tr=$(now_s)
rc=0
COMPOSE_PROJECT_NAME="${prefix}_flat" bash "$docker_dir/compose_run.sh" scenarios/flat.yaml --no-build --name flat \
  --set duration=6 || rc=$?
step "flat run: status $rc, $(elapsed_since "$tr") s"
check "the flat run's status is 0" test "$rc" -eq 0
check_run_dir "$NEUROLOCO_RUNS/flat"
check_secured_run "$NEUROLOCO_RUNS/flat" flat

step "flat experiment, 6 s, unsecured"
tr=$(now_s)
rc=0
COMPOSE_PROJECT_NAME="${prefix}_open" bash "$docker_dir/compose_run.sh" scenarios/flat.yaml --no-build --name flat_open \
  --set duration=6 --set security.enabled=false || rc=$?
step "unsecured flat run: status $rc, $(elapsed_since "$tr") s"
check "the unsecured flat run's status is 0" test "$rc" -eq 0
check_run_dir "$NEUROLOCO_RUNS/flat_open"
check "the secured run's telemetry is the unsecured run's (but loop_us)" \
  /usr/bin/python3 "$here/same_telemetry.py" secured="$NEUROLOCO_RUNS/flat" unsecured="$NEUROLOCO_RUNS/flat_open"

step "fault experiment (tests/docker/fault_short.yaml)"
tr=$(now_s)
rc=0
COMPOSE_PROJECT_NAME="${prefix}_fault" bash "$docker_dir/compose_run.sh" tests/docker/fault_short.yaml --no-build \
  --name fault || rc=$?
step "fault run: status $rc, $(elapsed_since "$tr") s"
check "the fault run's status is 0" test "$rc" -eq 0
d="$NEUROLOCO_RUNS/fault"
check_run_dir "$d"
check_fault_run "$d" restart
check_secured_run "$d" fault leg_RF

step "impaired links, 6 s (delay 4 ms, loss 5 %)"
tr=$(now_s)
rc=0
COMPOSE_PROJECT_NAME="${prefix}_impaired" bash "$docker_dir/compose_run.sh" scenarios/flat.yaml --no-build --name impaired \
  --set duration=6 --set security.enabled=false --set impair=delay_ms=4,loss=0.05,seed=7 || rc=$?
step "impaired run: status $rc, $(elapsed_since "$tr") s"
check "the impaired run's status is 0" test "$rc" -eq 0
d="$NEUROLOCO_RUNS/impaired"
check_run_dir "$d"
check "impaired: round trip +2 x 4 ms, 5 % of the datagrams dropped, the body reflex unimpaired" \
  /usr/bin/python3 - "$NEUROLOCO_RUNS/flat_open" "$d" <<'EOF'
import json, math, re, sys
plain, imp = sys.argv[1:3]
p50 = lambda d: json.load(open(f"{d}/summary.json"))["timing"]["loop_us_p50"]
grow = p50(imp) - p50(plain)
print(f"    loop_us p50: {p50(plain):.0f} plain, {p50(imp):.0f} impaired (+{grow / 1000:.2f} ms; at least 7.6 expected)")
sent = dropped = 0
for p in ("simulator", "leg_RF", "leg_RH", "leg_LF", "leg_LH"):
    m = re.search(r"impaired transport: sent (\d+), dropped (\d+)", open(f"{imp}/logs/{p}.log").read())
    if not m:
        print(f"    {p}: no impaired transport's count in its log")
        sys.exit(1)
    sent += int(m[1])
    dropped += int(m[2])
sigma = math.sqrt(0.05 * 0.95 / max(sent, 1))
print(f"    datagrams: {sent} sent, {dropped / max(sent, 1):.4f} dropped (0.05 +- {4.5 * sigma:.4f})")
reflex = "impaired" in open(f"{imp}/logs/body_reflex.log").read()
plain_sim = "impaired" in open(f"{plain}/logs/simulator.log").read()
ok = 2 * 4000 * 0.95 <= grow <= 2 * 4000 + 50000 and sent > 1000 and abs(dropped / sent - 0.05) <= 4.5 * sigma
sys.exit(0 if ok and not reflex and not plain_sim else 1)
EOF

left=$(for p in "${prefix}_flat" "${prefix}_open" "${prefix}_fault" "${prefix}_impaired"; do docker ps -q --filter "label=com.docker.compose.project=$p"; done)
check "no container left running" test -z "$left"
step "done: $failures check(s) failed (run directories in $NEUROLOCO_RUNS)"
[ "$failures" -eq 0 ]
