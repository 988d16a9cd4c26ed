#!/usr/bin/env bash
# The main job: set up everything (first time only), build millfire, run the paper's case
# (embedded default config) to t = 1.2 s on all cores with its footage, and end with the
# report page (figures, calibration table) in the run directory.
#   scripts/run_paper_case.sh [RUN_DIR]       (default: ./paper-case)
# Seeds 2-5 run too (a sweep without footage) so that the calibration table gives the mean,
# sd and range over five seeds (each seed costs about as much as the main run without its
# footage); MILLFIRE_REPORT_SEEDS chooses others, and MILLFIRE_REPORT_SEEDS= (empty) none.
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
seeds=${MILLFIRE_REPORT_SEEDS-2-5}
if [[ -n "$seeds" ]]; then
  "$millfire" sweep paper --seeds "$seeds" --out "$out/seeds" --threads "$(nproc)"
  seeds_dir=(--seeds-dir "$out/seeds")
fi
"$millfire" report "$out" "${seeds_dir[@]}" --notes "$root/configs/paper_case_report_notes.txt" || echo "report: see the message above (the run itself is complete)"
echo "paper case: $out/summary.txt, $out/report.html"
