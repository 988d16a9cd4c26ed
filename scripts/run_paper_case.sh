#!/usr/bin/env bash
# The main job: set up everything (first time only), build millfire, run the paper's case
# (embedded default config) to t = 1.2 s on all cores with its footage, and end with the
# report page (figures, calibration table) in the run directory.
#   scripts/run_paper_case.sh [RUN_DIR]       (default: ./paper-case)
# MILLFIRE_REPORT_SEEDS=2-5 also runs those seeds (a sweep) so that the calibration table
# gives the mean and range over seeds (each seed costs about as much as the main run).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-paper-case}
"$root/scripts/bootstrap.sh"
build=${MILLFIRE_BUILD_DIR:-$root/build}
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release > "$build.configure.log" 2>&1 ||
  { cat "$build.configure.log"; exit 1; }
cmake --build "$build" --target millfire
millfire="$build/core/millfire"
"$millfire" run paper --out "$out" --threads "$(nproc)"
seeds_dir=()
if [[ -n "${MILLFIRE_REPORT_SEEDS:-}" ]]; then
  "$millfire" sweep paper --seeds "$MILLFIRE_REPORT_SEEDS" --out "$out/seeds" --threads "$(nproc)"
  seeds_dir=(--seeds-dir "$out/seeds")
fi
"$millfire" report "$out" "${seeds_dir[@]}" --notes "$root/configs/paper_case_report_notes.txt" || echo "report: see the message above (the run itself is complete)"
echo "paper case: $out/summary.txt, $out/report.html"
