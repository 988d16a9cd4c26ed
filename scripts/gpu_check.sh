#!/usr/bin/env bash
# The GPU check: run on a GPU machine from the repository root, with a bundle made by
# scripts/device_bundle.sh, it writes everything under OUT (six files):
#   check.log            every stage's output and its verdict (the probe, the kernel launches
#                        and host copies per step), and a closing summary
#   equivalence.xml      CUDA run twice, and CUDA against Serial (gtest XML)
#   tests.xml            the rest of the CUDA build's test suite, every backend (gtest XML)
#   step_benchmark.json  the step benchmark: CUDA and OpenMP on all cores, N = 5e3 to 2e6
#   paper_summary.json   the paper's case on CUDA for 0.1 s
#   render_benchmark.json  the off-screen camera through EGL (render.backend = "egl"): the
#                        GPU's driver where there is one, Mesa's llvmpipe elsewhere
# Each stage runs under its own time limit (550 s in all, inside the device's 10-minute
# command) and the next runs whatever the last gave; the summary names the stages that
# failed, and the exit code is their count.
#   scripts/gpu_check.sh [--dry-run] BUNDLE_DIR|BUNDLE.tar.gz OUT_DIR
# --dry-run: for a machine without a GPU. With a bundle of the CPU build (device_bundle.sh
# build BUNDLE) every stage runs with OpenMP in CUDA's place on small sizes; with a CUDA
# bundle only the stages that need no GPU run.
set -uo pipefail
dry=0
if [[ "${1:-}" == "--dry-run" ]]; then dry=1; shift; fi
given=${1:?usage: gpu_check.sh [--dry-run] BUNDLE_DIR|BUNDLE.tar.gz OUT_DIR}
out=${2:?usage: gpu_check.sh [--dry-run] BUNDLE_DIR|BUNDLE.tar.gz OUT_DIR}
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
if [[ -f "$given" && "$given" == *.tar.gz ]]; then  # the archive device_bundle.sh packs
  tar -C "$scratch" -xzf "$given" || { echo "gpu_check: $given: not a bundle archive" >&2; exit 1; }
  bundle=$(find "$scratch" -mindepth 2 -maxdepth 2 -name bin -type d | sed -n 1p)
  [[ -n "$bundle" ]] || { echo "gpu_check: $given holds no bundle (no bin/)" >&2; exit 1; }
  bundle=$(dirname "$bundle")
elif [[ -d "$given/bin" ]]; then
  bundle=$(cd "$given" && pwd)
else
  echo "gpu_check: $given: neither a bundle directory nor a bundle archive (scripts/device_bundle.sh makes both)" >&2
  exit 1
fi
mkdir -p "$out"; out=$(cd "$out" && pwd)
root=$(cd "$(dirname "$0")/.." && pwd)
log="$out/check.log"
: > "$log"
failed=()
say() { echo "$*" | tee -a "$log"; }

# stage NAME LIMIT_S COMMAND...: runs COMMAND with its output in the log, and its verdict.
stage() {
  local name=$1 limit=$2; shift 2
  say "== $name (limit ${limit} s): $*"
  local start=$SECONDS
  timeout --kill-after=10 "$limit" "$@" >> "$log" 2>&1
  local rc=$?
  if ((rc == 0)); then
    say "== $name: passed in $((SECONDS - start)) s"
  else
    ((rc == 124 || rc == 137)) && say "== $name: ran past its ${limit} s"
    say "== $name: FAILED (exit code $rc) after $((SECONDS - start)) s"
    failed+=("$name")
  fi
}

# The binaries start with the machine's glibc when it is new enough, else (or with
# MILLFIRE_BUNDLED_GLIBC=1) through the bundled loader and glibc.
export LD_LIBRARY_PATH="$bundle/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
launcher=()
if [[ "${MILLFIRE_BUNDLED_GLIBC:-0}" == 1 ]]; then
  say "MILLFIRE_BUNDLED_GLIBC=1: using the bundled $(cat "$bundle/lib/glibc/VERSION")"
  launcher=("$bundle/lib/glibc/$(ls "$bundle/lib/glibc" | grep '^ld-linux' | sed -n 1p)" --library-path "$bundle/lib/glibc:$bundle/lib")
