#!/usr/bin/env bash
# Two hosts: the plant in one network namespace, the controller stack (estimator, planner,
# MPC) in another, joined by a veth pair with their own addresses (10.77.<n>.1/.2); DDS uses
# deploy/dds/unicast.xml (unicast discovery, no multicast). The monitor runs on the plant's
# side, so its sensor->command latency crosses the link twice; pivot_ddsping measures the bare
# round trip across it. Only loopback and the veth pair are used; both namespaces are torn
# down on exit. Needs root (ip netns); skips with exit code 77 otherwise. Domain 190.
# With --secure (domain 199): a keystore made for the test, every process with its own
# identity (the services', plus ping/pong for the round trip).
set -euo pipefail
BIN=${1:?bin dir}
SECURE=0
[ "${2:-}" = "--secure" ] && SECURE=1
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
SECONDS_WALK=${PIVOT_MULTIHOST_SECONDS:-15}
if [ "$(id -u)" -ne 0 ] || ! command -v ip >/dev/null; then
  echo "SKIP: needs root and iproute2 to create network namespaces"; exit 77
fi
tag=$$
NP=pivot-plant-$tag NC=pivot-ctrl-$tag
net=$(( (tag % 200) + 20 ))
AP=10.77.$net.1 AC=10.77.$net.2
W=$(mktemp -d)
cleanup() {
  for ns in $NP $NC; do
    ip netns pids $ns 2>/dev/null | xargs -r kill 2>/dev/null || true
  done
  sleep 0.5
  for ns in $NP $NC; do
    ip netns pids $ns 2>/dev/null | xargs -r kill -9 2>/dev/null || true
    ip netns del $ns 2>/dev/null || true
  done
  rm -rf "$W"
}
trap cleanup EXIT
if ! ip netns add $NP 2>"$W/err"; then echo "SKIP: cannot create a network namespace: $(cat "$W/err")"; exit 77; fi
ip netns add $NC
ip link add veth-p$tag type veth peer name veth-c$tag
ip link set veth-p$tag netns $NP
ip link set veth-c$tag netns $NC
ip -n $NP addr add $AP/24 dev veth-p$tag
ip -n $NC addr add $AC/24 dev veth-c$tag
for ns in $NP $NC; do ip -n $ns link set lo up; done
ip -n $NP link set veth-p$tag up
ip -n $NC link set veth-c$tag up
ip -n $NP route get $AC >/dev/null || { echo "FAIL: no route across the veth pair"; exit 1; }
echo "namespaces $NP ($AP) and $NC ($AC) joined by veth-p$tag/veth-c$tag"

URI=file://$ROOT/deploy/dds/unicast.xml
D=190
ident=()
if [ $SECURE = 1 ]; then
  D=199
  K=$W/keys
  python3 "$ROOT/deploy/tools/pivot_keys.py" init --dir "$K" >/dev/null
  python3 "$ROOT/deploy/tools/pivot_keys.py" add ping --dir "$K" --publish PivotPing --subscribe PivotPong >/dev/null
  python3 "$ROOT/deploy/tools/pivot_keys.py" add pong --dir "$K" --publish PivotPong --subscribe PivotPing >/dev/null
  echo "DDS Security: keystore $K"
fi
# on_plant|on_ctrl IDENTITY COMMAND...: in that namespace, with that identity when secured.
as_id() { if [ $SECURE = 1 ]; then echo "PIVOT_KEYS=$K PIVOT_IDENTITY=$1"; else echo "PIVOT_IDENTITY="; fi; }
on_plant() { local who=$1; shift; ip netns exec $NP env CYCLONEDDS_URI=$URI PIVOT_DDS_ADDRESS=$AP PIVOT_DDS_PEER=$AC $(as_id $who) "$@"; }
on_ctrl() { local who=$1; shift; ip netns exec $NC env CYCLONEDDS_URI=$URI PIVOT_DDS_ADDRESS=$AC PIVOT_DDS_PEER=$AP $(as_id $who) "$@"; }

echo "== bare DDS round trip across the link"
on_ctrl pong "$BIN/pivot_ddsping" pong --domain $D --seconds 20 2> "$W/pong.log" &
on_plant ping "$BIN/pivot_ddsping" ping --domain $D --count 2000 --json "$W/ping.json" | tee "$W/ping.txt"
kill %1 2>/dev/null || true; wait 2>/dev/null || true

echo "== walking across the link ($SECONDS_WALK s)"
on_ctrl estimator "$BIN/pivot_estimator" --domain $D > "$W/estimator.log" 2>&1 &
on_ctrl planner "$BIN/pivot_planner" --domain $D > "$W/planner.log" 2>&1 &
on_ctrl mpc "$BIN/pivot_mpc" --domain $D > "$W/mpc.log" 2>&1 &
sleep 1.5
on_plant plant "$BIN/pivot_plant" --domain $D --clock realtime --max-seconds $((SECONDS_WALK + 10)) > "$W/plant.log" 2>&1 &
on_plant monitor timeout $((SECONDS_WALK + 30)) "$BIN/pivot_monitor" --domain $D --seconds $SECONDS_WALK --out "$W/run" > "$W/monitor.log" 2>&1 || true
[ -f "$W/run/summary.json" ] || { echo "FAIL: no summary"; tail -n 5 "$W/monitor.log" "$W/plant.log" "$W/mpc.log"; exit 1; }
python3 - "$W/run/summary.json" "$W/ping.json" $SECURE <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); p = json.load(open(sys.argv[2]))
print(f"RESULT multi-host{' (DDS Security)' if sys.argv[3] == '1' else ''}: {s['steps']} steps in {s['sim_seconds']:.1f} s, fallen {s['fallen']}, "
      f"control rate {s['control_rate_hz']} Hz, sensor->command latency across the link p50 {s['latency_us_p50']} us "
      f"p99 {s['latency_us_p99']} us; bare DDS round trip across it p50 {p['p50']:.1f} us p99 {p['p99']:.1f} us")
assert not s["fallen"], "fell"
assert s["steps"] >= 20, s["steps"]
PY
echo "multihost test passed"
