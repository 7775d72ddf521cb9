#!/usr/bin/env bash
# Against shipping the voxels (docs/benchmarks.md): bake the Disney cloud's pair
# frontier, its volume-default file and four demo-cloud files, then measure them
# beside coded voxel grids with build/vxt_grid_march on vxt eval's lines.
# Writes bench/results/grid-march.md.  usage: bench/grid_march.sh [BUILD_DIR] [DATA_DIR]
# (about 5 minutes on 2 cores)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
b=${1:-$here/build}
data=${2:-$here/../shared/data}
vxt=$b/vxt
cmake --build "$b" --target vxt_tool vxt_grid_march >/dev/null
V=$data/wdas_cloud/wdas_cloud_sixteenth_126x86x154_uint8.nhdr
S=$here/examples/cloud.scene
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
disney=()
for ce in 16:0.08 24:0.08 32:0.08 40:0.08 44:0.08 48:0.04; do
  c=${ce%:*} e=${ce#*:}
  "$vxt" bake "$V" --scale 0.05 --param pairs --cells "$c" --max-error "$e" --levels 1 -q -o "$T/g$c.vxt" >/dev/null
  disney+=("$T/g$c.vxt")
done
"$vxt" bake "$V" --scale 0.05 -q -o "$T/default.vxt" >/dev/null
"$vxt" bake "$S" --param pairs --cells 14 --max-error 0.0073 --levels 1 -q -o "$T/s14.vxt" >/dev/null
"$vxt" bake "$S" --max-error 0.01 -q -o "$T/auto01.vxt" >/dev/null
"$vxt" bake "$S" --max-error 0.001953125 -q -o "$T/auto512.vxt" >/dev/null
"$vxt" bake "$S" --param pairs --cells 24 --levels 1 -q -o "$T/p24.vxt" >/dev/null
out=$here/bench/results/grid-march.md
{
  echo "# Against shipping the voxels"
  echo
  echo "\`bench/grid_march.sh\` ($(date -u +%Y-%m-%d), $(nproc) cores; one run, one thread: the shared host's"
  echo "speed moves by up to 1.9x between runs, on both sides alike). Files: the Disney cloud's pair frontier"
  echo "(\`vxt bake V --scale 0.05 --param pairs --cells N --max-error E --levels 1\`: gN.vxt), its volume"
  echo "default (\`vxt bake V --scale 0.05\`), the demo cloud at 14 cells within 0.0073, the auto 0.01 and"
  echo "1/512 files, and 24 cells flat float32."
  echo
  "$b/vxt_grid_march" "$V" --scale 0.05 --rays 100000 "${disney[@]}" "$T/default.vxt"
  echo
  "$b/vxt_grid_march" "$S" --rays 100000 "$T/s14.vxt" "$T/auto01.vxt" "$T/auto512.vxt" "$T/p24.vxt"
} | sed "s|$T/||g; s|$data/||g; s|$here/||g" > "$out"
echo "== wrote $out"
