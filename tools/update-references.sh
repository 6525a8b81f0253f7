#!/usr/bin/env bash
# update-references.sh: regenerate the image-regression references tests/refs/NAME.png on purpose.
#
#   bash tools/update-references.sh            # every scene the regression test checks
#   bash tools/update-references.sh suzanne    # only some (names of assets/scenes/NAME.json, or
#                                              # model-NAME for assets/models/NAME.obj alone)
#
# The test (tests/test_regression.cpp) never writes references: when a change to the renderer or
# to a scene is intended, run this, LOOK at the new images (and at `git diff --stat tests/refs`),
# and commit them with the change. The scene list is read from the test's check_scene("NAME")
# calls, so the two cannot drift apart; the render settings below must match its kWidth, kHeight
# and kSpp. Renders go through the CLI, which loads, renders and writes the PNG exactly as the test
# does in-process. BUILD_DIR (default: build) is the configured CMake build tree.
set -euo pipefail

WIDTH=256
HEIGHT=192
SPP=4

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
cd "$root"
cmake --build "$build" --target inkgrid test_render >/dev/null

mapfile -t known < <(grep -o 'check_scene("[^"]*")' tests/test_regression.cpp | sed 's/.*("\(.*\)")/\1/')
if (($# > 0)); then
  names=("$@")
  for name in "${names[@]}"; do
    if ! printf '%s\n' "${known[@]}" | grep -qx -- "$name"; then
      echo "update-references: \"$name\" is not checked by tests/test_regression.cpp (it checks: ${known[*]})" >&2
      exit 2
    fi
  done
else
  names=("${known[@]}")
fi

mkdir -p tests/refs
for name in "${names[@]}"; do
  # "model-NAME" is assets/models/NAME.obj rendered alone, as 'inkgrid render NAME.obj' does.
  source="assets/scenes/$name.json"
  [[ "$name" == model-* ]] && source="assets/models/${name#model-}.obj"
  "$build/apps/inkgrid" render "$source" -o "tests/refs/$name.png" \
    --width "$WIDTH" --height "$HEIGHT" --spp "$SPP" --threads 2 --quiet 2>/dev/null
  printf '%-20s %6d bytes\n' "$name" "$(stat -c %s "tests/refs/$name.png")"
done

# The fresh references must pass the test they are for.
filter=""
for name in "${names[@]}"; do filter+="${filter:+,}regression: $name"; done
"$build/tests/test_render" --warn NoTests "$filter" >/dev/null
echo "update-references: wrote ${#names[@]} reference(s) to tests/refs; the regression test passes" >&2
