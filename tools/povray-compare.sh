#!/usr/bin/env bash
# povray-compare.sh: time inkgrid against POV-Ray 3.7 on assets/scenes/bench-bunny.json.
#
#   tools/povray-compare.sh [WIDTH] [HEIGHT]        (default 1024 1024)
#
# Installs povray (apt-get, with sudo when not root) and builds inkgrid (./inkgrid.sh build) when
# missing, converts the scene with tools/scene-to-pov.py, then times, each RUNS times (default 3,
# interleaved) in this one run, the whole command (wall clock, process start to exit, PNG written):
#   inkgrid phong     render --spp 4 --threads 2 --pattern phong   (the same work as POV-Ray)
#   inkgrid hatching  render --spp 4 --threads 2                   (the scene's own crosshatch)
#   POV-Ray 2x2 AA    +A0.0 +AM1 +R2 +J1.0 +WT2 -D, PNG
#   POV-Ray 2x res    no AA at 2W x 2H: exactly 4 camera rays per output pixel (a cross-check)
# and prints the medians of the wall time, of each tool's own reported time (inkgrid's summary
# line; POV-Ray's parse + bounding + trace times) and of the CPU time (user + sys), each with its
# ratio to inkgrid phong's, plus the output images' paths and a side-by-side image.
#
# POV-Ray anti-aliasing (POV-Ray 3.7 reference, "Anti-Aliasing Options", and its tracetask.cpp):
# method 1 (+AM1, non-recursive) first traces one ray through each pixel's centre, then
# super-samples every pixel whose colour differs from its left or upper neighbour by at least
# the threshold (the test is `>=`), with an R x R grid of extra rays (+R2: 2 x 2), averaging all
# R*R + 1 samples. +A0.0 makes the threshold 0, so every pixel is super-sampled: 4 rays on a 2x2
# grid like inkgrid's --spp 4 strata, plus the centre ray, i.e. 5 camera rays per pixel (and one
# extra row of pixels above each render block, for the neighbour test), about 25% more camera
# rays than inkgrid. +J (jitter 1.0, POV-Ray's default) moves each of the 4 within its quarter of
# the pixel, like inkgrid's jittered strata. Method 2 (+AM2, recursive corners) cannot give a
# fixed 4 per pixel. The "2x res" row renders 4 rays per output pixel exactly (no AA at twice
# the width and height), but writes a 4x larger PNG and leaves the 2x2 box filter undone.
#
# Fixed costs are in the wall times: POV-Ray's front end idles about 0.6 s per run (a 16x16
# render takes 0.65 s wall for 0.03 s CPU), inkgrid starts in about 0.3 s. The "own" column
# leaves them out.
#
# Environment: RUNS (default 3), OUT_DIR (default: a new mktemp -d folder; kept after the run).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

width=${1:-1024}
height=${2:-1024}
runs=${RUNS:-3}
for n in "$width" "$height" "$runs"; do
  [[ $n =~ ^[1-9][0-9]*$ ]] || { echo "usage: tools/povray-compare.sh [WIDTH] [HEIGHT]  (positive integers)" >&2; exit 2; }
done
scene=assets/scenes/bench-bunny.json
inkgrid=$root/build/apps/inkgrid

# --- setup ---------------------------------------------------------------------------------------
if ! command -v povray >/dev/null; then
  sudo=()
  if [ "$(id -u)" != 0 ]; then
    command -v sudo >/dev/null || { echo "povray-compare.sh: need root or sudo to install povray" >&2; exit 1; }
    sudo=(sudo)
  fi
  echo "povray-compare.sh: installing povray" >&2
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q >/dev/null
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends povray >/dev/null
fi
if [ ! -x "$inkgrid" ]; then
  echo "povray-compare.sh: building inkgrid" >&2
  ./inkgrid.sh build >&2
fi

out=${OUT_DIR:-$(mktemp -d "${TMPDIR:-/tmp}/povray-compare.XXXXXX")}
mkdir -p "$out"
out=$(cd "$out" && pwd)
python3 tools/scene-to-pov.py "$scene" "$out/bench-bunny.pov"

