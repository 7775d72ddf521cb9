#!/usr/bin/env bash
# Both direction maps (and both spatial layouts) on the demo cloud at equal
# settings: error on 1e5 random lines against the closed form, size, bake and
# trace time.  Prints a Markdown table.  usage: bench/compare_params.sh [CELLS] [ANGLES]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cells=${1:-32}
angles=${2:-32}
vxt=${VXT:-$here/build/vxt}
[ -x "$vxt" ] || { cmake -S "$here" -B "$here/build" -DCMAKE_BUILD_TYPE=Release >/dev/null && cmake --build "$here/build" -j >/dev/null; }
scene=$here/examples/cloud.scene
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "| param | layout | file bytes | bake s | max/p99/rms abs dtau | max/p99/rms abs dT | max dT at 80-90 deg | ns/ray |"
echo "|---|---|---|---|---|---|---|---|"
for p in hemioct paper; do
  for l in nodes centres; do
    s=$(date +%s.%N)
    "$vxt" bake "$scene" -o "$tmp/t.vxt" --cells "$cells" --angles "$angles" --param $p --layout $l --levels 1 -q
    e=$(date +%s.%N)
    "$vxt" eval "$tmp/t.vxt" --reference "$scene" --rays 100000 --json > "$tmp/e.json"
    python3 - "$tmp/e.json" "$p" "$l" "$(echo "$e - $s" | bc)" <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); t, T = j["dtau"], j["dT"]
print("| %s | %s | %d | %.2f | %.3f / %.4f / %.4f | %.3f / %.4f / %.4f | %.4f | %.0f |" % (
    sys.argv[2], sys.argv[3], j["file_bytes"], float(sys.argv[4]), t["max"], t["p99"], t["rms"],
    T["max"], T["p99"], T["rms"], j["dT_max_by_incidence"][3], j["ns_per_ray_vxt"]))
PY
  done
done
