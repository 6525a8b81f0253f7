#!/usr/bin/env bash
# lane-loops.sh: the loops over a packet's lanes that GCC did not vectorise, with its reason. The
# frame's shading and set-up run a packet at a time in such loops, and one left scalar costs the
# whole frame: the hit points of a packet on one triangle stayed scalar from when they were
# written until 2026-12-15 (a glm vector's index operator, which is a switch, and a short-circuit
# &&), 6 % of the bunny's frame (docs/benchmarks-history.md). Some loops are scalar by design (a
# lane's own triangle, loops over the bits of the lanes that hit, the outline tracer's per-lane
# searches); read the list, do not expect it empty.
#
#   tools/lane-loops.sh [SOURCE...]   default: the renderer's and the hatch's hot files
#
# Compiles each SOURCE as the build in BUILD_DIR (default: build) does, with GCC's vectorisation
# report, into a scratch object; the build itself is not touched. Needs a configured build.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build}
[ -f "$build_dir/build.ninja" ] || { echo "lane-loops.sh: configure $build_dir first (./inkgrid.sh build)" >&2; exit 1; }
sources=("$@")
[ ${#sources[@]} -gt 0 ] || sources=(renderer/render.cpp renderer/mip_pyramid.cpp
  renderer/outline_tracer.cpp renderer/texture_sampler.cpp hatch/ink_lanes.cpp)
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
for source in "${sources[@]}"; do
  [ -f "$source" ] || { echo "lane-loops.sh: $source: no such file (paths are from the repository's top)" >&2; exit 1; }
  library=$(dirname "$source")
  object="$library/CMakeFiles/inkgrid_$library.dir/$(basename "$source").o"
  command=$(ninja -C "$build_dir" -t commands "$object" 2>/dev/null | tail -n 1) || command=""
  [ -n "$command" ] || { echo "lane-loops.sh: $source is not built in $build_dir" >&2; exit 1; }
  report="$scratch/$(basename "$source").txt"
  (cd "$build_dir" && eval "${command/-o $object/-o $scratch/object.o} -fopt-info-vec-all=$report")
  # A lane loop: for (int i = 0; i < kPacketSize / kLanes / kMipLanes / N; ...). Print those on
  # lines with no "loop vectorized" note, with the first reason GCC gives there. Only the notes on
  # SOURCE itself count: those on the headers it inlines carry their own line numbers.
  awk -v source="$source" '
    FNR == NR {
      if (index($0, source ":") && match($0, /:[0-9]+:[0-9]+: /)) {
        line = substr($0, RSTART + 1) + 0
        if ($0 ~ /optimized: loop vectorized/) vectorised[line] = 1
        else if ($0 ~ /missed: not vectorized/ && !(line in reason)) {
          reason[line] = $0; sub(/.*not vectorized: /, "", reason[line])
        }
      }
      next
    }
    /for \(int [a-z]+ = 0; [a-z]+ < (kPacketSize|kLanes|kMipLanes|N);/ && !(FNR in vectorised) {
      text = $0; gsub(/^ +/, "", text)
      printf "%s:%d: %s\n    %s\n", source, FNR, text, (FNR in reason) ? reason[FNR] : "(no note: unrolled, or vectorised as straight-line code)"
    }' "$report" "$source"
done
