#!/usr/bin/env bash
# Lit volumes on real data: the Disney cloud's .vdb baked with radiance tables at
# 24 ... 48 cells (within 0.02 and 0.01), each rendered lit in the vdb_render
# check's view (tests/vdb_render_lit.sh: 96 x 72, eye (-10, 75, 1100)) against the
# exact reference; prints bytes, bake time, image and covered p99 |dL| and alpha
# p99 a file.  usage: bench/lit_disney.sh [BUILD_DIR] [DATA_DIR] [CELLS...]
# (about 10 minutes on 2 cores for 24 32 40 48)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
b=${1:-$here/build}
data=${2:-$here/../shared/data}
shift $(($# < 2 ? $# : 2))
cells=${*:-24 32 40 48}
vxt=$b/vxt
vdb=$data/wdas_cloud/wdas_cloud_sixteenth.vdb
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
S=0.05 EYE="-10 75 1100" AT="-10 75 -41" WID=96 HEI=72
VFOV=$(/usr/bin/python3 -c "import math; print(2 * math.degrees(math.atan(math.tan(math.radians(20)) * 72 / 96)))")
echo "| cells | budget | bytes | bake s | image p99 \|ΔL\| | covered p99 \|ΔL\| | alpha p99 |"
echo "|---|---|---|---|---|---|---|"
for c in $cells; do
  for e in 0.02 0.01; do
    t0=$(date +%s.%N)
    "$vxt" bake "$vdb" --grid density --scale $S --cells "$c" --max-error $e --light 0.3 0.9 0.3 --radiance \
      -o "$T/c.vxt" --quiet
    t1=$(date +%s.%N)
    "$vxt" render "$T/c.vxt" -o "$T/v.exr" --lit --size $WID $HEI --eye $EYE --at $AT --up 0 1 0 --fov "$VFOV" \
      --reference "$vdb" --grid density --scale $S > "$T/r.txt"
    /usr/bin/python3 "$here/tests/image_diff.py" "$T/v.exr" "$T/v-ref.exr" --json "$T/d.json" > /dev/null
    img=$(sed -n 's/^image |dL|: .*p99 \([0-9.e-]*\),.*/\1/p' "$T/r.txt")
    cov=$(sed -n 's/^covered |dL|: .*p99 \([0-9.e-]*\) on.*/\1/p' "$T/r.txt")
    da=$(/usr/bin/python3 -c "import json; print('%.3g' % json.load(open('$T/d.json'))['da_p99'])")
    echo "| $c | $e | $(stat -c %s "$T/c.vxt") | $(awk "BEGIN{printf \"%.1f\", $t1 - $t0}") | $img | $cov | $da |"
  done
done
