#!/usr/bin/env bash
# The main job: install what is missing, build, bake the bundled demo cloud,
# render it beside the exact answer, measure the error, write out/summary.md.
# usage: scripts/demo.sh [OUT_DIR]   (default: out/)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$here/out}
bash "$here/scripts/deps.sh"
cmake -S "$here" -B "$here/build" -DCMAKE_BUILD_TYPE=Release -DVXT_BUILD_TESTS=OFF >/dev/null
cmake --build "$here/build" -j "$(nproc)" >/dev/null
vxt="$here/build/vxt"
scene="$here/examples/cloud.scene"
mkdir -p "$out"
echo "== bake (face pairs, the default kind, 20 cells along the longest edge)"
"$vxt" bake "$scene" -o "$out/cloud.vxt" --cells 20 | tee "$out/bake.txt"
echo "== the same scene as per-face direction tables (the paper's structure), 32 cells, 33 x 33 directions"
"$vxt" bake "$scene" -o "$out/cloud-face.vxt" --param hemioct --cells 32 --angles 33 | tee -a "$out/bake.txt"
echo "== render (vxt, exact reference, |dT| x 10)"
"$vxt" render "$out/cloud.vxt" -o "$out/cloud.png" --size 512 512 --reference "$scene" --threads 1 | tee "$out/render.txt"
"$vxt" render "$out/cloud.vxt" -o "$out/cloud.exr" --size 512 512 --reference "$scene" > /dev/null
echo "== lit: radiance tables of a light from (0.3, 0.9, 0.3), one lookup a pixel, beside the exact reference"
"$vxt" bake "$scene" -o "$out/cloud-lit.vxt" --cells 16 --light 0.3 0.9 0.3 --radiance --quiet
"$vxt" render "$out/cloud-lit.vxt" -o "$out/cloud-lit.png" --lit --size 256 256 --reference "$scene" \
  | tee "$out/lit.txt"
echo "== glowing: the same light, and examples/fire.scene's emission inside the cloud, orange (format-spec 16.4)"
fire="$here/examples/fire.scene"
"$vxt" bake "$scene" -o "$out/cloud-glow.vxt" --cells 16 --max-error 0.02 --light 0.3 0.9 0.3 --radiance \
  --emission "$fire" --emission-scale 0.5 --emission-color 1 0.55 0.2 --quiet
"$vxt" render "$out/cloud-glow.vxt" -o "$out/cloud-glow.png" --lit --size 256 256 --reference "$scene" \
  --emission "$fire" | tee "$out/glow.txt"
gpu="$here/build/vxt_gpu_render"
if [ -x "$gpu" ]; then
  echo "== the GPU path: vxt export (half-float layers, EXR) and shaders/vxt.glsl in an OpenGL 4.5 compute shader"
  { "$vxt" export "$out/cloud.vxt" -o "$out/cloud-tables.exr"
    # vxt render's default view of the unit box
    "$gpu" "$out/cloud-tables.exr" -o "$out/cloud-gpu.png" --size 512 512 --eye 1.3596 1.1686 2.4103 \
      --compare "$out/cloud.vxt" || echo "no OpenGL 4.5 through EGL here: GPU path not run"
    "$gpu" "$out/cloud-tables.exr" --lines 200000 --compare "$out/cloud.vxt" || true; } 2>&1 | tee "$out/gpu.txt"
fi
if [ -d "$here/build/python/vxt" ]; then
  echo "== Python: the README's example (a NumPy cloud baked, 65 536 camera rays in one call, matplotlib)"
  (cd "$out" && MPLCONFIGDIR="$out/.mpl" PYTHONPATH="$here/build/python" /usr/bin/python3 \
    "$here/examples/python_cloud.py" "$out/python-cloud.png" | tee "$out/python.txt")
fi
echo "== error on 100000 IUR lines, 100000 view rays and 100000 rays from inside"
"$vxt" eval "$out/cloud.vxt" --reference "$scene" --rays 100000 | tee "$out/eval.txt"
"$vxt" eval "$out/cloud-face.vxt" --reference "$scene" --rays 100000 | head -3 | tee -a "$out/eval.txt"
"$vxt" info "$out/cloud.vxt" > "$out/info.txt"
echo "== a distant view (the cloud about 16 pixels across): finest-level lookups, then footprint lookups"
far=(--size 64 64 --eye 0.5 0.5 -30 --at 0.5 0.5 0.5 --fov 30 --reference "$scene" --reference-spp 8)
{ "$vxt" render "$out/cloud.vxt" -o "$out/far.png" "${far[@]}"
  "$vxt" render "$out/cloud.vxt" -o "$out/far-fp.png" "${far[@]}" --footprint; } | tee "$out/far.txt"
echo "== streamed through a pipe: 10 % of the file, then all of it"
awk 'BEGIN { srand(7); for (i = 0; i < 2000; i++) printf "%g %g -1 %g %g 1\n", rand(), rand(), rand() - 0.5, rand() - 0.5 }' \
  > "$out/rays.txt"
size=$(stat -c %s "$out/cloud.vxt")
head -c $((size / 10)) "$out/cloud.vxt" | "$vxt" trace - --rays "$out/rays.txt" --partial > "$out/t10.txt" 2> "$out/stream.txt"
cat "$out/cloud.vxt" | "$vxt" trace - --rays "$out/rays.txt" > "$out/t100.txt"
paste "$out/t10.txt" "$out/t100.txt" | awk '{ d = $2 - $4; s += d * d; if (d < 0) d = -d; if (d > m) m = d }
  END { printf "after 10 %% of the bytes: |dT| against the whole file rms %.4f, max %.4f (2000 rays)\n", sqrt(s / NR), m }' \
  >> "$out/stream.txt"
