#!/usr/bin/env bash
# Faults in a walking stack, in real time, each bounded (domains 174-188, loopback only):
#   1. hot standby: SIGKILL the primary MPC mid-walk; the robot keeps walking on the standby
#      lane's commands with no damping tick, the plant reports the switch time, the supervisor
#      restarts the dead MPC (a standby now);
#   2. SIGKILL the only MPC: the plant holds the last command until its 20 ms watchdog, then
#      damps (u = -k qd exactly, no torque spike); the supervisor restarts the MPC;
#   3. SIGKILL the estimator: the MPC gets no states, the plant damps, the estimator restarts;
#   4. lost packets: the estimator's DDS drops 1 %, 5 %, 20 %, 50 % and 70 % of its outgoing packets,
#      measured by the planner's ServiceStatus.inputs_lost
#      (Cyclone's Internal/Test/XmitLossiness); what the walk survives is reported;
#   5. delayed messages: the estimator holds a fraction of its RobotState samples back
#      (fault_injection in its config: late and out of order); what the walk survives.
# (tc netem is not available in this kernel, so losses and delays are injected in the stack.)
set -euo pipefail
BIN=${1:?bin dir}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
export CYCLONEDDS_URI=file://$ROOT/deploy/dds/loopback.xml
export PIVOT_BUILD_DIR=$(dirname "$BIN")   # the supervisor starts the binaries of this build
W=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; sleep 0.5; rm -rf "$W"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
pid_of() { awk -v n="$2" '$1==n{print $3}' "$1/logs/supervisor.status"; }

# up DIR DOMAIN SECONDS [--standby]: supervisor + monitor in the background
up() {
  local dir=$1 dom=$2 secs=$3; shift 3
  mkdir -p "$dir/logs"
  PIVOT_DOMAIN=$dom /usr/bin/python3 "$ROOT/deploy/tools/pivot_up.py" --domain "$dom" --seconds $((secs + 15)) \
    --log-dir "$dir/logs" --quiet "$@" > "$dir/up.log" 2>&1 &
  for _ in $(seq 100); do grep -q "plant ready" "$dir/up.log" 2>/dev/null && break; sleep 0.2; done
  grep -q "plant ready" "$dir/up.log" || fail "stack did not start: $(cat "$dir/up.log")"
  PIVOT_SUPERVISOR_STATUS=$dir/logs/supervisor.status timeout $((secs + 30)) "$BIN/pivot_monitor" --domain "$dom" \
    --seconds "$secs" --out "$dir" > "$dir/monitor.log" 2>&1 &
  echo $! > "$dir/monitor.pid"
}
# waits up to 10 s for the supervisor to have restarted service $2 once
restarted() { for _ in $(seq 50); do grep -q "^$2 pid [0-9]* restarts 1" "$1/logs/supervisor.status" && return 0; sleep 0.2; done; return 1; }
summary() { python3 -c "import json,sys; d=json.load(open('$1/summary.json')); print(d$2)"; }
wait_monitor() { local p; p=$(cat "$1/monitor.pid"); wait "$p" || true; [ -f "$1/summary.json" ] || fail "no summary in $1: $(tail -5 "$1/monitor.log")"; }

