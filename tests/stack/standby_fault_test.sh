#!/usr/bin/env bash
# No single stage can drop the robot (docs/operations.md, failure table): a real-time walk with
# the standby lane (pivot up --standby) takes faults of every stage of both lanes, injected
# with `pivot fault` as a user would, each 2 s after the plant had a ready standby again (the
# previous fault repaired: pivot fault --wait-repaired); the robot must not fall, and the plant
# must not damp a tick that a source could have covered (deploy/tools/damping_events.py: one
# where every source had stalled or failed at once is a second fault, counted and shown).
#   separate processes (domain 177): kill, SIGSTOP 0.1 s, 1 s, 10 s, garbage answers, mute
#     (heartbeat kept, no answers) and starve (10 % of the CPU time) of estimator, planner and
#     MPC of lane a and lane b, and a kill and a SIGSTOP of the plant's second intake (its relay);
#   composed (domain 178): kill, SIGSTOP, garbage and mute of chain and chain-b;
#   lockstep (domain 179): kills and a SIGSTOP; a standby's answer steps the plant at the resend.
# Prints each fault and the switch it caused (the plant's log), then RESULT lines.
set -euo pipefail
BIN=${1:?bin dir}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
export CYCLONEDDS_URI=file://$ROOT/deploy/dds/loopback.xml
export PIVOT_BUILD_DIR=$(dirname "$BIN")
# The shipped placement (lane a on core 0, lane b on core 1, SCHED_FIFO where permitted): the
# test environment turns placement off, and this test is about it (tests run one at a time).
export PIVOT_PLACEMENT=on
W=$(mktemp -d)
# PIVOT_TEST_KEEP=1 keeps the logs (their folder is printed)
trap 'kill $(jobs -p) 2>/dev/null || true; sleep 0.5; if [ -n "${PIVOT_TEST_KEEP:-}" ]; then echo "logs kept in $W"; else rm -rf "$W"; fi' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
summary() { python3 -c "import json,sys; d=json.load(open('$1/summary.json')); print(d$2)"; }

