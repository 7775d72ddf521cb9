#!/usr/bin/env bash
# vxt against the marches a user would write instead (docs/benchmarks.md, "The
# peer"): build/vxt_peer on the Disney cloud (its volume-default file and the
# 44-cell pair file) and on the 8-octave noise cloud voxelized at 128^3, 256^3
# and 512^3 (one file baked from the scene), camera rays and IUR lines, one
# thread.  NanoVDB rows need libnanovdb-dev at configure (scripts/deps.sh
# installs it).  Writes bench/results/peer.md.
# usage: bench/peer.sh [BUILD_DIR] [DATA_DIR]   (about 20 minutes on 2 cores:
# the noise file's bake is 12 of them; VXT_PEER_NOISE_FILE=F reuses a bake of it,
# VXT_PEER_NOISE=0 leaves the noise cloud out)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
b=${1:-$here/build}
data=${2:-$here/../shared/data}
vxt=$b/vxt
cmake --build "$b" --target vxt_tool vxt_peer >/dev/null
V=$data/wdas_cloud/wdas_cloud_sixteenth_126x86x154_uint8.nhdr
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
"$vxt" bake "$V" --scale 0.05 -q -o "$T/disney-default.vxt" >/dev/null
"$vxt" bake "$V" --scale 0.05 --param pairs --cells 44 --max-error 0.08 --levels 1 -q -o "$T/disney-g44.vxt" >/dev/null
out=$here/bench/results/peer.md
{
  echo "# vxt against the marches a user would write"
  echo
  echo "\`bench/peer.sh\` ($(date -u +%Y-%m-%d), $(nproc) cores, one thread a row; ratios from one run). The"
  echo "dense march: float32 grid, inlined trilinear sampler, incremental positions, 8³-brick empty skip"
  echo "(the cheaper of with and without the skip counts at each step). NanoVDB: a FloatGrid active where"
  echo "the trilinear field can be nonzero, nanovdb::TreeMarcher over its leaves, the cached trilinear"
  echo "sampler, on the same step lattice. Files: \`vxt bake V --scale 0.05\` (disney-default) and"
  echo "\`--param pairs --cells 44 --max-error 0.08 --levels 1\` (disney-g44); noise8: \`vxt bake\` of the scene"
  echo "\`noise 0.5 0.5 0.5 0.45 0.35 0.4 6 8 7\` in a unit box (defaults)."
  echo
  "$b/vxt_peer" "$V" --scale 0.05 --rays 100000 "$T/disney-default.vxt" "$T/disney-g44.vxt"
  if [ "${VXT_PEER_NOISE:-1}" != 0 ]; then
    printf 'box 0 0 0 1 1 1\nnoise 0.5 0.5 0.5 0.45 0.35 0.4 6 8 7\n' > "$T/noise8.scene"
    if [ -n "${VXT_PEER_NOISE_FILE:-}" ]; then # a bake of that scene kept from an earlier run
      cp "$VXT_PEER_NOISE_FILE" "$T/noise8.vxt"
    else
      "$vxt" bake "$T/noise8.scene" -q -o "$T/noise8.vxt" >/dev/null
    fi
    for n in 128 256 512; do
      echo "## The 8-octave noise cloud voxelized at $n (longest edge)"
      echo
      "$b/vxt_peer" "$T/noise8.scene" --voxels "$n" --rays 100000 "$T/noise8.vxt"
    done
  fi
} | sed "s|$T/||g; s|$data/||g; s|$here/||g" > "$out"
echo "== wrote $out"
