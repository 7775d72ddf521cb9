#!/usr/bin/env bash
# The full test suite: install what is missing, build with warnings as errors,
# run ctest, then run it again under AddressSanitizer + UndefinedBehaviorSanitizer
# (exhaustive corruption sweeps sampled there: tests/test_corrupt.c says how),
# the threaded tests under ThreadSanitizer, then each libFuzzer harness for a
# bounded time when clang is present.  Each phase prints a line with its time;
# configure, build and apt output go to logs/ and are printed when a step fails.
# usage: scripts/test.sh     (VXT_FUZZ_SECONDS=N per harness, default 30; 0 to skip;
#                             fuzz/run.sh alone runs longer campaigns)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
jobs=$(nproc)
logs="$here/logs"
mkdir -p "$logs"
start=$(date +%s)

phase() { echo "== [$(($(date +%s) - start)) s] $*"; }
# quiet LOG CMD...: run CMD with its output in logs/LOG; show the log if it fails
quiet() {
  local log="$logs/$1"
  shift
  if ! "$@" > "$log" 2>&1; then
    echo "FAILED: $* (log: $log)" >&2
    tail -n 60 "$log" >&2
    exit 1
  fi
}

phase "dependencies (scripts/deps.sh)"
quiet deps.log bash "$here/scripts/deps.sh"

phase "build (-Wall -Wextra -Werror) and test"
quiet configure.log cmake -S "$here" -B "$here/build-ci" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVXT_WERROR=ON -DVXT_PYTHON=ON
quiet build.log cmake --build "$here/build-ci" -j "$jobs"
ctest --test-dir "$here/build-ci" --output-on-failure --timeout 900 -j "$jobs"

phase "ASan + UBSan build and test"
quiet configure-asan.log cmake -S "$here" -B "$here/build-asan" -DCMAKE_BUILD_TYPE=Debug -DVXT_WERROR=ON -DVXT_SANITIZE=ON
quiet build-asan.log cmake --build "$here/build-asan" -j "$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir "$here/build-asan" --output-on-failure --timeout 900 -j "$jobs"

# the resolution search's threads run in meets_target and profiles_cover_segments; its
# escalates and untuned cases bake the same way on bigger grids (10+ minutes under TSan)
phase "ThreadSanitizer: the threaded baker, sketch and codec 5 writer, many threads tracing one texture, a stream fed while queried, a shared lazy cache, the resolution search, the threaded render"
quiet configure-tsan.log cmake -S "$here" -B "$here/build-tsan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVXT_WERROR=ON \
  -DVXT_SANITIZE_THREAD=ON -DVXT_BUILD_BENCH=OFF -DVXT_OPENVDB=OFF
quiet build-tsan.log cmake --build "$here/build-tsan" -j "$jobs" --target test_trace test_bake test_stream test_lazy test_autores test_segments test_codec test_sketch test_half vxt_tool
TSAN_OPTIONS=halt_on_error=1 ctest --test-dir "$here/build-tsan" --output-on-failure --timeout 900 -j "$jobs" \
  -R "test_trace|test_bake|test_stream|test_lazy|test_autores[.](meets_target|profiles_cover_segments)|test_segments[.](threads|roundtrip)|test_codec[.]predictors_smooth|test_sketch[.]roundtrip|test_half[.]threads|render_threads"

secs=${VXT_FUZZ_SECONDS:-30}
if [ "$secs" != 0 ] && command -v clang >/dev/null 2>&1; then
  phase "fuzz smoke: ${secs}s per harness (libFuzzer, ASan + UBSan)"
  quiet configure-fuzz.log env CC=clang cmake -S "$here" -B "$here/build-fuzz" -DVXT_FUZZ=ON -DVXT_BUILD_TOOL=OFF \
    -DVXT_BUILD_TESTS=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo
  quiet build-fuzz.log cmake --build "$here/build-fuzz" -j "$jobs"
  bash "$here/fuzz/run.sh" "$here/build-fuzz/fuzz" "$secs"
elif [ "$secs" != 0 ] && [ -n "${CI:-}" ]; then
  echo "FAILED: clang not found: the fuzz smoke cannot run in CI" >&2
  exit 1
fi
phase "all tests passed"
