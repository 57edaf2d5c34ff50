#!/usr/bin/env bash
# Fingerprints what a run records, to show that a change of the code's structure changed no behaviour: runs the
# flat, obstacle and fault scenarios in-process and prints one hash per run of telemetry.csv's values and of
# events.csv (without wall-clock columns). Column names are not hashed, only their order and values, so a
# renamed column keeps the fingerprint; columns named in FINGERPRINT_IGNORE (comma-separated) are left out.
#
#   bash scripts/fingerprint.sh > before.txt; (change the code, rebuild); bash scripts/fingerprint.sh | diff before.txt -
set -euo pipefail
cd "$(dirname "$0")/.."
orch=build/bin/orchestrator
[ -x "$orch" ] || { echo "fingerprint: $orch is missing; run scripts/build.sh first" >&2; exit 1; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for s in flat obstacle fault_leg; do
  "$orch" run "scenarios/$s.yaml" --mode inprocess --out "$out/$s" --no-figures > /dev/null
  /usr/bin/python3 - "$out/$s" "${FINGERPRINT_IGNORE:-}" <<'EOF'
import csv, hashlib, sys
run, ignore = sys.argv[1], {c for c in sys.argv[2].split(",") if c}
def digest(path, drop):
    with open(path, newline="") as f:
        rows = csv.reader(f)
        header = next(rows)
        keep = [i for i, c in enumerate(header) if c not in drop]
        h = hashlib.sha256()
        n = 0
        for r in rows:
            h.update((",".join(r[i] for i in keep) + "\n").encode())
            n += 1
    return f"{h.hexdigest()[:16]} ({n} rows, {len(keep)} columns)"
name = run.rsplit("/", 1)[1]
print(f"{name}: telemetry {digest(run + '/telemetry.csv', ignore | {'loop_us'})}")
print(f"{name}: events    {digest(run + '/events.csv', {'wall_ns'})}")
EOF
done