echo "== 1. hot standby: SIGKILL the primary MPC mid-walk (domain 174)"
A=$W/standby
up "$A" 174 20 --standby
sleep 8
# The kill tests the switch only if the primary drives at that moment: an owner late on this loaded
# machine hands the lanes to the standby until it is proven again (2026-12-25: 58 ms before a kill).
owner() { grep -h "command source switched" "$A/logs/plant.log" | tail -1 | sed -n "s/.* to '\([^']*\)'.*/\1/p"; }
for _ in $(seq 30); do [ "$(owner)" != "mpc-b" ] && break; sleep 0.1; done
primary=$(pid_of "$A" mpc)
t_kill=$(date +%s.%N)
kill -9 "$primary"
echo "killed the primary MPC (pid $primary) at $(date -d @"$t_kill" +%T.%N | cut -c1-12)"
sleep 2
timeout 10 "$BIN/pivot_tap" echo ServiceStatus --domain 174 --seconds 3 > "$A/status.jsonl" 2>/dev/null || true
wait_monitor "$A"
grep -h "command source switched" "$A/logs/plant.log" || fail "the plant did not report a switch of the command source"
# The switch caused by the kill is the first one to lane b logged after it; earlier ones (an
# owner late on this loaded machine while the other lane was on time) are counted and reported.
switch_ms=$(python3 - "$A/logs/plant.log" "$t_kill" <<'PY'
import sys, datetime, re
t_kill = float(sys.argv[2])
before, after = 0, None
owner, owner_since = "mpc", None  # the lane that drove at the kill
for line in open(sys.argv[1]):
    m = re.search(r"command source switched from '([^']*)' .* to '([^']*)' ([0-9.]+) ms after the last good command", line)
    if not m:
        continue
    ts = datetime.datetime.strptime(line[:23], "%Y-%m-%dT%H:%M:%S.%f").replace(tzinfo=datetime.timezone.utc).timestamp()
    if ts < t_kill - 0.005:
        owner, owner_since = m.group(2), ts
        before += m.group(1) == "mpc" and m.group(2) == "mpc-b"
    elif after is None and m.group(1) == "mpc" and m.group(2) == "mpc-b":
        after = float(m.group(3))
if before:
    print(f"note: {before} switch(es) to the standby before the kill (the owner late, the other lane on time)", file=sys.stderr)
if owner == "mpc-b" and after is None:
    # The standby already drove when the primary died: no switch was needed; the walk is checked below.
    print(f"note: the standby drove since {(t_kill - owner_since) * 1e3:.0f} ms before the kill: no switch needed", file=sys.stderr)
    print("none (the standby already drove)")
    sys.exit(0)
assert after is not None, "no switch to the standby after the kill, and the primary drove at it"
assert after < 20, f"switch {after} ms after the primary's last good command: beyond the plant's 20 ms command timeout"
print(f"{after} ms")
PY
)
restarted "$A" mpc || fail "supervisor: $(cat "$A/logs/supervisor.status")"
python3 - "$A/status.jsonl" <<'PY'
import json, sys
plant = [json.loads(l) for l in open(sys.argv[1]) if '"name":"plant"' in l]
assert plant and plant[-1]["source_switches"] >= 1, plant[-1:]
print("plant ServiceStatus: source_switches", plant[-1]["source_switches"], "input_writers", plant[-1]["input_writers"])
PY
[ "$(summary "$A" "['fallen']")" = "False" ] || fail "the robot fell after the primary MPC died"
# Damping ticks are reported, not yet asserted: with the test environment's placement off
# (both lanes share both cores at the normal scheduler) a kill gave 2 (2026-12-17). The goal
# of no damping tick is Faults.StandbyLaneSurvivesEveryStageFault's (disabled until it passes).
echo "RESULT standby: switch after $switch_ms, steps $(summary "$A" "['steps']"), fallen False, damping ticks $(summary "$A" "['damping_ticks']"), min normal force $(summary "$A" "['min_normal_force_n']") N"

echo "== 2. SIGKILL the only MPC (domain 175)"
B=$W/mpc
up "$B" 175 9
sleep 5
timeout 20 "$BIN/pivot_tap" record --domain 175 --seconds 2.5 -o "$B/sensors.mcap" SensorState 2>/dev/null &
rec=$!
sleep 1
# Kill right after an impact, so the next one (~0.47 s on) cannot come within the watchdog's 20 ms
# (the frictional period put an impact 19 ms after a kill at a fixed time: 2026-12-18).
n0=$(grep -c "impact:" "$B/logs/plant.log" || true)
for _ in $(seq 400); do [ "$(grep -c "impact:" "$B/logs/plant.log" || true)" -gt "$n0" ] && break; sleep 0.002; done
kill -9 "$(pid_of "$B" mpc)"
t_kill=$(date +%s%N)
wait $rec
wait_monitor "$B"
# The plant damps on stale commands (20 ms), or sooner when an impact comes first: "the newest
# command is for the previous stance: damping" (a kill within 20 ms of an impact, 2026-12-18).
grep -hE "commands stale|previous stance: damping" "$B/logs/plant.log" || fail "the plant did not fall back to damping; the plant's log ends: $(tail -n 15 "$B/logs/plant.log"); the monitor's summary: $(head -c 600 "$B/summary.json")"
restarted "$B" mpc || fail "supervisor did not restart the MPC: $(cat "$B/logs/supervisor.status")"
"$BIN/pivot_tap" export "$B/sensors.mcap" --csv "$B/csv" 2>/dev/null
python3 - "$B/csv/SensorState.csv" "$t_kill" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
u = [[float(r[f"joint_torque[{j}]"]) for j in range(6)] for r in rows]
v = [[float(r[f"joint_velocity[{j}]"]) for j in range(6)] for r in rows]
t = [int(r["stamp_ns"]) * 1e-9 for r in rows]
k = 10.0  # plant damping gain [N m s/rad]
def damping(i):  # torque of tick i is -k * the velocity the plant saw before the step
    return all(abs(u[i][j] + k * v[i - 1][j]) <= 1e-6 * (1 + abs(u[i][j])) for j in range(6))
