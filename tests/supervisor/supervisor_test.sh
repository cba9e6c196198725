#!/usr/bin/env bash
# Supervisor (pivot up): a bad launch file is refused with a clear error; a killed service is
# restarted; SIGTERM stops everything and leaves no process behind. Bounded in time.
set -u
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
UP="/usr/bin/python3 $ROOT/deploy/tools/pivot_up.py"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; [ -n "${sup:-}" ] && kill -TERM "$sup" 2>/dev/null; exit 1; }

# 1. Bad launch files.
printf 'services: []\n' > "$tmp/empty.yaml"
out=$($UP --launch "$tmp/empty.yaml" 2>&1); rc=$?
[ $rc -eq 3 ] && grep -q "non-empty 'services'" <<<"$out" || fail "empty launch file: rc $rc: $out"
printf 'services:\n  - name: x\n    command: [no_such_binary]\n' > "$tmp/missing.yaml"
out=$($UP --launch "$tmp/missing.yaml" 2>&1); rc=$?
[ $rc -eq 3 ] && grep -q "no_such_binary not found" <<<"$out" || fail "missing binary: rc $rc: $out"
printf 'services: [\n' > "$tmp/broken.yaml"
out=$($UP --launch "$tmp/broken.yaml" 2>&1); rc=$?
[ $rc -eq 3 ] && grep -q "YAML error" <<<"$out" || fail "broken YAML: rc $rc: $out"
echo "ok: bad launch files are refused"

# 2. A bad service config: the service exits at once, restarts are bounded, the error is shown.
printf 'restart: {policy: on-failure, max_restarts: 1, backoff_s: 0.1}\nready_timeout_s: 5\nservices:\n  - name: mpc\n    command: [pivot_mpc, --config, %s/bad_mpc.yaml]\n    ready: "running on domain"\n' "$tmp" > "$tmp/badcfg.yaml"
printf 'reference_timeout_s: -1\n' > "$tmp/bad_mpc.yaml"
out=$($UP --launch "$tmp/badcfg.yaml" --domain 151 --quiet --log-dir "$tmp/logs_bad" 2>&1); rc=$?
[ $rc -ne 0 ] && grep -q "reference_timeout_s' must be > 0" <<<"$out" || fail "bad service config: rc $rc: $out"
echo "ok: a bad service config gives a clear error"

# 3. Restart and clean stop (no plant: estimator, planner, mpc).
$UP --plant none --domain 150 --quiet --log-dir "$tmp/logs" > "$tmp/up.log" 2>&1 &
sup=$!
for _ in $(seq 100); do grep -q "mpc ready" "$tmp/up.log" && break; sleep 0.1; done
grep -q "mpc ready" "$tmp/up.log" || fail "stack did not come up: $(cat "$tmp/up.log")"
grep -q "waiting for an external plant" "$tmp/up.log" || fail "--plant none did not say it waits for a plant"
mpc_pid=$(awk '$1=="mpc"{print $3}' "$tmp/logs/supervisor.status")
[ -n "$mpc_pid" ] || fail "no mpc pid in the status file"
kill -KILL "$mpc_pid"
for _ in $(seq 100); do grep -q "restarted mpc" "$tmp/up.log" && break; sleep 0.1; done
grep -q "restarted mpc" "$tmp/up.log" || fail "mpc was not restarted: $(cat "$tmp/up.log")"
grep -q "^restarts 1" "$tmp/logs/supervisor.status" || fail "restart not counted: $(cat "$tmp/logs/supervisor.status")"
echo "ok: a killed service is restarted and counted"
children=$(awk 'NF==5{print $3}' "$tmp/logs/supervisor.status")
kill -TERM "$sup"
for _ in $(seq 100); do kill -0 "$sup" 2>/dev/null || break; sleep 0.1; done
kill -0 "$sup" 2>/dev/null && fail "supervisor did not stop on SIGTERM"
for pid in $children; do
  kill -0 "$pid" 2>/dev/null && fail "process $pid left behind after the supervisor stopped"
done
grep -q "stopped" "$tmp/up.log" || fail "no stop message"
echo "ok: SIGTERM stops everything, no orphan processes"

