#!/bin/bash
# cross_plant.sh [SECONDS] [OUT]: the unchanged stack over DDS in lockstep on each plant (ODE pinned,
# ODE frictional, MuJoCo), each walk recorded (GroundTruth, MpcDiagnostics) for SECONDS of wall
# time, then one table measured the same way for all (deploy/tools/plant_table.py).
# Loopback only, unsecured (a measurement, not a deployment), domain 230.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
B=${PIVOT_BUILD_DIR:-$ROOT/build}/bin
SECONDS_EACH=${1:-60}
OUT=${2:-$ROOT/run/cross_plant}
export PIVOT_INSECURE=1 PIVOT_PLACEMENT=off CYCLONEDDS_URI=file://$ROOT/deploy/dds/loopback.xml
D=230
mkdir -p "$OUT"
sed "s#^robot: .*#robot: $ROOT/deploy/config/robot.yaml#; s#^initial_states: .*#initial_states: $ROOT/deploy/config/initial_states.yaml#; s#^terrain: [^ ]*#terrain: $ROOT/deploy/config/terrain.yaml#" \
  "$ROOT/deploy/config/plant.yaml" > "$OUT/plant.yaml"
sed 's/^  contact: [a-z]*/  contact: pinned/' "$OUT/plant.yaml" > "$OUT/pinned.yaml"
sed 's/^  contact: [a-z]*/  contact: frictional/' "$OUT/plant.yaml" > "$OUT/frictional.yaml"
walk() {  # NAME PLANT-COMMAND...
  local name=$1; shift
  echo "cross_plant: $name, ${SECONDS_EACH} s" >&2
  "$B/pivot_estimator" --domain $D > "$OUT/$name.estimator.log" 2>&1 & local e=$!
  "$B/pivot_planner" --domain $D > "$OUT/$name.planner.log" 2>&1 & local p=$!
  "$B/pivot_mpc" --domain $D > "$OUT/$name.mpc.log" 2>&1 & local m=$!
  sleep 1
  "$@" --domain $D --clock lockstep --max-seconds $((SECONDS_EACH + 5)) > "$OUT/$name.plant.log" 2>&1 & local pl=$!
  "$B/pivot_tap" record --domain $D -o "$OUT/$name.mcap" --seconds "$SECONDS_EACH" GroundTruth MpcDiagnostics > "$OUT/$name.tap.log" 2>&1
  kill $pl $e $p $m 2>/dev/null || true
  wait $pl $e $p $m 2>/dev/null || true
  rm -rf "${OUT:?}/$name"
  "$B/pivot_tap" export "$OUT/$name.mcap" --csv "$OUT/$name" > /dev/null
}
walk ode_pinned "$B/pivot_plant" --config "$OUT/pinned.yaml"
walk ode_frictional "$B/pivot_plant" --config "$OUT/frictional.yaml"
walk mujoco "$B/pivot_mujoco_plant" --model "${PIVOT_BUILD_DIR:-$ROOT/build}/share/pivot_biped.xml"
/usr/bin/python3 "$ROOT/deploy/tools/plant_table.py" "$OUT/ode_pinned" "$OUT/ode_frictional" "$OUT/mujoco" | tee "$OUT/table.md"
