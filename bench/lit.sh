#!/usr/bin/env bash
# Lit volumes (README "Lit volumes", docs/benchmarks.md): radiance tables on the
# demo cloud (flat and coded, 16 and 20 cells; glowing with examples/fire.scene
# as emission, flat and coded) and the Disney cloud (24 cells, coded), file sizes beside the tau-only files, the 384^2 lit image against the
# exact single-scattering reference, bake times, and one-thread trace cost with
# a hit against the same file without radiance (view rays).  Writes
# bench/results/lit.md.  usage: bench/lit.sh [BUILD_DIR] [DATA_DIR]   (about 5 minutes on 2 cores)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
b=${1:-$here/build}
data=${2:-$here/../shared/data}
vxt=$b/vxt
cmake --build "$b" --target vxt_tool vxt_lookup_speed >/dev/null
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
out=$here/bench/results/lit.md
scene=$here/examples/cloud.scene
vdb=$data/wdas_cloud/wdas_cloud_sixteenth.vdb
L="--light 0.3 0.9 0.3"
secs() { /usr/bin/time -f %e "$@" 2>&1 >/dev/null | tail -1; }
{
  echo "# Lit volumes: radiance tables"
  echo
  echo "Reproduce: \`bench/lit.sh\` ($(date -u +%Y-%m-%d), $(nproc) cores). Light toward (0.3, 0.9, 0.3), colour and"
  echo "albedo 1, isotropic phase; the reference is \`vxt_source_lit\` (256 steps a ray, exact step τ, an exact"
  echo "shadow ray a step). |ΔL| in light-colour units, the largest over R, G, B; *covered*: the pixels"
  echo "whose reference alpha > 0.01."
  echo
  echo "| scene | file | bytes | τ-only bytes | ratio | bake s (τ-only + light s) | image p99 \\|ΔL\\| | covered p99 \\|ΔL\\| | image p99 \\|ΔT\\| |"
  echo "|---|---|---|---|---|---|---|---|---|"
} > "$out"
row() { # name source cells extra-bake-flags render(1/0) [the lit bake's own flags] [its reference's]
  local name=$1 src=$2 cells=$3 flags=$4 render=$5 lit=${6:-} reflags=${7:-}
  local tl; tl=$(secs "$vxt" bake "$src" $flags --cells "$cells" $L --radiance $lit -o "$T/$name.vxt" --quiet)
  local tt; tt=$(secs "$vxt" bake "$src" $flags --cells "$cells" $L -o "$T/$name-tau.vxt" --quiet)
  local bl bt; bl=$(stat -c %s "$T/$name.vxt"); bt=$(stat -c %s "$T/$name-tau.vxt")
  local img="—" cov="—" dt="—"
  if [ "$render" = 1 ]; then
    "$vxt" render "$T/$name.vxt" -o "$T/$name.exr" --lit --size 384 384 --reference "$src" $reflags > "$T/$name.txt"
    img=$(sed -n 's/^image |dL|: .*p99 \([0-9.e-]*\),.*/\1/p' "$T/$name.txt")
    cov=$(sed -n 's/^covered |dL|: .*p99 \([0-9.e-]*\) on.*/\1/p' "$T/$name.txt")
    dt=$(sed -n 's/^image |dT|: .*p99 \([0-9.e-]*\),.*/\1/p' "$T/$name.txt")
  fi
  echo "| $name | --cells $cells $flags ${lit/$here\//} | $bl | $bt | $(awk "BEGIN{printf \"%.2f\", $bl/$bt}") | $tl ($tt) | $img | $cov | $dt |" >> "$out"
}
row demo-16 "$scene" 16 "" 1
row demo-20 "$scene" 20 "" 1
row demo-16-coded "$scene" 16 "--max-error 0.02" 1
# glowing (format-spec 16.4): examples/fire.scene's light emitted inside the cloud
fire="--emission $here/examples/fire.scene"
row demo-16-glow "$scene" 16 "" 1 "$fire --emission-scale 0.5" "$fire"
row demo-16-glow-coded "$scene" 16 "--max-error 0.02" 1 "$fire --emission-scale 0.5" "$fire"
if [ -f "$vdb" ]; then
  row disney-24-coded "$vdb" 24 "--grid density --scale 0.05 --max-error 0.02" 0
fi
{
  echo
  echo "One thread, 100 000 view rays (\`vxt_lookup_speed --view\`): *hit* is \`vxt_trace\` filling a \`vxt_hit\`; *lit batch* \`vxt_trace_batch_lit\`"
  echo "(with radiance for the lit file; and the emission for the glowing one)."
  echo
  "$b/vxt_lookup_speed" --view --rays 100000 "$T/demo-16.vxt" "$T/demo-16-tau.vxt" "$T/demo-16-glow.vxt" \
    "$T/demo-20.vxt" "$T/demo-20-tau.vxt"
} >> "$out"
echo "wrote $out"
