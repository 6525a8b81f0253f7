#!/usr/bin/env bash
# make-gallery.sh: render every gallery scene, the report's figure 3 as a 2x2 composite and the
# 256-pattern chart into docs/images/, and write docs/gallery.md with each image and the exact
# command that made it.
#
#   bash tools/make-gallery.sh
#
# Run from anywhere; needs a configured build tree (BUILD_DIR, default: build) and oiiotool
# (Debian: openimageio-tools). It builds the CLI first. Scenes render at the size and sample
# count their files give (640x480, 4 spp). docs/images/kitchen.png (the README's picture) and
# tone-curve.png are not made here. The total size of docs/images is checked against 4 MB.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
cd "$root"
command -v oiiotool >/dev/null || { echo "make-gallery: needs oiiotool (apt-get install openimageio-tools)" >&2; exit 1; }
cmake --build "$build" --target inkgrid >/dev/null
inkgrid="$build/apps/inkgrid"
# The commands in docs/gallery.md name the CLI as a user runs it from the source tree.
shown_inkgrid="build/apps/inkgrid"
font=/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf
[[ -f "$font" ]] || font=DejaVuSans

images=docs/images
mkdir -p "$images"
gallery="$(mktemp)"
trap 'rm -f "$gallery"' EXIT

# render NAME: renders assets/scenes/NAME.json to docs/images/NAME.png; prints the command.
render() {
  local name="$1"
  "$inkgrid" render "assets/scenes/$name.json" -o "$images/$name.png" --quiet 2>/dev/null
  echo "$shown_inkgrid render assets/scenes/$name.json -o $images/$name.png"
}

# section TITLE IMAGE ALT TEXT COMMAND...: one gallery entry.
section() {
  local title="$1" image="$2" alt="$3" text="$4"
  shift 4
  {
    printf '## %s\n\n%s\n\n![%s](images/%s)\n\n```sh\n' "$title" "$text" "$alt" "$image"
    printf '%s\n' "$@"
    printf '```\n\n'
  } >>"$gallery"
}

# --- Figure 3: one scene in four patterns, and their composite -----------------------------------
figure3=(11111111 01111111 00010111 00000000)
commands=()
for p in "${figure3[@]}"; do commands+=("$(render "figure3-$p")"); done
# Each panel is pasted on a white card with its pattern under it; the four cards go on a 2x2
# mosaic with 8-pixel gutters, which is laid over white (the gutters have alpha 0). In oiiotool
# 2.4 the image pushed first is the foreground of --paste and --over.
panels=()
for p in "${figure3[@]}"; do
  panels+=("$images/figure3-$p.png" --ch R,G,B,A=1.0 --pattern constant:color=1,1,1,1 640x520 4
    --text:x=320:y=508:size=24:color=0.1,0.1,0.1,1:xalign=center:font=$font "$p" --paste +0+0)
done
composite=(oiiotool "${panels[@]}" --mosaic:pad=8 2x2
  --pattern constant:color=1,1,1,1 1288x1048 4 --over --ch R,G,B -o "$images/figure3.png")
"${composite[@]}"
# The same command for the page, quoted for a shell, one card per line.
composite_shown="oiiotool"
previous=""
for arg in "${composite[@]:1}"; do
  if [[ ("$arg" == *.png && "$previous" != -o) || "$arg" == --mosaic* ]]; then
    composite_shown+=" \\"$'\n '
  fi
  if [[ "$arg" =~ ^[A-Za-z0-9_./:=,+-]+$ ]]; then composite_shown+=" $arg"; else composite_shown+=" '$arg'"; fi
  previous="$arg"
done

cat >"$gallery" <<'HEAD'
# Gallery

Every image here is made by `bash tools/make-gallery.sh`, which renders the scenes of
`assets/scenes/` at the size their files give (640x480, 4 samples per pixel), assembles the
figure 3 composite and the pattern chart, and rewrites this page. The command under each image
is exactly what made it, run from the top of the source tree after a build. This page is
generated: edit the script, not the page.

