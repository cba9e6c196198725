#!/usr/bin/env bash
# pivot compare scales out on an existing distributed engine (Dask): a scheduler and two worker
# processes on 127.0.0.1, as a cluster of machines would run them (dask scheduler, dask worker),
# give the same compare.json as the serial run in this process, and both workers did tasks.
# Bounded: a small plan (2 controllers, 2 grounds, 1 delay, 2 push directions, 4 seeds).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BIN=${1:-$ROOT/build/bin}
export PIVOT_BUILD_DIR=$(dirname "$BIN")
W=$(mktemp -d /tmp/pivot_scaleout.XXXXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$W"
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; for f in "$W"/*.log; do echo "--- $f" >&2; tail -20 "$f" >&2; done; exit 1; }
command -v dask > /dev/null || fail "dask not found (python3-distributed: deploy/pivot setup)"

PLAN=(--controllers default,alip_footstep --grounds flat,rough_2cm --conditions none,delay_5ms --steps 20
      --directions 0,180 --push-step 12 --resolution 5 --seeds 4 --basin-steps 10)

# The scheduler and the workers bind 127.0.0.1 only (no dashboard): the machine's loopback rule.
timeout 300 dask scheduler --host 127.0.0.1 --port 0 --no-dashboard --scheduler-file "$W/scheduler.json" > "$W/scheduler.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do [ -s "$W/scheduler.json" ] && break; sleep 0.1; done
[ -s "$W/scheduler.json" ] || fail "the scheduler did not start"
for i in 1 2; do
  timeout 300 dask worker --scheduler-file "$W/scheduler.json" --host 127.0.0.1 --nworkers 1 --nthreads 1 --no-dashboard \
    --local-directory "$W/worker$i" --name "worker$i" > "$W/worker$i.log" 2>&1 &
  pids+=($!)
done
ADDRESS=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['address'])" "$W/scheduler.json")
case "$ADDRESS" in tcp://127.0.0.1:*) ;; *) fail "the scheduler is not on 127.0.0.1: $ADDRESS" ;; esac
# Both workers registered before the work goes out (else one could take it all).
/usr/bin/python3 - "$ADDRESS" <<'EOF' || fail "two workers did not register"
import sys
from dask.distributed import Client
c = Client(sys.argv[1], timeout=30)
c.wait_for_workers(2, timeout=60)
c.close()
EOF

timeout 600 /usr/bin/python3 "$ROOT/deploy/tools/pivot_compare.py" "${PLAN[@]}" --cluster "$ADDRESS" --out "$W/cluster" \
  > "$W/cluster.log" 2>&1 || fail "pivot compare --cluster failed"
timeout 600 /usr/bin/python3 "$ROOT/deploy/tools/pivot_compare.py" "${PLAN[@]}" --workers 0 --out "$W/serial" \
  > "$W/serial.log" 2>&1 || fail "pivot compare --workers 0 failed"

cmp "$W/serial/compare.json" "$W/cluster/compare.json" || {
  diff <(/usr/bin/python3 -m json.tool "$W/serial/compare.json") <(/usr/bin/python3 -m json.tool "$W/cluster/compare.json") | head -30
  fail "the cluster's compare.json differs from the serial run's"
}
/usr/bin/python3 - "$W" <<'EOF' || fail "the cluster run's figures or workers are not as expected"
import json, sys
w = sys.argv[1]
t = json.load(open(f"{w}/cluster/timing.json"))
assert t["engine"] == "dask.distributed" and t["workers"] == 2, t
r = json.load(open(f"{w}/cluster/compare.json"))
assert not r["errors"], r["errors"]
for c in ("default", "alip_footstep"):
    e = r["controllers"][c]
    assert e["walks"]["flat/none"]["walked"], (c, e["walks"]["flat/none"])
    assert e["basin_starts"] == 4 and len(e["push_envelope"]) == 2, e
    assert e["cost_of_transport_flat"] > 0, e
# Each worker did some of the tasks (the work was spread, not sent to one).
spread = t["tasks_per_process"]
assert len(spread) == 2 and min(spread.values()) > 0, spread
print("tasks per worker process", spread)
print("serial", json.load(open(f"{w}/serial/timing.json"))["wall_seconds"], "s; cluster", t["wall_seconds"], "s")
EOF
grep -q "pivot compare: 2 Dask workers" "$W/cluster.log" || fail "the cluster run did not report its two workers"
echo "PASS: pivot compare on a scheduler and two workers equals the serial run"
