#!/usr/bin/env bash
# Bakes in parts, measured: for N parts baked one after another on one core
# each (what N farm nodes would each do), every part's wall time and values,
# the balance (slowest part against the mean), the merge's time, and the
# check that the merged file equals the whole bake.
# usage: bench/parts.sh [VXT] [SOURCE] [bake flags...]   (default: the Disney cloud, --cells 32)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
vxt=${1:-$here/build/vxt}
src=${2:-$here/../shared/data/wdas_cloud/wdas_cloud_sixteenth_126x86x154_uint8.nhdr}
shift $(($# > 2 ? 2 : $#))
flags=("$@")
[ ${#flags[@]} -gt 0 ] || flags=(--scale 0.05 --cells 32 --max-error 0.005)
w=$(mktemp -d)
trap 'rm -rf "$w"' EXIT
now() { date +%s.%N; }
t0=$(now)
"$vxt" bake "$src" -o "$w/whole.vxt" --threads 1 -q "${flags[@]}"
whole=$(echo "$(now) - $t0" | bc)
echo "source $(basename "$src") ($(wc -c < "$src") bytes header; every part reads the whole grid), flags ${flags[*]}"
echo "whole bake, one thread: ${whole} s, $(wc -c < "$w/whole.vxt") bytes"
printf "%6s %12s %12s %12s %10s %10s %s\n" N "max part s" "mean part s" "max/mean" "merge s" "part MB" identical
for n in 1 2 4 8 16; do
  rm -f "$w"/p-*.vxtp
  times=()
  for ((i = 0; i < n; i++)); do
    t=$(now)
    "$vxt" bake "$src" -o "$w/p-$i.vxtp" --threads 1 -q --part "$i/$n" "${flags[@]}"
    times+=("$(echo "$(now) - $t" | bc)")
  done
  t=$(now)
  "$vxt" merge "$w"/p-*.vxtp -o "$w/m.vxt" -q
  merge=$(echo "$(now) - $t" | bc)
  same=no
  cmp -s "$w/m.vxt" "$w/whole.vxt" && same=yes
  stats=$(printf "%s\n" "${times[@]}" | awk '{ s += $1; if ($1 > m) m = $1 } END { printf "%.3f %.3f %.2f", m, s / NR, m / (s / NR) }')
  mb=$(du -cb "$w"/p-*.vxtp | tail -1 | awk '{ printf "%.2f", $1 / 1e6 }')
  printf "%6d %12s %12s %12s %10.3f %10s %s\n" "$n" $stats "$merge" "$mb" "$same"
done
