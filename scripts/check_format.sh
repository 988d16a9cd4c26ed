#!/usr/bin/env bash
# Checks that every C++ file in the repository is laid out as .clang-format says (Debian's
# clang-format). Exit 1 names the files that are not; `clang-format -i FILE` lays one out.
set -euo pipefail
cd "$(dirname "$0")/.."
command -v clang-format >/dev/null || { echo "check_format: clang-format is not installed (scripts/bootstrap.sh installs it)" >&2; exit 2; }
mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h' '*.cu')
# One clang-format for all files (one per file spends 20 s starting them); it names each
# file it would change in a diagnostic "FILE:LINE:COL: error: ...".
status=0
report=$(clang-format --dry-run --Werror "${files[@]}" 2>&1) || status=$?
mapfile -t bad < <(grep -oE '^[^:]+:[0-9]+:[0-9]+: error' <<< "$report" | cut -d: -f1 | sort -u)
if ((status != 0 && ${#bad[@]} == 0)); then
  echo "check_format: clang-format failed: $(head -n 3 <<< "$report")" >&2
  exit 2
fi
if ((${#bad[@]})); then
  echo "check_format: ${#bad[@]} file(s) not laid out as .clang-format says (clang-format -i FILE fixes one):" >&2
  printf '  %s\n' "${bad[@]}" >&2
  exit 1
fi
echo "check_format: ${#files[@]} files laid out as .clang-format says ($(clang-format --version | head -1))"
