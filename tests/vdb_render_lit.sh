#!/usr/bin/env bash
# Lit volumes against OpenVDB's own renderer: the Disney cloud's .vdb
# (../shared/data) rendered with single scattering by vdb_render (Debian
# libopenvdb-tools) and by vxt from the same file, one view.
#
# Units and camera, written down: vdb_render marches in voxels, so its
# extinction per world unit is (scatter + absorb) x density / voxel size; vxt's
# --scale S is that per world unit: scatter = S x 3.3333 (the grid's voxel),
# absorb 0 (albedo 1).  vdb_render's -fov is horizontal, vxt's vertical:
# tan(v/2) = tan(h/2) x height / width.  Both put pixel centres at +0.5 and
# aim -translate/--eye at -lookat/--at with up +y; -light and --light are the
# direction toward the light.  -gain 0 (no in-scattering along shadow rays)
# and -cutoff 1e-9 make its model vxt's: single scattering, isotropic phase.
#
# Checked: vxt's exact reference (vxt_source_lit) is the limit vdb_render's
# march converges to (alpha within 0.003 at p99, |dL| shrinking with its
# step: halving the step at least a third closer), and vxt's one-lookup image
# within measured bounds of both.
# usage: vdb_render_lit.sh VXT_BINARY WORK_DIR
set -euo pipefail
VXT=$1
W=$2
SRC="$(cd "$(dirname "$0")/.." && pwd)"
VDB="$SRC/../shared/data/wdas_cloud/wdas_cloud_sixteenth.vdb"
PY=/usr/bin/python3
[ -f "$VDB" ] || { echo "vdb_render_lit: $VDB not found (../shared beside the clone)"; exit 1; }
mkdir -p "$W"
cd "$W"
S=0.05
SC=$("$PY" -c "print($S * 10 / 3)")
EYE="-10 75 1100" AT="-10 75 -41" HFOV=40 WID=96 HEI=72
VFOV=$("$PY" -c "import math; print(2 * math.degrees(math.atan(math.tan(math.radians($HFOV / 2)) * $HEI / $WID)))")
"$VXT" bake "$VDB" --grid density --scale $S --cells 24 --max-error 0.02 --light 0.3 0.9 0.3 --radiance \
  -o cloud.vxt --quiet
"$VXT" render cloud.vxt -o vxt.exr --lit --size $WID $HEI --eye $EYE --at $AT --up 0 1 0 --fov "$VFOV" \
  --reference "$VDB" --grid density --scale $S | tee render.txt
for st in 0.5 0.25; do
  vdb_render "$VDB" "vdb-$st.exr" -name density -res ${WID}x${HEI} -translate "${EYE// /,}" -lookat "${AT// /,}" \
    -up 0,1,0 -fov $HFOV -scatter $SC,$SC,$SC -absorb 0,0,0 -light 0.3,0.9,0.3,1,1,1 -gain 0 -step $st \
    -shadowstep $st -cutoff 1e-9 -cpus 2
done
D="$SRC/tests/image_diff.py"
"$PY" "$D" vxt-ref.exr vdb-0.5.exr --max da_p99=0.003 --max dl_cov_p99=0.04 --json coarse.json
"$PY" "$D" vxt-ref.exr vdb-0.25.exr --max da_p99=0.003 --max dl_cov_p99=0.02 --json fine.json
"$PY" -c "
import json, sys
c, f = json.load(open('coarse.json')), json.load(open('fine.json'))
ok = f['dl_cov_mean'] <= 0.67 * c['dl_cov_mean']
print('vdb_render toward the exact reference: covered mean |dL| %.4f at step 0.5, %.4f at 0.25%s' % (
    c['dl_cov_mean'], f['dl_cov_mean'], '' if ok else ': not converging'))
sys.exit(0 if ok else 1)"
# the one-lookup image: bounds measured at 24 cells (README \"Lit volumes\"), with a margin
"$PY" "$D" vxt.exr vxt-ref.exr --max da_p99=0.15 --max dl_cov_p99=0.3
"$PY" "$D" vxt.exr vdb-0.25.exr --max da_p99=0.15 --max dl_cov_p99=0.3
echo "vdb_render_lit: ok"
