#!/bin/sh
# Face-pair files of the Disney cloud over a ladder of cells and codec budgets:
# bytes and p99 |dT| on 100000 random lines against the exact voxel integral
# (docs/benchmarks.md, "Face pairs against per-face tables").
# usage: bench/disney_pairs.sh [BUILD_DIR] [DATA_DIR]   (about 12 minutes on 2 cores)
set -eu
B=${1:-build}/vxt
V=${2:-../shared/data}/wdas_cloud/wdas_cloud_sixteenth_126x86x154_uint8.nhdr
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
echo "cells budget bytes p99_dT"
for n in 16 20 24 28 32 36 40 44 48; do
    for E in 0.005 0.01 0.02 0.04 0.08; do
        f=$T/d.vxt
        "$B" bake "$V" --scale 0.05 --param pairs --cells $n --max-error $E --levels 1 -o "$f" --quiet >/dev/null
        p=$("$B" eval "$f" --reference "$V" --scale 0.05 --rays 100000 --json |
            sed 's/.*"dT": {[^}]*"p99": \([0-9.e+-]*\).*/\1/')
        echo "$n $E $(wc -c <"$f") $p"
    done
done
