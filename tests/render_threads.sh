#!/bin/sh
# vxt render --threads: the same bytes for any thread count (unlit batch,
# footprint lookups, a depth plane, the lit render and its exact reference),
# and the refusal of a bad count.  Run under ThreadSanitizer by scripts/test.sh.
# usage: render_threads.sh VXT SRC_DIR WORK_DIR
set -eu
VXT=$1 SRC=$2 W=$3
rm -rf "$W" && mkdir -p "$W"
fail() { echo "render_threads: FAIL: $*" >&2; exit 1; }
S=$SRC/examples/cloud.scene
"$VXT" bake "$S" --param pairs --cells 6 --levels 2 -q -o "$W/c.vxt" || fail "bake"
"$VXT" bake "$S" --param pairs --cells 5 --light 0.3 0.9 0.3 --radiance --light-cells 16 -q -o "$W/lit.vxt" ||
  fail "bake --radiance"
for n in 1 2 5; do
  "$VXT" render "$W/c.vxt" -o "$W/b$n.exr" --size 40 37 --threads "$n" > "$W/b$n.out" || fail "render --threads $n"
  grep -q "over $n thread" "$W/b$n.out" || fail "render --threads $n: the count it ran on"
  "$VXT" render "$W/c.vxt" -o "$W/f$n.exr" --size 33 20 --footprint --threads "$n" > /dev/null ||
    fail "render --footprint --threads $n"
  "$VXT" render "$W/c.vxt" -o "$W/p$n.exr" --size 24 24 --depth-plane 0 0 1 0.55 --threads "$n" > /dev/null ||
    fail "render --depth-plane --threads $n"
  "$VXT" render "$W/lit.vxt" -o "$W/l$n.exr" --size 20 19 --lit --reference "$S" --threads "$n" > /dev/null ||
    fail "render --lit --threads $n"
done
for k in b f p l l-ref l-err; do
  for n in 2 5; do
    cmp -s "$W/${k%%-*}1${k#?}.exr" "$W/${k%%-*}$n${k#?}.exr" || fail "$k: --threads $n differs from --threads 1"
  done
done
if "$VXT" render "$W/c.vxt" -o "$W/x.exr" --threads 0 > /dev/null 2> "$W/x.err"; then fail "--threads 0 accepted"; fi
grep -q -- "--threads expects an integer in 1 .. 64" "$W/x.err" || fail "--threads 0: message"
[ ! -e "$W/x.exr" ] || fail "--threads 0 wrote an image"
echo "render_threads: ok"
