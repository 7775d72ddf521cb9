#!/usr/bin/env bash
# Lit lookups against lit marches (issue "Lit volumes"; docs/benchmarks.md "Lit
# volumes against a lit march"): `vxt_lit_peer` on the demo cloud and the
# 8-octave noise cloud voxelized at 128^3 and on the Disney cloud's .vdb, the
# table baked from the very voxels the marches read (light (0.3, 0.9, 0.3),
# colour, albedo 1, isotropic), camera rays, one thread.  Writes
# bench/results/lit_peer.md.  usage: bench/lit_peer.sh [BUILD_DIR] [DATA_DIR]
# (about 3 minutes on 2 cores)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
b=${1:-$here/build}
data=${2:-$here/../shared/data}
cmake --build "$b" --target vxt_lit_peer >/dev/null
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
out=$here/bench/results/lit_peer.md
printf 'box 0 0 0 1 1 1\nnoise 0.5 0.5 0.5 0.45 0.35 0.4 6 8 7\n' > "$T/noise8.scene"
vdb=$data/wdas_cloud/wdas_cloud_sixteenth.vdb
{
  echo "# Lit lookups against lit marches"
  echo
  echo "Reproduce: \`bench/lit_peer.sh\` ($(date -u +%Y-%m-%d), $(nproc) cores; \`vxt_lit_peer\`, bench/lit_peer.c)."
  echo "Each table is baked from the same voxels the marches read; |dL| against the exact single scattering"
  echo "of those voxels. The light-volume march reads a float32 light volume at the voxel centres (exact"
  echo "transmittance toward the light, trilinear between); the shadow-ray march marches toward the light"
  echo "at every step (timed on a tenth of the rays)."
  echo
  "$b/vxt_lit_peer" "$here/examples/cloud.scene" --voxels 128 --rays 40000 --cells 16
  "$b/vxt_lit_peer" "$T/noise8.scene" --voxels 128 --rays 40000 --cells 16
  if [ -f "$vdb" ]; then
    "$b/vxt_lit_peer" "$vdb" --grid density --scale 0.05 --rays 40000 --cells 24
    "$b/vxt_lit_peer" "$vdb" --grid density --scale 0.05 --rays 40000 --cells 32
  fi
} > "$out"
echo "wrote $out"
