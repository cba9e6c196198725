#!/usr/bin/env bash
# pivot tap against a type it was not compiled with (foreign::Telemetry, tests/tap/Telemetry.idl):
#   list and echo learn the type from XTypes discovery; echo's JSON equals what was sent;
#   record writes MCAP that npm's @mcap/core + Foxglove's OMG IDL decoder read back to the
#   same values; replay puts byte-identical samples back on the bus (checked by a reader
#   compiled with the type); export writes the CSV. DDS domains 160-163, loopback only.
set -euo pipefail
BIN=${1:?bin dir}
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
export CYCLONEDDS_URI=file://$ROOT/deploy/dds/loopback.xml
W=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$W"' EXIT
TAP=$BIN/pivot_tap PROBE=$BIN/tap_probe
fail() { echo "FAIL: $*" >&2; exit 1; }

# Node.js reader: install the pinned packages once (npm registry; package-lock.json).
if ! command -v node >/dev/null; then fail "node is not installed (./deploy/pivot setup installs it)"; fi
if [ ! -d "$HERE/node/node_modules/@mcap/core" ]; then
  (cd "$HERE/node" && timeout 300 npm ci --no-audit --no-fund --loglevel=error) || fail "npm ci in tests/tap/node"
fi

echo "== echo: a live topic of an unknown type (domain 160)"
"$PROBE" publish 160 40 100 "$W/sent_echo.jsonl" &
timeout 30 "$TAP" echo Telemetry --count 40 --domain 160 > "$W/echo.jsonl"
wait %1
python3 - "$W/sent_echo.jsonl" "$W/echo.jsonl" <<'PY'
import json, sys, math
sent = [json.loads(l) for l in open(sys.argv[1])]
got = [json.loads(l) for l in open(sys.argv[2])]
assert len(got) == len(sent) == 40, (len(got), len(sent))
def same(a, b):
    if isinstance(a, dict): return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if isinstance(a, list): return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    if isinstance(a, float) or isinstance(b, float): return math.isclose(a, b, rel_tol=1e-7, abs_tol=1e-7)
    return a == b
for s, g in zip(sent, got):
    assert same(s, g), f"echo differs:\n sent {s}\n got  {g}"
print(f"echo: {len(got)} samples equal to what was sent, e.g. {got[3]}")
PY

echo "== list (domain 161)"
"$PROBE" publish 161 200 100 "$W/sent_list.jsonl" &
sleep 0.5
timeout 20 "$TAP" echo Telemetry --count 1 --domain 161 >/dev/null   # lets the probe start publishing
timeout 10 "$TAP" list --seconds 1.5 --domain 161 | tee "$W/list.txt"
grep -Eq '^Telemetry +foreign::Telemetry +1 ' "$W/list.txt" || fail "list does not show the Telemetry writer"
wait %1

echo "== record 300 samples (domain 162)"
"$PROBE" publish 162 300 200 "$W/sent.jsonl" &
timeout 60 "$TAP" record -o "$W/rec.mcap" --count 300 --domain 162 Telemetry
wait %1
"$TAP" info "$W/rec.mcap"

echo "== independent reader (Node.js: @mcap/core + @foxglove/omgidl-serialization)"
(cd "$HERE/node" && node read_mcap.mjs "$W/rec.mcap") > "$W/node.jsonl"
python3 - "$W/sent.jsonl" "$W/node.jsonl" <<'PY'
import json, sys, math
sent = [json.loads(l) for l in open(sys.argv[1])]
rows = [json.loads(l) for l in open(sys.argv[2])]
assert len(rows) == 300 == len(sent), (len(rows), len(sent))
modes = ["MODE_IDLE", "MODE_ACTIVE", "MODE_FAULT"]
for s, r in zip(sent, rows):
    v = r["value"]
    v["mode"] = modes[v["mode"]] if isinstance(v["mode"], int) else v["mode"]
    v["c"] = v["c"] if isinstance(v["c"], str) else chr(v["c"])
    v["big"] = int(v["big"])
    for k in s:
        a, b = s[k], v[k]
        if k == "samples":
            assert len(a) == len(b) and all(math.isclose(x, y) for x, y in zip(a, b)), (k, a, b)
        elif k == "corner":
            assert all(math.isclose(a[q], b[q], rel_tol=1e-6) for q in "xy"), (k, a, b)
        elif k == "weights":
            assert all(math.isclose(x, y, rel_tol=1e-6, abs_tol=1e-9) for x, y in zip(a, b)), (k, a, b)
        else:
            assert a == b, (k, a, b)