# walk DIR DOMAIN [pivot up args]: the stack harness (deploy/tools/stack_run.py: supervisor, then
# the monitor once the plant is ready) in the background, walking until finish()
walk() {
  local dir=$1 dom=$2; shift 2
  mkdir -p "$dir"
  PIVOT_DOMAIN=$dom /usr/bin/python3 "$ROOT/deploy/tools/stack_run.py" --out "$dir" --domain "$dom" --seconds 360 \
    -- --seconds 400 --standby --fault-injection "$@" > "$dir/harness.log" 2>&1 &
  echo $! > "$dir/harness.pid"
  for _ in $(seq 150); do grep -q "plant ready" "$dir/up.log" 2>/dev/null && break; sleep 0.2; done
  grep -q "plant ready" "$dir/up.log" || fail "stack did not start: $(cat "$dir/up.log" "$dir/harness.log")"
}
finish() {  # DIR: 3 s more of walking after the last repair, then the monitor's summary, then the stack stops
  local dir=$1
  sleep 3
  kill -INT "$(cat "$dir/harness.pid")" 2>/dev/null || true
  wait "$(cat "$dir/harness.pid")" || true
}
# DIR STAGE kill|stop|garbage|mute [SECONDS]: one fault, then the wait for its repair (the plant
# has a ready standby again: the next fault is a single fault again), then 2 s
fault() {
  local dir=$1 stage=$2 kind=$3 secs=${4:-1} args=()
  [ "$kind" = kill ] || args=(--for "$secs")
  /usr/bin/python3 "$ROOT/deploy/tools/pivot_fault.py" "$stage" "$kind" "${args[@]}" --logs "$dir/logs" \
    --wait-repaired 40 >> "$dir/faults.log" 2>&1 || fail "$stage $kind: $(tail -3 "$dir/faults.log")
the plant's last lines: $(tail -6 "$dir/logs/plant.log" | cut -c12-400)
pivot up: $(tail -4 "$dir/up.log")"
  sleep 2
}
# DIR kill|stop: kill -9 of the plant's second intake (its relay process, pid from the plant's
# log), or SIGSTOP of it for 1 s (the plant must call it hung by its heartbeat, kill it, and
# SIGCONT then finds it gone); the plant must log its end and start it again within 4 s, and the
# walk go on (the judge below). With lanes split (plant.yaml second_intake: lanes) lane b is then
# heard by no intake until the relay is back: a loss of redundancy, never a damping tick.
relay_fault() {
  local dir=$1 how=$2 pid n
  pid=$(grep -o "second intake: relay pid [0-9]*" "$dir/logs/plant.log" | tail -1 | grep -o "[0-9]*$" || true)
  [ -n "$pid" ] || fail "no second intake in the plant's log"
  n=$(grep -c "second intake: relay pid" "$dir/logs/plant.log")
  if [ "$how" = kill ]; then
    kill -9 "$pid"
    echo "$(date +%H:%M:%S.%3N) killed relay (pid $pid)" >> "$dir/faults.log"
  else
    kill -STOP "$pid"
    echo "$(date +%H:%M:%S.%3N) stopped relay (pid $pid) for 1 s" >> "$dir/faults.log"
    sleep 1
    kill -CONT "$pid" 2>/dev/null || true
    grep -q "the relay (pid $pid) gave no heartbeat" "$dir/logs/plant.log" || fail "the plant did not call its stopped relay hung"
  fi
  for _ in $(seq 40); do [ "$(grep -c "second intake: relay pid" "$dir/logs/plant.log")" -gt "$n" ] && break; sleep 0.1; done
  grep -q "the relay (pid $pid) ended" "$dir/logs/plant.log" || fail "the plant did not log its relay's end"
  [ "$(grep -c "second intake: relay pid" "$dir/logs/plant.log")" -gt "$n" ] || fail "the plant did not start its relay again within 4 s"
  echo "$(date +%H:%M:%S.%3N) repaired: $(grep -o "second intake: relay pid [0-9]*" "$dir/logs/plant.log" | tail -1)" >> "$dir/faults.log"
  sleep 2
}
check() {  # DIR NAME: the walk's verdict
  local dir=$1 name=$2
  finish "$dir"
  [ -f "$dir/summary.json" ] || fail "no summary in $dir: $(tail -5 "$dir/monitor.log" "$dir/harness.log")"
  # The verdict first (a CI excerpt shows a failing test's first lines), then what it was judged on
  local verdict=0
  python3 - "$dir" "$name" "$ROOT/deploy/tools" <<'PY' || verdict=$?
import json, re, sys
sys.path.insert(0, sys.argv[-1])
import damping_events
d, name = sys.argv[1], sys.argv[2]
s = json.load(open(f"{d}/summary.json"))
faults = sum(1 for l in open(f"{d}/faults.log") if re.match(r"[0-9:.]+ (killed|stopped|garbage|mute|starved) ", l))
gaps = [float(m.group(1)) for l in open(f"{d}/logs/plant.log") for m in [re.search(r"' ([0-9.]+) ms after the last good command", l)] if m]
# The same gaps in the plant's own time (samples at 1 kHz), as its 20 ms command timeout counts:
# a stall of the plant itself lengthens the wall-clock gap, not the robot's.
gap_samples = [int(m.group(1)) for l in open(f"{d}/logs/plant.log") for m in [re.search(r"of '[^']+' \((\d+) samples[;)]", l)] if m]
repairs = [float(m.group(1)) for l in open(f"{d}/faults.log") for m in [re.search(r"standby ready again ([0-9.]+) s after", l)] if m]
causes = {}
for l in open(f"{d}/logs/plant.log"):
    if m := re.search(r"command source switched from '[^']+' \((late|degraded|garbage|previous stance|outranked)", l):
        causes[m.group(1)] = causes.get(m.group(1), 0) + 1
print("switches by cause (the plant's log has each): " + ", ".join(f"{k} {v}" for k, v in sorted(causes.items())))
print(f"RESULT {name}: {faults} faults, {s['steps']} steps, fallen {s['fallen']}, damping ticks {s['damping_ticks']}, "
      f"{s['source_switches']} switches (gap p50 {sorted(gaps)[len(gaps) // 2] if gaps else 0:.1f} ms, max {max(gaps, default=0):.1f} ms), "
      f"{s['service_restarts']} restarts, repaired in p50 {sorted(repairs)[len(repairs) // 2] if repairs else 0:.1f} s, "
      f"max {max(repairs, default=0):.1f} s, deadline misses {s['deadline_misses']}")
assert not s["fallen"], f"the robot fell: {s['fall_reason']}"
# A damping tick is a failure unless no source could have covered it: every lane stalled or
# failed at once, a second fault (deploy/tools/damping_events.py; counted and shown here)
damping = damping_events.events(f"{d}/logs/plant.log")
for e in damping:
    print(f"damping at {e['time'][11:]} ({e['kind']}): {'COVERED' if e['covered'] else 'uncovered'}: {e['why']}")
covered = [e for e in damping if e["covered"]]
print(f"damping: {s['damping_ticks']} ticks in {len(damping)} events, {len(covered)} a source could have covered, "
      f"{len(damping) - len(covered)} with every source stalled or failed (a second fault), "
      f"{sum(e['intake'] for e in damping)} of them the plant's intake stalled (every sender's answers held in transit)")
assert not covered, f"the plant damped {s['damping_ticks']} ticks, {len(covered)} events of them a source could have covered"
assert s["damping_ticks"] == 0 or damping, f"the plant damped {s['damping_ticks']} ticks without a watchdog or stance-switch entry"
print(f"switch gaps in samples: p50 {sorted(gap_samples)[len(gap_samples) // 2] if gap_samples else 0}, max {max(gap_samples, default=0)}")
assert len(gap_samples) == len(gaps), "every switch line gives its gap in samples"
relay_kills = sum(1 for l in open(f"{d}/faults.log") if re.search(r" (killed|stopped) relay ", l))
assert s.get("plant_helper_restarts", 0) >= relay_kills, \
    f"{relay_kills} relay kills, {s.get('plant_helper_restarts')} counted in the plant's ServiceStatus.helper_restarts"
# A switch 20 samples or more after the owner's last good command is a takeover too late unless
# no standby could have taken over sooner: it ends a damping event judged uncovered above (every
# source stalled or failed, or the intake held every sender's answers), or the new owner had
# been proven (20 good and agreeing answers in a row) for fewer answers than it was late by (a
# standby still proving itself after its own fault while the owner stalled: a second fault).
from datetime import datetime
def at(stamp):
    return datetime.strptime(stamp[:23], "%Y-%m-%dT%H:%M:%S.%f")
uncovered_at = [at(e["time"]) for e in damping if not e["covered"]]
late = []
for l in open(f"{d}/logs/plant.log"):
    m = re.search(r"command source switched .*' ([0-9.]+) ms after the last good command of '[^']+' \((\d+) samples(?:; '[^']+' proven for (\d+) answers)?(?:; every proven standby as far behind for (\d+) of those samples)?\)", l)
    if not m or int(m.group(2)) < 20:
        continue
    t, gap_ms, gap = at(l), float(m.group(1)), int(m.group(2))
    proven = int(m.group(3)) if m.group(3) is not None else None
    as_late = int(m.group(4)) if m.group(4) is not None else 0
    ended = [u for u in uncovered_at if 0 <= (t - u).total_seconds() * 1e3 <= gap_ms + 2]
    if ended:
        why = "it ends the uncovered damping event at " + ended[0].strftime("%H:%M:%S.%f")[:12]
    elif gap - as_late < 20:
        # The arbiter hands over at the first sample a proven standby has something newer than the
        # late owner: for as_late samples none had (every lane behind at once, a second fault)
        why = f"every proven standby was as far behind as the owner for {as_late} of the {gap} samples: both lanes stalled at once"
    elif proven is not None and proven < gap - 19:
        why = f"the new owner had been proven for {proven} answers: it could not have taken over within 20 samples"
    else:
        why = "LATE: " + (f"the new owner had been proven for {proven} answers" if proven is not None else "no proof count logged")
        late.append(l.strip())
    print(f"switch {gap} samples after the owner's last good command at {l[11:23]}: {why}")
assert not late, f"{len(late)} switch(es) 20 or more samples after the owner's last good command without the damping event of a second fault: {late[0]}"
assert s["source_switches"] >= 1, "no fault made a standby take over"
PY
  cat "$dir/faults.log"
  grep -hE "commands stale|previous stance|fresh commands|no standby ready|redundancy restored" "$dir/logs/plant.log" | cut -c12-23,49- || true
  [ "$verdict" = 0 ] || fail "$name: see the verdict above"
}

