#!/usr/bin/env bash
# pivot view FILE.mcap in headless Chromium (issue 25): a short real-time walk recorded through the
# stack harness (deploy/tools/stack_run.py --record, domain 133), then pivot_bridge --play on it
# (no DDS domain joined) and the page driven with its own timeline controls (view_playback.mjs):
# pausing holds the position and the step; a seek to a quarter lands there and the view follows;
# two ticks on move 2 ms; 2x plays faster than the clock. The screenshots show the robot, its
# footprints and the COM's ground projection; they are kept in $PIVOT_VIEW_SHOTS (default: a
# temporary folder).
set -euo pipefail
BIN=${1:?bin dir}
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
export CYCLONEDDS_URI=file://$ROOT/deploy/dds/loopback.xml
export PIVOT_BUILD_DIR=$(dirname "$BIN")
W=$(mktemp -d)
SHOTS=${PIVOT_VIEW_SHOTS:-$W}
mkdir -p "$SHOTS"
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; rm -rf "$W"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }
CHROME=$(command -v chromium || command -v chromium-browser || true)
[ -n "$CHROME" ] || { echo "SKIP: no chromium"; exit 77; }
WEB=$ROOT/services/bridge/web
[ -f "$WEB/node_modules/three/build/three.module.min.js" ] || (cd "$WEB" && timeout 300 npm ci --no-audit --no-fund --loglevel=error) \
  || fail "npm ci in services/bridge/web"
(cd "$HERE/node" && [ -d node_modules ] || timeout 300 npm ci --no-audit --no-fund --loglevel=error) || fail "npm ci in tests/bridge/node"

# A real-time walk (its recording's timeline is the wall clock's), as pivot walk records one
PIVOT_DOMAIN=133 timeout 120 /usr/bin/python3 "$ROOT/deploy/tools/stack_run.py" --out "$W/run" --domain 133 \
  --seconds 5 --record > "$W/harness.log" 2>&1 || fail "the recorded walk: $(tail -n 5 "$W/harness.log" "$W/run/monitor.log" "$W/run/up.log")"
[ -s "$W/run/recording.mcap" ] || fail "no recording: $(tail -5 "$W/harness.log" "$W/run/logs/record.log")"
"$BIN/pivot_tap" info "$W/run/recording.mcap" | head -12

"$BIN/pivot_bridge" --play "$W/run/recording.mcap" --port 18733 --web "$WEB" --max-seconds 90 --token-file "$W/token" > "$W/bridge.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do grep -q "playing" "$W/bridge.log" && grep -q "Foxglove WebSocket server" "$W/bridge.log" && break; sleep 0.2; done
grep -q "playing" "$W/bridge.log" || fail "the bridge did not play: $(tail -5 "$W/bridge.log")"
TOKEN=$(cat "$W/token")
# A bad playback command is refused with its reason (400), and the bridge plays on
/usr/bin/python3 - "$TOKEN" <<'PY' || fail "a bad playback command was not refused with 400"
import sys, urllib.error, urllib.request
def post(body, token):
    req = urllib.request.Request("http://127.0.0.1:18733/playback", data=body.encode(), method="POST",
                                 headers={"Cookie": f"pivot_bridge_token={token}"} if token else {})
    try:
        with urllib.request.urlopen(req, timeout=5) as r:
            return r.status, r.read().decode()
    except urllib.error.HTTPError as e:
        return e.code, e.read().decode()
code, body = post("seek soon", sys.argv[1])
print(f"POST /playback 'seek soon': {code} {body}")
assert code == 400 and "not a number" in body
code, body = post("pause", "")
print(f"POST /playback without the token: {code}")
assert code == 403, "the timeline obeyed a request without the token"
PY
(cd "$HERE/node" && timeout 120 node view_playback.mjs "$CHROME" "http://127.0.0.1:18733/?token=$TOKEN" "$SHOTS" "$W/playback.json") \
  || fail "headless Chromium: $(tail -5 "$W/bridge.log")"
/usr/bin/python3 - "$W/playback.json" "$SHOTS" <<'PY'
import json, sys
from PIL import Image
r, shots = json.load(open(sys.argv[1])), sys.argv[2]
a, b = r["paused"]
print(f"paused: position {a['state']['position_s']:.3f} -> {b['state']['position_s']:.3f} s, step {a['seen']['step']} -> {b['seen']['step']}")
assert a["state"]["paused"] and b["state"]["paused"], "the pause button did not pause"
assert a["state"]["position_s"] == b["state"]["position_s"] and a["seen"]["step"] == b["seen"]["step"], "paused, the view moved"
s = r["seek"]
print(f"seek to {s['to']:.3f} s: at {s['state']['position_s']:.3f} s, sim time on the page {s['seen']['time']}, step {s['seen']['step']}")
assert abs(s["state"]["position_s"] - s["to"]) < 0.01, "the seek did not land where asked"
assert int(s["seen"]["step"]) <= int(b["seen"]["step"]), "after seeking back the page shows a later step"
st = r["step"]
moved = st["state"]["position_s"] - s["state"]["position_s"]
print(f"two ticks on: +{moved * 1e3:.2f} ms, paused {st['state']['paused']}")
assert st["state"]["paused"] and 0.0005 < moved < 0.02, "two steps did not move two ticks"
f = r["fast"]
gained = f["state"]["position_s"] - f["from"]
print(f"2x for 1.5 s: +{gained:.2f} s of the recording (speed {f['state']['speed']}), at_end {f['state']['at_end']}")
assert f["state"]["speed"] == 2 and (gained > 2.2 or f["state"]["at_end"]), "2x did not play faster than the clock"
img = Image.open(f"{shots}/playback_seek.png").convert("RGB")
view = img.crop((0, 44, img.width - 420, img.height - 60))  # the 3D canvas above the timeline
px = list(view.getdata())
count = lambda c: sum(1 for p in px if max(abs(p[i] - c[i]) for i in range(3)) <= 12)
com, right, left = count((255, 210, 31)), count((242, 160, 126)), count((127, 185, 224))
robot = sum(1 for r_, g, b_ in px if r_ > 150 and 50 < g < 130 and b_ < 80)
print(f"RESULT playback: COM projection pixels {com}, footprint pixels {right} right / {left} left, right-leg pixels {robot}")
assert com > 20, "no COM projection drawn"
assert right + left > 40, "no footprints drawn"
assert robot > 200, "the robot is not on the view"
PY
echo "playback test passed"
