#!/usr/bin/env bash
# pivot bridge during a lockstep walk (domain 166), then in real time (domain 168):
#   1. npm's @foxglove/ws-protocol client subscribes to SensorState, GroundTruth and the
#      scene, decodes them from the advertised schemas and checks them against GroundTruth;
#   2. a client that never reads does not change the plant's tick rate (pivot tap hz) or the
#      sensor->command latency (a pivot_monitor over each window), and the bridge's memory stays
#      flat (bounded queue per client).
set -euo pipefail
BIN=${1:?bin dir}
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
W=$(mktemp -d)
pids=()
cleanup() {  # every child of this script (the monitor behind its pipe too), then the folder
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  pkill -TERM -P $$ 2>/dev/null || true
  wait 2>/dev/null || true
  rm -rf "$W"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }
command -v node >/dev/null || { echo "SKIP: no node"; exit 77; }
(cd "$HERE/node" && timeout 300 npm ci --no-audit --no-fund --loglevel=error) || fail "npm ci in tests/bridge/node"

echo "== 1. the Foxglove reference client during a lockstep walk"
/usr/bin/python3 "$ROOT/deploy/tools/pivot_up.py" --clock lockstep --domain 166 --seconds 40 --quiet --log-dir "$W/logs1" > "$W/up1.log" 2>&1 &
pids+=($!)
"$BIN/pivot_bridge" --domain 166 --port 18766 --max-seconds 40 --allow-publish SimControl --token-file "$W/token1" > "$W/bridge1.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do grep -q "advertising GroundTruth" "$W/bridge1.log" && break; sleep 0.2; done
grep -q "advertising GroundTruth" "$W/bridge1.log" || fail "the bridge did not advertise GroundTruth: $(tail -5 "$W/bridge1.log")"
(cd "$HERE/node" && timeout 30 node client.mjs "ws://127.0.0.1:18766/?token=$(cat "$W/token1")" 6 "$W/client.json") || fail "reference client: $(cat "$W/client.json" 2>/dev/null | head -c 600)"
echo "== 1a. what an attacker on this host tries: no token, a wrong one, another page's Origin"
/usr/bin/python3 "$HERE/intruder.py" 127.0.0.1 18766 "$(cat "$W/token1")" || fail "the bridge let an intruder in (above)"
grep -q "refused a client" "$W/bridge1.log" || fail "the bridge did not log the refusals"
echo "== 1b. a client publishes SimControl (pause, resume) through --allow-publish SimControl"
(cd "$HERE/node" && timeout 30 node publish.mjs "ws://127.0.0.1:18766/?token=$(cat "$W/token1")" 2 "$ROOT/idl") || fail "publishing client"
sleep 0.5
grep -q "INFO paused" "$W/logs1/plant.log" || fail "the plant did not pause: $(tail -5 "$W/logs1/plant.log")"
grep -q "INFO resumed" "$W/logs1/plant.log" || fail "the plant did not resume: $(tail -5 "$W/logs1/plant.log")"
grep -q "a client publishes on SimControl" "$W/bridge1.log" || fail "the bridge did not log the publishing client"
echo "ok: the plant paused and resumed on a client's SimControl"
kill "${pids[@]}" 2>/dev/null || true; wait 2>/dev/null || true; pids=()

echo "== 2. a client that never reads, in real time"
rate() {  # SensorState rate seen by pivot tap over 5 s
  "$BIN/pivot_tap" hz SensorState --domain 168 --seconds 5 2>/dev/null | awk '/^total:/ {print $3}'
}
# measure NAME: "rate latency_p50" over the same 5 s: the SensorState rate (pivot tap hz) and the
# sensor->command latency p50 of a pivot_monitor watching just that window (stopped by SIGTERM,
# it writes its summary).
measure() {
  timeout -s TERM 6 "$BIN/pivot_monitor" --domain 168 --seconds 100000 --out "$W/$1" > "$W/$1.log" 2>&1 &
  local mon=$! r l
  r=$(rate)
  wait $mon 2>/dev/null || true
  l=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['latency_us_p50'])" "$W/$1/summary.json" 2>/dev/null || echo 0)
  echo "$r $l"
}
rss() { awk '/VmRSS/ {print $2}' /proc/$1/status; }
/usr/bin/python3 "$ROOT/deploy/tools/pivot_up.py" --clock realtime --domain 168 --seconds 60 --quiet --log-dir "$W/logs2" > "$W/up2.log" 2>&1 &
pids+=($!)
"$BIN/pivot_bridge" --domain 168 --port 18768 --max-seconds 60 --token-file "$W/token2" > "$W/bridge2.log" 2>&1 &
bridge=$!
pids+=($bridge)
for _ in $(seq 100); do grep -q "advertising GroundTruth" "$W/bridge2.log" && break; sleep 0.2; done
grep -q "advertising GroundTruth" "$W/bridge2.log" || fail "the bridge did not advertise GroundTruth"
sleep 2
read -r before lat_before <<< "$(measure before)"
/usr/bin/python3 "$HERE/slow_client.py" 127.0.0.1 18768 25 "$(cat "$W/token2")" > "$W/slow.log" 2>&1 &
pids+=($!)
sleep 3
rss0=$(rss $bridge)
read -r during lat_during <<< "$(measure during)"
rss1=$(rss $bridge)
sleep 3
during2=$(rate)
rss2=$(rss $bridge)
cat "$W/slow.log"
grep -q "subscribed to" "$W/slow.log" || fail "slow client did not subscribe: $(cat "$W/slow.log")"
echo "RESULT slow client: SensorState ${before} Hz before, ${during} and ${during2} Hz while a client never reads;" \
     "sensor->command latency p50 ${lat_before} us before, ${lat_during} us during;" \
     "bridge RSS ${rss0} -> ${rss1} -> ${rss2} kB"
/usr/bin/python3 - "$before" "$during" "$during2" "$lat_before" "$lat_during" "$rss0" "$rss2" <<'PY'
import sys
before, during, during2, lat0, lat1, rss0, rss2 = map(float, sys.argv[1:])
assert lat0 > 0 and lat1 > 0, "no latency measured (monitor)"
assert before > 900, f"the stack is not at 1 kHz before the slow client ({before} Hz)"
assert min(during, during2) > 0.95 * before, f"tick rate fell from {before} to {min(during, during2)} Hz"
# Not a timing goal (the machine is shared): a bridge blocked on its slow client would hold up
# nothing of the chain, so the latency must stay of the same order.
assert lat1 < 2 * lat0 + 200, f"latency p50 rose from {lat0} to {lat1} us"
assert rss2 < rss0 + 8192, f"bridge memory grew by {rss2 - rss0:.0f} kB"
PY
grep "dropped for slow clients" "$W/bridge2.log" | tail -1
echo "bridge test passed"
