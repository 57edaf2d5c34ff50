# The checks the end-to-end tests in containers share (tests/docker/test_compose.sh, test_swarm.sh; sourced, not
# run). Each check prints what it measured and "ok:" or "FAILED:", and counts the failures in `failures`.
# shellcheck shell=bash

failures=0
check() {  # description, command...
  local what=$1
  shift
  if "$@"; then echo "  ok: $what"; else echo "  FAILED: $what"; failures=$((failures + 1)); fi
}

has_figures() { compgen -G "$1/figures/*.png" >/dev/null; }

# What every run directory holds: scenario.yaml, telemetry.csv with duration x control_rate rows, events.csv,
# summary.json of a completed run, figures.
check_run_files() {  # dir
  local d=$1
  check "scenario.yaml" test -s "$d/scenario.yaml"
  check "telemetry.csv has duration x control_rate rows" /usr/bin/python3 - "$d" <<'EOF'
import csv, sys, yaml
d = sys.argv[1]
s = yaml.safe_load(open(f"{d}/scenario.yaml"))
want = round(float(s["duration"]) * float(s["control_rate"]))
rows = list(csv.reader(open(f"{d}/telemetry.csv")))
print(f"    telemetry.csv: {len(rows) - 1} rows, {want} expected (duration {s['duration']} s x {s['control_rate']} Hz)")
sys.exit(0 if rows and rows[0][:2] == ["tick", "t"] and len(rows) - 1 == want else 1)
EOF
  check "events.csv" grep -q '^t,kind,detail' "$d/events.csv"
  check "summary.json is JSON, of a completed run" /usr/bin/python3 -c \
    'import json, sys; sys.exit(0 if json.load(open(sys.argv[1]))["timing"]["completed"] else 1)' "$d/summary.json"
  check "figures/*.png" has_figures "$d"
}

# A fault run of tests/docker/fault_short.yaml: RF lost once and then back, in events.csv; in injections.csv the
# kill of leg_RF and then its second action (restart by fault.sh, or rescheduled by Swarm), in that order.
check_fault_run() {  # dir, second action
  local d=$1
  check "events.csv: leg_lost RF, then leg_rejoined RF" /usr/bin/python3 - "$d/events.csv" <<'EOF'
import csv, sys
ev = list(csv.DictReader(open(sys.argv[1])))
for e in ev:
    if e["kind"] in ("fault_due", "restart_due", "leg_lost", "leg_rejoined"):
        print(f"    t={e['t']} {e['kind']} {e['detail']}")
lost = [float(e["t"]) for e in ev if e["kind"] == "leg_lost" and e["detail"] == "RF"]
back = [float(e["t"]) for e in ev if e["kind"] == "leg_rejoined" and e["detail"] == "RF"]
sys.exit(0 if len(lost) == 1 and len(back) == 1 and lost[0] < back[0] else 1)
EOF
  check "injections.csv: kill leg_RF, then $2 leg_RF" /usr/bin/python3 - "$d/injections.csv" "$2" <<'EOF'
import sys
lines = [l.strip() for l in open(sys.argv[1]) if l.strip()]
print("    " + "\n    ".join(lines))
rows = [l.split(",") for l in lines[1:]]
ok = (lines[0] == "wall_ns,action,process" and [r[1:] for r in rows] == [["kill", "leg_RF"], [sys.argv[2], "leg_RF"]]
      and int(rows[0][0]) < int(rows[1][0]))
sys.exit(0 if ok else 1)
EOF
}

# A secured compose run: every process's log names its own identity of /certs once per start (twice for the one
# process given, restarted by docker/fault.sh) and its discovery by unicast, and scenario.yaml records
# security.enabled: true.
check_secured_run() {  # dir, label, [restarted process]
  check "$2: secured, every process with its own identity at each start, discovering by unicast alone" \
    /usr/bin/python3 - "$1" "${3:-}" <<'EOF'
import re, sys
d, restarted = sys.argv[1], sys.argv[2]
bad = []
for p in ("simulator", "body_reflex", "leg_RF", "leg_RH", "leg_LF", "leg_LH", "orchestrator"):
    log = open(f"{d}/logs/{p}.log").read()
    n, want = log.count(f"DDS Security on (identity {p} of /certs)"), 2 if p == restarted else 1
    if n != want: bad.append(f"{p}: secured {n} times, {want} expected")
    if "discovery by unicast to" not in log: bad.append(f"{p}: no unicast discovery")
if not re.search(r"^security:\n  enabled: true$", open(f"{d}/scenario.yaml").read(), re.M):
    bad.append("scenario.yaml does not record security.enabled: true")
print("    " + ("; ".join(bad) if bad else "all seven secured, all by unicast" + (f", {restarted} at both its starts" if restarted else "")))
sys.exit(1 if bad else 0)
EOF
}
