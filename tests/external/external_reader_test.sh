#!/usr/bin/env bash
# DDS tools still tap the secured stack (issue 22): a plain C program (tests/external/
# sensor_reader.c: Cyclone and idl/ only) reads SensorState from a secured plant with an
# identity from `pivot keys add`, given to it only by Cyclone XML (a <Security> section, the
# recipe in docs/security.md). Control: the same program without that section reads nothing.
# Then Cyclone's own ddsperf, as an identity of its own, on the secured domain (and without it,
# nothing). Domain 197, loopback only, bounded (~40 s).
set -euo pipefail
BIN=${1:?bin dir}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
LOOP=file://$ROOT/deploy/dds/loopback.xml
W=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$W"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
K=$W/keys
/usr/bin/python3 "$ROOT/deploy/tools/pivot_keys.py" init --dir "$K" > /dev/null
/usr/bin/python3 "$ROOT/deploy/tools/pivot_keys.py" add reader --subscribe SensorState --dir "$K" > /dev/null
/usr/bin/python3 "$ROOT/deploy/tools/pivot_keys.py" add ddsperf --publish 'DDSPerf*@*' --subscribe 'DDSPerf*' --dir "$K" > /dev/null
# security_xml IDENTITY: the <Security> section of an identity of the keystore (pivot keys xml)
security_xml() { /usr/bin/python3 "$ROOT/deploy/tools/pivot_keys.py" xml "$1" --dir "$K"; }
# The secured plant, in lockstep: it publishes its first sample and re-publishes it every 50 ms.
CYCLONEDDS_URI=$LOOP PIVOT_KEYS=$K PIVOT_IDENTITY=plant "$BIN/pivot_plant" --domain 197 --clock lockstep --max-seconds 20 \
  > "$W/plant.log" 2>&1 &
sleep 2
echo "== the C reader with the reader identity in its Cyclone XML"
CYCLONEDDS_URI="$LOOP,$(security_xml reader)" "$BIN/sensor_reader" 197 4 | tee "$W/secured.txt" \
  || fail "the secured C reader got nothing: $(cat "$W/secured.txt"; tail -3 "$W/plant.log")"
echo "== control: the same reader without a <Security> section"
if CYCLONEDDS_URI=$LOOP "$BIN/sensor_reader" 197 3 > "$W/plain.txt" 2>&1; then
  fail "an unsecured reader read the secured plant: $(cat "$W/plain.txt")"
fi
cat "$W/plain.txt"
kill %1 2>/dev/null || true
echo "== Cyclone's ddsperf on the secured domain (identity ddsperf: its topics)"
SEC=$(security_xml ddsperf)
CYCLONEDDS_URI="$LOOP,$SEC" timeout 20 ddsperf -i 197 -D 8 pong > "$W/pong.txt" 2>&1 &
sleep 1
CYCLONEDDS_URI="$LOOP,$SEC" timeout 20 ddsperf -i 197 -D 5 ping 1000Hz > "$W/ping.txt" 2>&1 || true
grep -E "50%" "$W/ping.txt" | tail -2
grep -qE "50%" "$W/ping.txt" || fail "secured ddsperf measured no round trip: $(tail -5 "$W/ping.txt")"
echo "== control: ddsperf without the section against the secured pong"
CYCLONEDDS_URI=$LOOP timeout 20 ddsperf -i 197 -D 3 ping 1000Hz > "$W/ping_plain.txt" 2>&1 || true
if grep -qE "50%" "$W/ping_plain.txt"; then fail "an unsecured ddsperf got answers from the secured one"; fi
echo "unsecured ddsperf: no round trip ($(wc -l < "$W/ping_plain.txt") lines of output, none a latency report)"
echo "external reader test passed"
