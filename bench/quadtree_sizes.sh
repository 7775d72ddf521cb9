#!/usr/bin/env bash
# File size against accuracy: flat float32 / float16 tables against quadtree
# tables at several budgets, on the demo cloud and the Disney cloud.
# usage: bench/quadtree_sizes.sh [CELLS] [ANGLES] [RAYS]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cells=${1:-32}
angles=${2:-33}
rays=${3:-100000}
vxt=${VXT:-$here/build/vxt}
[ -x "$vxt" ] || { cmake -S "$here" -B "$here/build" -DCMAKE_BUILD_TYPE=Release >/dev/null && cmake --build "$here/build" -j >/dev/null; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
run() { # name input extra-flags...
  local name=$1 input=$2; shift 2
  local vol=()
  case "$input" in *.nhdr) vol=(--scale 0.05);; esac
  local flat16=""
  for cfg in "f32|" "f16|--half" "qt 0.02|--max-error 0.02" "qt 0.01|--max-error 0.01" \
             "qt 0.005|--max-error 0.005" "qt 0.002|--max-error 0.002" "qt tau 0.01|--max-tau-error 0.01" \
             "qt 0.02 once|--max-error 0.02 --lines-once"; do
    label=${cfg%%|*}; flags=${cfg#*|}
    "$vxt" bake "$input" "${vol[@]}" -o "$tmp/t.vxt" --cells "$cells" --angles "$angles" --levels 1 $flags -q
    "$vxt" eval "$tmp/t.vxt" --reference "$input" "${vol[@]}" --rays "$rays" --json > "$tmp/e.json"
    "$vxt" info --json "$tmp/t.vxt" > "$tmp/i.json"
    size=$(stat -c %s "$tmp/t.vxt")
    [ "$label" = f16 ] && flat16=$size
    python3 - "$tmp/e.json" "$name" "$label" "$size" "${flat16:-0}" "$tmp/i.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); T = j["dT"]; size = int(sys.argv[4]); f16 = int(sys.argv[5])
info = json.load(open(sys.argv[6]))
cells = sum(f["grid"][0] * f["grid"][1] for f in info["faces"])  # spatial samples, each a direction table
ratio = "%.1fx" % (f16 / size) if f16 else "-"
print("| %s | %s | %d | %.0f | %s | %.4f / %.4f / %.5f |" % (sys.argv[2], sys.argv[3], size, size / cells, ratio,
      T["max"], T["p99"], T["rms"]))
PY
  done
}
echo "cells $cells, angles $angles, $rays random lines"
echo
echo "| scene | tables | bytes | bytes per cell | vs flat f16 | max / p99 / rms abs dT |"
echo "|---|---|---|---|---|---|"
run "Gaussian cloud" "$here/examples/cloud.scene"
data=$here/../shared/data/wdas_cloud/wdas_cloud_sixteenth_126x86x154_uint8.nhdr
[ -f "$data" ] && run "Disney cloud (scale 0.05)" "$data"
