#!/usr/bin/env bash
# Packs the CUDA variant for a bare GPU machine (an NVIDIA driver, no Debian packages, a
# glibc of unknown age): the millfire, test and benchmark binaries (the render benchmark
# too: its EGL backend opens the machine's libEGL.so.1, never bundled), the shared libraries
# they need beyond glibc (libstdc++, libgomp, fmt, ...), and this machine's glibc with its
# loader apart in lib/glibc, which scripts/gpu_check.sh uses when the machine's own glibc
# is older than the one the binaries were linked against. The source tree (configs/,
# docs/) travels beside it. BUNDLE_DIR.tar.gz is the bundle packed for the journey
# (scripts/check_device_transfer.sh says whether it and the tree fit one transfer).
#   scripts/device_bundle.sh [BUILD_DIR] [BUNDLE_DIR]   (defaults: build-cuda, device-bundle)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-cuda}
bundle=${2:-$root/device-bundle}
rm -rf "$bundle"; mkdir -p "$bundle/bin" "$bundle/lib/glibc"
for exe in core/millfire tests/millfire_tests benchmarks/millfire_step_benchmark \
  benchmarks/render/millfire_render_benchmark; do
  [[ -x "$build/$exe" ]] || { echo "device_bundle: $build/$exe missing (run scripts/build_cuda.sh first)" >&2; exit 1; }
  cp "$build/$exe" "$bundle/bin/"
  strip --strip-unneeded "$bundle/bin/$(basename "$exe")"
  ldd "$build/$exe" | awk '/=> \// {print $3}' | while read -r lib; do
    case "$(basename "$lib")" in
      libc.so*|libm.so*|libdl.so*|libpthread.so*|librt.so*|libresolv.so*) cp -nL "$lib" "$bundle/lib/glibc/" ;;
      *) cp -nL "$lib" "$bundle/lib/" ;;
    esac
  done
done
loader=$(ldd "$build/core/millfire" | awk '/ld-linux/ {print $1}')
cp -L "$loader" "$bundle/lib/glibc/"
ldd --version | sed -n 1p > "$bundle/lib/glibc/VERSION"
# The newest glibc symbol version any binary asks for: the machine's glibc must have it.
objdump -T "$bundle"/bin/* "$bundle"/lib/*.so* 2>/dev/null | grep -o 'GLIBC_[0-9.]*' | sort -uV | tail -n 1 \
  > "$bundle/lib/glibc/NEEDED"
# The archive that travels to the GPU machine (scripts/gpu_check.sh unpacks it there):
# gzip, which every Linux machine has.
tar -C "$(dirname "$bundle")" -cf - "$(basename "$bundle")" | gzip -9 > "$bundle.tar.gz"
echo "bundle: $bundle ($(du -sh "$bundle" | cut -f1); needs $(cat "$bundle/lib/glibc/NEEDED") or the bundled $(cat "$bundle/lib/glibc/VERSION"))"
echo "bundle archive: $bundle.tar.gz ($(du -h "$bundle.tar.gz" | cut -f1))"