# --- timing --------------------------------------------------------------------------------------
median() { sort -g | awk '{ v[NR] = $1 } END { if (NR == 0) print "-"; else if (NR % 2) print v[(NR + 1) / 2]; else printf "%.3f\n", (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

# Own reported times, from a run's stderr.
inkgrid_own() { sed -n 's/.* threads: \([0-9.]*\) s,.*/\1/p' "$1" | tail -1; }
povray_own() {  # parse + bounding + trace (+ photon / radiosity if any), in seconds
  tr '\r' '\n' <"$1" | sed -n 's/^ *\(Parse\|Bounding\|Photon\|Radiosity\|Trace\) Time:.*(\([0-9.]*\) seconds).*/\2/p' |
    awk '{ s += $1; n++ } END { if (n) printf "%.3f\n", s; else print "-" }'
}

# time_one NAME OWN_PARSER CMD...: one run, timed with bash's `time` (wall clock, and the CPU
# time, user + sys, of the command and its children); appended to $out/NAME.{wall,cpu,own}.
time_one() {
  local name=$1 own=$2
  shift 2
  local n=$(($(wc -l <"$out/$name.wall") + 1))
  local log="$out/$name.run$n.log" times TIMEFORMAT='%3R %3U %3S'
  if ! times=$({ time (cd "$out" && "$@" >"$log" 2>&1); } 2>&1); then
    echo "povray-compare.sh: $name failed (run $n); see $log:" >&2
    tr '\r' '\n' <"$log" | tail -n 20 >&2
    exit 1
  fi
  read -r wall user sys <<<"$times"
  echo "$wall" >>"$out/$name.wall"
  awk -v u="$user" -v s="$sys" 'BEGIN { printf "%.3f\n", u + s }' >>"$out/$name.cpu"
  "$own" "$log" >>"$out/$name.own"
  echo "  $name run $n: $wall s wall, $(tail -1 "$out/$name.cpu") s cpu, $(tail -1 "$out/$name.own") s own" >&2
}

names=(inkgrid-phong inkgrid-hatching povray-aa povray-2x)
for name in "${names[@]}"; do : >"$out/$name.wall"; : >"$out/$name.cpu"; : >"$out/$name.own"; done
load_before=$(cut -d' ' -f1-3 /proc/loadavg)
echo "povray-compare.sh: ${width}x${height}, $runs runs each (interleaved), output in $out" >&2
# The runs are interleaved (all four commands, then again), so that a burst of other load on
# the machine hits every tool rather than one.
for ((i = 1; i <= runs; i++)); do
  time_one inkgrid-phong inkgrid_own \
    "$inkgrid" render "$root/$scene" --spp 4 --threads 2 --pattern phong \
    --width "$width" --height "$height" -q -o "$out/inkgrid-phong.png"
  time_one inkgrid-hatching inkgrid_own \
    "$inkgrid" render "$root/$scene" --spp 4 --threads 2 \
    --width "$width" --height "$height" -q -o "$out/inkgrid-hatching.png"
  # POV-Ray runs inside $out: its default I/O restrictions allow writing to the current folder.
  time_one povray-aa povray_own \
    povray +I"$out/bench-bunny.pov" +O"$out/povray.png" +FN +W"$width" +H"$height" \
    +A0.0 +AM1 +R2 +J1.0 +WT2 -D
  time_one povray-2x povray_own \
    povray +I"$out/bench-bunny.pov" +O"$out/povray-2x.png" +FN +W$((2 * width)) +H$((2 * height)) \
    -A +WT2 -D
done
load_after=$(cut -d' ' -f1-3 /proc/loadavg)

# --- report --------------------------------------------------------------------------------------
base=$(median <"$out/inkgrid-phong.wall")
base_own=$(median <"$out/inkgrid-phong.own")
base_cpu=$(median <"$out/inkgrid-phong.cpu")
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (a == "-" || b == "-" || b == 0) print "-"; else printf "%.2fx\n", a / b }'; }
format='%-8s %-40s %6s %6s %6s %6s %6s %6s\n'
row() {  # NAME TOOL SETTINGS
  local wall own cpu
  wall=$(median <"$out/$1.wall")
  cpu=$(median <"$out/$1.cpu")
  own=$( (grep -v '^-$' "$out/$1.own" || true) | median)
  printf "$format" "$2" "$3" "$wall" "$(ratio "$wall" "$base")" "$own" "$(ratio "$own" "$base_own")" \
    "$cpu" "$(ratio "$cpu" "$base_cpu")"
}
echo
echo "bench-bunny.json at ${width}x${height}, 2 threads, median of $runs runs (seconds)"
printf "$format" tool settings wall ratio own ratio cpu ratio
printf "$format" ---- -------- ---- ----- --- ----- --- -----
row inkgrid-phong inkgrid "render --spp 4 --pattern phong"
row inkgrid-hatching inkgrid "render --spp 4 (the scene's crosshatch)"
row povray-aa POV-Ray "+A0.0 +AM1 +R2 +J1.0 (1+2x2 rays/px)"
row povray-2x POV-Ray "-A at $((2 * width))x$((2 * height)) (4 rays/output px)"
echo "wall: the whole command, start to exit, PNG written; own: the tool's reported time (inkgrid's"
echo "summary line; POV-Ray's parse + bounding + trace); cpu: user + sys of the whole command, the"
echo "least sensitive to other load; each ratio: to inkgrid phong's."
echo "load average (1, 5, 15 min) before: $load_before, after: $load_after, on $(nproc) cores:"
echo "other work on the machine slows the runs (and POV-Ray's longer ones more)."
echo
echo "images:"
echo "  inkgrid phong:    $out/inkgrid-phong.png"
echo "  inkgrid hatching: $out/inkgrid-hatching.png"
echo "  POV-Ray:          $out/povray.png"
echo "  POV-Ray 2x:       $out/povray-2x.png"
if command -v oiiotool >/dev/null; then
  oiiotool "$out/inkgrid-phong.png" "$out/povray.png" --mosaic 2x1 -o "$out/side.png" &&
    echo "  side by side:     $out/side.png (inkgrid phong | POV-Ray)"
  diff=$(oiiotool "$out/inkgrid-phong.png" "$out/povray.png" --diff 2>&1 || true)
  echo "  inkgrid phong vs POV-Ray: $(echo "$diff" | sed -n 's/^ *\(Mean error = [0-9.e-]*\).*/\1/p'), $(echo "$diff" | sed -n 's/^ *\(RMS error = [0-9.e-]*\).*/\1/p') (0..1 per channel, sRGB)"
fi
