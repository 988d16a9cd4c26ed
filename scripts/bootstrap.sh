#!/usr/bin/env bash
# Installs everything millfire needs on a fresh Debian 12 machine (run as root).
#   scripts/bootstrap.sh            Debian packages + host Kokkos (Serial+OpenMP)
#   scripts/bootstrap.sh --cuda     also the CUDA Kokkos (Serial+OpenMP+CUDA: sm_80 and sm_90
#                                   machine code, compute_80 PTX for newer GPUs)
# Kokkos is built from the packages/kokkos tree of Debian's trilinos source package
# and cached under $MILLFIRE_CACHE (default /opt/millfire), keyed by version and
# backend set; whatever is already there is skipped.
set -euo pipefail

CACHE=${MILLFIRE_CACHE:-/opt/millfire}
KOKKOS_VERSION=3.4.01
WITH_CUDA=0
for arg in "$@"; do
  case "$arg" in
    --cuda) WITH_CUDA=1 ;;
    -h|--help) sed -n '2,7p' "$0"; exit 0 ;;
    *) echo "bootstrap: unknown option '$arg' (use --cuda or --help)" >&2; exit 2 ;;
  esac
done
here=$(cd "$(dirname "$0")" && pwd)
log() { echo "[bootstrap] $*"; }

# ---- Debian packages -------------------------------------------------------
packages=(build-essential cmake ninja-build pkg-config git xz-utils dpkg-dev python3
  libeigen3-dev libpng-dev zlib1g-dev libosmesa6-dev libgl-dev libegl-dev libegl-mesa0
  libgtest-dev googletest libbenchmark-dev libtomlplusplus-dev libcli11-dev libfmt-dev
  ffmpeg gnuplot-nox openmpi-bin libopenmpi-dev clang-format)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  log "installing Debian packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
else
  log "Debian packages: all present"
fi

# ---- Kokkos source from Debian's trilinos source package -------------------
src="$CACHE/src/kokkos-$KOKKOS_VERSION"
if [[ ! -f "$src/CMakeLists.txt" ]]; then
  log "fetching Kokkos $KOKKOS_VERSION source (Debian trilinos source package, ~166 MB)"
  apt_dir="$CACHE/apt-src"
  mkdir -p "$apt_dir/sources.list.d" "$apt_dir/lists/partial" "$CACHE/src/download"
  # A deb-src twin of the machine's own deb sources, in a private apt config:
  # the system's apt files stay untouched.
  for f in /etc/apt/sources.list.d/*.sources; do
    [[ -e "$f" ]] && sed 's/^Types:.*$/Types: deb-src/' "$f" > "$apt_dir/sources.list.d/src-$(basename "$f")"
  done
  if [[ -f /etc/apt/sources.list ]]; then
    sed -n 's/^deb /deb-src /p' /etc/apt/sources.list > "$apt_dir/sources.list.d/src-main.list"
  fi
  aptopts=(-o "Dir::Etc::SourceParts=$apt_dir/sources.list.d" -o "Dir::Etc::SourceList=/dev/null"
           -o "Dir::State::Lists=$apt_dir/lists" -o "APT::Sandbox::User=root")
  apt-get "${aptopts[@]}" update -qq
  (cd "$CACHE/src/download" && apt-get "${aptopts[@]}" source --download-only -qq trilinos)
  orig=$(ls "$CACHE"/src/download/trilinos_*.orig.tar.* | head -n 1)
  tmp=$(mktemp -d "$CACHE/src/extract.XXXX")
  tar -xf "$orig" -C "$tmp" --wildcards '*/packages/kokkos/*'
  kdir=$(find "$tmp" -maxdepth 3 -type d -path '*/packages/kokkos' | head -n 1)
  grep -q "Kokkos_VERSION_MAJOR 3" "$kdir/CMakeLists.txt" || { echo "bootstrap: $kdir is not Kokkos 3" >&2; exit 1; }
  rm -rf "$src"; mv "$kdir" "$src"; rm -rf "$tmp" "$CACHE/src/download"
else
  log "Kokkos source: $src (cached)"
fi
"$here/patch_kokkos_cuda13.sh" "$src"   # idempotent

# ---- Kokkos builds ---------------------------------------------------------
build_kokkos() { # name cmake-options...
  local name=$1; shift
  local prefix="$CACHE/kokkos-$KOKKOS_VERSION-$name"
  if [[ -f "$prefix/.complete" ]]; then log "Kokkos $name: $prefix (cached)"; return; fi
  log "building Kokkos $name into $prefix"
  local b; b=$(mktemp -d "$CACHE/build-kokkos-$name.XXXX")
  cmake -S "$src" -B "$b" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$prefix" \
        -DCMAKE_CXX_STANDARD=17 -DKokkos_ENABLE_SERIAL=ON -DKokkos_ENABLE_OPENMP=ON \
        -DKokkos_ENABLE_TESTS=OFF -DKokkos_ENABLE_EXAMPLES=OFF "$@" > "$b/configure.log"
  cmake --build "$b" -j"$(nproc)" > "$b/build.log"
  cmake --install "$b" > /dev/null
  touch "$prefix/.complete"; rm -rf "$b"
}
build_kokkos serial-openmp -DCMAKE_CXX_COMPILER=g++
if ((WITH_CUDA)); then
  [[ -x /usr/local/cuda/bin/nvcc ]] || { echo "bootstrap: --cuda needs nvcc at /usr/local/cuda/bin" >&2; exit 1; }
  export PATH=/usr/local/cuda/bin:$PATH
  # Kokkos 3.4 knows no Hopper: AMPERE80 gives sm_80 code and compute_80 PTX, and sm_90
  # code is added beside them. Kokkos::Cuda::initialize aborts when the code a kernel runs
  # was compiled for another major compute capability than the device's, so an H100
  # (9.0) must find sm_90 code, in Kokkos' own kernels too.
  build_kokkos serial-openmp-cuda-sm80-sm90 -DKokkos_ENABLE_CUDA=ON -DKokkos_ARCH_AMPERE80=ON \
     -DCMAKE_CXX_FLAGS="-gencode=arch=compute_90,code=sm_90" \
     -DKokkos_ENABLE_CUDA_LAMBDA=ON -DCMAKE_CXX_COMPILER="$src/bin/nvcc_wrapper"
fi
log "done"
