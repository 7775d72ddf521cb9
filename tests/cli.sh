#!/bin/sh
# End-to-end test of the vxt tool: bake, info, verify, trace, render, eval,
# and the error paths users hit (bad scene, corrupt file, unwritable output).
# usage: cli.sh VXT SOURCE_DIR WORK_DIR
set -u
VXT=$1
SRC=$2
W=$3
rm -rf "$W" && mkdir -p "$W" || exit 1
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }

"$VXT" bake "$SRC/examples/cloud.scene" -o "$W/c.vxt" --cells 8 --angles 9 --threads 2 -q || fail "bake"
[ -s "$W/c.vxt" ] || fail "bake wrote nothing"
ls "$W" | grep -q tmp && fail "temporary file left behind"

"$VXT" info "$W/c.vxt" > "$W/info.txt" || fail "info"
grep -q "directions:    hemioct, 9 x 9" "$W/info.txt" || fail "info: directions line"
grep -q "meta:          vxt:source = cloud.scene" "$W/info.txt" || fail "info: source metadata"
"$VXT" info --json "$W/c.vxt" > "$W/info.json" || fail "info --json"
"$VXT" info --chunks "$W/c.vxt" > "$W/chunks.txt" || fail "info --chunks"
# 8 cells, 9 angles: levels 9/8, 5/4, 3/2 (the default halves down to 3 angles or 2 cells)
grep -q "chunks:        18 " "$W/chunks.txt" || fail "info: chunk count (3 levels x 6 faces, one 16-tile each)"
[ "$(grep -c " zlib " "$W/chunks.txt")" -eq 18 ] || fail "info --chunks: one line per chunk"
"$VXT" info --json --chunks "$W/c.vxt" | grep -q '"chunks": \[{"level": 2, "face": 0' || fail "info --json --chunks: coarsest level first"
grep -q '"param": "hemioct"' "$W/info.json" || fail "info --json: param"
grep -q "\"grid\": \[9, 9\]" "$W/info.json" || fail "info --json: cells"
if command -v python3 >/dev/null 2>&1; then
  python3 -c "import json,sys; j=json.load(open(sys.argv[1])); assert j['angles']==[9,9] and len(j['faces'])==6" \
    "$W/info.json" || fail "info --json is not valid JSON"
fi

"$VXT" verify "$W/c.vxt" > "$W/verify.txt" || fail "verify of a good file"
# a damaged copy: verify must fail and say why
cp "$W/c.vxt" "$W/bad.vxt"
size=$(wc -c < "$W/c.vxt")
printf 'X' | dd of="$W/bad.vxt" bs=1 seek=$((size - 10)) conv=notrunc 2>/dev/null
if "$VXT" verify "$W/bad.vxt" > "$W/verify-bad.txt"; then fail "verify accepted a damaged file"; fi
grep -q "CRC" "$W/verify-bad.txt" || fail "verify message does not name the CRC"
head -c 100 "$W/c.vxt" > "$W/short.vxt"
if "$VXT" info "$W/short.vxt" 2> "$W/short.err"; then fail "info accepted a truncated file"; fi
grep -q "short.vxt" "$W/short.err" || fail "error does not name the file"

# trace: rays on stdin; a ray through the middle, a miss, and one from inside
printf '%s\n' "-1 0.5 0.5 1 0 0" "# comment" "-1 5 5 1 0 0" "0.5 0.5 0.5 0 0 1" > "$W/rays.txt"
"$VXT" trace "$W/c.vxt" < "$W/rays.txt" > "$W/trace.txt" || fail "trace"
[ "$(wc -l < "$W/trace.txt")" -eq 3 ] || fail "trace: expected 3 output lines"
sed -n 2p "$W/trace.txt" | grep -q "^0 1$" || fail "trace: a miss must be 'tau 0, transmittance 1'"
awk 'NR==1 { if (!($1 > 0.5 && $2 < 0.7)) exit 1 }' "$W/trace.txt" || fail "trace: central ray tau"
echo "1 2 3" | "$VXT" trace "$W/c.vxt" > /dev/null 2> "$W/trace.err" && fail "trace accepted a short line"
grep -q "stdin:1" "$W/trace.err" || fail "trace error lacks the line number"

# levels, streaming from a pipe, partial input, lazy reads, footprints
grep -q "^levels:        3 " "$W/info.txt" || fail "info: levels line"
grep -q "level 2      3 x 3 directions" "$W/info.txt" || fail "info: per-level line"
"$VXT" bake "$SRC/examples/cloud.scene" -o "$W/one.vxt" --cells 8 --angles 9 --levels 1 -q || fail "bake --levels 1"
"$VXT" info "$W/one.vxt" | grep -q "^levels:        1 " || fail "bake --levels 1: one level"
"$VXT" bake "$SRC/examples/cloud.scene" -o "$W/x.vxt" --levels 17 -q 2> /dev/null && fail "--levels 17 accepted"
# interpolation: cubic by default, bilinear on request, same table bytes, different answers
grep -q "^interpolation: cubic over directions" "$W/info.txt" || fail "info: default interpolation is cubic"
"$VXT" bake "$SRC/examples/cloud.scene" -o "$W/bil.vxt" --cells 8 --angles 9 --interp bilinear -q || fail "bake --interp bilinear"
"$VXT" info "$W/bil.vxt" | grep -q "^interpolation: bilinear" || fail "info: bilinear"
"$VXT" info --json "$W/bil.vxt" | grep -q '"interp": "bilinear"' || fail "info --json: interp"
[ "$(wc -c < "$W/bil.vxt")" -eq "$(wc -c < "$W/c.vxt")" ] || fail "--interp changed the file size"
echo "0.3 0.4 -1 0.13 0.21 1" > "$W/one-ray.txt"
[ "$("$VXT" trace "$W/bil.vxt" --rays "$W/one-ray.txt")" != "$("$VXT" trace "$W/c.vxt" --rays "$W/one-ray.txt")" ] ||
  fail "bilinear and cubic gave the same answer between samples"
"$VXT" bake "$SRC/examples/cloud.scene" -o "$W/x.vxt" --interp spline -q 2> "$W/interp.err" && fail "--interp spline accepted"
grep -q "'bilinear' or 'cubic'" "$W/interp.err" || fail "--interp: message names the choices"
# an accuracy without a resolution: the baker chooses cells and angles and says so
"$VXT" bake "$SRC/examples/cloud.scene" -o "$W/auto.vxt" --param hemioct --max-error 0.08 --auto-rays 300 --levels 1 > "$W/auto.out" 2>&1 ||
  fail "bake --max-error without --cells/--angles"
grep -q "^auto resolution: [0-9]* cells, [0-9]* angles" "$W/auto.out" || fail "bake: auto resolution summary"
# the default kind, face pairs: only the cells are chosen
"$VXT" bake "$SRC/examples/cloud.scene" -o "$W/autop.vxt" --max-error 0.05 --auto-rays 300 --auto-check-rays 2000 \
  > "$W/autop.out" 2>&1 || fail "bake --max-error (face pairs)"
