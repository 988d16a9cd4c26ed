#!/usr/bin/env bash
# Runs on the GPU machine, from a bundle made by scripts/device_bundle.sh: the check of
# every backend against Serial and the step-throughput table, as JSON under OUT.
#   ./device_run.sh OUT_DIR
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out=${1:-$here/out}
mkdir -p "$out"
export LD_LIBRARY_PATH="$here/lib:${LD_LIBRARY_PATH:-}"
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv > "$out/gpu.txt" 2>&1 || true
"$here/bin/millfire" backends | tee "$out/backends.txt"
# Throughput over N (the CUDA rows come from the first worker; OpenMP on the host's cores).
"$here/bin/millfire_step_benchmark" --sizes 5e3,5e4,5e5,2e6 --threads-list "$(nproc)" --work 2e8 \
  --config-dir "$here/configs" --json "$out/step_benchmark_gpu.json" | tee "$out/step_benchmark_gpu.txt"
# The paper's case on the GPU, short: steps/s of the launch-bound N = 5e3 case.
"$here/bin/millfire" run paper --backend cuda --until 0.1 --out "$out/paper_cuda" --quiet \
  --set render.enabled=false --set settling.max_time_s=0.05 | tee "$out/paper_cuda.txt"
