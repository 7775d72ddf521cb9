#!/bin/sh
# A separate C-only project against the installed package, as a user builds one:
# CMake find_package(vxt) with the shared and the static target, and pkg-config
# with and without --static; each runs the README's example (examples/trace.c,
# which must be the README's code block) on a file the tool baked, and must
# print what `vxt trace` prints for the same ray.
# usage: consumer.sh BUILD_DIR SOURCE_DIR WORK_DIR VXT
set -u
B=$1; SRC=$2; W=$3; VXT=$4
rm -rf "$W" && mkdir -p "$W" || exit 1
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
step() { # what, log, command...: run quietly, show the log if it fails
  what=$1; log=$2; shift 2
  if ! "$@" > "$log" 2>&1; then fail "$what"; tail -20 "$log" >&2; return 1; fi
}

# the README shows examples/trace.c verbatim
awk '/^```c$/{on=1; next} /^```$/{if (on) exit} on' "$SRC/README.md" > "$W/readme.c"
cmp -s "$W/readme.c" "$SRC/examples/trace.c" || fail "README's code block differs from examples/trace.c"

# a plain configure of libvxt itself prints no warning or error
step "plain configure" "$W/self.log" cmake -S "$SRC" -B "$W/self" -DVXT_BUILD_TESTS=OFF -DVXT_BUILD_BENCH=OFF &&
  { grep -i -E "warning|error|does not exist" "$W/self.log" && fail "a plain configure of libvxt warns"; }

"$VXT" bake "$SRC/examples/cloud.scene" -o "$W/cloud.vxt" --cells 6 -q || fail "bake"
want=$(echo "0.5 0.5 -2 0 0 1" | "$VXT" trace "$W/cloud.vxt" | awk '{printf "tau %.6f, transmittance %.6f\n", $1, $2}')

# consume PREFIX LABEL: the four builds of examples/trace.c against one install
consume() {
P=$1; L=$2
mkdir -p "$W/$L"
cp "$SRC/examples/trace.c" "$W/$L/"
cat > "$W/$L/CMakeLists.txt" <<'CM'
cmake_minimum_required(VERSION 3.16)
project(consumer LANGUAGES C)
find_package(vxt REQUIRED)
add_executable(trace_shared trace.c)
target_link_libraries(trace_shared PRIVATE vxt::vxt)
add_executable(trace_static trace.c)
target_link_libraries(trace_static PRIVATE vxt::vxt_static)
CM
if step "$L: consumer configure" "$W/$L-configure.log" cmake -S "$W/$L" -B "$W/$L/build" -DCMAKE_PREFIX_PATH="$P"; then
  grep -i "warning" "$W/$L-configure.log" && fail "$L: consumer configure warns"
  step "$L: consumer build" "$W/$L-build.log" cmake --build "$W/$L/build"
  for kind in shared static; do
    got=$(LD_LIBRARY_PATH="$P/lib:$P/lib64:$(ls -d "$P"/lib/*-linux-gnu 2>/dev/null | head -1)" \
      "$W/$L/build/trace_$kind" "$W/cloud.vxt") || fail "$L: cmake $kind: run"
    [ "$got" = "$want" ] || fail "$L: cmake $kind: printed '$got', vxt trace says '$want'"
  done
  if ldd "$W/$L/build/trace_static" | grep -q libvxt; then fail "$L: trace_static links libvxt.so"; fi
fi
PC=$(ls -d "$P"/lib*/pkgconfig "$P"/lib/*/pkgconfig 2>/dev/null | head -1)
libdir=$(PKG_CONFIG_PATH="$PC" pkg-config --variable=libdir vxt)
[ -f "$libdir/libvxt.a" ] || fail "$L: vxt.pc: libdir $libdir holds no libvxt.a"
step "$L: pkg-config shared" "$W/$L-pc-shared.log" sh -c "cc '$SRC/examples/trace.c' \$(PKG_CONFIG_PATH='$PC' pkg-config --cflags --libs vxt) -o '$W/$L/pc_shared'" &&
  { got=$(LD_LIBRARY_PATH="$libdir" "$W/$L/pc_shared" "$W/cloud.vxt");
    [ "$got" = "$want" ] || fail "$L: pkg-config shared: printed '$got'"; }
step "$L: pkg-config static" "$W/$L-pc-static.log" sh -c "cc '$SRC/examples/trace.c' \$(PKG_CONFIG_PATH='$PC' pkg-config --cflags vxt) '$libdir/libvxt.a' \$(PKG_CONFIG_PATH='$PC' pkg-config --static --libs vxt | sed 's/-lvxt//') -o '$W/$L/pc_static'" &&
  { got=$("$W/$L/pc_static" "$W/cloud.vxt"); [ "$got" = "$want" ] || fail "$L: pkg-config static: printed '$got'"; }
}

command -v pkg-config > /dev/null 2>&1 || fail "pkg-config not found"
# this build (with the OpenVDB importer when it was found), into a multiarch libdir
step "install" "$W/install.log" cmake --install "$B" --prefix "$W/prefix" || exit 1
consume "$W/prefix" with-build
# the library alone, without OpenVDB
if step "configure without OpenVDB" "$W/novdb.log" cmake -S "$SRC" -B "$W/novdb" -DVXT_OPENVDB=OFF \
     -DVXT_BUILD_TOOL=OFF -DVXT_BUILD_TESTS=OFF -DCMAKE_INSTALL_LIBDIR=lib/x86_64-linux-gnu &&
   step "build without OpenVDB" "$W/novdb-build.log" cmake --build "$W/novdb" -j 2 &&
   step "install without OpenVDB" "$W/novdb-install.log" cmake --install "$W/novdb" --prefix "$W/prefix-novdb"; then
  consume "$W/prefix-novdb" without-openvdb
fi

if [ $fails -ne 0 ]; then echo "consumer: $fails failure(s)"; exit 1; fi
echo "consumer: CMake (shared, static) and pkg-config (shared, static) builds of examples/trace.c agree with vxt trace, with and without the OpenVDB importer"
