#!/usr/bin/env bash
# Line coverage of src/ reached by the fuzz harnesses' inputs: a clang
# source-based coverage build (checksums accepted, as under the fuzzer), every
# harness's replay program run over its seeds (the vectors, examples, fuzz/seeds,
# fuzz/regressions) and, when given, a corpus kept by `fuzz/run.sh BUILD SECONDS
# CORPUS_DIR`; then `llvm-cov report` per file.
# usage: fuzz/coverage.sh [CORPUS_DIR] [BUILD_DIR]   (writes BUILD_DIR/coverage.txt)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
corpus=${1:-}
b=${2:-$here/build-cov}
mkdir -p "$b"
CC=clang cmake -S "$here" -B "$b" -DCMAKE_BUILD_TYPE=Debug -DVXT_COVERAGE=ON -DVXT_BUILD_TOOL=OFF \
  -DVXT_BUILD_BENCH=OFF -DVXT_OPENVDB=OFF > "$b/configure.log" 2>&1 || { cat "$b/configure.log"; exit 1; }
cmake --build "$b" -j "$(nproc)" --target fuzz_replay_open fuzz_replay_stream fuzz_replay_part \
  fuzz_replay_scene fuzz_replay_nrrd > "$b/build.log" 2>&1 || { tail -30 "$b/build.log"; exit 1; }
prof=$b/profiles
rm -rf "$prof" && mkdir -p "$prof"
run() { # harness, then its input directories
  local h=$1
  shift
  local dirs=()
  for d in "$@"; do [ -d "$d" ] && dirs+=("$d"); done
  if [ -n "$corpus" ] && [ -d "$corpus/$h" ]; then dirs+=("$corpus/$h"); fi
  LLVM_PROFILE_FILE="$prof/$h-%p.profraw" "$b/tests/fuzz_replay_$h" "${dirs[@]}" > /dev/null
}
V=$here/format-spec/vectors R=$here/fuzz/regressions
python3 "$here/fuzz/seed_modes.py" "$V" "$b/seeds-open"
python3 "$here/fuzz/seed_modes.py" "$here/fuzz/seeds/open" "$b/seeds-open"
run open "$b/seeds-open" "$R"
run stream "$V" "$R"
run part "$here/fuzz/seeds/part" "$R"
run scene "$here/examples" "$here/fuzz/seeds/scene" "$R"
run nrrd "$here/fuzz/seeds/nrrd" "$R"
llvm-profdata merge -sparse "$prof"/*.profraw -o "$b/fuzz.profdata"
objs=()
for h in stream part scene nrrd; do objs+=(-object "$b/tests/fuzz_replay_$h"); done
llvm-cov report "$b/tests/fuzz_replay_open" "${objs[@]}" -instr-profile="$b/fuzz.profdata" \
  "$here/src" > "$b/coverage.txt"
sed "s|$here/||" "$b/coverage.txt"
echo "== wrote $b/coverage.txt"