grep -q "^auto resolution: [0-9]* cells, face pairs, codec 5" "$W/autop.out" || fail "bake: face-pair auto resolution summary"
grep -q "on 2000 other lines" "$W/autop.out" || fail "bake --auto-check-rays: the check's line count"
"$VXT" bake "$SRC/examples/cloud.scene" -o "$W/x.vxt" --max-error 0.05 --auto-check-rays 50 -q 2> "$W/acr.err" &&
  fail "--auto-check-rays 50 accepted"
grep -q -- "--auto-check-rays" "$W/acr.err" || fail "--auto-check-rays: message names the flag"
"$VXT" info "$W/autop.vxt" | grep -q "^kind: *pairs" || fail "info: face-pair kind"
"$VXT" verify "$W/autop.vxt" > /dev/null || fail "verify: face-pair file"
"$VXT" bake "$SRC/examples/cloud.scene" -o "$W/bad.vxt" --param pairs --angles 9 -q 2> "$W/pa.err" && fail "--param pairs --angles accepted"
grep -q "face pairs" "$W/pa.err" || fail "--angles with pairs: message"
"$VXT" info "$W/auto.vxt" | grep -q "^resolution:    chosen by the baker for p99 |dT| <= 0.08" || fail "info: auto resolution line"
"$VXT" eval "$W/auto.vxt" --reference "$SRC/examples/cloud.scene" --rays 4000 --json > "$W/auto-eval.json" || fail "eval of auto bake"
if command -v python3 >/dev/null 2>&1; then
  python3 -c "import json,sys; j=json.load(open(sys.argv[1])); p=j['dT']['p99']; assert p <= 0.08*1.15, p" "$W/auto-eval.json" ||
    fail "auto bake misses its p99 target on other lines"
fi
awk 'BEGIN { for (i = 0; i < 200; i++) printf "%g %g -1 %g %g 1\n", 0.1 + i % 20 * 0.04, 0.1 + int(i / 20) * 0.08, (i % 7 - 3) * 0.05, (i % 5 - 2) * 0.05 }' > "$W/many.txt"
"$VXT" trace "$W/c.vxt" --rays "$W/many.txt" > "$W/t-file.txt" || fail "trace --rays"
cat "$W/c.vxt" | "$VXT" trace - --rays "$W/many.txt" > "$W/t-pipe.txt" || fail "trace - (pipe)"
cmp -s "$W/t-file.txt" "$W/t-pipe.txt" || fail "trace from a pipe differs from the file"
head -c 20000 "$W/c.vxt" | "$VXT" trace - --rays "$W/many.txt" > /dev/null 2> "$W/short.err"
[ $? -eq 1 ] || fail "a short pipe without --partial must fail"
grep -q "input ended after 20000 of" "$W/short.err" || fail "short pipe: message names the bytes"
head -c 20000 "$W/c.vxt" | "$VXT" trace - --rays "$W/many.txt" --partial > "$W/t-part.txt" 2> "$W/part.err" ||
  fail "--partial"
grep -q "partial input: 20000 of" "$W/part.err" || fail "--partial: says how much arrived on stderr"
[ "$(wc -l < "$W/t-part.txt")" -eq 200 ] || fail "--partial: one answer a ray"
"$VXT" trace - < "$W/c.vxt" > /dev/null 2>&1; [ $? -eq 2 ] || fail "trace - without --rays: usage error"
"$VXT" trace "$W/c.vxt" --partial < "$W/rays.txt" > /dev/null 2>&1; [ $? -eq 2 ] || fail "--partial needs a pipe"
"$VXT" trace "$W/c.vxt" --lazy --rays "$W/many.txt" > "$W/t-lazy.txt" 2> "$W/lazy.err" || fail "trace --lazy"
cmp -s "$W/t-file.txt" "$W/t-lazy.txt" || fail "lazy answers differ"
grep -q "lazy: read [0-9]* of [0-9]* bytes" "$W/lazy.err" || fail "--lazy: bytes read on stderr"
"$VXT" trace "$W/c.vxt" --footprint 1.0 0 --hit --rays "$W/many.txt" | sed -n 2p | grep -q "level=2" ||
  fail "--footprint: a wide cone reads a coarse level"
"$VXT" render "$W/c.vxt" -o "$W/fp.png" --size 32 32 --footprint | grep -q "footprint lookups" ||
  fail "render --footprint"
"$VXT" render "$W/c.vxt" -o "$W/lv.png" --size 32 32 --level 1.5 > /dev/null || fail "render --level"

# depth profiles: bake, info, segments (a whole chord equals the ray; a part
# reads the profiles, and differs from the chord's share)
"$VXT" bake "$SRC/examples/cloud.scene" -o "$W/prof.vxt" --cells 6 --profiles -q || fail "bake --profiles"
"$VXT" info "$W/prof.vxt" | grep -q "^profiles: *depth profiles along every line (up to 8 knots, within 0.005" ||
  fail "info: profiles line"
"$VXT" info --json "$W/prof.vxt" | grep -q '"profiles": true' || fail "info --json: profiles"
"$VXT" info "$W/prof.vxt" | grep -q "^format: *vxt 1.3" || fail "info: a profile file is 1.3"
"$VXT" verify "$W/prof.vxt" > /dev/null || fail "verify a profile file"
printf '%s\n' "-1 0.4 0.5 2 0.6 0.5" "0.2 0.4 0.5 0.7 0.6 0.5" "0.5 0.5 0.5 0.5 0.5 0.5" > "$W/segs.txt"
"$VXT" trace "$W/prof.vxt" --segments --hit --rays "$W/segs.txt" > "$W/segs.out" || fail "trace --segments"
echo "-1 0.4 0.5 3 0.2 0" | "$VXT" trace "$W/prof.vxt" > "$W/seg-ray.out" || fail "trace the same line as a ray"
[ "$(sed -n 1p "$W/segs.out" | cut -d' ' -f1)" = "$(cut -d' ' -f1 "$W/seg-ray.out")" ] ||
  fail "--segments: a segment past both ends is the ray"
sed -n 2p "$W/segs.out" | grep -q "flags=66 " || fail "--segments: a part from inside reads the profiles (flags 64 + 2)"
sed -n 3p "$W/segs.out" | grep -q "^0 1 " || fail "--segments: a == b is tau 0"
"$VXT" bake "$SRC/examples/cloud.scene" -o "$W/noprof.vxt" --cells 6 -q || fail "bake without profiles"
"$VXT" trace "$W/noprof.vxt" --segments --hit --rays "$W/segs.txt" | sed -n 2p | grep -q "flags=34 " ||
  fail "--segments without profiles: the chord's share (flags 32 + 2)"
