#!/usr/bin/env bash
# Record the shared library's ABI as the baseline tests/abi_check.sh compares
# against (tests/abi/libvxt.abi), from a RelWithDebInfo build (abidw needs its
# debug information).  Run it when a release adds to the interface, or with a
# soname bump after an incompatible change (docs/library.md "ABI").
# usage: scripts/abi_baseline.sh [BUILD_DIR]   (default build)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
lib=$(readlink -f "$build/libvxt.so")
abidw --headers-dir "$here/include" --exported-interfaces-only --no-show-locs --no-corpus-path --no-comp-dir-path "$lib" > "$here/tests/abi/libvxt.abi"
echo "wrote tests/abi/libvxt.abi from $lib"
