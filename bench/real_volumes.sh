#!/usr/bin/env bash
# Bake every real volume of ../shared/data and measure it: dims, bake time on
# 1 and 2 threads, file size against the raw volume, transmittance error on
# random lines against the exact voxel integral.  Prints a Markdown table.
# usage: bench/real_volumes.sh [CELLS] [ANGLES] [RAYS]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
data=${VXT_DATA:-$here/../shared/data}
cells=${1:-32}
angles=${2:-16}
rays=${3:-100000}
vxt=${VXT:-$here/build/vxt}
[ -x "$vxt" ] || { cmake -S "$here" -B "$here/build" -DCMAKE_BUILD_TYPE=Release >/dev/null && cmake --build "$here/build" -j >/dev/null; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "cells $cells, angles $angles, $rays random lines, $(nproc) cores"
echo
echo "| volume | dims | scale | raw bytes | vxt bytes | bake 1 thread s | bake 2 threads s | rays/s (2 thr) | max / p99 / rms abs dT | vxt ns/ray | exact ns/ray |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
for spec in "wdas_cloud/wdas_cloud_sixteenth_126x86x154_uint8.nhdr 0.05" \
            "neghip/neghip_64x64x64_uint8.nhdr 0.05" \
            "stent/stent_128x128x256_uint8.nhdr 1"; do
  set -- $spec
  vol=$data/$1
  scale=$2
  raw=$(du -cb "$(dirname "$vol")"/*.raw | tail -1 | cut -f1)
  t1=$( { /usr/bin/time -f %e "$vxt" bake "$vol" --scale "$scale" -o "$tmp/v.vxt" --cells "$cells" --angles "$angles" --levels 1 --threads 1 -q; } 2>&1 )
  t2=$( { /usr/bin/time -f %e "$vxt" bake "$vol" --scale "$scale" -o "$tmp/v.vxt" --cells "$cells" --angles "$angles" --levels 1 --threads 2 -q; } 2>&1 )
  values=$("$vxt" info --json "$tmp/v.vxt" | python3 -c "import json,sys; print(json.load(sys.stdin)['value_count'])")
  "$vxt" eval "$tmp/v.vxt" --reference "$vol" --scale "$scale" --rays "$rays" --json > "$tmp/e.json"
  python3 - "$tmp/e.json" "$1" "$scale" "$raw" "$t1" "$t2" "$values" <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); T = j["dT"]
name = sys.argv[2].split("/")[0]
dims = sys.argv[2].split("_")[-2] if "x" in sys.argv[2].split("_")[-2] else "?"
t2 = float(sys.argv[6])
print("| %s | %s | %s | %s | %d | %s | %s | %.3g | %.3f / %.3f / %.4f | %.0f | %.0f |" % (
    name, dims, sys.argv[3], sys.argv[4], j["file_bytes"], sys.argv[5], sys.argv[6],
    int(sys.argv[7]) / t2 if t2 > 0 else 0, T["max"], T["p99"], T["rms"], j["ns_per_ray_vxt"], j["ns_per_ray_exact"]))
PY
done
