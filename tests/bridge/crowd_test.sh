#!/usr/bin/env bash
# 50 Foxglove clients, each subscribed to every topic the bridge advertises, on a real-time
# walking stack with the shipped placement (domain 169): the plant's tick rate (simulated time
# over wall time, from GroundTruth seen by a SCHED_FIFO monitor over 5 s) stays within 1 % of the
# rate without them, and the walk goes on; deadline misses, the sensor->command latency, the
# rate pivot tap hz sees (an ordinary process, beside the crowd) and the bridge's CPU are reported.
set -euo pipefail
BIN=${1:?bin dir}
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
W=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  pkill -TERM -P $$ 2>/dev/null || true
  wait 2>/dev/null || true
  rm -rf "$W"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }
command -v node >/dev/null || { echo "SKIP: no node"; exit 77; }
(cd "$HERE/node" && timeout 300 npm ci --no-audit --no-fund --loglevel=error) || fail "npm ci in tests/bridge/node"
CLIENTS=50
rate() { "$BIN/pivot_tap" hz SensorState --domain 169 --seconds 5 2>/dev/null | awk '/^total:/ {print $3}'; }
measure() {  # "tick_rate_hz tap_rate_hz latency_p50 deadline_misses fallen" over the same 5 s
  timeout -s TERM 6 "$BIN/pivot_monitor" --domain 169 --seconds 100000 --fifo 60 --out "$W/$1" > "$W/$1.log" 2>&1 &
  local mon=$! r
  r=$(rate)
  wait $mon 2>/dev/null || true
  python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(round(1000 * d['running_real_time_factor'], 1), sys.argv[2], d['latency_us_p50'], d['deadline_misses'], d['fallen'])" \
    "$W/$1/summary.json" "$r" 2>/dev/null || echo "0 $r 0 0 True"
}
cpu() { awk '{print $14 + $15}' /proc/$1/stat; }
/usr/bin/python3 "$ROOT/deploy/tools/pivot_up.py" --clock realtime --domain 169 --seconds 70 --quiet --log-dir "$W/logs" > "$W/up.log" 2>&1 &
pids+=($!)
"$BIN/pivot_bridge" --domain 169 --port 18769 --max-seconds 70 --max-clients 64 --token-file "$W/token" > "$W/bridge.log" 2>&1 &
bridge=$!
pids+=($bridge)
for _ in $(seq 100); do grep -q "advertising GroundTruth" "$W/bridge.log" && break; sleep 0.2; done
grep -q "advertising GroundTruth" "$W/bridge.log" || fail "the bridge did not advertise GroundTruth: $(tail -5 "$W/bridge.log")"
sleep 2
c0=$(cpu $bridge)
read -r before tap_before lat_before miss_before fell_before <<< "$(measure before)"
c1=$(cpu $bridge)
(cd "$HERE/node" && timeout 60 node crowd.mjs "ws://127.0.0.1:18769/?token=$(cat "$W/token")" $CLIENTS 14 "$W/crowd.json") > "$W/crowd.log" 2>&1 &
crowd=$!
pids+=($crowd)
sleep 4
c2=$(cpu $bridge)
read -r during tap_during lat_during miss_during fell_during <<< "$(measure during)"
c3=$(cpu $bridge)
wait $crowd || fail "the crowd: $(cat "$W/crowd.log")"
hz=$(getconf CLK_TCK)
echo "RESULT $CLIENTS clients on every topic: plant tick rate $before Hz before, $during Hz during (pivot tap hz: $tap_before -> $tap_during);" \
     "latency p50 $lat_before -> $lat_during us; deadline misses in 5 s $miss_before -> $miss_during;" \
     "bridge CPU $(python3 -c "print(round(($c1-$c0)/$hz/5*100,1), '->', round(($c3-$c2)/$hz/5*100,1))") % of a core"
/usr/bin/python3 - "$W/crowd.json" "$before" "$during" "$fell_during" "$CLIENTS" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
before, during, fell, n = float(sys.argv[2]), float(sys.argv[3]), sys.argv[4], int(sys.argv[5])
rs = d["results"]
assert len(rs) == n, f"{len(rs)} clients ran, not {n}"
subscribed = [r["subscribed"] for r in rs]
got = [r["messages"] for r in rs]
errors = [e for r in rs for e in r["errors"]]
print(f"clients: {n}, channels subscribed per client {min(subscribed)}..{max(subscribed)}, "
      f"messages per client {min(got)}..{max(got)}, errors {len(errors)} {errors[:3]}")
assert min(subscribed) >= 8, "a client did not get every topic advertised"
assert min(got) > 0, "a client received nothing"
assert before > 900, f"the stack is not at 1 kHz before the crowd ({before} Hz)"
assert during >= 0.99 * before, f"tick rate fell from {before} to {during} Hz with {n} clients (more than 1 %)"
assert fell == "False", "the robot fell"
PY
echo "crowd test passed"
