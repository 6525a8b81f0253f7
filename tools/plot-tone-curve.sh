#!/usr/bin/env bash
# Regenerates docs/images/tone-curve.png: ink coverage against energy E for stepped and smooth
# tone, measured on a render by the tone test (tests/test_antialiasing.cpp), plotted by gnuplot.
#   bash tools/plot-tone-curve.sh
set -euo pipefail
cd "$(dirname "$0")/.."
command -v gnuplot >/dev/null || { echo "needs gnuplot: apt-get install gnuplot-nox" >&2; exit 1; }
./inkgrid.sh build >/dev/null
build/tests/test_render "tone: smooth tone*" >/dev/null
csv=build/tests/antialiasing/tone-curve.csv
gnuplot <<PLOT
set terminal pngcairo size 720,420 font "DejaVu Sans,11"
set output "docs/images/tone-curve.png"
set datafile separator ","
set datafile missing "nan"
set key top right
set grid
set xlabel "energy E = max(r, g, b) of the lit colour"
set ylabel "ink coverage (fraction drawn in shadow colour)"
set title "Tone reproduction: crosshatch, k = 4, coverage anti-aliasing"
set xrange [0:1]
set yrange [0:*]
plot "$csv" using 1:2 with linespoints lw 2 pt 7 ps 0.6 title "stepped (floor(kE), the report)", \
     "$csv" using 1:3 with linespoints lw 2 pt 5 ps 0.6 title "smooth (octave cross-fade)"
PLOT
echo "wrote docs/images/tone-curve.png" >&2
