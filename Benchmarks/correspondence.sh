#!/usr/bin/env bash
# Point correspondence (issue 11): time against error per case, and what landmarks buy.
#   bash Benchmarks/correspondence.sh            -> Benchmarks/out/correspondence.txt (one key=value line a run)
# Cases (Benchmarks/CorrespondenceBench.cpp): the target resampled independently (points drawn on its
# triangles, another count, shuffled); error = mean distance to the true places over the diagonal.
# docs/Correspondence.md gives the table made from these lines: /usr/bin/python3 Benchmarks/correspondence_table.py
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
out="$here/out"
mkdir -p "$out"
export POINTMORPH_THREADS="${POINTMORPH_THREADS:-$(nproc)}"
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build"
fi
cmake --build "$build" --target CorrespondenceBench -j"$(nproc)" >/dev/null
bench="$build/Benchmarks/CorrespondenceBench"
runs=(
  "case=horse01"
  "case=horse01 turn=1"
  "case=horse01 candidates=1"
  "case=horse01 intrinsic=0 candidates=3"
  "case=horse01 isometric=1"
  "case=horse03"
  "case=horse08"
  "case=cat07"
  "case=horse01 turn=1 seed=41"
  "case=horse01 turn=1 seed=41 isometric=1"
  "case=cat turn=1 seed=51"
  "case=cat turn=1 seed=51 isometric=1"
  "case=human count=8000 seed=11"
  "case=human count=8000 seed=11 turn=1"
  "case=human count=8000 seed=11 nodes=512"
  "case=human count=8000 seed=11 nodes=2048"
  "case=human count=8000 seed=11 stages=4 iterations=2"
  "case=cat"
  "case=cat landmarks=1"
  "case=cat turn=1"
  "case=cat turn=1 landmarks=1"
  "case=cat stages=4 iterations=2 landmarks=1"
  "case=cat05"
  "case=cat05 landmarks=1"
  "case=cat landmarks=1 area=1"
  "case=cat05 landmarks=1 area=1"
  "case=human count=8000 seed=11 nonormals=1"
  "case=cat isometric=1"
  "case=cat isometric=1 landmarks=1"
  "case=cat turn=1 isometric=1"
  "case=cat turn=1 isometric=1 landmarks=1"
  "case=cat05 isometric=1"
  "case=cat05 isometric=1 landmarks=1"
  "case=cat isometric=1 landmarks=1 area=1"
  "case=cat05 isometric=1 landmarks=1 area=1"
  "case=cat isometric=1 spectral=1"
  "case=cat isometric=1 spectral=1 landmarks=1"
  "case=cat05 isometric=1 spectral=1"
  "case=cat spectral=1"
  "case=human count=8000 seed=11 isometric=1"
  "case=spot m=30 count=9000"
  "case=spot m=41 count=12000"
  "case=bunny m=30 count=9000"
  "case=bunny m=41 count=12000"
  "case=spot m=30 count=9000 untangle=0"
  "case=bunny m=30 count=9000 untangle=0"
  "case=bunny m=41 count=12000 untangle=0"
  "case=cat isometric=1 settle=0"
  "case=cat isometric=1 landmarks=1 settle=0"
  "case=cat landmarks=paws"
  "case=cat turn=1 landmarks=paws"
  "case=cat isometric=1 landmarks=paws"
  "case=cat turn=1 isometric=1 landmarks=paws"
  "case=cat isometric=1 landmarks=paws nodes=2048"
  "case=cat05 landmarks=paws area=1"
  "case=cat05 isometric=1 landmarks=paws area=1"
  # Other placements on cat-01 (docs: Benchmarks/CORRESPONDENCE.md, "Where to put six landmarks"): the four
  # leg roots (the outermost point of each quadrant at the height of the belly) with the tail's tip and
  # the nose; the four roots with the two hind paws; the four paws, the four roots, the tip and the nose.
  "case=cat isometric=1 ids=6033,5027,2221,1246,7205,4260"
  "case=cat isometric=1 ids=6033,5027,2221,1246,7019,5991"
  "case=cat isometric=1 ids=7019,5991,2963,1914,6033,5027,2221,1246,7205,4260"
)
: >"$out/correspondence.txt"
for r in "${runs[@]}"; do
  # shellcheck disable=SC2086
  "$bench" $r | tee -a "$out/correspondence.txt"
done
