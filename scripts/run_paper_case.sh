#!/usr/bin/env bash
# The main job: set up everything (first time only), build millfire, run the paper's case
# (embedded default config) to t = 1.2 s on all cores, and write its run directory
# (trajectory, impacts, reaction, snapshots, footage, summary, report).
#   scripts/run_paper_case.sh [RUN_DIR]       (default: ./paper-case)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-paper-case}
"$root/scripts/bootstrap.sh"
build=${MILLFIRE_BUILD_DIR:-$root/build}
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release > "$build.configure.log" 2>&1 ||
  { cat "$build.configure.log"; exit 1; }
cmake --build "$build" --target millfire
"$build/core/millfire" run paper --out "$out" --threads "$(nproc)"
if "$build/core/millfire" --help | grep -q "report"; then
  "$build/core/millfire" report "$out"
fi
echo "paper case: $out/summary.txt"
