#!/usr/bin/env bash
# The full test suite: install what is missing, build with warnings as errors,
# run ctest, then run it again under AddressSanitizer + UndefinedBehaviorSanitizer,
# the threaded tests under ThreadSanitizer, then each libFuzzer harness for a
# bounded time when clang is present.
# usage: scripts/test.sh     (VXT_FUZZ_SECONDS=N to change the fuzz budget, 0 to skip)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
jobs=$(nproc)
bash "$here/scripts/deps.sh"

echo "== build (-Wall -Wextra -Werror) and test"
cmake -S "$here" -B "$here/build-ci" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVXT_WERROR=ON >/dev/null
cmake --build "$here/build-ci" -j "$jobs" >/dev/null
ctest --test-dir "$here/build-ci" --output-on-failure -j "$jobs"

echo "== ASan + UBSan build and test"
cmake -S "$here" -B "$here/build-asan" -DCMAKE_BUILD_TYPE=Debug -DVXT_WERROR=ON -DVXT_SANITIZE=ON >/dev/null
cmake --build "$here/build-asan" -j "$jobs" >/dev/null
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir "$here/build-asan" --output-on-failure -j "$jobs"

echo "== ThreadSanitizer: the threaded baker, many threads tracing one texture, a stream fed while queried, a shared lazy cache, the resolution search"
cmake -S "$here" -B "$here/build-tsan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVXT_WERROR=ON -DVXT_SANITIZE_THREAD=ON \
  -DVXT_BUILD_TOOL=OFF -DVXT_OPENVDB=OFF >/dev/null
cmake --build "$here/build-tsan" -j "$jobs" --target test_trace test_bake test_stream test_lazy test_autores >/dev/null
TSAN_OPTIONS=halt_on_error=1 ctest --test-dir "$here/build-tsan" --output-on-failure -R "test_trace|test_bake|test_stream|test_lazy|test_autores"

secs=${VXT_FUZZ_SECONDS:-60}
if [ "$secs" != 0 ] && command -v clang >/dev/null 2>&1; then
  echo "== fuzz smoke: ${secs}s per harness (libFuzzer, ASan + UBSan)"
  CC=clang cmake -S "$here" -B "$here/build-fuzz" -DVXT_FUZZ=ON -DVXT_BUILD_TOOL=OFF -DVXT_BUILD_TESTS=OFF \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
  cmake --build "$here/build-fuzz" -j "$jobs" >/dev/null
  bash "$here/fuzz/run.sh" "$here/build-fuzz/fuzz" "$secs"
fi
echo "== all tests passed"
