#!/usr/bin/env bash
# `make bench`: the default scene drawn (stipples) at growing view sizes, with its wall time,
# peak resident memory and bytes per view pixel, against issue 16's goals: <= 48 bytes a pixel
# at 4096², 8192² within the default 4 GiB budget, 4096² <= 6 s.
set -euo pipefail
inkmat="$1"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
printf '%-7s %9s %12s %12s\n' view seconds "peak MB" "bytes/px"
for side in 512 1024 2048 4096 8192; do
  /usr/bin/time -f "%e %M" -o "$out/time" "$inkmat" render -q --default --resolution "$side" -o "$out/d.svg" >/dev/null
  read -r seconds kb < "$out/time"
  awk -v s="$side" -v t="$seconds" -v kb="$kb" \
    'BEGIN { b = kb * 1024; printf "%-7s %9.2f %12.0f %12.1f\n", s "²", t, b / 1e6, b / (s * s) }'
done
