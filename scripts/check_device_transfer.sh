#!/usr/bin/env bash
# Whether the GPU check can travel: one transfer to a device machine carries at most
# 64 MiB, the tracked tree and the bundle archive together. Fails, in one line, when they
# pass LIMIT_MIB (default 56: room for what a change adds).
#   scripts/check_device_transfer.sh BUNDLE.tar.gz [LIMIT_MIB]
set -euo pipefail
archive=${1:?usage: check_device_transfer.sh BUNDLE.tar.gz [LIMIT_MIB]}
limit_mib=${2:-56}
root=$(cd "$(dirname "$0")/.." && pwd)
[[ -f "$archive" ]] || { echo "check_device_transfer: $archive: no such archive (scripts/device_bundle.sh packs it)" >&2; exit 1; }
tree=$(git -C "$root" ls-files -z | (cd "$root" && xargs -0 stat -c %s 2> /dev/null) | awk '{s += $1} END {print s + 0}')
bundle=$(stat -c %s "$archive")
total=$((tree + bundle))
mib() { awk -v b="$1" 'BEGIN {printf "%.1f", b / 1048576}'; }
summary="tracked tree $(mib "$tree") MiB + bundle archive $(mib "$bundle") MiB = $(mib "$total") MiB"
if ((total > limit_mib * 1048576)); then
  echo "check_device_transfer: $summary, above the $limit_mib MiB a device transfer leaves room for; slim the bundle" >&2
  exit 1
fi
echo "device transfer: $summary (limit $limit_mib MiB of the 64 MiB a transfer carries)"
