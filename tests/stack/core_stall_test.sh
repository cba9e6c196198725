#!/usr/bin/env bash
# Core 0 taken away (issue 21): a real-time walk with the standby lane (pivot up --standby, the
# shipped placement: lane a and the plant's tick on core 0, lane b and the plant's backup tick on
# core 1, the plant's receive threads on either) while `pivot fault core0 stall` runs a
# SCHED_FIFO 99 spinner on core 0 for 50 ms, 20 times, one a second. Every process on core 0
# stalls; lane b must answer the ticks the backup serves. Fails on a fall or a damping tick;
# prints the plant's misses, late ticks and backup ticks beside the machine's floor
# (pivot_jitter --cores 0,1, 10 s, after the walk). Domain 176, loopback only, bounded (~50 s).
set -euo pipefail
BIN=${1:?bin dir}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
export CYCLONEDDS_URI=file://$ROOT/deploy/dds/loopback.xml
export PIVOT_BUILD_DIR=$(dirname "$BIN")
export PIVOT_PLACEMENT=on  # the test environment turns placement off; this test is about it
W=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; sleep 0.5; if [ -n "${PIVOT_TEST_KEEP:-}" ]; then echo "logs kept in $W"; else rm -rf "$W"; fi' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
[ "$(nproc)" -ge 2 ] || { echo "SKIP: one core"; exit 77; }
/usr/bin/python3 -c "import os; os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(10))" 2>/dev/null \
  || { echo "SKIP: SCHED_FIFO not permitted here"; exit 77; }

# The stack harness (deploy/tools/stack_run.py): supervisor, then the monitor once the plant is ready
PIVOT_DOMAIN=176 /usr/bin/python3 "$ROOT/deploy/tools/stack_run.py" --out "$W" --domain 176 --seconds 200 \
  -- --seconds 60 --standby > "$W/harness.log" 2>&1 &
harness=$!
for _ in $(seq 150); do grep -q "plant ready" "$W/up.log" 2>/dev/null && break; sleep 0.2; done
grep -q "plant ready" "$W/up.log" || fail "stack did not start: $(cat "$W/up.log" "$W/harness.log")"
sleep 6  # on the orbit, both lanes ready
/usr/bin/python3 "$ROOT/deploy/tools/pivot_fault.py" core0 stall --for 0.05 --times 20 --every 1 --logs "$W/logs" \
  | tee "$W/faults.log" || fail "pivot fault core0 stall"
sleep 3
kill -INT $harness; wait $harness || true
[ -f "$W/summary.json" ] || fail "no summary: $(tail -5 "$W/monitor.log")"
grep -hE "command source switched|commands stale|previous stance|backup tick" "$W/logs/plant.log" | cut -c12-23,49- | head -60 || true
"$BIN/pivot_jitter" --seconds 10 --cores 0,1 --json "$W/jitter.json" > /dev/null
python3 - "$W" <<'PY'
import json, re, sys
d = sys.argv[1]
s = json.load(open(f"{d}/summary.json"))
j = json.load(open(f"{d}/jitter.json"))
log = open(f"{d}/logs/plant.log").read()
m = re.search(r"ticks served by the backup: (\d+) of (\d+)", log)
backup = f"{m.group(1)} of {m.group(2)}" if m else "?"
print(f"RESULT core0 stall: 20 x 50 ms, {s['steps']} steps, fallen {s['fallen']}, damping ticks {s['damping_ticks']}, "
      f"{s['source_switches']} switches, deadline misses {s['deadline_misses']}, late command ticks {s['late_command_ticks']}, "
      f"ticks served by the backup {backup}; machine floor: {json.dumps(j)[:240]}")
assert not s["fallen"], f"the robot fell: {s['fall_reason']}"
assert s["damping_ticks"] == 0, f"the plant damped {s['damping_ticks']} ticks"
assert s["source_switches"] >= 1, "no stall made lane b take over"
PY
