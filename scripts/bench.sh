#!/usr/bin/env bash
# The benchmarks (opt-in; minutes, not part of the test suite): accuracy against
# speed and size for vxt and ray marching on every scene, CSV + SVG charts +
# summary.md in bench/results/ (linked from the README).
# usage: scripts/bench.sh [--rays N] [--quick]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bash "$here/scripts/deps.sh"
cmake -S "$here" -B "$here/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$here/build" -j "$(nproc)" --target vxt_bench vxt_stability vxt_bench_levels >/dev/null
out="$here/bench/results"
# what this script writes, and only that: sizes.md and interp.md come from
# bench/size_frontier.sh and bench/interp.sh (hours, and minutes) and stay, as
# do vxt_segments' charts and grid-march.md (bench/grid_march.sh): their own commands
mkdir -p "$out"
rm -f "$out"/summary.md "$out"/results.csv "$out"/bake.csv "$out"/*-views.svg "$out"/*-speed-*.svg \
  "$out"/*-size.svg "$out"/crossover.svg "$out"/bake.svg "$out"/*-view-*.png "$out"/stability.md "$out"/levels.md
"$here/build/vxt_bench" "$out" --data "$here/../shared/data" "$@"
"$here/build/vxt_stability" "$out/stability.md"
"$here/build/vxt_bench_levels" "$out/levels.md" --data "$here/../shared/data" --scene "$here/examples/cloud.scene" \
  $(printf '%s\n' "$@" | grep -x -- --quick || true)
echo "== wrote $out/summary.md, $out/stability.md and $out/levels.md"