# a density sketch: info, version, segments read it (flags 128 + 2), closer to
# the exact segment than the chord's share
"$VXT" bake "$SRC/examples/cloud.scene" -o "$W/sk.vxt" --cells 6 --sketch 16 -q || fail "bake --sketch"
"$VXT" info "$W/sk.vxt" | grep -q "^sketch: *density sketch of 17 x 17 x 17 nodes" || fail "info: sketch line"
"$VXT" info --json "$W/sk.vxt" | grep -q '"sketch_nodes": \[17, 17, 17\]' || fail "info --json: sketch_nodes"
"$VXT" info "$W/sk.vxt" | grep -q "^format: *vxt 1.5" || fail "info: a sketch file is 1.5"
"$VXT" verify "$W/sk.vxt" > /dev/null || fail "verify a sketch file"
"$VXT" trace "$W/sk.vxt" --segments --hit --rays "$W/segs.txt" > "$W/sk-segs.out" || fail "trace --segments (sketch)"
sed -n 2p "$W/sk-segs.out" | grep -q "flags=130 " || fail "--segments with a sketch: its share (flags 128 + 2)"
[ "$(sed -n 1p "$W/sk-segs.out" | cut -d' ' -f1)" = "$(sed -n 1p "$W/segs.out" | cut -d' ' -f1)" ] ||
  fail "--segments with a sketch: a whole chord is the table's (as with profiles)"
# a light volume: info, and a ray from inside toward its light reads it (flags 256 + 2); another direction does not
"$VXT" bake "$SRC/examples/cloud.scene" -o "$W/li.vxt" --cells 6 --light 0 1 0 --light-cells 12 -q || fail "bake --light"
"$VXT" info "$W/li.vxt" | grep -q "^light: *light volume of 13 x 13 x 13 nodes toward (0 1 0)" || fail "info: light line"
echo "0.5 0.4 0.5 0 3 0" | "$VXT" trace "$W/li.vxt" --hit | grep -q "flags=258 " || fail "trace toward the light: flags 256 + 2"
echo "0.5 0.4 0.5 0 3 0.1" | "$VXT" trace "$W/li.vxt" --hit | grep -q "flags=258 " && fail "trace off the light: not the volume's"
# radiance tables: info, a lit ray's colour (flags 512), the lit render and eval, refusals
"$VXT" bake "$SRC/examples/cloud.scene" -o "$W/lit.vxt" --cells 4 --light 0.3 0.9 0.3 --light-cells 8 --radiance \
  --albedo 0.9 0.8 0.7 --light-color 1 0.5 1 --phase-g 0.3 -q || fail "bake --radiance"
"$VXT" info "$W/lit.vxt" | grep -q "^radiance: .*light colour (1 0.5 1), albedo (0.9 0.8 0.7), Henyey-Greenstein g 0.3" ||
  fail "info: radiance line"
"$VXT" info "$W/lit.vxt" | grep -q "^format: *vxt 1.7" || fail "info: a radiance file is 1.7"
echo "0.5 0.5 -2 0 0 1" | "$VXT" trace "$W/lit.vxt" --hit | grep -q "flags=512 .*radiance=0\.[0-9]" ||
  fail "trace: a lit ray's radiance (flags 512)"
"$VXT" render "$W/lit.vxt" -o "$W/lit.png" --lit --size 16 16 --reference "$SRC/examples/cloud.scene" > "$W/lit.out" ||
  fail "render --lit --reference"
grep -q "^image |dL|: mean" "$W/lit.out" && [ -s "$W/lit-ref.png" ] && [ -s "$W/lit-err.png" ] || fail "render --lit: images, |dL|"
"$VXT" eval "$W/lit.vxt" --reference "$SRC/examples/cloud.scene" --rays 200 --lit --json | python3 -c \
  "import json, sys; d = json.load(sys.stdin)['lit']; sys.exit(0 if d['rays'] == 200 and d['covered'] > 100 and d['dL']['p50'] < 0.03 and d['dL']['p99'] < 0.25 else 1)" ||
  fail "eval --lit --json"
# emission (format-spec 16.4): a second scene glows inside the cloud; its light adds to the
# radiance, the lit reference takes it with --emission, and without it the reference stops
printf 'box 0 0 0 1 1 1\ngaussian 0.5 0.45 0.5 0.12 6\n' > "$W/fire.scene"
"$VXT" bake "$SRC/examples/cloud.scene" -o "$W/glow.vxt" --cells 4 --light 0.3 0.9 0.3 --light-cells 8 --radiance \
  --albedo 0.9 0.8 0.7 --light-color 1 0.5 1 --phase-g 0.3 --emission "$W/fire.scene" --emission-scale 0.5 -q ||
  fail "bake --emission"
"$VXT" info "$W/glow.vxt" | grep -q "^emission: .*grid 'fire.scene' x 0.5" || fail "info: emission line"
"$VXT" info "$W/glow.vxt" | grep -q "^format: *vxt 1.9" || fail "info: a flat emission file is 1.9 (encoding 3)"
"$VXT" export "$W/glow.vxt" -o "$W/glow.exr" | grep -q "radiance and emission (parts radiance, emission)" ||
  fail "export: the emission part"
python3 -c "import json, sys; e = json.load(open('$W/glow.json'))['emission']; sys.exit(0 if e['part'] == 'emission' and e['scale'] == 0.5 and e['name'] == 'fire.scene' else 1)" ||
  fail "export: the sidecar's emission"
lit_r=$(echo "0.5 0.5 -2 0 0 1" | "$VXT" trace "$W/lit.vxt" --hit | sed -n 's/.*radiance=\([0-9.e+-]*\).*/\1/p')
glow_r=$(echo "0.5 0.5 -2 0 0 1" | "$VXT" trace "$W/glow.vxt" --hit | sed -n 's/.*radiance=\([0-9.e+-]*\).*/\1/p')
python3 -c "import sys; sys.exit(0 if float('$glow_r') > float('$lit_r') + 0.05 else 1)" ||
  fail "trace: emission adds light ($glow_r against $lit_r without it)"
"$VXT" eval "$W/glow.vxt" --reference "$SRC/examples/cloud.scene" --emission "$W/fire.scene" --rays 200 --lit --json |
  python3 -c "import json, sys; d = json.load(sys.stdin)['lit']; sys.exit(0 if d['dL']['p50'] < 0.03 and d['dL']['p99'] < 0.25 else 1)" ||
  fail "eval --lit --emission"
expect_refusal "render --lit --reference without the emission" "name its source for the reference with --emission" \
  "$VXT" render "$W/glow.vxt" -o "$W/r.png" --lit --size 8 8 --reference "$SRC/examples/cloud.scene"
# a VDB written by OpenVDB's own Python module with a density and a temperature grid: the
# temperature glows (--emission names a grid of the input), and the reference finds it by the
# name the file records (where the tool reads VDBs and Debian's python3-openvdb is there)
if /usr/bin/python3 -c "import pyopenvdb" 2> /dev/null && mkdir -p "$W/vdbg" &&
  /usr/bin/python3 "$SRC/tests/vdb_grids.py" "$W/vdbg" &&
  "$VXT" bake "$W/vdbg/two-half.vdb" --grid density --cells 4 -o "$W/probe.vxt" -q 2> /dev/null; then
  "$VXT" bake "$W/vdbg/two-half.vdb" --grid density --emission temperature --light 0 1 0 --radiance --cells 6 \
    -o "$W/tv.vxt" -q || fail "bake --emission GRID of a .vdb"
  "$VXT" info "$W/tv.vxt" | grep -q "^emission: .*grid 'temperature' x 1" || fail "info: the vdb emission grid"
  "$VXT" eval "$W/tv.vxt" --reference "$W/vdbg/two-half.vdb" --grid density --rays 300 --lit --json |
    python3 -c "import json, sys; d = json.load(sys.stdin)['lit']; sys.exit(0 if d['dL']['p50'] < 0.05 else 1)" ||
    fail "eval --lit: the reference's emission grid found by its recorded name"
  expect_refusal "--emission GRID missing from the .vdb" "no grid named 'flame'" \
    "$VXT" bake "$W/vdbg/two-half.vdb" --grid density --emission flame --light 0 1 0 --radiance -o "$W/x2.vxt"