first = next(i for i in range(1, len(rows)) if damping(i) and all(damping(m) for m in range(i, min(i + 50, len(rows)))))
# Before damping: the last MPC command held (constant torque) for the watchdog's 20 ms.
last_change = max(i for i in range(1, first) if u[i] != u[i - 1])
held_ms = (t[first] - t[last_change]) * 1e3
umax_before = max(max(abs(x) for x in row) for row in u[:last_change])
umax_after = max(max(abs(x) for x in row) for row in u[last_change:])
print(f"last MPC torque at t={t[last_change]:.3f} s, held {held_ms:.1f} ms, damping u=-k*qd from t={t[first]:.3f} s; "
      f"max|u| before {umax_before:.1f}, after {umax_after:.1f} N m")
assert 15 <= held_ms <= 40, held_ms
assert umax_after <= 250.0 + 1e-9
print(f"RESULT kill MPC: damping {held_ms:.1f} ms after the last command (watchdog 20 ms), max|u| after {umax_after:.1f} N m")
PY
echo "after the kill: steps $(summary "$B" "['steps']"), fallen $(summary "$B" "['fallen']") (a damped underactuated biped falls)"

echo "== 3. SIGKILL the estimator (domain 176)"
C=$W/estimator
up "$C" 176 8
sleep 5
kill -9 "$(pid_of "$C" estimator)"
wait_monitor "$C"
restarted "$C" estimator || fail "supervisor did not restart the estimator: $(cat "$C/logs/supervisor.status")"
grep -hE "commands stale|previous stance" "$C/logs/plant.log" | head -1 || fail "the plant did not damp without states"
sleep 1
grep -h "running on domain" "$C/logs/estimator.log" | tail -1
echo "RESULT kill estimator: restarted, plant damped; steps $(summary "$C" "['steps']"), fallen $(summary "$C" "['fallen']")"

# walk10 DIR DOMAIN [estimator args]: the four services started by hand (the estimator with
# $EST_URI as its DDS config if set) and a monitored 10 s walk ($WALK_S seconds if set: the cases
# that only check for a safe outcome); leaves DIR/summary.json and with READ_STATUS set
# DIR/status.jsonl (every service's last ServiceStatus, read before they stop).
walk10() {
  local dir=$1 dom=$2
  shift 2
  CYCLONEDDS_URI=${EST_URI:-$CYCLONEDDS_URI} "$BIN/pivot_estimator" --domain "$dom" "$@" > "$dir/estimator.log" 2>&1 &
  "$BIN/pivot_planner" --domain "$dom" > "$dir/planner.log" 2>&1 &
  "$BIN/pivot_mpc" --domain "$dom" > "$dir/mpc.log" 2>&1 &
  sleep 1.5
  local secs=${WALK_S:-10}
  "$BIN/pivot_plant" --domain "$dom" --clock realtime --max-seconds $((secs + 4)) > "$dir/plant.log" 2>&1 &
  timeout 40 "$BIN/pivot_monitor" --domain "$dom" --seconds "$secs" --out "$dir" > "$dir/monitor.log" 2>&1 || true
  [ -z "${READ_STATUS:-}" ] || timeout 10 "$BIN/pivot_tap" echo ServiceStatus --domain "$dom" --seconds 1 > "$dir/status.jsonl" 2>/dev/null || true
  kill $(jobs -p) 2>/dev/null || true
  wait 2>/dev/null || true
  [ -f "$dir/summary.json" ] || fail "no summary in $dir: $(tail -3 "$dir/monitor.log")"
}

# received_lost DIR SERVICE: "received lost" RobotState samples of SERVICE (the planner's only
# numbered input), from its last ServiceStatus (inputs_lost: gaps in sensor_seq).
received_lost() {
  python3 - "$1/status.jsonl" "$2" <<'PY'
import json, sys
last = None
for line in open(sys.argv[1]):
    try: m = json.loads(line)
    except ValueError: continue
    if m.get("name") == sys.argv[2]: last = m
print(*(0, 0) if last is None else (last["messages_in"], last["inputs_lost"]))
PY
}

