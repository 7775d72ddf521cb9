#!/bin/sh
# The shared library's interface against what it promises:
#  1. it exports exactly the functions include/vxt.h declares (VXT_API), and
#     no other symbol (cmake/vxt.map);
#  2. the header's version is the project's, and the soname is its major;
#  3. abidiff (Debian abigail-tools) finds no change against the stored
#     baseline tests/abi/libvxt.abi but added functions: a struct reordered,
#     grown or shrunk, a function removed or its type changed fails.  scripts/abi_baseline.sh rewrites the baseline (docs/library.md
#     "ABI" says when that is allowed).
# usage: abi_check.sh LIBVXT.so SOURCE_DIR PROJECT_VERSION WORKDIR
set -u
lib=$1 src=$2 version=$3 work=$4
mkdir -p "$work"
fail=0
no() { echo "FAIL: $*" >&2; fail=$((fail + 1)); }

grep -oE 'VXT_API [^(]*\(' "$src/include/vxt.h" | grep -oE 'vxt_[a-z0-9_]+ *\($' | tr -d ' (' | sort > "$work/header.txt"
nm -D --defined-only "$lib" | awk '$2 != "A" {print $3}' | sed 's/@.*//' | sort > "$work/exported.txt"
[ -s "$work/header.txt" ] || no "no VXT_API function found in include/vxt.h"
if ! cmp -s "$work/header.txt" "$work/exported.txt"; then
  no "exported symbols differ from the header's functions (< header only, > exported only):"
  diff "$work/header.txt" "$work/exported.txt" | grep '^[<>]' | head -20 >&2
fi
nm -D --defined-only "$lib" | grep -q ' vxt_trace@@VXT_1$' || no "symbols are not versioned VXT_1 (cmake/vxt.map)"

hv=$(sed -n 's/^#define VXT_VERSION_STRING "\(.*\)"$/\1/p' "$src/include/vxt.h")
[ "$hv" = "$version" ] || no "include/vxt.h says version $hv, CMakeLists.txt $version"
soname=$(objdump -p "$lib" | awk '$1 == "SONAME" {print $2}')
[ "$soname" = "libvxt.so.${version%%.*}" ] || no "soname $soname, expected libvxt.so.${version%%.*}"

if ! command -v abidiff > /dev/null 2>&1; then
  if [ -n "${CI:-}" ]; then no "abidiff not found (abigail-tools): the ABI cannot be checked in CI"; fi
  echo "abi_check: abidiff not found; layouts not checked" >&2
else
  # added functions are not reported (--no-added-syms): an addition passes; any
  # other change to an exported function, its types included, fails
  abidiff --exported-interfaces-only --no-added-syms --suppressions "$src/tests/abi/opaque.suppr" \
    "$src/tests/abi/libvxt.abi" "$lib" > "$work/abidiff.txt" 2>&1
  rc=$?
  # abidiff's exit status is a bit set: 1 error, 2 usage, 4 an ABI change, 8 an incompatible one
  if [ $((rc & 3)) -ne 0 ]; then
    no "abidiff could not compare (status $rc):"
    head -20 "$work/abidiff.txt" >&2
  elif [ $((rc & 12)) -ne 0 ]; then
    no "abidiff: the ABI changed against tests/abi/libvxt.abi (status $rc; docs/library.md \"ABI\"):"
    head -60 "$work/abidiff.txt" >&2
  fi
fi
[ $fail -eq 0 ] && echo "abi_check: $(wc -l < "$work/exported.txt") functions, soname $soname, the ABI of tests/abi/libvxt.abi"
exit $fail