fi
# rays that stop at geometry: a plane, and a depth image written by OpenImageIO
"$VXT" render "$W/prof.vxt" -o "$W/dp.png" --size 24 24 --eye 0.5 0.5 0.1 --at 0.5 0.5 1 --fov 60 \
  --depth-plane 0 0 1 0.55 --reference "$SRC/examples/cloud.scene" > "$W/dp.out" || fail "render --depth-plane"
grep -q "image |dT|" "$W/dp.out" || fail "render --depth-plane: error statistics"
if command -v oiiotool > /dev/null 2>&1; then
  oiiotool --pattern constant:color=0.45 24x24 1 --chnames Z -d float -o "$W/z.exr" || fail "oiiotool depth image"
  "$VXT" render "$W/prof.vxt" -o "$W/dz.png" --size 24 24 --eye 0.5 0.5 0.1 --at 0.5 0.5 1 --fov 60 \
    --depth "$W/z.exr" > /dev/null || fail "render --depth"
  cmp -s "$W/dp.png" "$W/dz.png" || fail "render --depth: camera-space z 0.45 is the plane z = 0.55"
  "$VXT" render "$W/prof.vxt" -o "$W/dz.png" --size 20 24 --depth "$W/z.exr" > /dev/null 2> "$W/dz.err" &&
    fail "render --depth accepted an image of another size"
  grep -q "depth: its data window is not the image size" "$W/dz.err" || fail "render --depth: size message"
else
  echo "cli: oiiotool not installed (Debian openimageio-tools): render --depth not checked against it"
fi
"$VXT" render "$W/prof.vxt" -o "$W/dz.png" --size 8 8 --depth "$W/prof.vxt" > /dev/null 2> "$W/dz.err" &&
  fail "render --depth accepted a .vxt as depth"
grep -q "not an OpenEXR file" "$W/dz.err" || fail "render --depth: not-EXR message"
"$VXT" render "$W/prof.vxt" -o "$W/dz.png" --size 8 8 --depth-plane 0 0 1 0.5 --footprint > /dev/null 2>&1
[ $? -eq 2 ] || fail "--depth-plane with --footprint: usage error"

# render PNG and EXR with a reference
"$VXT" render "$W/c.vxt" -o "$W/img.png" --size 48 32 --reference "$SRC/examples/cloud.scene" > "$W/render.txt" \
  || fail "render png"
for f in img.png img-ref.png img-err.png; do
  [ "$(head -c 4 "$W/$f" | od -An -c | tr -d ' ')" = "211PNG" ] || fail "$f is not a PNG"
done
grep -q "PSNR" "$W/render.txt" || fail "render: no error summary"
"$VXT" render "$W/c.vxt" -o "$W/img.exr" --size 40 30 --eye 0.5 0.5 -3 --at 0.5 0.5 0.5 || fail "render exr"
[ "$(head -c 4 "$W/img.exr" | od -An -tx1 | tr -d ' ')" = "762f3101" ] || fail "img.exr is not OpenEXR"

# eval against the exact scene
"$VXT" eval "$W/c.vxt" --reference "$SRC/examples/cloud.scene" --rays 2000 --json > "$W/eval.json" || fail "eval"
grep -q '"dT": {"max"' "$W/eval.json" || fail "eval --json"
# eval one level of detail: the coarser level is less accurate; a level the file lacks is refused
"$VXT" eval "$W/c.vxt" --reference "$SRC/examples/cloud.scene" --rays 2000 --level 1 --json > "$W/eval1.json" ||
  fail "eval --level 1"
python3 -c "import json,sys; a=json.load(open(sys.argv[1]))['dT']['rms']; b=json.load(open(sys.argv[2]))['dT']['rms']; assert b > a, (a, b)" \
  "$W/eval.json" "$W/eval1.json" || fail "eval --level 1: coarser than level 0"
"$VXT" eval "$W/c.vxt" --reference "$SRC/examples/cloud.scene" --rays 10 --level 60 2> "$W/eval60.err" &&
  fail "eval --level 60: accepted"
grep -q "the file has levels 0 .. " "$W/eval60.err" || fail "eval --level 60: message"
# face-pair tables held as binary16: p99 within 1e-3 of float32's on the same lines;
# per-face tables stay float32, and the tool says so
"$VXT" bake "$SRC/examples/cloud.scene" -o "$W/p.vxt" --param pairs --cells 8 -q || fail "bake pairs"
for h in "" --half; do
  "$VXT" eval "$W/p.vxt" --reference "$SRC/examples/cloud.scene" --rays 2000 $h --json > "$W/evalp$h.json" ||
    fail "eval pairs $h"
done
python3 -c "import json,sys; a=json.load(open(sys.argv[1]))['dT']; b=json.load(open(sys.argv[2]))['dT']; assert abs(a['p99'] - b['p99']) <= 1e-3 and a != b, (a, b)" \
  "$W/evalp.json" "$W/evalp--half.json" || fail "eval --half: p99 moved, or nothing did"
"$VXT" eval "$W/c.vxt" --reference "$SRC/examples/cloud.scene" --rays 10 --half 2> "$W/evalh.err" > /dev/null ||
  fail "eval --half of a per-face file"
grep -q "per-face tables, read as float32" "$W/evalh.err" || fail "eval --half of a per-face file: no note"
# held in 8 bits: the change holding made reported (info, eval --json), p99 within 2e-3 of
# float32's, traces within the kernel's weight sum (1.25^4) times it; a bad form refused
"$VXT" eval "$W/p.vxt" --reference "$SRC/examples/cloud.scene" --rays 2000 --resident q8 --json > "$W/evalq8.json" ||
  fail "eval --resident q8"
python3 -c "import json,sys; a=json.load(open(sys.argv[1])); b=json.load(open(sys.argv[2])); assert b['resident'] == 'q8' and 0 < b['resident_max_dt'] < 0.01 and abs(a['dT']['p99'] - b['dT']['p99']) <= 2e-3 and a['dT'] != b['dT'], (a['dT'], b)" \
  "$W/evalp.json" "$W/evalq8.json" || fail "eval --resident q8: not reported, or p99 moved too far"
"$VXT" info "$W/p.vxt" --resident q8 | grep -Eq "^resident: +q8: every value within \|dtau\| [0-9.e-]+, \|dT\| " ||
  fail "info --resident q8"