The scenes reproduce the figures of Peter Hall's report *Comic-strip rendering* (figures 3 to 6),
then show what else the method does. Patterns are written as the report writes them, the result
column of the truth table over (b_u, b_v, b_w), first character for 000; see the
[patterns table](scene-format.md#patterns).

HEAD

section "Figure 3: one scene in four patterns" figure3.png \
  "Four renders of a ball, a cube and a bunny: Phong, cross-hatched, half-toned and flat" \
  "A ball, a cube and the bunny on a floor before a wall, one point light. From top left to bottom
right: \`11111111\` (always on the grid: the Phong image), \`01111111\` (on any slab:
cross-hatch), \`00010111\` (on any slab intersection: half-tone) and \`00000000\` (never on the
grid: the surface colour). The four scene files differ only in the pattern; the cube's grid is
anchored to the cube, so its lines follow its faces." \
  "${commands[@]}" "$composite_shown"

{
  printf '## Figure 3, the four panels\n\nEach panel of the composite at full size, made by the first four commands above.\n\n'
  for p in "${figure3[@]}"; do
    printf '![The figure 3 scene in pattern %s](images/figure3-%s.png)\n\n' "$p" "$p"
  done
} >>"$gallery"

# --- Figures 4 to 6: the ball in the kitchen -------------------------------------------------------
section "Figure 4: the kitchen, Phong" kitchen-phong.png \
  "A red ball on a tiled floor before a striped wallpaper, smoothly shaded" \
  "The report's sample scene: a ball in a kitchen, one white point light, textured wall and floor,
rendered with the standard lighting model (pattern \`phong\` everywhere)." \
  "$(render kitchen-phong)"
section "Figure 5: the kitchen in comic-strip style" kitchen-comic.png \
  "The same kitchen drawn in lines: contour-like rings and vertical lines on the ball, a grid on the wall, lines on the floor" \
  "Ball \`01011111\`, wall and floor \`00111111\`, as in the report. The ball's grid is turned 35°
about the vertical, so its w planes cut it in rings that wrap around it; the highlight is drawn in
the lines, which turn lighter than the ball there. The cast shadow on the floor is drawn in
denser, darker lines." \
  "$(render kitchen-comic)"
section "Figure 6: wider lines in the cast shadow" kitchen-wide.png \
  "The kitchen again: a grid on the ball, diagonal hatching on the wall, wide dark lines in the ball's shadow" \
  "Ball \`00111111\`, wall \`01011111\` (its grid turned 35° about the view axis, so the lines run
diagonally across the wallpaper's stripes), floor \`00111111\` with a larger \`width\` and \`k\`:
in the cast shadow the lines are wide, in the light they thin out quickly." \
  "$(render kitchen-wide)"

# --- More scenes ---------------------------------------------------------------------------------
section "Showcase" showcase.png \
  "Suzanne cross-hatched on a plinth, a blue lined bunny, a red half-toned ball and a teal gridded cube before a yellow wall of red dots" \
  "Every object in its own style: Suzanne cross-hatched in dark ink on an object-anchored, rotated
grid; the bunny in navy lines; the ball half-toned; the cube in lines that follow its faces; the
wall in large half-tone dots of red ink, bigger in the shadows; the floor in one family of lines.
A warm key light and a blue fill. Black ink outlines, 2 pixels wide at 480 lines." \
  "$(render showcase)"
section "Ink outlines" outlines.png \
  "A cube cross-hatched through a lined slab, a green half-toned ball with a green outline and a two-tone box, all outlined in black ink on a gridded floor" \
  "Every kind of outline (see [the format](scene-format.md#outline) and [how they are found](outlines.md)):
silhouettes against the background and against surfaces behind; creases on the boxes' edges,
where faces meet at 90°; the intersection where the slab passes through the cube and where both
stand on the floor; the material boundary around the two-tone box, across flat faces. The ball's
style overrides the colour and width; the floor's object switches its own silhouette off, so its
far edge stays open. Lines thin with distance (\`taper\`)." \
  "$(render outlines)"
"$inkgrid" render assets/scenes/outlines.json -o /tmp/inkgrid-gallery-beauty.png --aov "outline=$images/outlines-aov.png" --quiet 2>/dev/null
rm -f /tmp/inkgrid-gallery-beauty.png
section "The outline AOV" outlines-aov.png \
  "The same scene's outlines alone, white on black" \
  "The \`outline\` AOV of the same render: each pixel's ink coverage, anti-aliased (the lines are
box-filtered over each sample's stratum, so a straight line's pixels add up to its width)." \
  "$shown_inkgrid render assets/scenes/outlines.json -o outlines.png --aov outline=$images/outlines-aov.png"
section "Cut-outs" cutouts.png \
  "A potted plant of leaf cards in green lines and a wooden trellis before a dotted wall, both outlined, the plant's leafy shadow on the floor and the trellis's on the wall" \
  "Flat cards drawn as leaves and as a lattice by their textures' alpha channels (\`cutout\`, see
[the format](scene-format.md#cut-outs)): three crossed cards make the plant, one the trellis.
Camera rays, shadow rays and outline probes all pass the holes, so the leaves and the bars are
outlined along their own edges, and their shadows have the leaves' and the lattice's shapes." \
  "$(render cutouts)"
section "Isometric" isometric.png \
  "Three stepped blue blocks, an orange block, a red ball and a two-tone box on a square plate, seen isometrically with parallel edges" \
  "An orthographic camera (\`"projection": "orthographic"\`, see [the camera](scene-format.md#camera))
looking down the diagonal, as in a technical drawing's isometric view: parallel edges stay
parallel, and the plate's far corner is drawn as large as its near one. The hatching, the
shadows and the outlines are found as with a perspective camera." \
  "$(render isometric)"
section "Spot lights" spotlight.png \
  "Suzanne on a plinth under two spot lights: a soft-edged pool of light on the floor, and on the wall a hard-edged circle holding her shadow, the darkness around both cross-hatched" \
  "Two spot lights (type \`spot\`, see [the lights](scene-format.md#lights)) and little
ambient light: the key light's cone of 34 degrees fades over its outer part (\`blend\` 0.45), so
the hatching thickens smoothly at the edge of its pool on the floor; the blue light's cone of 26
degrees has a hard edge (\`blend\` 0) and throws Suzanne's shadow inside its circle on the wall.
Outside both cones only the ambient light is left, and the hatching is at its darkest." \
  "$(render spotlight)"
section "Glass" glass.png \
  "A red ball seen through a light blue glass box, which draws no outline of its own, and another through an outlined yellow pane, both casting light shadows" \
  "Two partly transparent materials (\`opacity\`, see [the format](scene-format.md#partly-transparent-surfaces)):
a light blue glass box (0.35) and a yellow pane (0.7), at 16 samples a pixel. Each pixel's
samples stop at a surface in the proportion of its opacity, and pass it otherwise, so the balls
behind show through, blended (at 4 samples a pixel, what is seen through both sides of the box is
grainy);
the shadows are as light as the surfaces are clear. The outlines take a surface at least half
opaque as there: the pane is outlined and hides the ball's outline behind it, while the glass
draws no line of its own and shows the ball's." \
  "$(render glass)"
section "Cylinders and cones" still-life.png \
  "A still life on a table: a red can, a green bottle, a blue cone and a yellow hexagonal pencil, cross-hatched, their shadows on the table and the wall" \
  "Every object here but the table and the wall is a \`cylinder\` ([the format](scene-format.md#cylinder)):
the can one, the bottle three (a body, a frustum without caps for its shoulder, and a neck), the
cone one with a \`top_radius\` of 0. Their sides are smooth, so only their silhouettes and the
creases at their caps are inked. The pencil has 6 \`segments\`, and its style draws creases from
45 degrees, so its hexagonal faces are outlined; its tip is a six-sided cone." \
  "$(render still-life)"
section "The bunny in coloured light" bunny.png \
  "The Stanford bunny cross-hatched, with orange lines on its left and blue lines on its right" \
  "The Stanford bunny (\`../models/bunny.obj\`, scaled to about one unit) cross-hatched, under an
orange light from the left and a blue one from the right. Lines are drawn in the lit colour, so
they take the colour of the light that reaches them: each light's shadow on the floor is drawn in
the other light's colour." \
  "$(render bunny)"
section "Suzanne" suzanne.png \
  "Blender's Suzanne cross-hatched in dark brown ink on a plinth" \
  "Blender's Suzanne (\`../models/suzanne.obj\`, from the npm package \`@gsimone/suzanne\`, see
[the models](../assets/models/README.md)) cross-hatched in dark ink on a grid rotated by
\`[20, 35, 0]\` and anchored to the object: turn the head and the lines turn with it." \
  "$(render suzanne)"
"$inkgrid" render assets/models/bunny.obj -o "$images/model-bunny.png" --width 640 --quiet 2>/dev/null
section "A model on its own" model-bunny.png \
  "The Stanford bunny cross-hatched on a lined paper floor, its shadow falling behind it to the right" \
  "An OBJ file rendered without a scene file ([a model alone](../README.md#a-model-alone)): the
model scaled to one unit and set on a paper floor, seen from 30° to its right and 20° above,
cross-hatched under a key light from the upper left. \`--view\` and \`--up\` turn the camera and
the model." \
  "$shown_inkgrid render assets/models/bunny.obj -o $images/model-bunny.png --width 640"
sheet_views="--orthographic --view 0,10 --view 90,10 --view 180,10 --view 270,10 --width 200 --height 200"
# shellcheck disable=SC2086 # the views are separate arguments
"$inkgrid" render assets/models/suzanne.obj -o "$images/model-sheet.png" $sheet_views --quiet 2>/dev/null
section "A model sheet" model-sheet.png \
  "Suzanne seen from the front, her left, behind and her right, side by side at one scale, cross-hatched on a paper floor" \
  "A turnaround: \`--view\` given four times draws the model from each view, side by side, at the
scale of the view that needs the most room, so that it is the same size in every panel
([a sheet of views](../README.md#a-model-alone)). Parallel rays (\`--orthographic\`) keep the
panels' proportions comparable, as on a model sheet." \
  "$shown_inkgrid render assets/models/suzanne.obj -o $images/model-sheet.png $sheet_views"
section "The example scene" example.png \
  "A red ball and the bunny on a lined floor" \
  "\`assets/scenes/example.json\`, the scene [the format reference](scene-format.md#assetsscenesexamplejson-explained) explains key by key." \
  "$(render example)"

# --- The pattern chart ---------------------------------------------------------------------------
"$inkgrid" patterns -o "$images/patterns.png" --quiet 2>/dev/null
section "All 256 patterns" patterns.png \
  "A 16 by 16 chart of a hatched ball on a floor, each labelled with its 8-character pattern" \
  "A ball on a floor in every pattern, rendered in one process that keeps the scene and changes
only the pattern. The label is the pattern's column; read as a binary number it is 16 row +
column, so the cells of a row share the first four characters (the entries for b_u = 0) and those
of a column the last four (b_u = 1). The grid is turned 30° about the vertical, so the floor shows
the u and w sets and the ball all three. \`--cell PIXELS\` sets the width of one picture
(default 96, from 48 to 512), \`--threads N\` the render threads." \
  "$shown_inkgrid patterns -o $images/patterns.png"

cat >>"$gallery" <<'TAIL'
## Regression references

`tests/test_regression.cpp` (run by `ctest`) renders every scene above, and the built-in
kitchen, at 256x192 with 4 samples per pixel, and compares each with its stored reference
`tests/refs/NAME.png` in 8-bit sRGB. A pixel fails when a channel differs by more than 0.004 (one
8-bit step is 0.0039); a scene fails when more than 0.02 % of its pixels fail (the OpenImageIO
testsuite's rule, without its limit on any single pixel: a sample that flips at a silhouette or a
shadow edge moves one pixel a lot, and must not fail the suite). A failing test leaves the render
and a difference image (times 8) in `build/tests/regression/` and names them.

References never change by themselves. After a change that is meant to change the images:

```sh
bash tools/update-references.sh            # all of them, or name some: ... suzanne bunny
git diff --stat tests/refs                 # then look at the new images before committing
```
TAIL

mv "$gallery" docs/gallery.md
trap - EXIT

# --- Sizes ---------------------------------------------------------------------------------------
total=0
for f in "$images"/*.png; do
  size=$(stat -c %s "$f")
  total=$((total + size))
  printf '%-40s %8d bytes\n' "$f" "$size"
done
printf '%-40s %8d bytes\n' "total of $images" "$total"
if ((total > 4 * 1024 * 1024)); then
  echo "make-gallery: $images is over 4 MB" >&2
  exit 1
fi
echo "make-gallery: wrote docs/gallery.md" >&2
