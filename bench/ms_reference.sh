#!/usr/bin/env bash
# What single scattering leaves out on the Disney cloud (README "Lit volumes", issue
# "Lit volumes": multiple scattering is not modelled): vxt_ms_reference's path tracer in the
# view of tests/vdb_render_lit.sh (96 x 72, eye (-10, 75, 1100)), by scattering order, for
# albedos 1, 0.9 and 0.5 and phases g 0 and 0.8.  Writes bench/results/multiple_scattering.md.
# usage: bench/ms_reference.sh [BUILD_DIR] [DATA_DIR] [SPP]   (about a minute on 2 cores)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
b=${1:-$here/build}
data=${2:-$here/../shared/data}
spp=${3:-512}
vdb=$data/wdas_cloud/wdas_cloud_sixteenth.vdb
cmake --build "$b" --target vxt_ms_reference >/dev/null
VFOV=$(/usr/bin/python3 -c "import math; print(2 * math.degrees(math.atan(math.tan(math.radians(20)) * 72 / 96)))")
out=$here/bench/results/multiple_scattering.md
{
  echo "# What single scattering leaves out: the Disney cloud"
  echo
  echo "Reproduce: \`bench/ms_reference.sh\` ($(date -u +%Y-%m-%d), $(nproc) cores). \`vxt_ms_reference\`"
  echo "(bench/ms_reference.c): delta tracking, the light's transmittance exact at every collision,"
  echo "$spp paths a pixel, up to 256 scatterings, on the camera rays of the vdb_render check's view"
  echo "(\`--grid density --scale 0.05\`, light toward (0.3, 0.9, 0.3), colour 1). Order 1 is the single"
  echo "scattering the radiance tables hold, checked against \`vxt_source_lit\` on the same rays."
  for run in "1 0" "0.9 0" "0.5 0" "1 0.8"; do
    set -- $run
    echo
    echo "## albedo $1, Henyey-Greenstein g $2"
    echo
    "$b/vxt_ms_reference" "$vdb" --grid density --scale 0.05 --eye -10 75 1100 --at -10 75 -41 --fov "$VFOV" \
      --size 96 72 --spp "$spp" --bounces 256 --albedo "$1" --phase-g "$2" | tail -n +3
  done
} > "$out"
cat "$out"