printf '%s\n' "-0.5 0.45 0.5 1 0.1 0" "0.3 -0.5 0.4 0.2 1 0.1" > "$W/rays-q8.txt"
"$VXT" trace "$W/p.vxt" --rays "$W/rays-q8.txt" > "$W/trace-f32.txt" || fail "trace float32"
"$VXT" trace "$W/p.vxt" --rays "$W/rays-q8.txt" --resident q8 > "$W/trace-q8.txt" || fail "trace --resident q8"
dtau=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['resident_max_dtau'])" "$W/evalq8.json")
paste "$W/trace-f32.txt" "$W/trace-q8.txt" | python3 -c "
import sys
b = 2.45 * float(sys.argv[1])
for line in sys.stdin:
    x, y = float(line.split()[0]), float(line.split()[2])
    assert x > 0.1 and x != y and abs(x - y) <= b * (1 + 1e-5), (x, y, b)" "$dtau" || fail "trace --resident q8: beyond the bound"
"$VXT" trace "$W/p.vxt" --rays "$W/rays-q8.txt" --resident q4 2> "$W/q4.err"; [ $? -eq 2 ] || fail "--resident q4 accepted"
grep -q "'f32', 'f16' or 'q8'" "$W/q4.err" || fail "--resident q4: message"

# user errors: clear messages and exit code 2 for usage, 1 for bad input
printf 'box 0 0 0 1 1 1\nblob 1 2 3\n' > "$W/bad.scene"
"$VXT" bake "$W/bad.scene" -o "$W/x.vxt" 2> "$W/bad-scene.err"; [ $? -eq 1 ] || fail "bad scene exit code"
grep -q "bad.scene:2: unknown item 'blob'" "$W/bad-scene.err" || fail "bad scene message"
[ -e "$W/x.vxt" ] && fail "a failed bake left an output file"
"$VXT" bake "$SRC/examples/cloud.scene" --cells nope -o "$W/x.vxt" 2>/dev/null; [ $? -eq 2 ] || fail "usage exit code"
"$VXT" bake "$SRC/examples/cloud.scene" -o /nonexistent-dir/x.vxt -q 2> "$W/nodir.err" && fail "bake into a missing dir"
grep -q "/nonexistent-dir/x.vxt" "$W/nodir.err" || fail "write error lacks the path"
# an existing output survives a failed bake untouched
cp "$W/c.vxt" "$W/keep.vxt"
"$VXT" bake "$W/bad.scene" -o "$W/keep.vxt" 2>/dev/null
cmp -s "$W/c.vxt" "$W/keep.vxt" || fail "a failed bake changed an existing file"
"$VXT" frobnicate 2>/dev/null; [ $? -eq 2 ] || fail "unknown command exit code"
"$VXT" --version | grep -q "container 1.9" || fail "--version"

# quadtree tables within an error budget
"$VXT" bake "$SRC/examples/cloud.scene" -o "$W/q.vxt" --cells 8 --angles 9 --max-error 0.01 -q || fail "bake --max-error"
"$VXT" info "$W/q.vxt" | grep -q "tables:        quadtree, within 0.01 in exp(-k tau) for every density scale k in \[1/4, 4\]" ||
  fail "info: quadtree line"
"$VXT" info "$W/q.vxt" | grep -q "^format: *vxt 1.6" || fail "info: a metric-2 file is 1.6"
# --error-metric: the capped transmittance coding on request, names checked, json spelling
"$VXT" bake "$SRC/examples/cloud.scene" -o "$W/qt0.vxt" --cells 6 --max-error 0.02 --error-metric transmittance -q ||
  fail "bake --error-metric transmittance"
"$VXT" info "$W/qt0.vxt" | grep -q "within 0.02 in transmittance (tau capped" || fail "info: metric 0 line"
"$VXT" info "$W/qt0.vxt" --json | grep -q '"error_metric": "transmittance"' || fail "info --json: metric 0"
"$VXT" info "$W/q.vxt" --json | grep -q '"error_metric": "scales"' || fail "info --json: metric 2"
"$VXT" bake "$SRC/examples/cloud.scene" -o "$W/x.vxt" --cells 6 --max-error 0.02 --error-metric dT -q 2> "$W/em.err"
[ $? -eq 2 ] || fail "--error-metric dT: exit code"
grep -q "'scales', 'transmittance' or 'tau'" "$W/em.err" || fail "--error-metric dT: message"
"$VXT" bake "$SRC/examples/cloud.scene" -o "$W/x.vxt" --max-tau-error 0.02 --error-metric scales -q 2> "$W/em.err"
[ $? -eq 2 ] || fail "--max-tau-error with --error-metric scales: exit code"
"$VXT" verify "$W/q.vxt" > /dev/null || fail "verify a quadtree file"
"$VXT" bake "$SRC/examples/cloud.scene" -o "$W/x.vxt" --angles 16 --max-error 0.01 -q 2> "$W/qt.err"
[ $? -eq 1 ] || fail "--max-error with 16 angles: exit code"
grep -q "need 2^L + 1" "$W/qt.err" || fail "--max-error with 16 angles: message"
# a procedural noise cloud
printf 'box 0 0 0 1 1 1\nnoise 0.5 0.5 0.5 0.4 0.4 0.4 4 2 1\n' > "$W/noise.scene"
"$VXT" bake "$W/noise.scene" -o "$W/noise.vxt" --cells 4 --angles 5 -q || fail "bake a noise cloud"
"$VXT" eval "$W/noise.vxt" --reference "$W/noise.scene" --rays 200 > /dev/null || fail "eval a noise cloud"

# voxel volumes from ../shared/data (read in place, never copied)
DATA="$SRC/../shared/data"
if [ -d "$DATA" ]; then
  NEG="$DATA/neghip/neghip_64x64x64_uint8.nhdr"
  "$VXT" bake "$NEG" --scale 0.05 -o "$W/neghip.vxt" --cells 8 --angles 8 -q || fail "bake a NRRD volume"
  # a voxel grid without --cells or --max-error: a cell per 3.5 voxels of the longest edge, coded
  "$VXT" bake "$NEG" --scale 0.05 -o "$W/negdef.vxt" > "$W/negdef.out" || fail "bake a volume with defaults"
  grep -q "^a voxel grid: 19 cells (65 voxels along the longest edge / 3.5), codec budget 0.02" "$W/negdef.out" ||
    fail "volume defaults: message (got: $(head -1 "$W/negdef.out"))"
  "$VXT" info "$W/negdef.vxt" | grep -q "within 0.02 in exp(-k tau) for every density scale" ||
    fail "volume defaults: codec budget"
  "$VXT" bake "$NEG" --scale 0.05 --cells 8 -o "$W/neg8.vxt" | grep -q "a voxel grid" && fail "--cells: volume defaults"
  "$VXT" info "$W/neghip.vxt" | grep -q "vxt:source.grid = 64 64 64" || fail "volume metadata"
  "$VXT" eval "$W/neghip.vxt" --reference "$NEG" --scale 0.05 --rays 500 | grep -q "voxel integral" \
    || fail "eval against a volume"
  "$VXT" render "$W/neghip.vxt" -o "$W/neg.png" --size 24 24 --reference "$NEG" --scale 0.05 > /dev/null \
    || fail "render --reference VOLUME"
  RAW="$DATA/neghip/neghip_64x64x64_uint8.raw"
  "$VXT" bake "$RAW" --dims 64 64 64 --type u8 --scale 0.05 -o "$W/raw.vxt" --cells 8 --angles 8 -q \
    || fail "bake a raw volume"
  "$VXT" bake "$RAW" -o "$W/x.vxt" 2> "$W/raw.err"; [ $? -eq 2 ] || fail "raw without --dims: usage error"
  grep -q "needs --dims" "$W/raw.err" || fail "raw without --dims: message"
  "$VXT" bake "$RAW" --dims 64 64 65 --type u8 -o "$W/x.vxt" 2> "$W/raw2.err" && fail "raw with wrong dims"
  grep -q "has 262144 bytes, the volume needs 266240" "$W/raw2.err" || fail "wrong dims: message"
  "$VXT" bake "$DATA/wdas_cloud/wdas_cloud_sixteenth.vdb" -o "$W/x.vxt" --cells 8 2> "$W/vdb.err"
  [ -s "$W/vdb.err" ] || [ -s "$W/x.vxt" ] || fail "vdb: neither a texture nor an error"
