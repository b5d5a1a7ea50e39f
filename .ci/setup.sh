#!/usr/bin/env bash
# Shared set-up for a fresh Debian 12 machine: install the Debian packages, configure, build.
# Sourced by .ci/run (all tests) and .ci/main-job (the rendered morph). Idempotent.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${POINTMORPH_BUILD_DIR:-$here/build}"
packages=(cmake g++ make pkg-config git ca-certificates
  paraview paraview-dev python3-paraview libopenmpi-dev openmpi-bin libdouble-conversion-dev
  libeigen3-dev libsuitesparse-dev libnanoflann-dev libspectra-dev libgtest-dev libopenblas0-pthread
  xvfb xauth python3-numpy python3-matplotlib
  qttools5-dev qtxmlpatterns5-dev-tools # these two: the filter's help for the GUI's "?" button
  libqt5svg5) # the GUI's toolbar icons (SVG): without it Debian's ParaView draws none
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "== installing: ${missing[*]}"
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
data_dir="${POINTMORPH_DATA_DIR:-$here/../shared/data}"
echo "== configure ($build)"
mkdir -p "$build"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release -DPOINTMORPH_BUILD_PLUGIN=ON -DBUILD_TESTING=ON -DPOINTMORPH_DATA_DIR="$data_dir" >"$build/configure.log" 2>&1 \
  || { cat "$build/configure.log"; exit 1; }
echo "== build"
cmake --build "$build" -j"$(nproc)"
export POINTMORPH_BUILD_DIR="$build"
# The plugin's path as CMake wrote it (top-level CMakeLists.txt): no ParaView version spelled here.
export POINTMORPH_PLUGIN="$(cat "$build/PointMorphPlugin.path")"
export POINTMORPH_PLUGIN_DIR="$(dirname "$POINTMORPH_PLUGIN")"
[ -f "$POINTMORPH_PLUGIN" ] || { echo "plugin not built: $POINTMORPH_PLUGIN" >&2; exit 1; }
