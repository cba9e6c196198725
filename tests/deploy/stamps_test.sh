#!/usr/bin/env bash
# deploy/pivot skips the setup check and the build when nothing changed since they last passed
# (the stamps .pivot-setup and .pivot-built in the build folder), and does each again after a
# change: a new file among the build inputs, a different package state. Usage: stamps_test.sh BUILD_DIR
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
export PIVOT_BUILD_DIR=$1 PIVOT_INSECURE=1
P=$ROOT/deploy/pivot
probe=$ROOT/tools/.pivot_stamps_test_probe_$$
err=$(mktemp)
trap 'rm -f "$probe" "$err"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
run() { "$P" mjcf --help >/dev/null 2>"$err" || fail "pivot mjcf --help: $(cat "$err")"; }

run  # brings both stamps up to date
[ -f "$1/.pivot-setup" ] && [ -f "$1/.pivot-built" ] || fail "no stamps in $1 after a run"
before=$(stat -c %y "$1/.pivot-built")
run
grep -q "setup:" "$err" && fail "the setup check ran with nothing changed: $(cat "$err")"
[ "$(stat -c %y "$1/.pivot-built")" = "$before" ] || fail "built again with nothing changed"
echo "nothing changed: no setup check, no build"

touch "$probe"
run
[ "$1/.pivot-built" -nt "$probe" ] || fail "a new file among the build inputs did not bring a build"
echo "a new file in tools/: built again"

echo "a different package state" >"$1/.pivot-setup"
run
grep -q "setup: all .* packages present" "$err" || fail "a changed package state did not bring the setup check: $(cat "$err")"
run
grep -q "setup:" "$err" && fail "the setup check ran again after it passed"
echo "a changed package state: checked once, then skipped"
echo "PASS"