else
  fail "$DATA not found (the real-volume checks need ../shared beside the clone)"
fi

# a rotated grid (NRRD space directions) keeps its world placement through the
# texture's transform: eval and render compare in the right space, so the errors
# match those of the same voxels axis-aligned
if command -v python3 >/dev/null 2>&1; then
  for form in plain rotated; do
    if [ $form = plain ]; then dirs="(0.5,0,0) (0,0.5,0) (0,0,0.5)"; else dirs="(0,0.5,0) (-0.5,0,0) (0,0,0.5)"; fi
    printf 'NRRD0004\ntype: uchar\ndimension: 3\nsizes: 8 8 8\nspace dimension: 3\nspace directions: %s\nspace origin: (3,1,2)\nencoding: raw\n\n' "$dirs" > "$W/$form.nrrd"
    python3 -c "import math,sys; sys.stdout.buffer.write(bytes(int(250*math.exp(-((x-3.5)**2+(y-3.5)**2+(z-3.5)**2)/6)) for z in range(8) for y in range(8) for x in range(8)))" >> "$W/$form.nrrd"
    "$VXT" bake "$W/$form.nrrd" -o "$W/$form.vxt" --cells 8 -q || fail "bake $form nrrd"
    "$VXT" eval "$W/$form.vxt" --reference "$W/$form.nrrd" --rays 3000 --json > "$W/$form.json" || fail "eval $form"
  done
  "$VXT" info "$W/rotated.vxt" | grep -q "transform:     object-to-world affine" || fail "rotated nrrd: no transform"
  python3 -c "
import json, sys
p, r = (json.load(open(sys.argv[i]))['dT']['p99'] for i in (1, 2))
sys.exit(0 if r <= 1.5 * p + 1e-4 else 1)" "$W/plain.json" "$W/rotated.json" || fail "rotated nrrd: eval error differs from the axis-aligned grid's"
  "$VXT" render "$W/rotated.vxt" -o "$W/rot.png" --size 32 32 --reference "$W/rotated.nrrd" > "$W/rot.txt" || fail "render rotated"
  awk '/image \|dT\|/ { if ($4 + 0 > 0.02) exit 1 }' "$W/rot.txt" || fail "rotated nrrd: render reference in the wrong space ($(tail -1 "$W/rot.txt"))"
fi

# checks before work: a bad output, reference or view is refused before anything
# is rendered or baked, and nothing is written
expect_refusal() { # what, expected message, command...
  what=$1; want=$2; shift 2
  "$@" > "$W/refuse.out" 2> "$W/refuse.err" && fail "$what: accepted"
  grep -q "$want" "$W/refuse.err" || fail "$what: message (got: $(cat "$W/refuse.err"))"
  grep -q "rendered\|baked" "$W/refuse.out" && fail "$what: worked before refusing"
}
rm -f "$W/x.vxt" "$W/r.png"
expect_refusal "render -o r.jpg" "unknown image type" "$VXT" render "$W/c.vxt" -o "$W/r.jpg" --size 8 8
expect_refusal "render into a missing directory" "directory $W/nodir does not exist" \
  "$VXT" render "$W/c.vxt" -o "$W/nodir/r.png" --size 8 8
expect_refusal "render --reference typo" "typo.scene: cannot open" \
  "$VXT" render "$W/c.vxt" -o "$W/r.png" --size 8 8 --reference "$W/typo.scene"
[ -e "$W/r.png" ] && fail "render --reference typo: wrote the image"
expect_refusal "render --eye = --at" "same point" "$VXT" render "$W/c.vxt" -o "$W/r.png" --eye 1 1 1 --at 1 1 1
expect_refusal "bake into a missing directory" "does not exist" \
  "$VXT" bake "$SRC/examples/cloud.scene" -o "$W/nodir/x.vxt" --cells 2
expect_refusal "bake a directory" "not a regular file" "$VXT" bake "$SRC/examples" -o "$W/x.vxt"
printf 'box 0 0 0 1 1 1\n' > "$W/empty.scene"
expect_refusal "bake an empty scene" "only zeros" "$VXT" bake "$W/empty.scene" -o "$W/x.vxt"
printf 'box 0 0 0 1 1 1\nbox 0 0 0 2 2 2\n' > "$W/box2.scene"
expect_refusal "two box lines" "second 'box' line" "$VXT" bake "$W/box2.scene" -o "$W/x.vxt"
printf 'box 0 0 0 1 1 1\ngaussian 0.5 0.5 abc 0.1 1\n' > "$W/tok.scene"
expect_refusal "a bad token" "gaussian cz is 'abc'" "$VXT" bake "$W/tok.scene" -o "$W/x.vxt"
echo "0.5 0.5 -1 0 0 0" > "$W/zero.rays"
expect_refusal "--half with --lazy" "not with '-' or --lazy" "$VXT" trace "$W/c.vxt" --half --lazy --rays "$W/zero.rays"
expect_refusal "a zero direction" "direction (dx dy dz) is zero" "$VXT" trace "$W/c.vxt" --rays "$W/zero.rays"
expect_refusal "--profiles with direction tables" "applies to face-pair tables" \
  "$VXT" bake "$SRC/examples/cloud.scene" -o "$W/x.vxt" --param hemioct --profiles
expect_refusal "--sketch with --part" "parts do not carry a density sketch" \
  "$VXT" bake "$SRC/examples/cloud.scene" -o "$W/x.vxtp" --cells 4 --sketch 8 --part 0/2
expect_refusal "render --lit without radiance" "no radiance tables" "$VXT" render "$W/li.vxt" -o "$W/r.png" --lit --size 8 8
expect_refusal "--radiance without --light" "needs a light" \
  "$VXT" bake "$SRC/examples/cloud.scene" -o "$W/x.vxt" --cells 4 --radiance
expect_refusal "--light 0 0 0 --radiance" "light: expected a direction toward the light, not zero" \
  "$VXT" bake "$SRC/examples/cloud.scene" -o "$W/x.vxt" --cells 4 --light 0 0 0 --radiance
