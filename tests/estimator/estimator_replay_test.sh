#!/usr/bin/env bash
# Estimator regression test on recorded data: the sensor-replay plant (`pivot tap replay`
# of tests/data/walk_noisy_sensors.mcap, SensorState only, original timing) drives a fresh
# pivot_estimator; its RobotState output must equal the RobotState recorded with the same
# input (tests/data/make_estimator_fixture.sh). The first 100 ms are the filter's warm-up (the
# recorded estimator had run for 3 s already) and are compared only for stance. Domain 164.
set -euo pipefail
BIN=${1:?bin dir}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
export CYCLONEDDS_URI=file://$ROOT/deploy/dds/loopback.xml
D=164
W=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$W"' EXIT
FIXTURE=$ROOT/tests/data/walk_noisy_sensors.mcap

# One replay; prints how many samples the estimator processed. At half speed (the estimator
# does not use arrival times) so that a loaded machine does not make it skip samples; if it
# still skipped some (its input keeps the newest 16), the comparison would be meaningless and
# the replay is repeated, at most three times.
replay_once() {
  "$BIN/pivot_estimator" --domain $D --config "$ROOT/tests/config/estimator_noise.yaml" > "$W/estimator.log" 2>&1 &
  local est=$!
  "$BIN/pivot_tap" record --domain $D --seconds 12 -o "$W/out.mcap" RobotState 2> "$W/record.log" &
  local rec=$!
  sleep 1.5
  "$BIN/pivot_tap" replay "$FIXTURE" --topic SensorState --domain $D --rate 0.5 >&2
  sleep 0.5
  kill -INT $rec; wait $rec || true
  kill -INT $est; wait $est || true
  sed -nE 's/.*stopped after ([0-9]+) estimates.*/\1/p' "$W/estimator.log"
}
N=$(python3 -c "import sys; print(sum(1 for _ in open(sys.argv[1])) - 1)" <("$BIN/pivot_tap" export "$FIXTURE" --csv "$W/rec" 2>/dev/null; cat "$W/rec/SensorState.csv"))
for attempt in 1 2 3; do
  done_n=$(replay_once)
  echo "attempt $attempt: the estimator processed $done_n of $N replayed samples"
  [ "$done_n" = "$N" ] && break
done
[ "$done_n" = "$N" ] || { echo "FAIL: the estimator skipped replayed samples in 3 attempts (machine overloaded?)"; exit 1; }
# On clean recorded data the estimator has nothing to complain about: any warning or error fails
# (but the one every --insecure process gives at its start: the tests run unsecured).
if grep -E " (WARN|ERROR) |rejected" "$W/estimator.log" | grep -v "INSECURE: DDS Security is off"; then
  echo "FAIL: the estimator complained on recorded data (above)"
  exit 1
fi

"$BIN/pivot_tap" export "$W/out.mcap" --csv "$W/out"
python3 - "$W/rec/RobotState.csv" "$W/out/RobotState.csv" <<'PY'
import csv, sys
rec = {int(r["sensor_seq"]): r for r in csv.DictReader(open(sys.argv[1]))}
out = {int(r["sensor_seq"]): r for r in csv.DictReader(open(sys.argv[2]))}
seqs = sorted(rec)
common = [s for s in seqs if s in out]
print(f"recorded RobotState {len(rec)}, estimator output {len(out)}, common {len(common)}")
assert len(common) >= 0.99 * len(rec), "the estimator missed replayed samples"
numeric = [k for k in next(iter(rec.values())) if k.startswith(("q[", "qd[", "com_", "angular_momentum"))]
warm = seqs[0] + 100
worst, worst_key, stance_bad = 0.0, None, 0
for s in common:
    a, b = rec[s], out[s]
    stance_bad += a["stance"] != b["stance"]
    if s < warm:
        continue
    for k in numeric:
        d = abs(float(a[k]) - float(b[k]))
        if d > worst:
            worst, worst_key = d, (s, k)
print(f"after the 100-sample warm-up: max |difference| {worst:.3g} at {worst_key}; stance mismatches {stance_bad}")
assert stance_bad == 0
assert worst < 1e-9, "the estimator's output changed on recorded data"
PY
echo "estimator replay test passed"
