#!/usr/bin/env bash
# File size at equal accuracy: vxt's automatic bakes -- per-face quadtree
# tables and face-pair tables (codec 4) -- against the flat float16 table, on
# the demo cloud, a sharp scene and the Disney cloud; and face pairs against
# the best per-face file at equal bytes.
#
# The flat baseline is a frontier, not one configuration: flat float16 tables
# (Catmull-Rom, one level) over a grid of cells x angles, each measured on the
# same random lines; for a vxt file at p99 P the baseline size is the frontier
# interpolated to P (log size against log p99 between the two frontier points
# around P), so neither side is handed a resolution that suits the other.
# Writes bench/results/sizes.md.  About an hour on 2 cores; opt-in.
# usage: bench/size_frontier.sh [RAYS]   (VXT_FLAT=sparse: a 15-point flat ladder, 3x faster)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
rays=${1:-100000}
build=${VXT_BUILD:-$here/build}
vxt=${VXT:-$build/vxt}
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j "$(nproc)" --target vxt_tool >/dev/null
out=$here/bench/results/sizes.md
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$(dirname "$out")"
: > "$tmp/failed"

measure() { # tag input vol-flags... -- bake-flags...  -> appends "tag bytes p99 max rms" to $tmp/rows
  local tag=$1 input=$2; shift 2
  local vol=() bake=()
  while [ $# -gt 0 ] && [ "$1" != -- ]; do vol+=("$1"); shift; done
  shift
  bake=("$@")
  local t0 t1
  t0=$(date +%s.%N)
  if ! "$vxt" bake "$input" "${vol[@]}" -o "$tmp/t.vxt" --levels 1 -q "${bake[@]}" 2> "$tmp/err"; then
    echo "$tag FAILED $(tr '\n' ' ' < "$tmp/err")" >> "$tmp/failed"
    return 0
  fi
  t1=$(date +%s.%N)
  "$vxt" eval "$tmp/t.vxt" --reference "$input" "${vol[@]}" --rays "$rays" --json > "$tmp/e.json"
  local choice
  choice=$("$vxt" info --json "$tmp/t.vxt" | python3 -c 'import json,sys; m=json.load(sys.stdin)["meta"]; a=m.get("vxt:bake.angles"); print(m.get("vxt:bake.cells","?")+("/"+a if a else "/pairs"))')
  python3 - "$tmp/e.json" "$tag" "$(stat -c %s "$tmp/t.vxt")" "$choice" "$t0" "$t1" >> "$tmp/rows" <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); T = j["dT"]
print(sys.argv[2], sys.argv[3], T["p99"], T["max"], T["rms"], sys.argv[4], "%.1f" % (float(sys.argv[6]) - float(sys.argv[5])))
PY
}

