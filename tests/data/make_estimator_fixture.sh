#!/usr/bin/env bash
# Makes tests/data/walk_noisy_sensors.mcap, the recorded input and output of the estimator
# regression test (tests/estimator/estimator_replay_test.sh): the whole stack walks in real time on the
# ODE plant with sensor noise on (tests/config/plant_noise.yaml), and pivot tap records
# SensorState (the estimator's only input) and RobotState (its output) for 1.5 s after the
# robot has walked for 3 s. Rerun it when a change of the estimator is intended; the test
# then compares against the new output.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BIN=${1:-$ROOT/build/bin}
D=${PIVOT_FIXTURE_DOMAIN:-169}
export CYCLONEDDS_URI=file://$ROOT/deploy/dds/loopback.xml
trap 'kill $(jobs -p) 2>/dev/null || true' EXIT
"$BIN/pivot_estimator" --domain $D --config "$ROOT/tests/config/estimator_noise.yaml" > /tmp/fixture_estimator.log 2>&1 &
"$BIN/pivot_planner" --domain $D > /tmp/fixture_planner.log 2>&1 &
"$BIN/pivot_mpc" --domain $D > /tmp/fixture_mpc.log 2>&1 &
sleep 1
"$BIN/pivot_plant" --domain $D --clock realtime --config "$ROOT/tests/config/plant_noise.yaml" > /tmp/fixture_plant.log 2>&1 &
sleep 3
"$BIN/pivot_tap" record --domain $D --seconds 1.5 -o "$ROOT/tests/data/walk_noisy_sensors.mcap" SensorState RobotState
"$BIN/pivot_tap" info "$ROOT/tests/data/walk_noisy_sensors.mcap"
