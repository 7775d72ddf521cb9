#!/usr/bin/env bash
# The accuracy promise (docs/benchmarks.md): `vxt bake SCENE --max-error E` (the
# resolution search) on four scenes at four targets, each file then measured on
# 100 000 fresh IUR lines and 100 000 fresh view rays (`vxt eval --seed 2`: the
# search drew its own lines), beside the same bake by an earlier vxt when OLD_VXT
# is given (the size the stricter check costs).  Writes bench/results/promise.md.
# usage: bench/accuracy_promise.sh [BUILD_DIR] [DATA_DIR] [OLD_VXT]   (about 40 minutes on 2 cores)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
b=${1:-$here/build}
data=${2:-$here/../shared/data}
old=${3:-}
vxt=$b/vxt
cmake --build "$b" --target vxt_tool >/dev/null
V=$data/wdas_cloud/wdas_cloud_sixteenth_126x86x154_uint8.nhdr
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
out=$here/bench/results/promise.md
# p99 |dT| of FILE on IUR lines and on view rays, "iur view"
measure() {
  "$vxt" eval "$1" --reference "$2" "${@:3}" --rays 100000 --seed 2 --json |
    python3 -c "import json,sys; j=json.load(sys.stdin); print('%.5f %.5f' % (j['dT']['p99'], j['view']['dT']['p99']))"
}
# one row: scene label, reference, target, extra flags
row() {
  local label=$1 ref=$2 E=$3
  shift 3
  local f=$T/new.vxt s0 s1 t0 t1 p cells before=""
  t0=$(date +%s.%N)
  if "$vxt" bake "$ref" "$@" --max-error "$E" -q -o "$f" 2> "$T/err"; then
    t1=$(date +%s.%N)
    p=$(measure "$f" "$ref" "$@")
    s1=$(stat -c %s "$f")
    read -r pi pv <<< "$p"
    ok=$(python3 -c "print('yes' if max($pi, $pv) <= $E else 'NO')")
    cells=$("$vxt" info "$f" | sed -n 's/^resolution: .*: \([0-9]*\) cells.*/\1/p')
    if [ -n "$old" ]; then
      if "$old" bake "$ref" "$@" --max-error "$E" -q -o "$T/old.vxt" 2>/dev/null; then
        s0=$(stat -c %s "$T/old.vxt")
        read -r oi ov <<< "$(measure "$T/old.vxt" "$ref" "$@")"
        before=" | $s0 B, IUR $oi, view $ov | $(python3 -c "print('%+.0f %%' % (100.0 * $s1 / $s0 - 100))")"
      else
        before=" | no grid | "
      fi
    fi
    printf '| %s | %s | %s | %s B | %s | %s | %s | %.0f s%s |\n' "$label" "$E" "$cells" "$s1" "$pi" "$pv" "$ok" \
      "$(python3 -c "print($t1 - $t0)")" "$before"
  else
    local why
    why=$(sed -n 's/.*(\(best estimate [^)]*\)).*/\1/p' "$T/err" | head -n 1)
    printf '| %s | %s | no grid (%s) | | | | no grid: the bake says so | |%s\n' "$label" "$E" "${why:-see the bake}" \
      "$([ -n "$old" ] && echo ' | |')"
  fi
}
{
  echo "# The accuracy promise on IUR lines and view rays"
  echo
  echo "\`bench/accuracy_promise.sh\` ($(date -u +%Y-%m-%d), $(nproc) cores). Each file: \`vxt bake SCENE --max-error E\`"
  echo "(the search picks the cells; face pairs; default metric), then p99 |ΔT| on 100 000 fresh IUR lines and"
  echo "100 000 fresh view rays (\`vxt eval FILE --reference SCENE --rays 100000 --seed 2\`)."
  [ -n "$old" ] && echo "\"Before\": the same bake by \`$("$old" --version)\` (IUR lines only, no margin, metric transmittance)."
  echo
  if [ -n "$old" ]; then
    echo "| scene | E | cells | bytes | p99 IUR | p99 view | meets E | bake | before | size change |"
    echo "|---|---|---|---|---|---|---|---|---|---|"
  else
    echo "| scene | E | cells | bytes | p99 IUR | p99 view | meets E | bake |"
    echo "|---|---|---|---|---|---|---|---|"
  fi
  for E in 0.001953125 0.00390625 0.01 0.05; do row "demo cloud" "$here/examples/cloud.scene" $E; done
  for E in 0.001953125 0.00390625 0.01 0.05; do row "sharp scene" "$here/examples/sharp.scene" $E; done
  for E in 0.001953125 0.00390625 0.01 0.05; do row "2 x 1 x 0.6 box, 4 off-centre Gaussians" "$here/examples/offcentre.scene" $E; done
  for E in 0.001953125 0.00390625 0.01 0.1; do row "Disney cloud, scale 0.05" "$V" $E --scale 0.05; done
} | tee "$out"
