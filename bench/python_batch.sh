#!/usr/bin/env bash
# Python against C (docs/benchmarks.md "Python against C"): the demo cloud at 20
# cells and the Disney cloud's default file, 10^6 IUR lines each, one call.
# usage: bench/python_batch.sh [BUILD] [DATA]   (defaults build, ../shared/data)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
data=${2:-$here/../shared/data}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$build/vxt" bake "$here/examples/cloud.scene" --cells 20 -o "$work/demo20.vxt" > /dev/null
"$build/vxt" bake "$data/wdas_cloud/wdas_cloud_sixteenth_126x86x154_uint8.nhdr" --scale 0.05 \
  -o "$work/disney.vxt" > /dev/null
for f in "$work/demo20.vxt" "$work/disney.vxt"; do
  /usr/bin/python3 "$here/bench/python_batch.py" "$build" "$f" 1000000 5
done