scene() { # name input "E list" "pairs E list" vol-flags...
  local name=$1 input=$2 elist=$3 plist=$4; shift 4
  : > "$tmp/rows"
  # flat tables take any angle count: a dense ladder, so the frontier is not
  # sparse where vxt's points fall (a sparse one would overstate the flat size)
  local alist="17 25 33 41 49 65" clist="8 12 16 20 24 32 40 48"
  if [ "${VXT_FLAT:-dense}" = sparse ]; then alist="17 33 65"; clist="8 16 24 32 48"; fi
  for a in $alist; do
    for c in $clist; do
      [ $((6 * (c + 1) * (c + 1) * a * a)) -le 70000000 ] || continue
      measure "flat" "$input" "$@" -- --cells "$c" --angles "$a" --half
    done
  done
  for e in $elist; do
    measure "auto" "$input" "$@" -- --max-error "$e" --param hemioct
    measure "auto+once" "$input" "$@" -- --max-error "$e" --lines-once --param hemioct
  done
  for e in $plist; do
    measure "pairs" "$input" "$@" -- --max-error "$e" --param pairs
  done
  python3 - "$tmp/rows" "$name" "$elist" "$plist" >> "$out" <<'PY'
import math, sys
rows = [l.split() for l in open(sys.argv[1])]
flat = sorted([(int(r[1]), float(r[2]), r[5]) for r in rows if r[0] == "flat"])
# the Pareto frontier: smaller files that are also at least as accurate dominate
front = []
for b, p, cfg in flat:
    if not front or p < front[-1][1]:
        front.append((b, p, cfg))
def flat_at(p):
    for (b0, p0, _), (b1, p1, _) in zip(front, front[1:]):
        if p1 <= p <= p0:
            w = (math.log(p) - math.log(p0)) / (math.log(p1) - math.log(p0))
            return math.exp(math.log(b0) + w * (math.log(b1) - math.log(b0)))
    return None
print("## %s\n" % sys.argv[2])
print("Flat float16 frontier (cubic, one level; cells/angles, bytes, p99 |ΔT| on the same lines):",
      ", ".join("%s %d B %.4f" % (c, b, p) for b, p, c in front) + ".\n")
print("| bake | chosen cells/angles | bytes | p99 / max / rms \\|ΔT\\| | flat f16 at that p99 | smaller by | bake s |")
print("|---|---|---|---|---|---|---|")
E = sys.argv[3].split()
P = sys.argv[4].split()
i = j = 0
for r in rows:
    if r[0] == "flat":
        continue
    tag, b, p, mx, rms, cfg, secs = r[0], int(r[1]), float(r[2]), float(r[3]), float(r[4]), r[5], r[6]
    if tag == "pairs":
        e = P[j]
        j += 1
    else:
        e = E[i // 2]
        i += 1
    f = flat_at(p)
    ratio = "%.1fx" % (f / b) if f else "outside the frontier"
    fs = "%.0f" % f if f else "-"
    flags = {"auto": " --param hemioct", "auto+once": " --param hemioct --lines-once", "pairs": " --param pairs"}[tag]
    print("| --max-error %s%s | %s | %d | %.4f / %.3f / %.4f | %s | %s | %s |" %
          (e, flags, cfg, b, p, mx, rms, fs, ratio, secs))
print()
# face pairs against the best per-face file at the same bytes: the per-face
# Pareto frontier (quadtree and lines-once bakes) interpolated in log-log
face = sorted([(int(r[1]), float(r[2])) for r in rows if r[0] in ("auto", "auto+once")])
pf = []
for b, p in face:
    if not pf or p < pf[-1][1]:
        pf.append((b, p))
def face_at(b):
    if not pf or b < pf[0][0]:
        return None
    for (b0, p0), (b1, p1) in zip(pf, pf[1:]):
        if b0 <= b <= b1:
            w = (math.log(b) - math.log(b0)) / (math.log(b1) - math.log(b0))
            return math.exp(math.log(p0) + w * (math.log(p1) - math.log(p0)))
    return pf[-1][1]  # beyond the largest per-face file: its p99 (favours per-face)
pairs = [(int(r[1]), float(r[2])) for r in rows if r[0] == "pairs"]
if pairs:
    print("Face pairs against the best per-face file at equal bytes (p99 |ΔT|; per-face frontier: " +
          ", ".join("%d B %.4f" % x for x in pf) + "):\n")
    print("| face-pair file bytes | p99 | best per-face p99 at those bytes | lower by |")
    print("|---|---|---|---|")
    for b, p in pairs:
        f = face_at(b)
        if f is None:
            print("| %d | %.4f | smaller than every per-face file (the smallest: %d B at %.4f) | %.1fx at fewer bytes |" %
                  (b, p, pf[0][0], pf[0][1], pf[0][1] / p))
        else:
            print("| %d | %.4f | %.4f | %.1fx |" % (b, p, f, f / p))
    print()
PY
}

{
  echo "# File size at equal accuracy"
  echo
  echo "Reproduce: \`VXT_FLAT=${VXT_FLAT:-dense} bench/size_frontier.sh $rays\` ($rays random lines per file, exact reference; one level"
  echo "everywhere, so the pyramid's extra 9-14 % is left out of both sides). vxt rows are"
  echo "\`vxt bake --max-error E\` with no \`--cells/--angles\`: the baker picks the resolution for"
  echo "p99 |ΔT| <= E on its own held-out lines and codes the tables within E (per-face: quadtrees,"
  echo "codecs 2/3; face pairs: codec 5)."
  echo
} > "$out"
scene "12-Gaussian cloud (examples/cloud.scene)" "$here/examples/cloud.scene" "0.04 0.02 0.01" \
  "0.02 0.01 0.005 0.001953125"
scene "20 sharp Gaussians, sigma 0.02-0.08 (examples/sharp.scene)" "$here/examples/sharp.scene" "0.08 0.04 0.02" \
  "0.04 0.02 0.01"
data=$here/../shared/data/wdas_cloud/wdas_cloud_sixteenth_126x86x154_uint8.nhdr
[ -f "$data" ] && scene "Disney cloud 126x86x154, scale 0.05" "$data" "0.4 0.3" "0.3 0.2 0.1" --scale 0.05
if "$vxt" bake "$here/examples/cloud.scene" -o "$tmp/t.vxt" --max-error 0.001953125 --levels 1 -q 2> "$tmp/err"; then
  "$vxt" eval "$tmp/t.vxt" --reference "$here/examples/cloud.scene" --rays "$rays" --json > "$tmp/e.json"
  echo "Target p99 |ΔT| <= 1/512 on the Gaussian cloud with the default kind (\`vxt bake examples/cloud.scene --max-error 0.001953125\`): $(stat -c %s "$tmp/t.vxt") bytes, p99 $(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["dT"]["p99"])' "$tmp/e.json") on $rays other lines." >> "$out"
else
  { echo "Target p99 |ΔT| <= 1/512 on the Gaussian cloud: \`vxt bake --max-error 0.001953125\` says:"; echo;
    echo "> $(cat "$tmp/err")"; echo; } >> "$out"
fi
[ -s "$tmp/failed" ] && { echo "Failed bakes:"; sed 's/^/- /' "$tmp/failed"; } >> "$out"
echo "== wrote $out"