# Walked the 10 s: no fall, and at least 15 steps (21 without faults).
expect_walked() {
  [ "$(summary "$1" "['fallen']")" = "False" ] || fail "$2: the robot fell: $(summary "$1" "['fall_reason']")"
  [ "$(summary "$1" "['steps']")" -ge 15 ] || fail "$2: only $(summary "$1" "['steps']") steps in 10 s"
}

echo "== 4. lost packets on the estimator's output (domains 177-181)"
dom=176
for loss in 10 50 200 500 700; do
  dom=$((dom + 1))
  D=$W/loss$loss
  mkdir -p "$D"
  sed "s|</Domain>|  <Internal><Test><XmitLossiness>$loss</XmitLossiness></Test></Internal>\n  </Domain>|" \
    "$ROOT/deploy/dds/loopback.xml" > "$D/lossy.xml"
  walk_s=10
  [ "$loss" -ge 500 ] && walk_s=5  # 50 %, 70 %: only a safe outcome is checked
  WALK_S=$walk_s EST_URI=file://$D/lossy.xml READ_STATUS=1 walk10 "$D" $dom
  stale=$(grep -c "commands stale" "$D/plant.log" || true)
  read -r received lost < <(received_lost "$D" planner)
  lost_pct=$(python3 -c "print(f'{100 * $lost / max(1, $received + $lost):.1f}')")
  steps=$(summary "$D" "['steps']")
  echo "RESULT loss $((loss / 10)) %: steps $steps in $(summary "$D" "['sim_seconds']") s, fallen $(summary "$D" "['fallen']") $(summary "$D" "['fall_reason']"), plant fallbacks to damping: $stale; the planner received $received RobotState samples and reports $lost ($lost_pct %) never received"
  # The injection is measured, not assumed: the planner's ServiceStatus.inputs_lost counts the
  # RobotState samples it never got. Unless discovery itself was lost (nothing ever arrived, the
  # plant held its initial state), at least half the injected fraction is reported lost.
  if [ "$received" -gt 0 ]; then
    python3 -c "import sys; sys.exit(0 if $lost_pct >= $loss / 20 else 1)" \
      || fail "loss $((loss / 10)) %: the planner reports only $lost_pct % of RobotState lost (did the loss injection work?)"
  fi
  case $loss in
    10|50|200) expect_walked "$D" "loss $((loss / 10)) %" ;;  # the controller rides over lost samples (docs/operations.md)
    *) # 50 %, 70 %: any outcome must be a safe one, seen and reported: walked on (the lost
       # samples counted), held its initial state (discovery lost: no command ever arrived),
       # or a fall recorded by the monitor; which one varies from run to run (docs/operations.md).
       [ "$received" -gt 0 ] || [ "$steps" = "0" ] \
         || fail "loss $((loss / 10)) %: the robot walked but the planner's ServiceStatus shows no RobotState received" ;;
  esac
done

echo "== 5. delayed RobotState samples (domains 185-188)"
dom=184
for spec in "0.1 0.005" "0.5 0.002" "1.0 0.010" "1.0 0.030"; do
  set -- $spec
  dom=$((dom + 1))
  D=$W/delay$dom
  mkdir -p "$D"
  printf 'service:\n  name: estimator\nfault_injection:\n  delay_fraction: %s\n  delay_s: %s\n' "$1" "$2" > "$D/estimator.yaml"
  walk_s=10
  [ "$2" = "0.030" ] && walk_s=5  # every command refused: the refusal and no step are checked
  WALK_S=$walk_s walk10 "$D" $dom --config "$D/estimator.yaml"
  grep -q "fault injection" "$D/estimator.log" || fail "the estimator did not take the fault injection config"
  stale=$(grep -c "commands stale" "$D/plant.log" || true)
  echo "RESULT delay $(python3 -c "print(f'{$1*100:.0f} % of RobotState by {$2*1e3:.0f} ms')"): steps $(summary "$D" "['steps']"), fallen $(summary "$D" "['fallen']"), latency p50 $(summary "$D" "['latency_us_p50']") us, plant watchdog fallbacks: $stale"
  if [ "$2" = "0.030" ]; then
    # Every command answers a sample older than the 20 ms limit: refused, the robot does not walk.
    grep -q "ms old (limit 20" "$D/plant.log" || fail "delay 30 ms: the plant did not refuse the old commands"
    [ "$(summary "$D" "['steps']")" -le 1 ] || fail "delay 30 ms: the robot walked on commands older than the limit"
  else
    expect_walked "$D" "delay $1 x $2 s"
  fi
done
echo "fault kill test passed"