expect_refusal "--albedo past 1" "albedo: expected values in 0 .. 1" \
  "$VXT" bake "$SRC/examples/cloud.scene" -o "$W/x.vxt" --cells 4 --light 0 1 0 --radiance --albedo 1.5
expect_refusal "--phase-g 1" "phase-g: expected -1 < G < 1" \
  "$VXT" bake "$SRC/examples/cloud.scene" -o "$W/x.vxt" --cells 4 --light 0 1 0 --radiance --phase-g 1
expect_refusal "--albedo without --radiance" "add --radiance" \
  "$VXT" bake "$SRC/examples/cloud.scene" -o "$W/x.vxt" --cells 4 --light 0 1 0 --albedo 0.5
expect_refusal "--emission without --radiance" "stored in the radiance tables: add --radiance" \
  "$VXT" bake "$SRC/examples/cloud.scene" -o "$W/x.vxt" --cells 4 --light 0 1 0 --emission "$W/fire.scene"
expect_refusal "--emission of a missing file" "emission $W/nofire.scene: no such file" \
  "$VXT" bake "$SRC/examples/cloud.scene" -o "$W/x.vxt" --cells 4 --light 0 1 0 --radiance --emission "$W/nofire.scene"
expect_refusal "--emission-scale without --emission" "name the grid" \
  "$VXT" bake "$SRC/examples/cloud.scene" -o "$W/x.vxt" --cells 4 --light 0 1 0 --radiance --emission-scale 2
expect_refusal "--emission-scale 0" "emission-scale: expected a finite value > 0" \
  "$VXT" bake "$SRC/examples/cloud.scene" -o "$W/x.vxt" --cells 4 --light 0 1 0 --radiance --emission "$W/fire.scene" \
  --emission-scale 0
expect_refusal "--light-cells without --light" "needs --light" \
  "$VXT" bake "$SRC/examples/cloud.scene" -o "$W/x.vxt" --cells 4 --light-cells 8
expect_refusal "--profile-error 0" "expects a tau > 0" \
  "$VXT" bake "$SRC/examples/cloud.scene" -o "$W/x.vxt" --profile-error 0
echo "1 2 3 4 5" > "$W/short.segs"
expect_refusal "a short segment line" "expected 6 finite numbers 'ax ay az bx by bz'" \
  "$VXT" trace "$W/c.vxt" --segments --rays "$W/short.segs"
[ -e "$W/x.vxt" ] && fail "a refused bake left a file"
"$VXT" bake --help | grep -q "vxt bake SCENE|VOLUME" || fail "bake --help"
"$VXT" help render | grep -q "vxt render FILE" || fail "help render"
# one damaged chunk: info still shows the file, verify names the chunk
cp "$W/c.vxt" "$W/dmg.vxt"
size=$(wc -c < "$W/dmg.vxt")
printf '\377' | dd of="$W/dmg.vxt" bs=1 seek=$((size - 100)) conv=notrunc 2> /dev/null
"$VXT" info "$W/dmg.vxt" | grep -q "directions:    hemioct, 9 x 9" || fail "info on a damaged chunk"
"$VXT" verify "$W/dmg.vxt" > "$W/dmg.txt" && fail "verify: damaged chunk accepted"
grep -q "FAILED: chunk [0-9]* (level" "$W/dmg.txt" || fail "verify: names the chunk"
grep -q "1 of 18 chunks damaged" "$W/dmg.txt" || fail "verify: counts the damage"
"$VXT" info --chunks "$W/dmg.vxt" > "$W/dmg-info.txt" || fail "info --chunks on a damaged chunk"
[ "$(grep -c " DAMAGED: chunk" "$W/dmg-info.txt")" -eq 1 ] || fail "info --chunks: marks the damaged chunk"
[ "$(grep -c " ok$" "$W/dmg-info.txt")" -eq 17 ] || fail "info --chunks: marks the others ok"

# export: GPU layers as EXR plus a JSON sidecar; every damaged input refused before anything is written
"$VXT" bake "$SRC/examples/cloud.scene" -o "$W/p.vxt" --cells 6 --levels 2 -q || fail "bake pairs for export"
"$VXT" export "$W/p.vxt" -o "$W/p.exr" > "$W/export.txt" || fail "export"
grep -q "15 layers of 49 x 49 at level 0, half, 72030 bytes" "$W/export.txt" || fail "export: summary line"
[ -s "$W/p.exr" ] && [ -s "$W/p.json" ] || fail "export: no image or sidecar"
"$VXT" export "$W/p.vxt" -o "$W/all.exr" --level all --float --json "$W/all-side.json" > /dev/null ||
  fail "export --level all --float"
if command -v python3 > /dev/null 2>&1; then
  python3 -c "import json,sys; j=json.load(open(sys.argv[1])); l=j['levels']
assert j['kind']=='pairs' and j['sample']=='float' and j['channel']=='tau' and len(l)==2, j
assert l[0]['layers']==15 and l[0]['width']==49 and l[1]['width']==16 and l[0]['layer_faces'][14]==[4,5], l
assert l[0]['bytes']==49*49*15*4" "$W/all-side.json" || fail "export sidecar fields"
fi
if command -v exrheader > /dev/null 2>&1; then # OpenEXR's own reader (C++ library)
  exrheader "$W/all.exr" > "$W/exrheader.txt" || fail "exrheader cannot read the export"
  grep -q 'name (type string): "level1"' "$W/exrheader.txt" || fail "exrheader: part level1"
  grep -q "tau, 32-bit floating-point" "$W/exrheader.txt" || fail "exrheader: channel tau, float"
  grep -q 'vxtKind (type string): "pairs"' "$W/exrheader.txt" || fail "exrheader: vxtKind"
else
  echo "cli: exrheader not installed (Debian openexr): export not read back by OpenEXR's tool"
fi
if command -v oiiotool > /dev/null 2>&1; then # a second reader (OpenImageIO)
  oiiotool --info -v "$W/p.exr" > "$W/oiio.txt" 2>&1 || fail "oiiotool cannot read the export"
  grep -q "49 x *735, 1 channel, half" "$W/oiio.txt" || fail "oiiotool: 49 x (49 x 15) half"
  grep -q "vxtFace0Grid: 7, 7" "$W/oiio.txt" || fail "oiiotool: vxtFace0Grid"
  grep -q "vxtLayers: 15" "$W/oiio.txt" || fail "oiiotool: vxtLayers"
else
  echo "cli: oiiotool not installed (Debian openimageio-tools): export not read back by OpenImageIO"
