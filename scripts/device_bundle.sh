#!/usr/bin/env bash
# Packs the CUDA variant for a bare GPU machine (NVIDIA driver, no Debian packages):
# the millfire and benchmark binaries, the shared libraries they need beyond glibc
# (toml++, fmt, libstdc++, libgomp, cudart), the configs, and the run script.
#   scripts/device_bundle.sh [BUILD_DIR] [BUNDLE_DIR]   (defaults: build-cuda, device-bundle)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-cuda}
bundle=${2:-$root/device-bundle}
rm -rf "$bundle"; mkdir -p "$bundle/bin" "$bundle/lib" "$bundle/configs"
for exe in core/millfire benchmarks/millfire_step_benchmark; do
  cp "$build/$exe" "$bundle/bin/"
  ldd "$build/$exe" | awk '/=> \// {print $3}' | while read -r lib; do
    case "$(basename "$lib")" in
      libc.so*|libm.so*|libdl.so*|libpthread.so*|librt.so*|ld-linux*) ;;  # glibc: the machine's own
      *) cp -n "$lib" "$bundle/lib/" ;;
    esac
  done
done
cp "$root"/configs/*.toml "$bundle/configs/"
cp "$root/scripts/device_run.sh" "$bundle/"
echo "bundle: $bundle ($(du -sh "$bundle" | cut -f1))"
