#!/usr/bin/env bash
# loader-weights.sh: which shared libraries make the dynamic loader's work when PROGRAM starts,
# the figures behind the list in cmake/oiio_load_order.cmake. For each library: the symbol
# references bound to it, its place in the load order, and their product (a lookup walks the
# libraries before it), largest first.
#
#   tools/loader-weights.sh [PROGRAM]   PROGRAM defaults to build/apps/inkgrid (run as --version)
#
# Environment: TOP (rows printed, default 15).
set -euo pipefail
program=${1:-build/apps/inkgrid}
# Tricky: awk reads to the end where grep -m1 or head would stop early and, under pipefail, fail
# the pipeline with the writer's SIGPIPE.
scope=$(LD_DEBUG=scopes "$program" --version 2>&1 >/dev/null |
  awk '/scope 0:/ && !seen { sub(/.*scope 0: */, ""); print; seen = 1 }')
echo "    weight place references library"
LD_DEBUG=bindings "$program" --version 2>&1 >/dev/null | awk -v scope="$scope" '
  BEGIN { n = split(scope, libs, " "); for (i = 1; i <= n; ++i) if (!(libs[i] in place)) place[libs[i]] = i }
  /binding file / { for (i = 1; i <= NF; ++i) if ($i == "to") { count[$(i + 1)]++; break } }
  END {
    for (l in count) {
      printf "%10d %5d %10d %s\n", count[l] * place[l], place[l], count[l], l
      total += count[l] * place[l]; references += count[l]
    }
    printf "%10d %5s %10d %s\n", total, "-", references, "(all libraries)"
  }' |
  sort -rn | awk -v top="${TOP:-15}" 'NR <= top'
