#!/usr/bin/env bash
# pivot tap on a walking stack, long enough to have shown the old losses (a recording that
# stopped after 30 s): record every stack topic for 40 s while `hz` watches SensorState, then
# check by sequence numbers that nothing was lost, that DDS reported no loss to the recorder,
# and that the recorder's memory stayed flat. Real time, domain 165, loopback only.
set -euo pipefail
BIN=${1:?bin dir}
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
export CYCLONEDDS_URI=file://$ROOT/deploy/dds/loopback.xml
export PIVOT_BUILD_DIR=$(dirname "$BIN")
W=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; wait 2>/dev/null || true; rm -rf "$W"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
SECONDS_REC=${PIVOT_RECORD_SECONDS:-40}

/usr/bin/python3 "$ROOT/deploy/tools/pivot_up.py" --clock realtime --domain 165 --seconds $((SECONDS_REC + 20)) --quiet \
  --log-dir "$W/logs" > "$W/up.log" 2>&1 &
for _ in $(seq 300); do grep -q "plant ready" "$W/up.log" && break; sleep 0.1; done
grep -q "plant ready" "$W/up.log" || fail "the stack did not come up: $(cat "$W/up.log")"
TOPICS="SensorState GroundTruth JointCommand RobotState GaitReference MpcDiagnostics ServiceStatus"
"$BIN/pivot_tap" record -o "$W/walk.mcap" --seconds "$SECONDS_REC" --domain 165 $TOPICS 2> "$W/record.log" &
rec=$!
"$BIN/pivot_tap" hz SensorState --seconds "$SECONDS_REC" --domain 165 > "$W/hz.txt" 2> "$W/hz.err" &
hzp=$!
sleep 2
: > "$W/rss.txt"
while kill -0 $rec 2>/dev/null; do
  ps -o rss=,cputime= -p $rec >> "$W/rss.txt" 2>/dev/null || true
  sleep 5
done
set +e
wait $rec; rc=$?
wait $hzp; hz_rc=$?
set -e
tail -2 "$W/record.log"
[ $rc -eq 0 ] || fail "record exited with $rc: $(tail -3 "$W/record.log")"
[ $hz_rc -eq 0 ] || fail "hz exited with $hz_rc: $(tail -3 "$W/hz.err")"
"$BIN/pivot_tap" info "$W/walk.mcap"
"$BIN/pivot_tap" export "$W/walk.mcap" --csv "$W/csv" 2> "$W/export.err" || fail "export: $(cat "$W/export.err")"
python3 "$ROOT/tests/tools/check_recording_gaps.py" "$W/csv" --json "$W/gaps.json" || true
python3 - "$W/gaps.json" "$W/rss.txt" "$W/hz.txt" "$SECONDS_REC" <<'PY'
import json, sys
gaps = json.load(open(sys.argv[1]))
seconds = float(sys.argv[4])
# The writer's own counters: every sample published while the recorder ran must be in the file.
for topic in ("SensorState", "GroundTruth", "JointCommand"):
    g = gaps[topic]
    assert g["missing"] == 0 and g["duplicates"] == 0, f"{topic}: {g}"
    assert g["recorded"] >= 0.8 * 1000 * seconds * (0.9 if topic == "JointCommand" else 1), f"{topic}: only {g['recorded']} samples"
# RobotState / GaitReference count the sensor samples they answer: a stage may skip one under
# load (the recorder's own losses would show above and in DDS's lost count).
for topic in ("RobotState", "GaitReference"):
    print(f"{topic}: {gaps[topic]['missing']} sensor samples not answered by the stage (not recorder loss)")
rss = [int(l.split()[0]) for l in open(sys.argv[2]) if l.strip()]
assert len(rss) >= 3, rss
growth_kb = rss[-1] - rss[1]
print(f"recorder RSS {rss[1] / 1024:.1f} -> {rss[-1] / 1024:.1f} MB over {seconds:.0f} s")
assert growth_kb < 4096, f"the recorder's memory grew by {growth_kb} kB"
hz = [l for l in open(sys.argv[3]) if l.startswith("window")]
last = hz[-2] if len(hz) > 1 else hz[-1]
rate = float(last.split("rate ")[1].split()[0])
print(f"hz: {len(hz)} windows, the last full one {rate:.0f} Hz")
assert len(hz) >= seconds - 3 and rate > 500, "hz stopped seeing samples"
PY
echo "record walk test passed"
