#!/usr/bin/env bash
# Bilinear against Catmull-Rom over directions on the same tables (the file
# bytes are identical: only TEXR.interpolation differs), on the demo cloud and
# the Disney cloud: median / p99 / max |dT| on random lines and ns per lookup.
# Writes bench/results/interp.md.  About two minutes; opt-in.
# usage: bench/interp.sh [RAYS]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
rays=${1:-100000}
vxt=${VXT:-$here/build/vxt}
cmake -S "$here" -B "$here/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$here/build" -j "$(nproc)" --target vxt_tool >/dev/null
out=$here/bench/results/interp.md
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$(dirname "$out")"
{
  echo "# Interpolation over directions: bilinear vs Catmull-Rom on the same table"
  echo
  echo "Reproduce: \`bench/interp.sh $rays\` ($rays random lines, exact reference, one level, flat float32;"
  echo "ns per lookup from \`vxt eval\`, one thread, best of 3, random lines: cache misses included)."
  echo
  echo "| scene | cells/angles | bytes | interp | median / p99 / max \\|ΔT\\| | ns/ray |"
  echo "|---|---|---|---|---|---|"
} > "$out"
run() { # name input cells angles vol-flags...
  local name=$1 input=$2 c=$3 a=$4; shift 4
  for ip in bilinear cubic; do
    "$vxt" bake "$input" "$@" -o "$tmp/t.vxt" --cells "$c" --angles "$a" --levels 1 --interp "$ip" -q
    "$vxt" eval "$tmp/t.vxt" --reference "$input" "$@" --rays "$rays" --json > "$tmp/e.json"
    python3 - "$tmp/e.json" "$name" "$c/$a" "$(stat -c %s "$tmp/t.vxt")" "$ip" >> "$out" <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); T = j["dT"]
print("| %s | %s | %s | %s | %.2e / %.4f / %.3f | %.0f |" % (sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5],
      T["p50"], T["p99"], T["max"], j["ns_per_ray_vxt"]))
PY
  done
}
for cfg in "16 17" "32 17" "32 33" "16 65"; do
  set -- $cfg
  run "Gaussian cloud" "$here/examples/cloud.scene" "$1" "$2"
done
data=$here/../shared/data/wdas_cloud/wdas_cloud_sixteenth_126x86x154_uint8.nhdr
if [ -f "$data" ]; then
  for cfg in "32 17" "32 33"; do
    set -- $cfg
    run "Disney cloud" "$data" "$1" "$2" --scale 0.05
  done
fi
echo "== wrote $out"
