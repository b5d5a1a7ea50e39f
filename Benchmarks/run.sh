#!/usr/bin/env bash
# Reproduce Benchmarks/REPORT.md and its plots from scratch:
#   bash Benchmarks/run.sh [--quick] [--with-1m]
# Configures/builds into build/ if needed (BUILD_DIR to override; PLUGIN=/path/PointMorph.so to use a
# plugin built elsewhere), runs the C++ benchmark (one process per configuration, JSON into
# Benchmarks/out/), the pvpython TemporalInterpolator comparison (if the plugin is built or can be
# built), a perf profile, then writes Benchmarks/REPORT.md and Benchmarks/*.png.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
out="$here/out"
py=/usr/bin/python3
quick=""
extra=()
for a in "$@"; do
  case "$a" in
    --quick) quick="--quick" ;;
    --with-1m) extra+=(--with-1m) ;;
    *) echo "usage: $0 [--quick] [--with-1m]" >&2; exit 2 ;;
  esac
done
# Core threads (std::thread fork-join; OMP_NUM_THREADS is only its fallback)
export POINTMORPH_THREADS="${POINTMORPH_THREADS:-$(nproc)}"
mkdir -p "$out"
rm -f "$out"/*.json "$out"/*.jsonl "$out"/*.bin "$out"/perf*.txt

if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build"
fi
cmake --build "$build" --target PointMorphBench -j"$(nproc)"
exe="$build/Benchmarks/PointMorphBench"
[ -x "$exe" ] || { echo "PointMorphBench not built: configure with -DBUILD_TESTING=ON" >&2; exit 1; }

# The plugin, for the pvpython comparison: from this build if it builds plugins, else a side build
# inside it (build/bench-plugin) so that the main configuration is left as it is. Its path is the one
# CMake wrote into PointMorphPlugin.path (top-level CMakeLists.txt).
# PLUGIN=/path/PointMorph.so uses a plugin built elsewhere (of the same Core) and skips the side build.
pb="$build"
if [ -n "${PLUGIN:-}" ]; then
  :
elif grep -q '^POINTMORPH_BUILD_PLUGIN:BOOL=ON' "$build/CMakeCache.txt"; then
  cmake --build "$build" --target PointMorph -j"$(nproc)" || true
elif command -v pvpython >/dev/null; then
  pb="$build/bench-plugin"
  [ -f "$pb/CMakeCache.txt" ] || cmake -S "$root" -B "$pb" -DPOINTMORPH_BUILD_PLUGIN=ON -DBUILD_TESTING=OFF >/dev/null || true
  cmake --build "$pb" --target PointMorph -j"$(nproc)" >/dev/null || true
fi
plugin="${PLUGIN:-$(cat "$pb/PointMorphPlugin.path" 2>/dev/null || true)}"

start=$(date +%s)
echo "load at start: $(uptime)"
$py "$here/bench.py" "$exe" "$out" $quick "${extra[@]}"

if [ -n "$plugin" ] && [ -f "$plugin" ] && command -v pvpython >/dev/null; then
  echo "pvpython: PointMorph vs TemporalInterpolator"
  pvpython "$here/pv_temporal.py" "$plugin" "$out" $quick 2>&1 | grep -v '^$' | tail -n 4 || true
else
  echo "no plugin or pvpython: skipping the TemporalInterpolator comparison"
fi

if command -v perf >/dev/null; then
  echo "perf: profiling one paper row"
  if [ -n "$quick" ]; then prof=(case=bar nodes=512 frames=10); else prof=(case=torus nodes=1024 frames=100); fi
  perf record -F 499 -o "$out/perf.data" -- "$exe" "${prof[@]}" >/dev/null 2>"$out/perf-record.txt" || true
  perf report -i "$out/perf.data" --stdio --no-children --sort dso,symbol --percent-limit 0.8 2>/dev/null \
    | grep -v '^#' | grep -v '^$' | sed -e 's/[ -]*$//' -e 's/   */  /g' | cut -c1-150 | head -n 30 > "$out/perf_top.txt" || true
  perf report -i "$out/perf.data" --stdio --no-children --sort dso --percent-limit 0.5 2>/dev/null \
    | grep -v '^#' | grep -v '^$' | sed -e 's/[ -]*$//' | head -n 12 > "$out/perf_dso.txt" || true
  echo "${prof[*]}" > "$out/perf_config.txt"
fi

$py "$here/report.py" "$out" "$here" $quick
echo "load at end: $(uptime)"
echo "done in $(( $(date +%s) - start )) s: $here/REPORT.md"