print(f"node reader: {len(rows)} messages decoded from the IDL schema, equal to what was sent")
PY

echo "== replay: byte-identical samples back on the bus (domain 163)"
"$PROBE" subscribe 163 12 "$W/replayed.hex" &
sleep 1
timeout 60 "$TAP" replay "$W/rec.mcap" --domain 163
wait %1
python3 - "$W/node.jsonl" "$W/replayed.hex" <<'PY'
import json, sys
rec = [json.loads(l) for l in open(sys.argv[1])]
got = [l.strip() for l in open(sys.argv[2]) if l.strip()]
assert len(got) == len(rec), (len(got), len(rec))
# Telemetry is keyed (@key id, three instances): a reader takes a batch instance by instance,
# so the order is compared per instance (the id: bytes 8-11, after the header and DHEADER).
recs = [r["hex"] for r in rec]
assert sorted(recs) == sorted(got), "the replayed samples are not the recorded ones"
def by_key(samples):
    d = {}
    for h in samples:
        d.setdefault(h[16:24], []).append(h)
    return d
assert by_key(recs) == by_key(got), "the order within an instance changed"
span_rec = (int(rec[-1]["log_time"]) - int(rec[0]["log_time"])) * 1e-9
print(f"replay: {len(got)} samples byte-identical, recorded span {span_rec:.2f} s")
PY

echo "== export CSV"
"$TAP" export "$W/rec.mcap" --csv "$W/csv"
python3 - "$W/csv/Telemetry.csv" "$W/sent.jsonl" <<'PY'
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
sent = [json.loads(l) for l in open(sys.argv[2])]
assert len(rows) == 300, len(rows)
assert rows[10]["label"] == sent[10]["label"] and rows[10]["extra.note"] == sent[10]["extra"]["note"], rows[10]
assert float(rows[12]["corner.x"]) == sent[12]["corner"]["x"] and float(rows[12]["weights[2]"]) == sent[12]["weights"][2]
assert rows[4]["samples[3]"] == repr(sent[4]["samples"][3]) and rows[0]["samples[0]"] == "", (rows[4], rows[0])
print("export: 300 rows, columns", ", ".join(list(rows[0].keys())[:8]), "...")
PY

echo "== a recorder killed by SIGKILL leaves a readable file (domain 164)"
"$PROBE" publish 164 1000 200 "$W/sent_kill.jsonl" &
"$TAP" record -o "$W/killed.mcap" --seconds 60 --domain 164 Telemetry 2> "$W/killed_rec.err" &
rec=$!
sleep 3.5
kill -KILL $rec
wait $rec 2>/dev/null || true
wait %1
"$TAP" info "$W/killed.mcap" > "$W/killed_info.txt" 2> "$W/killed_info.err" || fail "info on the killed recording: $(cat "$W/killed_info.err")"
cat "$W/killed_info.txt" "$W/killed_info.err"
grep -q "cut short" "$W/killed_info.err" || fail "info does not say that the recording was cut short"
"$TAP" export "$W/killed.mcap" --csv "$W/killed_csv" 2> "$W/killed_export.err" || fail "export of the killed recording: $(cat "$W/killed_export.err")"
python3 - "$W/sent_kill.jsonl" "$W/killed_csv/Telemetry.csv" "$W/killed_info.txt" <<'PY'
import csv, json, sys, re
sent = [json.loads(l) for l in open(sys.argv[1])]
rows = list(csv.DictReader(open(sys.argv[2])))
n_info = int(re.search(r"^Telemetry\s+\S+\s+(\d+)", open(sys.argv[3]).read(), re.M).group(1))
# At 200 Hz with a chunk closed every second, ~3 s of recording leave at least 1.5 s of samples.
assert len(rows) == n_info >= 300, (len(rows), n_info)
ids = [int(r["big"]) for r in rows]  # unique per sample
first = [int(s["big"]) for s in sent[:len(ids)]]
assert ids == first, "the recovered samples are not the first ones sent, in order"
print(f"killed recording: {len(rows)} samples recovered (of {len(sent)} sent), in order, none missing")
PY

echo "== bad input: a file that is not MCAP is refused with a clear error"
head -c 2000 /dev/urandom > "$W/junk.mcap"
set +e
"$TAP" info "$W/junk.mcap" 2> "$W/junk.err"; rc=$?
set -e
[ $rc -eq 3 ] && grep -q "not an MCAP file" "$W/junk.err" || fail "junk file: rc $rc, $(cat "$W/junk.err")"
cat "$W/junk.err"
echo "tap test passed"