# 4. --plant none: the stack waits; a plant started by hand afterwards is picked up.
$UP --plant none --domain 152 --quiet --log-dir "$tmp/logs_none" > "$tmp/up_none.log" 2>&1 &
sup=$!
for _ in $(seq 100); do grep -q "waiting for an external plant" "$tmp/up_none.log" && break; sleep 0.1; done
grep -q "waiting for an external plant" "$tmp/up_none.log" || fail "stack did not come up without a plant"
sleep 1
PIVOT_DOMAIN=152 timeout 20 "$ROOT/build/bin/pivot_plant" --clock lockstep --max-seconds 4 > "$tmp/plant_by_hand.log" 2>&1
grep -q "impact: step 3" "$tmp/plant_by_hand.log" || fail "a plant started by hand did not walk with the stack: $(tail -5 "$tmp/plant_by_hand.log")"
kill -TERM "$sup"; wait "$sup" 2>/dev/null
echo "ok: --plant none waits, and a plant started afterwards walks"

# 5. A hung service (SIGSTOP: alive, but its ServiceStatus heartbeats stop) is killed and
#    restarted, the restart counted; readiness came from heartbeats, not from log lines.
sed 's/^liveness_timeout_s: .*/liveness_timeout_s: 1.0/' "$ROOT/deploy/launch/stack.yaml" > "$tmp/hang.yaml"
$UP --launch "$tmp/hang.yaml" --plant none --domain 153 --quiet --log-dir "$tmp/logs_hang" > "$tmp/up_hang.log" 2>&1 &
sup=$!
for _ in $(seq 150); do grep -q "mpc ready" "$tmp/up_hang.log" && break; sleep 0.1; done
grep -q "mpc ready" "$tmp/up_hang.log" || fail "stack did not come up: $(cat "$tmp/up_hang.log")"
planner_pid=$(awk '$1=="planner"{print $3}' "$tmp/logs_hang/supervisor.status")
t_stop=$(date +%s.%N)
kill -STOP "$planner_pid"
for _ in $(seq 100); do grep -q "restarted planner" "$tmp/up_hang.log" && break; sleep 0.05; done
t_restart=$(date +%s.%N)
grep -q "planner: no ServiceStatus heartbeat for" "$tmp/up_hang.log" || fail "the hung planner was not noticed: $(cat "$tmp/up_hang.log")"
grep -q "restarted planner" "$tmp/up_hang.log" || fail "the hung planner was not restarted: $(cat "$tmp/up_hang.log")"
kill -0 "$planner_pid" 2>/dev/null && fail "the hung planner (pid $planner_pid) is still there"
awk '$1=="planner"{exit !($5==1 && $7==1)}' "$tmp/logs_hang/supervisor.status" || fail "restart/hang not counted: $(cat "$tmp/logs_hang/supervisor.status")"
new_pid=$(awk '$1=="planner"{print $3}' "$tmp/logs_hang/supervisor.status")
[ "$new_pid" != "$planner_pid" ] || fail "no new planner process"
printf 'ok: a hung service (SIGSTOP) is killed and restarted %.2f s after it stopped (liveness timeout 1.0 s, restart backoff 0.5 s)\n' \
  "$(python3 -c "print($t_restart - $t_stop)")"
kill -TERM "$sup"; wait "$sup" 2>/dev/null

# 6. pivot up is secured by default (here without the tests' PIVOT_INSECURE=1), on a network
#    DDS config too; a keystore that would be refused stops it before any service starts, with
#    the reason.
UNICAST="file://$ROOT/deploy/dds/unicast.xml"
set +e
env -u PIVOT_INSECURE CYCLONEDDS_URI=$UNICAST $UP --keys "$tmp/no_keys" --domain 154 --seconds 1 --quiet --log-dir "$tmp/logs_sec" > "$tmp/up_sec.log" 2>&1
rc=$?
set -e
[ $rc = 3 ] || fail "a network config without a keystore: exit $rc, expected 3: $(cat "$tmp/up_sec.log")"
grep -q "would be refused" "$tmp/up_sec.log" || fail "no reason given: $(cat "$tmp/up_sec.log")"
grep -q "no identity 'plant'" "$tmp/up_sec.log" || fail "the missing identity is not named: $(cat "$tmp/up_sec.log")"
[ ! -s "$tmp/logs_sec/plant.log" ] || fail "a service was started"
CYCLONEDDS_URI=$UNICAST PIVOT_DDS_ADDRESS=127.0.0.1 PIVOT_DDS_PEER=127.0.0.1 $UP --insecure --plant none --domain 154 --seconds 2 --quiet \
  --log-dir "$tmp/logs_insec" > "$tmp/up_insec.log" 2>&1 || true
grep -q "WARNING: INSECURE.*a network DDS config: any host" "$tmp/up_insec.log" || fail "--insecure did not warn: $(cat "$tmp/up_insec.log")"
echo "ok: pivot up runs secured unless --insecure (which warns); a refused keystore stops it with the reason"
echo "6 passed, 0 failed"