echo "== separate processes, both lanes (domain 177)"
A=$W/separate
walk "$A" 177
sleep 6
fault "$A" mpc kill
fault "$A" estimator-b stop 1
fault "$A" planner kill
fault "$A" mpc-b stop 0.1
fault "$A" estimator kill
fault "$A" planner-b stop 10   # the supervisor kills it as hung after 2 s and restarts it
fault "$A" mpc stop 1
fault "$A" estimator-b kill
fault "$A" planner stop 0.1
fault "$A" mpc-b garbage 1     # torques 40 x the limit: refused, the lane loses its role
fault "$A" estimator garbage 1 # NaN estimates: the lane's MPC damps (degraded), the plant hands over
fault "$A" planner-b mute 1    # heartbeat kept, no references
fault "$A" mpc mute 0.5        # heartbeat kept, no commands
fault "$A" planner garbage 1   # NaN references
fault "$A" estimator-b mute 1
fault "$A" mpc starve 1        # runs 10 % of the time: late answers
fault "$A" estimator-b starve 1
relay_fault "$A" kill          # the plant's second intake: started again by the plant
relay_fault "$A" stop          # hung: killed by the plant (its heartbeat), started again
check "$A" separate

echo "== composed chains (domain 178)"
B=$W/composed
walk "$B" 178 --compose
sleep 6
fault "$B" chain kill
fault "$B" chain-b stop 1
fault "$B" chain stop 0.1
fault "$B" chain-b kill
fault "$B" chain garbage 1
fault "$B" chain-b mute 1
check "$B" composed