elif ! "$bundle/bin/millfire" --help > /dev/null 2>> "$log"; then
  say "the machine's glibc cannot start the bundle (it needs $(cat "$bundle/lib/glibc/NEEDED")): using the bundled $(cat "$bundle/lib/glibc/VERSION")"
  launcher=("$bundle/lib/glibc/$(ls "$bundle/lib/glibc" | grep '^ld-linux' | sed -n 1p)" --library-path "$bundle/lib/glibc:$bundle/lib")
fi
# A wrapper per binary that starts it the same way (the CLI tests start millfire too).
bin="$scratch/wrappers"
mkdir -p "$bin"
for exe in millfire millfire_tests millfire_step_benchmark millfire_render_benchmark; do
  printf '#!/usr/bin/env bash\nexec %s "%s" "$@"\n' "${launcher[*]}" "$bundle/bin/$exe" > "$bin/$exe"
  chmod +x "$bin/$exe"
done
export PATH="$bin:$PATH"
export MILLFIRE_CLI="$bin/millfire" MILLFIRE_SOURCE_DIR="$root"

has_cuda=0
millfire backends 2>> "$log" | sed -n 1p | grep cuda > /dev/null && has_cuda=1
gpu=cuda sizes=5e3,5e4,5e5,2e6 until=0.1 settling=() threads=$(nproc)
if ((dry)); then
  gpu=openmp sizes=5e3,5e4 until=0.002 settling=(--set settling.max_time_s=0.005)
fi

say "millfire GPU check, $(date -u '+%Y-%m-%d %H:%M UTC'), commit $(git -C "$root" rev-parse --short HEAD 2> /dev/null || echo unknown)"
stage machine 30 bash -c 'uname -a; nproc; free -g | sed -n 1,2p; ldd --version | sed -n 1p; nvidia-smi || echo "no nvidia-smi"'
stage bundle 30 bash -o pipefail -c "millfire backends && millfire_tests --gtest_list_tests | tail -n 3 &&
  millfire_step_benchmark --help | sed -n 1,3p"
if ((dry)); then
  stage render_egl 20 millfire_render_benchmark --backend egl --frames-small 5 --frames-large 1 --size 256 \
    --out "$scratch/render" --json "$out/render_benchmark.json"
else
  stage render_egl 20 millfire_render_benchmark --backend egl --frames-small 100 --frames-large 10 \
    --out "$scratch/render" --json "$out/render_benchmark.json"
fi
if ((dry && has_cuda)); then
  say "dry run with a CUDA bundle: the stages that need a GPU are left out"
else
  stage probe 60 millfire backends --probe
  stage equivalence 85 millfire_tests --gtest_filter='BackendEquivalence.*' --gtest_output="xml:$out/equivalence.xml"
  stage tests 125 millfire_tests --gtest_filter='-BackendEquivalence.*' --gtest_output="xml:$out/tests.xml"
  if ((dry)); then
    stage step_benchmark 300 millfire_step_benchmark --backends "$gpu" --sizes "$sizes" --threads-list "$threads" --steps 40 \
      --work 1e5 --config-dir "$root/configs" --json "$out/step_benchmark.json"
  else
    stage step_benchmark 120 millfire_step_benchmark --backends cuda,openmp --sizes "$sizes" --threads-list "$threads" \
      --config-dir "$root/configs" --json "$out/step_benchmark.json"
  fi
  stage launches 30 millfire_step_benchmark --count-launches --backends "$gpu" --steps 400 --config-dir "$root/configs"
  stage paper_case 50 millfire run paper --backend "$gpu" --until "$until" --out "$out/paper" --quiet \
    --set render.enabled=false "${settling[@]}"
  [[ -f "$out/paper/summary.json" ]] && cp "$out/paper/summary.json" "$out/paper_summary.json"
  rm -rf "$out/paper"
fi
if ((${#failed[@]})); then
  say "GPU check: ${#failed[@]} stage(s) failed: ${failed[*]}"
else
  say "GPU check: every stage passed"
fi
exit "${#failed[@]}"
