#!/usr/bin/env bash
# Builds the libFuzzer targets (tap parsers, the bridge's client input, terrain.yaml, plant.yaml's physics and noise files, controller files' gait sections, the plant's second-intake ring) with clang (ASan + UBSan) and runs each for a bounded time on a
# copy of its seed corpus (tests/fuzz/corpus/, made by make_seeds from a real recording).
#   run_fuzz.sh BUILD_DIR [SECONDS_PER_TARGET]   (default 60; $PIVOT_FUZZ_SECONDS overrides)
# Fails if any target finds a crash, a leak, a hang (> 5 s on one input) or runs out of memory;
# the failing input is kept in BUILD_DIR/fuzz/artifacts/ and its path printed.
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
BUILD=${1:?build dir}
SECONDS_EACH=${PIVOT_FUZZ_SECONDS:-${2:-60}}
OUT=$BUILD/fuzz
command -v clang++ >/dev/null || { echo "clang++ is not installed (./deploy/pivot setup installs it)" >&2; exit 1; }
cmake -S "$HERE" -B "$OUT" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Debug >/dev/null
cmake --build "$OUT" -j "$(nproc)" >/dev/null
mkdir -p "$OUT/artifacts"
# One target per core at a time: each is single-threaded, and each writes its own log.
run_target() {  # CORPUS BIN
  local corpus=$1 bin=$2 work log rc runs cov
  work=$(mktemp -d)
  cp "$HERE/corpus/$corpus"/* "$work/"
  log=$OUT/$bin.log
  set +e
  "$OUT/$bin" -max_total_time="$SECONDS_EACH" -timeout=5 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
    -artifact_prefix="$OUT/artifacts/$bin-" "$work" > "$log" 2>&1
  rc=$?
  set -e
  runs=$(grep -Eo 'Done [0-9]+ runs' "$log" | grep -Eo '[0-9]+' || grep -Eo '^#[0-9]+' "$log" | tail -1 | tr -d '#' || echo 0)
  cov=$(grep -Eo 'cov: [0-9]+' "$log" | tail -1 | grep -Eo '[0-9]+' || echo 0)
  if [ $rc -ne 0 ]; then
    echo "FAIL: $bin (exit $rc) after $runs runs; see $log"
    grep -E 'ERROR|SUMMARY|Test unit written' "$log" | head -5
  else
    echo "$bin: $runs inputs in ${SECONDS_EACH} s, coverage $cov edges, corpus $(ls "$work" | wc -l) inputs, no crash"
  fi
  rm -rf "$work"
  return $rc
}
status=0
jobs_max=$(nproc)
pids=()
for t in cdr:fuzz_cdr_decode idl:fuzz_idl_text mcap:fuzz_mcap_reader text:fuzz_value_text bridge:fuzz_bridge_client \
  playback:fuzz_playback_control terrain:fuzz_terrain physics:fuzz_plant_physics gait:fuzz_gait_parameters ring:fuzz_command_ring; do
  run_target "${t%%:*}" "${t#*:}" &
  pids+=($!)
  if [ ${#pids[@]} -ge "$jobs_max" ]; then
    wait "${pids[0]}" || status=1
    pids=("${pids[@]:1}")
  fi
done
for pid in "${pids[@]}"; do wait "$pid" || status=1; done
exit $status
