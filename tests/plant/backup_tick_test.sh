#!/usr/bin/env bash
# The plant's backup tick (pivot/plant/backed_up_tick_schedule.hpp) against a core taken away:
# a SCHED_FIFO 99 thread spins 4 ms on core 0 (the plant's core) every 100 ms for 5 s, the way
# a hypervisor deschedules a vCPU. Each such stall is a deadline miss for a plant ticking on
# core 0 alone; with the backup on core 1, the ticks are served from there instead.
# Real time, the plant alone (domain 189, loopback only), bounded: two 6 s runs.
set -euo pipefail
BIN=${1:?bin dir}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
export CYCLONEDDS_URI=file://$ROOT/deploy/dds/loopback.xml
export PIVOT_PLACEMENT=on  # the test environment turns placement off; this test is about it
unset PIVOT_BACKUP_TICK
W=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$W"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

[ "$(nproc)" -ge 2 ] || { echo "SKIP: one core"; exit 77; }
/usr/bin/python3 -c "import os; os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(10))" 2>/dev/null \
  || { echo "SKIP: SCHED_FIFO not permitted here"; exit 77; }

# run TAG [env...]: the plant for 6 s beside the core thief; prints "misses backup_ticks ticks"
run() {
  local tag=$1
  shift
  env "$@" "$BIN/pivot_plant" --domain 189 --clock realtime --max-seconds 6 > "$W/$tag.log" 2>&1 &
  local plant=$!
  sleep 0.5
  /usr/bin/python3 - <<'PY' &
import os, time
os.sched_setaffinity(0, {0})
os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(99))
end = time.monotonic() + 5
while time.monotonic() < end:
    t = time.monotonic()
    while time.monotonic() - t < 0.004:  # the core taken away for 4 ms
        pass
    time.sleep(0.096)
PY
  wait "$plant" || fail "$tag: the plant failed: $(tail -3 "$W/$tag.log")"
  wait
  grep -qE "placement: SCHED_FIFO priority [0-9]+" "$W/$tag.log" || fail "$tag: the plant did not run at SCHED_FIFO: $(grep placement "$W/$tag.log")"
  sed -n 's/.* \([0-9]*\) deadline misses.*; ticks served by the backup: \([0-9]*\) of \([0-9]*\).*/\1 \2 \3/p' "$W/$tag.log"
}

read -r m0 b0 n0 < <(run alone)  # the shipped plant.yaml: no backup
echo "core 0 alone: $m0 deadline misses, $b0 of $n0 ticks from the backup"
read -r m1 b1 n1 < <(run backed_up PIVOT_BACKUP_TICK=1)
grep -h "backup tick" "$W/backed_up.log"
echo "with the backup on core 1: $m1 deadline misses, $b1 of $n1 ticks from the backup"

[ "$b0" = 0 ] || fail "no backup configured, yet $b0 ticks from a backup"
# 50 stalls of 4 ms: each one a miss on core 0 alone. The machine's own misses come on top in
# both runs (both cores late at once: 0-80 a minute on this VM, pivot_jitter --cores 0,1).
[ "$m0" -ge 40 ] || fail "core 0 alone missed only $m0 ticks under 50 stalls of 4 ms: the thief did not take the core"
# The backup serves the stalled ticks (about 3 per stall: 4 ms less the 0.9 ms grace).
[ "$b1" -ge 80 ] || fail "the backup served only $b1 ticks in 50 stalls of 4 ms"
[ "$((m1 + 30))" -le "$m0" ] || fail "with the backup $m1 misses, alone $m0: the backup did not take the stalled ticks"
echo "backup tick test passed"