fi
rm -f "$W/x.exr" "$W/x.json"
expect_refusal "export a damaged file" "CRC" "$VXT" export "$W/bad.vxt" -o "$W/x.exr"
expect_refusal "export a truncated file" "short.vxt" "$VXT" export "$W/short.vxt" -o "$W/x.exr"
expect_refusal "export a level out of range" "levels 0..1, not 5" "$VXT" export "$W/p.vxt" -o "$W/x.exr" --level 5
expect_refusal "export to .png" "OpenEXR image (.exr)" "$VXT" export "$W/p.vxt" -o "$W/x.png"
expect_refusal "export into a missing directory" "does not exist" "$VXT" export "$W/p.vxt" -o "$W/nodir/x.exr"
[ -e "$W/x.exr" ] || [ -e "$W/x.json" ] && fail "a refused export left a file"
ls "$W" | grep -q "json.tmp" && fail "export left a temporary sidecar"
"$VXT" help export | grep -q "vxt export FILE" || fail "help export"

# bakes in parts: vxt bake --part I/N, then vxt merge: the bytes of one bake
for i in 0 1 2; do
  "$VXT" bake "$SRC/examples/cloud.scene" -o "$W/part-$i.vxtp" --cells 6 --part $i/3 > "$W/part-$i.txt" || fail "bake --part $i/3"
done
grep -q "part 1 of 3, cells" "$W/part-1.txt" || fail "bake --part: summary line"
"$VXT" merge "$W/part-2.vxtp" "$W/part-0.vxtp" "$W/part-1.vxtp" -o "$W/merged.vxt" > /dev/null || fail "merge"
"$VXT" bake "$SRC/examples/cloud.scene" -o "$W/whole.vxt" --cells 6 -q || fail "whole bake"
cmp -s "$W/merged.vxt" "$W/whole.vxt" || fail "merge: not the bytes of the whole bake"
# with depth profiles (part file version 2): the same bytes as the whole bake
for i in 0 1 2; do
  "$VXT" bake "$SRC/examples/cloud.scene" -o "$W/pp-$i.vxtp" --cells 6 --profiles --part $i/3 -q ||
    fail "bake --profiles --part $i/3"
done
"$VXT" merge "$W/pp-1.vxtp" "$W/pp-2.vxtp" "$W/pp-0.vxtp" -o "$W/pmerged.vxt" > /dev/null || fail "merge with profiles"
cmp -s "$W/pmerged.vxt" "$W/prof.vxt" || fail "merge with profiles: not the bytes of the whole bake"
expect_refusal "merge parts with and without profiles" "the depth profiles differs" \
  "$VXT" merge "$W/pp-0.vxtp" "$W/part-1.vxtp" "$W/part-2.vxtp" -o "$W/m.vxt"
# lit bakes in parts: every part bakes the light volume, its lines' radiance; the merge is the whole bake
LIT="--cells 6 --light 0.3 0.9 0.3 --radiance --light-color 1 0.9 0.8 --phase-g 0.4"
for i in 0 1; do "$VXT" bake "$SRC/examples/cloud.scene" $LIT --part $i/2 -o "$W/lp-$i.vxtp" --quiet || fail "lit part $i"; done
"$VXT" bake "$SRC/examples/cloud.scene" $LIT -o "$W/litwhole.vxt" --quiet || fail "lit whole bake"
"$VXT" merge "$W/lp-1.vxtp" "$W/lp-0.vxtp" -o "$W/litmerged.vxt" > /dev/null || fail "merge lit parts"
cmp -s "$W/litmerged.vxt" "$W/litwhole.vxt" || fail "merge lit parts: not the bytes of the whole bake"
GLOW="$LIT --emission $W/fire.scene --emission-scale 0.5"
for i in 0 1; do "$VXT" bake "$SRC/examples/cloud.scene" $GLOW --part $i/2 -o "$W/gp-$i.vxtp" -q || fail "emission part $i"; done
"$VXT" bake "$SRC/examples/cloud.scene" $GLOW -o "$W/glowwhole.vxt" -q || fail "emission whole bake"
"$VXT" merge "$W/gp-0.vxtp" "$W/gp-1.vxtp" -o "$W/glowmerged.vxt" > /dev/null || fail "merge emission parts"
cmp -s "$W/glowmerged.vxt" "$W/glowwhole.vxt" || fail "merge emission parts: not the bytes of the whole bake"
expect_refusal "merge a glowing part with a lit one" "the light and radiance options differs" \
  "$VXT" merge "$W/gp-0.vxtp" "$W/lp-1.vxtp" -o "$W/m.vxt"
"$VXT" bake "$SRC/examples/cloud.scene" --cells 6 --part 1/2 -o "$W/up-1.vxtp" --quiet || fail "unlit part"
expect_refusal "merge a lit part with an unlit one" "the light and radiance options differs" \
  "$VXT" merge "$W/lp-0.vxtp" "$W/up-1.vxtp" -o "$W/m.vxt"
expect_refusal "--part with --profiles and --light" "profiles or a light volume, not both" \
  "$VXT" bake "$SRC/examples/cloud.scene" -o "$W/x.vxtp" --cells 4 --light 0 1 0 --profiles --part 0/2
"$VXT" bake "$SRC/examples/sharp.scene" -o "$W/other-1.vxtp" --cells 6 --part 1/3 -q || fail "bake another part"
head -c 300 "$W/part-1.vxtp" > "$W/short.vxtp"
cp "$W/part-1.vxtp" "$W/flip.vxtp"
printf '\001' | dd of="$W/flip.vxtp" bs=1 seek=20 conv=notrunc 2> /dev/null
rm -f "$W/m.vxt"
expect_refusal "merge a missing part" "part 2 of 3 is missing" "$VXT" merge "$W/part-0.vxtp" "$W/part-1.vxtp" -o "$W/m.vxt"
expect_refusal "merge a repeated part" "part-1.vxtp and $W/part-1.vxtp are both part 1 of 3" \
  "$VXT" merge "$W/part-0.vxtp" "$W/part-1.vxtp" "$W/part-1.vxtp" -o "$W/m.vxt"
expect_refusal "merge a foreign part" "other-1.vxtp is part 1 of 3 of another bake" \
  "$VXT" merge "$W/part-0.vxtp" "$W/other-1.vxtp" "$W/part-2.vxtp" -o "$W/m.vxt"
expect_refusal "merge a truncated part" "short.vxtp" "$VXT" merge "$W/part-0.vxtp" "$W/short.vxtp" "$W/part-2.vxtp" -o "$W/m.vxt"
expect_refusal "merge a flipped part" "flip.vxtp: header CRC-32" \
  "$VXT" merge "$W/part-0.vxtp" "$W/flip.vxtp" "$W/part-2.vxtp" -o "$W/m.vxt"
expect_refusal "merge a .vxt" "not a vxt part file" "$VXT" merge "$W/whole.vxt" -o "$W/m.vxt"
expect_refusal "bake --part with auto resolution" "choose it first" \
  "$VXT" bake "$SRC/examples/cloud.scene" -o "$W/x.vxtp" --max-error 0.01 --part 0/2
expect_refusal "bake --part 3/3" "expects I/N" "$VXT" bake "$SRC/examples/cloud.scene" -o "$W/x.vxtp" --part 3/3
[ -e "$W/m.vxt" ] && fail "a refused merge left a file"
ls "$W" | grep -q "m.vxt.tmp" && fail "a refused merge left a temporary file"

if [ $fails -ne 0 ]; then echo "cli: $fails failure(s)"; exit 1; fi
echo "cli: all checks passed"
