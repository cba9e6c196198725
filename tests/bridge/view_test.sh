#!/usr/bin/env bash
# pivot view in headless Chromium (driven through the DevTools protocol, view_shots.mjs) during a
# lockstep walk (domain 131): two screenshots four seconds apart; the 3D view is not blank (the robot's colours are on it) and the step counter
# has advanced. The screenshots are kept in $PIVOT_VIEW_SHOTS (default: a temporary folder).
# PIVOT_VIEW_TERRAIN=FILE (a terrain file, e.g. terrain/rough_2cm.yaml): the walk on that ground,
# the bridge told it (--terrain), and the page must have drawn its heights (/pivot/terrain).
set -euo pipefail
BIN=${1:?bin dir}
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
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
TERRAIN=${PIVOT_VIEW_TERRAIN:-}
ground=()
[ -z "$TERRAIN" ] || ground=(--terrain "$TERRAIN")
DOMAIN=${PIVOT_VIEW_DOMAIN:-131}
PORT=$((18600 + DOMAIN))
/usr/bin/python3 "$ROOT/deploy/tools/pivot_up.py" --clock lockstep --domain "$DOMAIN" --seconds 60 --quiet --log-dir "$W/logs" "${ground[@]}" > "$W/up.log" 2>&1 &
pids+=($!)
"$BIN/pivot_bridge" --domain "$DOMAIN" --port "$PORT" --web "$WEB" --max-seconds 60 --token-file "$W/token" "${ground[@]}" > "$W/bridge.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do grep -q "advertising GroundTruth" "$W/bridge.log" && break; sleep 0.2; done
grep -q "advertising GroundTruth" "$W/bridge.log" || fail "the bridge did not come up: $(tail -5 "$W/bridge.log")"
(cd "$HERE/node" && [ -d node_modules ] || timeout 300 npm ci --no-audit --no-fund --loglevel=error) || fail "npm ci in tests/bridge/node"
(cd "$HERE/node" && timeout 120 node view_shots.mjs "$CHROME" "http://127.0.0.1:$PORT/?token=$(cat "$W/token")" 4 "$SHOTS/view1.png" "$SHOTS/view2.png" "$W/steps.json") \
  || fail "headless Chromium: $(tail -5 "$W/bridge.log")"
/usr/bin/python3 - "$SHOTS/view1.png" "$SHOTS/view2.png" "$W/steps.json" "$TERRAIN" <<'PY'
import json, sys
from PIL import Image, ImageStat
shown = json.load(open(sys.argv[3]))
steps, terrain = shown["steps"], sys.argv[4]
for png in sys.argv[1:3]:
    img = Image.open(png).convert("RGB")
    view = img.crop((0, 44, img.width - 420, img.height))  # the 3D canvas
    spread = max(ImageStat.Stat(view).stddev)
    # The right leg is drawn orange (0.85, 0.33, 0.10), the left blue (0, 0.45, 0.74).
    px = view.getdata()
    orange = sum(1 for r, g, b in px if r > 150 and 50 < g < 130 and b < 80)
    blue = sum(1 for r, g, b in px if r < 60 and 80 < g < 160 and b > 120)
    print(f"{png}: 3D view pixel spread {spread:.1f}, right-leg pixels {orange}, left-leg pixels {blue}")
    assert spread > 10, "the 3D view is blank"
    assert orange > 200 and blue > 200, "the robot is not on the 3D view"
print(f"RESULT view: step counter {steps[0]} -> {steps[1]}" + (f", terrain {terrain}: drew {shown['terrain']!r} (height meshes, friction patches)" if terrain else ""))
assert steps[1] > steps[0], "the step counter did not advance"
if terrain:
    assert shown["terrain"] and int(shown["terrain"].split()[0]) >= 1, "the page drew no height mesh of the terrain"
PY
echo "view test passed"
