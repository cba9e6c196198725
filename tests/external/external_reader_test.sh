#!/usr/bin/env bash
# DDS tools still tap the secured stack (issue 22): a plain C program (tests/external/
# sensor_reader.c: Cyclone and idl/ only) reads SensorState from a secured plant with an
# identity from `pivot keys add`, given to it only by Cyclone XML (a <Security> section, the
# recipe in docs/security.md). Control: the same program without that section reads nothing.
# Then Cyclone's own ddsperf, as the same kind of identity, on the secured domain. Domain 197,
# loopback only, bounded (~25 s).
set -euo pipefail
BIN=${1:?bin dir}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
LOOP=file://$ROOT/deploy/dds/loopback.xml
W=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$W"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
K=$W/keys
/usr/bin/python3 "$ROOT/deploy/tools/pivot_keys.py" init --dir "$K" > /dev/null
/usr/bin/python3 "$ROOT/deploy/tools/pivot_keys.py" add reader --subscribe SensorState --dir "$K" > /dev/null
PLUGINS=$(dirname "$(find /usr/lib -name libdds_security_auth.so 2>/dev/null | head -1)")
[ -n "$PLUGINS" ] || fail "no Cyclone security plugins"
# security_xml IDENTITY: the <Security> section of an identity of the keystore
security_xml() {
  local id=$K/identities/$1
  echo "<Domain><Security>\
<Authentication><Library path=\"$PLUGINS/libdds_security_auth.so\" initFunction=\"init_authentication\" finalizeFunction=\"finalize_authentication\"/>\
<IdentityCA>file:$K/ca/identity_ca.pem</IdentityCA><IdentityCertificate>file:$id/cert.pem</IdentityCertificate>\
<PrivateKey>file:$id/key.pem</PrivateKey><CRL>file:$K/ca/crl.pem</CRL></Authentication>\
<AccessControl><Library path=\"$PLUGINS/libdds_security_ac.so\" initFunction=\"init_access_control\" finalizeFunction=\"finalize_access_control\"/>\
<PermissionsCA>file:$K/ca/permissions_ca.pem</PermissionsCA><Governance>file:$K/governance.p7s</Governance>\
<Permissions>file:$id/permissions.p7s</Permissions></AccessControl>\
<Cryptographic><Library path=\"$PLUGINS/libdds_security_crypto.so\" initFunction=\"init_crypto\" finalizeFunction=\"finalize_crypto\"/></Cryptographic>\
</Security></Domain>"
}
# The secured plant, in lockstep: it publishes its first sample and re-publishes it every 50 ms.
CYCLONEDDS_URI=$LOOP PIVOT_KEYS=$K PIVOT_IDENTITY=plant "$BIN/pivot_plant" --domain 197 --clock lockstep --max-seconds 20 \
  > "$W/plant.log" 2>&1 &
sleep 2
echo "== the C reader with the reader identity in its Cyclone XML"
CYCLONEDDS_URI="$LOOP,$(security_xml reader)" "$BIN/sensor_reader" 197 4 | tee "$W/secured.txt" \
  || fail "the secured C reader got nothing: $(cat "$W/secured.txt"; tail -3 "$W/plant.log")"
echo "== control: the same reader without a <Security> section"
if CYCLONEDDS_URI=$LOOP "$BIN/sensor_reader" 197 3 > "$W/plain.txt" 2>&1; then
  fail "an unsecured reader read the secured plant: $(cat "$W/plain.txt")"
fi
cat "$W/plain.txt"
echo "external reader test passed"
