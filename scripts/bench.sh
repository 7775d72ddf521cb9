#!/usr/bin/env bash
# The benchmarks (opt-in; minutes, not part of the test suite): accuracy against
# speed and size for vxt and ray marching on every scene, CSV + SVG charts +
# summary.md in bench/results/ (linked from the README).
# usage: scripts/bench.sh [--rays N] [--quick]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bash "$here/scripts/deps.sh"
cmake -S "$here" -B "$here/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$here/build" -j "$(nproc)" --target vxt_bench vxt_stability >/dev/null
out="$here/bench/results"
rm -rf "$out"
"$here/build/vxt_bench" "$out" --data "$here/../shared/data" "$@"
"$here/build/vxt_stability" "$out/stability.md"
echo "== wrote $out/summary.md and $out/stability.md"
