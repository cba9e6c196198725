#!/usr/bin/env bash
# Core 0 taken away (issue 21): a real-time walk with the standby lane (pivot up --standby, the
# shipped placement: lane a and the plant's tick on core 0, lane b and the plant's backup tick on
# core 1, the plant's receive threads on either) while `pivot fault core0 stall` runs a
# SCHED_FIFO 99 spinner on core 0 for 50 ms, 20 times, one a second. Every process on core 0
# stalls; lane b must answer the ticks the backup serves. Fails on a fall or a damping tick a
# source could have covered or during an injected stall (deploy/tools/damping_events.py: a stall of
# the machine outside the windows is counted and shown);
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
python3 - "$W" "$ROOT/deploy/tools" <<'PY'
import json, re, sys
sys.path.insert(0, sys.argv[2])
import damping_events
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
# A damping tick is a failure unless no source could have covered it (the rule of
# Faults.StandbyLaneSurvivesEveryStageFault, deploy/tools/damping_events.py): lane b stalled as
# well, or the plant's intake held every sender's answers (a stall of the other core too)
damping = damping_events.events(f"{d}/logs/plant.log")
for e in damping:
    print(f"damping at {e['time'][11:]} ({e['kind']}): {'COVERED' if e['covered'] else 'uncovered'}: {e['why']}")
covered = [e for e in damping if e["covered"]]
print(f"damping: {s['damping_ticks']} ticks in {len(damping)} events, {len(covered)} a source could have covered, "
      f"{sum(e['intake'] for e in damping)} the plant's intake stalled")
# The injected stalls themselves are answered without a damping tick: an event during a window
# (or within the command timeout after it) fails whatever the judge says
windows = [(m.group(1), m.group(2)) for l in open(f"{d}/faults.log")
           for m in [re.match(r"([0-9:.]+) core 0 stalled until ([0-9:.]+)", l)] if m]
assert len(windows) == 20, f"pivot fault logged {len(windows)} stall windows, not 20"
def ms(hms):
    h, m, sec = hms.split(":")
    return (int(h) * 3600 + int(m) * 60 + float(sec)) * 1e3
in_window = [e for e in damping for a, b in windows if ms(a) <= ms(e["time"][11:23]) <= ms(b) + 25]
print(f"damping events during a stall window (or 25 ms after it): {len(in_window)}")
assert not in_window, f"the plant damped during an injected stall of core 0: {in_window[0]['line']}"
assert not covered, f"the plant damped {s['damping_ticks']} ticks, {len(covered)} events of them a source could have covered"
assert s["damping_ticks"] == 0 or damping, f"the plant damped {s['damping_ticks']} ticks without a watchdog or stance-switch entry"
assert s["source_switches"] >= 1, "no stall made lane b take over"
PY
