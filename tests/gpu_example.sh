#!/bin/sh
# The GPU example end to end: bake the demo cloud, vxt export it, render it with
# examples/gpu/render.c (vxt_gpu_render) beside the CPU decoder, check the image and
# the agreement it prints.  77 (skip) without OpenGL 4.5 through EGL, except under CI.
# usage: gpu_example.sh VXT VXT_GPU_RENDER SOURCE_DIR WORK_DIR
set -u
VXT=$1 GPU=$2 SRC=$3 W=$4
rm -rf "$W" && mkdir -p "$W" || exit 1
"$VXT" bake "$SRC/examples/cloud.scene" -o "$W/c.vxt" --cells 10 -q || { echo "FAIL: bake"; exit 1; }
"$VXT" export "$W/c.vxt" -o "$W/c.exr" > /dev/null || { echo "FAIL: export"; exit 1; }
"$GPU" "$W/c.exr" -o "$W/c.png" --size 96 64 --compare "$W/c.vxt" > "$W/out.txt" 2>&1
rc=$?
cat "$W/out.txt"
if [ $rc -eq 3 ]; then
  echo "gpu_example_render: SKIP: no OpenGL 4.5 through EGL here"
  case "${CI:-}" in ''|0|false) exit 77 ;; esac
  echo "FAIL: CI=true and no GPU path"; exit 1
fi
[ $rc -eq 0 ] || { echo "FAIL: vxt_gpu_render exited $rc"; exit 1; }
[ "$(head -c 8 "$W/c.png" | od -An -tx1 | tr -d ' ')" = "89504e470d0a1a0a" ] || { echo "FAIL: no PNG written"; exit 1; }
awk '/max \|dT\| GPU vs CPU/ { if ($NF + 0 > 2e-3) bad = 1; seen = 1 } END { exit !(seen && !bad) }' "$W/out.txt" ||
  { echo "FAIL: GPU and CPU images differ by more than 2e-3 (half tables)"; exit 1; }
echo "gpu_example_render: passed"