echo "== lockstep, both lanes (domain 179): a standby's answer steps the plant at the resend"
C=$W/lockstep
mkdir -p "$C/logs"
PIVOT_DOMAIN=179 /usr/bin/python3 "$ROOT/deploy/tools/pivot_up.py" --domain 179 --clock lockstep --standby --seconds 24 \
  --log-dir "$C/logs" --quiet > "$C/up.log" 2>&1 &
sup=$!
for _ in $(seq 150); do grep -q "plant ready" "$C/up.log" 2>/dev/null && break; sleep 0.2; done
grep -q "plant ready" "$C/up.log" || fail "lockstep stack did not start: $(cat "$C/up.log")"
sleep 3
fault "$C" mpc kill
fault "$C" estimator-b kill
fault "$C" planner stop 1
wait "$sup" || true
cat "$C/faults.log"
python3 - "$C/logs/plant.log" <<'PY'
import re, sys
log = open(sys.argv[1]).read()
m = re.search(r"stopped after (\d+) steps \(([0-9.]+) s simulated\).*?(\d+) damping ticks, (\d+) command source switches", log)
assert m, "no stop line in the plant's log"
steps, sim, damping, switches = int(m.group(1)), float(m.group(2)), int(m.group(3)), int(m.group(4))
impacts = len(re.findall(r"impact: step", log))
print(f"RESULT lockstep: 3 faults, {impacts} steps in {sim:.0f} s simulated, fallen {'robot fell' in log}, damping ticks {damping}, {switches} switches")
assert "robot fell" not in log, "the robot fell"
assert damping == 0, f"the plant damped {damping} ticks"
assert switches >= 1, "no fault made a standby take over"
PY