cat "$out/stream.txt"
echo "== an accuracy instead of a resolution: the baker picks the cells for p99 |dT| <= 1/512"
"$vxt" bake "$scene" -o "$out/cloud-auto.vxt" --max-error 0.001953125 2>&1 | tee "$out/auto.txt"
"$vxt" eval "$out/cloud-auto.vxt" --reference "$scene" --rays 100000 | sed -n '1,3p;/view rays/,+2p' | tee -a "$out/auto.txt"
data="$here/../shared/data/wdas_cloud/wdas_cloud_sixteenth_126x86x154_uint8.nhdr"
if [ -f "$data" ]; then
  echo "== the Disney cloud (../shared/data, --scale 0.05): face pairs and per-face tables, bake, render, error"
  "$vxt" bake "$data" --scale 0.05 -o "$out/wdas.vxt" --cells 32 --max-error 0.005 | tee "$out/wdas-bake.txt"
  "$vxt" bake "$data" --scale 0.05 -o "$out/wdas-face.vxt" --param hemioct --cells 32 --angles 33 \
    | tee -a "$out/wdas-bake.txt"
  "$vxt" render "$out/wdas.vxt" -o "$out/wdas.png" --size 384 384 --reference "$data" --scale 0.05 \
    | tee "$out/wdas-render.txt"
  "$vxt" render "$out/wdas-face.vxt" -o "$out/wdas-face.png" --size 384 384 --reference "$data" --scale 0.05 \
    | tee -a "$out/wdas-render.txt"
  "$vxt" eval "$out/wdas.vxt" --reference "$data" --scale 0.05 --rays 100000 | tee "$out/wdas-eval.txt"
  "$vxt" eval "$out/wdas-face.vxt" --reference "$data" --scale 0.05 --rays 100000 | head -3 | tee -a "$out/wdas-eval.txt"
fi
{
  echo "# libvxt demo: the 12-Gaussian cloud (examples/cloud.scene)"
  echo
  echo "Reproduce: \`scripts/demo.sh\` ($(date -u +%Y-%m-%d), $(nproc) cores)."
  echo
  echo "## Bake"; echo '```'; cat "$out/bake.txt"; echo '```'
  echo "## Accuracy against the closed-form integral"; echo '```'; cat "$out/eval.txt"; echo '```'
  echo "## Render (512 x 512 camera rays)"; echo '```'; cat "$out/render.txt"; echo '```'
  echo "![vxt](cloud.png) ![exact](cloud-ref.png) ![error x10](cloud-err.png)"
  echo
  echo "Images: cloud.png (vxt lookup), cloud-ref.png (exact), cloud-err.png (|dT| x 10);"
  echo "the same as float EXR: cloud.exr, cloud-ref.exr, cloud-err.exr."
  echo
  echo "## Lit (radiance tables, 16 cells: \`vxt bake --light 0.3 0.9 0.3 --radiance\`, \`vxt render --lit\`)"
  echo '```'; cat "$out/lit.txt"; echo '```'
  echo "![vxt lit](cloud-lit.png) ![exact single scattering](cloud-lit-ref.png) ![error x10](cloud-lit-err.png)"
  echo
  echo "## Glowing (emission tables, 16 cells within 0.02: \`--emission examples/fire.scene --emission-scale 0.5 --emission-color 1 0.55 0.2\`)"
  echo '```'; cat "$out/glow.txt"; echo '```'
  echo "![vxt glowing](cloud-glow.png) ![exact](cloud-glow-ref.png) ![error x10](cloud-glow-err.png)"
  echo
  if [ -f "$out/gpu.txt" ]; then
    echo "## The GPU path (vxt export, shaders/vxt.glsl; Mesa's llvmpipe here, a CPU rasterizer)"
    echo '```'; cat "$out/gpu.txt"; echo '```'
    [ -f "$out/cloud-gpu.png" ] && echo "![GPU](cloud-gpu.png) ![CPU](cloud.png)"
    echo
  fi
  if [ -f "$out/python.txt" ]; then
    echo "## Python (examples/python_cloud.py: \`import vxt\`, a NumPy density baked and traced)"
    echo '```'; cat "$out/python.txt"; echo '```'
    echo "![transmittance from Python](python-cloud.png)"
    echo
  fi
  echo "## A distant view: point lookups against footprint lookups (64 x 64, reference 8 x 8 rays a pixel)"
  echo '```'; cat "$out/far.txt"; echo '```'
  echo "![finest level](far.png) ![footprint](far-fp.png) ![exact](far-ref.png)"
  echo
  echo "## Streaming: the file cut at 10 % and piped in"; echo '```'; cat "$out/stream.txt"; echo '```'
  echo "## An accuracy instead of a resolution (face pairs, codec 4)"
  echo '```'; cat "$out/auto.txt"; echo '```'
  echo "## File"; echo '```'; cat "$out/info.txt"; echo '```'
  if [ -f "$out/wdas-eval.txt" ]; then
    echo "## The Disney cloud (real data, 126 x 86 x 154 u8, --scale 0.05)"
    echo '```'; cat "$out/wdas-bake.txt" "$out/wdas-render.txt" "$out/wdas-eval.txt"; echo '```'
    echo "Face pairs, exact, error x 10; then per-face tables and their error x 10:"
    echo
    echo "![vxt pairs](wdas.png) ![exact](wdas-ref.png) ![error x10](wdas-err.png) ![vxt per-face](wdas-face.png) ![per-face error x10](wdas-face-err.png)"
  fi
} > "$out/summary.md"
echo "== wrote $out/summary.md and the images beside it"
