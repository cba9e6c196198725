#!/usr/bin/env bash
# pivot bridge --allow-publish on a secured domain (domain 211): the bridge's identity
# must be granted each topic it lets clients publish (deploy/launch/topics.yaml). The `bridge`
# identity writes nothing: refused at the start with what to do (exit 2); `operator` may write
# SimControl: it starts. An unsecured bridge needs no grant (any program may write there).
set -euo pipefail
BIN=${1:?bin dir}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
export CYCLONEDDS_URI=file://$ROOT/deploy/dds/loopback.xml
unset PIVOT_INSECURE PIVOT_IDENTITY
/usr/bin/python3 "$ROOT/deploy/tools/pivot_keys.py" init --dir "$W/keys" > /dev/null
bridge() {  # IDENTITY: the bridge for 2 s with --allow-publish SimControl; its exit status
  local rc=0
  PIVOT_KEYS=$W/keys timeout 20 "$BIN/pivot_bridge" --domain 211 --port 18711 --identity "$1" --allow-publish SimControl \
    --max-seconds 2 > "$W/$1.log" 2>&1 || rc=$?
  echo "$rc"
}
rc=$(bridge bridge)
[ "$rc" = 2 ] || fail "the bridge identity's --allow-publish SimControl: exit $rc, not 2: $(tail -3 "$W/bridge.log")"
grep -q "the identity 'bridge' may not publish it" "$W/bridge.log" || fail "no clear refusal: $(tail -3 "$W/bridge.log")"
echo "ok: refused: $(grep -o "\-\-allow-publish SimControl: the identity 'bridge'.*" "$W/bridge.log")"
rc=$(bridge operator)
[ "$rc" = 0 ] || fail "the operator identity's --allow-publish SimControl: exit $rc: $(tail -3 "$W/operator.log")"
grep -q "the identity 'operator' is granted it" "$W/operator.log" || fail "the grant was not checked: $(tail -3 "$W/operator.log")"
echo "ok: operator granted SimControl"
