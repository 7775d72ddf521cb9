#!/usr/bin/env bash
# Install the Debian packages libvxt needs, if any are missing.  Sourced or run
# by demo.sh and test.sh; safe to run again (does nothing when all are present).
set -euo pipefail
need=(cmake make gcc pkg-config zlib1g-dev libpng-dev libopenexr-dev libimath-dev)
# clang and its sanitizer runtime build the fuzzers; python3 checks JSON in the CLI test;
# OpenVDB (with the boost headers its own headers need) builds the optional .vdb importer;
# teem's unu and OpenVDB's Python module write the files the import tests read;
# EGL, the GL headers and Mesa's software rasterizer (llvmpipe) run the gpu_* tests;
# OpenEXR's exrheader and OpenImageIO's oiiotool read the exports back; Slurm and
# munge run the farm test (bakes in parts on a real scheduler); OpenVDB's vdb_render and
# OpenImageIO's Python module check lit renders against OpenVDB's own renderer; NanoVDB's
# headers build the peer benchmark's march (bench/peer.c); Python's headers, NumPy,
# pytest and matplotlib build and test the Python module and its README example;
# abigail-tools' abidiff checks the shared library's ABI against its baseline;
# Chromium (headless, SwiftShader's WebGL2) runs the viewer test
[ "${VXT_DEPS_MINIMAL:-0}" = 1 ] || need+=(clang libclang-rt-14-dev python3 libopenvdb-dev libboost-dev teem-apps
  python3-openvdb libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri openexr openimageio-tools
  slurmctld slurmd slurm-client munge libopenvdb-tools python3-openimageio libnanovdb-dev
  python3-numpy python3-pytest python3-dev python3-matplotlib abigail-tools chromium)
missing=()
for p in "${need[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "deps: installing ${missing[*]}" >&2
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
if ! $sudo apt-get install -y --no-install-recommends "${missing[@]}" >/dev/null 2>&1; then
  $sudo apt-get update -qq >/dev/null
  $sudo apt-get install -y --no-install-recommends "${missing[@]}" >/dev/null
fi
