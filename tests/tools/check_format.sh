#!/usr/bin/env bash
# Every C/C++ source of the tree is as clang-format (.clang-format) writes it. Lists the files that
# are not and exits 1; `./deploy/pivot format` rewrites them.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
cd "$ROOT"
command -v clang-format >/dev/null || { echo "SKIP: clang-format not installed"; exit 77; }
if git rev-parse --git-dir >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.c' '*.h')
else
  mapfile -t files < <(find common services tools tests -name '*.cpp' -o -name '*.hpp' -o -name '*.c' -o -name '*.h')
fi
clang-format --dump-config > /dev/null || { echo "clang-format cannot read .clang-format" >&2; exit 1; }
# Batches of files, one clang-format per core; a file that is not as it would write it is named
# in its "FILE:LINE:COL: error: code should be clang-formatted" lines.
mapfile -t bad < <(printf '%s\0' "${files[@]}" | xargs -0 -n 16 -P "$(nproc)" clang-format --dry-run --Werror 2>&1 >/dev/null |
  sed -nE 's/^(.+):[0-9]+:[0-9]+: error: .*clang-format.*/\1/p' | sort -u)
if [ ${#bad[@]} -gt 0 ]; then
  printf 'not clang-formatted (./deploy/pivot format): %s\n' "${bad[@]}"
  exit 1
fi
echo "${#files[@]} files clang-formatted"
