#!/usr/bin/env bash
# A host cut off the network (issue 21): pivot up --standby-host runs the plant, lane a and lane b
# each on its own host (three network namespaces joined by a bridge; deploy/tools/netns_hosts.py),
# and `pivot fault STAGE partition` takes a lane's host off the link (ip link set down) for 1 s
# and 5 s, then joins it again; a kill on lane b's host shows the supervisor repairing across
# hosts. Each fault comes 2 s after the previous one was repaired (a ready standby again). Fails
# on a fall or on a damping tick a source could have covered (deploy/tools/damping_events.py).
# Real time, domain 175, bounded; needs root (skips otherwise).
set -euo pipefail
BIN=${1:?bin dir}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
export PIVOT_BUILD_DIR=$(dirname "$BIN")
export CYCLONEDDS_URI=file://$ROOT/deploy/dds/loopback.xml
if [ "$(id -u)" -ne 0 ] || ! command -v ip >/dev/null; then echo "SKIP: needs root and iproute2"; exit 77; fi
W=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; sleep 1; if [ -n "${PIVOT_TEST_KEEP:-}" ]; then echo "logs kept in $W"; else rm -rf "$W"; fi' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
# The stack harness (deploy/tools/stack_run.py): pivot up on three hosts, then the monitor on the robot host
PIVOT_DOMAIN=175 /usr/bin/python3 "$ROOT/deploy/tools/stack_run.py" --out "$W" --domain 175 --seconds 250 --monitor-host robot \
  -- --seconds 300 --standby-host > "$W/harness.log" 2>&1 &
harness=$!
for _ in $(seq 200); do grep -q "plant ready" "$W/up.log" 2>/dev/null && break; sleep 0.2; done
grep -q "plant ready" "$W/up.log" || fail "stack did not start: $(tail -20 "$W/up.log" "$W/harness.log")"
grep "standby-host" "$W/up.log"
sup=$(pgrep -f "pivot_up.py --clock realtime --domain 175" | head -1)
sleep 6
fault() {  # STAGE KIND [SECONDS]
  local args=()
  [ "$2" = kill ] || args=(--for "${3:-1}")
  /usr/bin/python3 "$ROOT/deploy/tools/pivot_fault.py" "$1" "$2" "${args[@]}" --logs "$W/logs" --wait-repaired 40 \
    >> "$W/faults.log" || fail "$1 $2: $(tail -3 "$W/faults.log")"
  sleep 2
}
fault mpc partition 1
fault mpc-b partition 1
fault estimator partition 5
fault planner-b partition 5
fault mpc-b kill
sleep 3
kill -INT $harness; wait $harness || true
cat "$W/faults.log"
[ -f "$W/summary.json" ] || fail "no summary: $(tail -5 "$W/monitor.log" "$W/harness.log")"
grep -hE "commands stale|previous stance|no standby ready|redundancy restored" "$W/logs/plant.log" | cut -c12-23,49- || true
ip netns list | grep -q "pivot-$sup-" && fail "pivot up left its namespaces behind"
python3 - "$W" "$ROOT/deploy/tools" <<'PY'
import json, re, sys
sys.path.insert(0, sys.argv[-1])
import damping_events
d = sys.argv[1]
s = json.load(open(f"{d}/summary.json"))
gaps = [float(m.group(1)) for l in open(f"{d}/logs/plant.log") for m in [re.search(r"' ([0-9.]+) ms after the last good command", l)] if m]
repairs = [float(m.group(1)) for l in open(f"{d}/faults.log") for m in [re.search(r"standby ready again ([0-9.]+) s after", l)] if m]
causes = {}
for l in open(f"{d}/logs/plant.log"):
    if m := re.search(r"command source switched from '[^']+' \((late|degraded|garbage|previous stance|outranked)", l):
        causes[m.group(1)] = causes.get(m.group(1), 0) + 1
print("switches by cause (the plant's log has each): " + ", ".join(f"{k} {v}" for k, v in sorted(causes.items())))
print(f"RESULT partition: 5 faults, {s['steps']} steps, fallen {s['fallen']}, damping ticks {s['damping_ticks']}, "
      f"{s['source_switches']} switches (gap max {max(gaps, default=0):.1f} ms), {s['service_restarts']} restarts, "
      f"repaired in max {max(repairs, default=0):.1f} s, deadline misses {s['deadline_misses']}")
assert not s["fallen"], f"the robot fell: {s['fall_reason']}"
# A damping tick is a failure unless no source could have covered it: every lane stalled or
# failed at once, a second fault (deploy/tools/damping_events.py; counted and shown here)
damping = damping_events.events(f"{d}/logs/plant.log")
for e in damping:
    print(f"damping at {e['time'][11:]} ({e['kind']}): {'COVERED' if e['covered'] else 'uncovered'}: {e['why']}")
covered = [e for e in damping if e["covered"]]
print(f"damping: {s['damping_ticks']} ticks in {len(damping)} events, {len(covered)} a source could have covered, "
      f"{len(damping) - len(covered)} with every source stalled or failed (a second fault)")
assert not covered, f"the plant damped {s['damping_ticks']} ticks, {len(covered)} events of them a source could have covered"
assert s["damping_ticks"] == 0 or damping, f"the plant damped {s['damping_ticks']} ticks without a watchdog or stance-switch entry"
assert s["source_switches"] >= 1, "no partition made a standby take over"
PY
