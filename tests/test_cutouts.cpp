// Cut-outs: a material's coverage mask (CoverageMask) read from a file, and the holes it makes
// for camera rays, shadow rays and outline probes alike; and where a texture or a cut-out lies
// on a surface (scale and offset).
#include "renderer/coverage_mask.h"
#include "renderer/embree_scene.h"
#include "renderer/texture_error.h"

#include "render_helpers.h"
#include "scratch_dir.h"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <catch2/catch.hpp>

using namespace inkgrid;
using namespace inkgrid::test;

namespace {

namespace OIIO = OIIO_NAMESPACE;

/// Writes `codes` (width x height pixels of `channels`, the top row first) as an 8-bit file.
std::filesystem::path write_codes(const std::filesystem::path& path, int width, int height,
                                  int channels, const std::vector<std::uint8_t>& codes) {
    auto out = OIIO::ImageOutput::create(path.string());
    REQUIRE(out);
    OIIO::ImageSpec spec(width, height, channels, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:UnassociatedAlpha", 1); // the codes as given
    REQUIRE(out->open(path.string(), spec));
    REQUIRE(out->write_image(OIIO::TypeDesc::UINT8, codes.data()));
    REQUIRE(out->close());
    return path;
}

/// A 4 x 4 RGBA mask, opaque but for the middle 2 x 2 texels: a square hole over the middle
/// half of u and v, its corners rounded by the bilinear lookup.
std::filesystem::path square_hole(const ScratchDir& dir) {
    std::vector<std::uint8_t> codes;
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) {
            const bool hole = x >= 1 && x <= 2 && y >= 1 && y <= 2;
            codes.insert(codes.end(), {200, 40, 40, std::uint8_t(hole ? 0 : 255)});
        }
    return write_codes(dir.path() / "hole.png", 4, 4, 4, codes);
}

/// A card facing the camera, with a wall behind it: the card is 2 x 2 at z = 0, the wall at
/// z = -2, the light behind the camera so that the card's shadow falls on the wall around the
/// picture's middle. Drawn in the "phong" pattern, so that a pixel is its lit colour.
Scene card_scene(const std::string& material, const std::string& outline = "false") {
    return scene_from_json(R"({
      "camera": { "position": [0, 0, 5], "look_at": [0, 0, 0], "fov": 40 },
      "image": { "width": 64, "height": 64, "spp": 1, "jitter": false },
      "background": [1, 1, 1], "ambient": [0.1, 0.1, 0.1],
      "lights": [ { "type": "point", "position": [0, 0, 10], "intensity": 1 } ],
      "default_style": { "pattern": "phong" },
      "outline": )" + outline +
                           R"(,
      "objects": [
        { "name": "card", "type": "plane", "point": [0, 0, 0], "normal": [0, 0, 1],
          "size": [2, 2], "material": )" +
                           material + R"( },
        { "name": "wall", "type": "plane", "point": [0, 0, -2], "normal": [0, 0, 1],
          "size": [40, 40], "material": { "diffuse": [0.2, 0.6, 0.9] } }
      ]
    })");
}

std::string material_with(const std::filesystem::path& cutout, const std::string& more = "") {
    return R"({ "diffuse": [0.9, 0.3, 0.3], "cutout": { "file": ")" + cutout.string() + "\"" +
           more + " } }";
}

/// The pixel of `image` where world point `p` at z = 0 is seen (64 x 64, fov 40, at z = 5).
const float* pixel_at_card(const Image& image, float x, float y) {
    const float focal = 32.0f / std::tan(20.0f * 3.14159265f / 180.0f);
    const int px = int(std::floor(32.0f + x / 5.0f * focal));
    const int py = int(std::floor(32.0f - y / 5.0f * focal));
    return image.at(px, py);
}

/// Whether the object AOV `objects` of a card_scene() sees the wall, rather than the card, past
/// the card's point (x, y): the wall's colour is the one in the image's corner.
bool sees_wall(const Image& objects, float x, float y) {
    const float* seen = pixel_at_card(objects, x, y);
    const float* wall = objects.at(0, 0);
    return seen[0] == wall[0] && seen[1] == wall[1] && seen[2] == wall[2];
}

/// The mask of the file at `path`, read as a cut-out of no scene file.
CoverageMask read_mask(const std::string& path) {
    return CoverageMask::read({path, TextureFilter::coverage});
}

} // namespace

TEST_CASE("a coverage mask is bilinear between texel centres, repeating, v up", "[cutout]") {
    // Two rows: top 0 255, bottom 255 51.
    const CoverageMask mask(2, 2, {0, 255, 255, 51});
    CHECK(mask.at({0.25f, 0.75f}) == 0.0f);         // the top left texel's centre
    CHECK(mask.at({0.75f, 0.75f}) == 1.0f);         // top right
    CHECK(mask.at({0.75f, 0.25f}) == Approx(0.2f)); // bottom right
    CHECK(mask.at({0.5f, 0.75f}) == Approx(0.5f));  // between the top row's centres
    CHECK(mask.at({0.0f, 0.75f}) == Approx(0.5f));  // the same, across the wrap
    CHECK(mask.at({0.25f, 0.5f}) == Approx(0.5f));  // between the left column's centres
    CHECK(mask.at({0.5f, 0.5f}) == Approx((0.0f + 1.0f + 1.0f + 0.2f) / 4.0f));
    for (const glm::vec2 uv : {glm::vec2(0.1f, 0.9f), glm::vec2(0.6f, 0.3f)}) {
        CHECK(mask.at(uv + glm::vec2(1.0f, 0.0f)) == Approx(mask.at(uv)));
        CHECK(mask.at(uv + glm::vec2(-3.0f, 2.0f)) == Approx(mask.at(uv)));
        CHECK(mask.at(uv + glm::vec2(1024.0f, -2048.0f)) == Approx(mask.at(uv)).margin(1e-3));
    }
    CHECK_THROWS_AS(CoverageMask(2, 2, {0, 1, 2}), std::invalid_argument);
    CHECK_THROWS_AS(CoverageMask(0, 0, {}), std::invalid_argument);
}

TEST_CASE("a mask file's coverage is its alpha channel, else the mean of its channels",
          "[cutout]") {
    const ScratchDir dir("inkgrid-cutout-files");
    // 2 x 1 pixels: RGBA takes the alpha, whatever the colour.
    const CoverageMask rgba = read_mask(
        write_codes(dir.path() / "rgba.png", 2, 1, 4, {255, 255, 255, 0, 0, 0, 0, 255}).string());
    CHECK(rgba.at({0.25f, 0.5f}) == 0.0f);
    CHECK(rgba.at({0.75f, 0.5f}) == 1.0f);
    // Grey with alpha: the alpha.
    const CoverageMask grey_alpha =
        read_mask(write_codes(dir.path() / "ga.png", 2, 1, 2, {255, 102, 0, 255}).string());
    CHECK(grey_alpha.at({0.25f, 0.5f}) == Approx(0.4f));
    CHECK(grey_alpha.at({0.75f, 0.5f}) == 1.0f);
    // Grey: its codes as they are, not decoded from sRGB.
    const CoverageMask grey =
        read_mask(write_codes(dir.path() / "grey.png", 2, 1, 1, {128, 51}).string());
    CHECK(grey.at({0.25f, 0.5f}) == Approx(128.0f / 255.0f));
    CHECK(grey.at({0.75f, 0.5f}) == Approx(0.2f));
    // RGB: the mean of the three, rounded.
    const CoverageMask rgb = read_mask(
        write_codes(dir.path() / "rgb.png", 2, 1, 3, {255, 0, 0, 255, 255, 254}).string());
    CHECK(rgb.at({0.25f, 0.5f}) == Approx(85.0f / 255.0f));
    CHECK(rgb.at({0.75f, 0.5f}) == 1.0f);
    // A float file's alpha, clamped to 0..1.
    const auto exr = dir.path() / "alpha.exr";
    {
        auto out = OIIO::ImageOutput::create(exr.string());
        REQUIRE(out);
        OIIO::ImageSpec spec(2, 1, 4, OIIO::TypeDesc::FLOAT);
        REQUIRE(out->open(exr.string(), spec));
        const float pixels[] = {1, 1, 1, 0.25f, 1, 1, 1, 3.0f};
        REQUIRE(out->write_image(OIIO::TypeDesc::FLOAT, pixels));
        REQUIRE(out->close());
    }
    const CoverageMask floats = read_mask(exr.string());
    CHECK(floats.at({0.25f, 0.5f}) == Approx(64.0f / 255.0f));
    CHECK(floats.at({0.75f, 0.5f}) == 1.0f);
    CHECK_THROWS_AS(read_mask((dir.path() / "none.png").string()), TextureFileError);
    CHECK_THROWS_WITH(
        read_mask((dir.path() / "none.png").string()),
        Catch::StartsWith("texture " + (dir.path() / "none.png").string() + ": cannot open it: "));
}

TEST_CASE("camera rays and shadow rays pass a cut-out's holes, and only those",
          "[cutout][render]") {
    const ScratchDir dir("inkgrid-cutout-render");
    const auto hole = square_hole(dir);
    const Scene solid = card_scene(R"({ "diffuse": [0.9, 0.3, 0.3] })");
    const Scene cut = card_scene(material_with(hole));
    REQUIRE(cut.materials[cut.objects[0].material].cutout != kNoTexture);
    const RenderResult a = render_with(solid, {Aov::object});
    const RenderResult b = render_with(cut, {Aov::object});
    const Image& objects = *b.aov(Aov::object);
    CHECK(sees_wall(objects, 0.0f, 0.0f)); // the hole's middle
    CHECK(sees_wall(objects, 0.4f, -0.3f));
    CHECK_FALSE(sees_wall(objects, 0.75f, 0.0f)); // the card beside it
    CHECK_FALSE(sees_wall(objects, 0.0f, -0.8f));
    CHECK_FALSE(sees_wall(objects, -0.7f, 0.7f)); // the rounded corner's outside
    CHECK_FALSE(sees_wall(*a.aov(Aov::object), 0.0f, 0.0f));

    // Through the hole the camera sees the wall lit: the light passed the hole too. Near the
    // hole's edge it sees the wall in the card's shadow, which the light's hole (from farther
    // away) makes narrower, and which gets the ambient light alone.
    const float* lit = pixel_at_card(b.beauty, 0.0f, 0.0f);
    const float* dark = pixel_at_card(b.beauty, 0.47f, 0.0f);
    CHECK(sees_wall(objects, 0.47f, 0.0f));
    CHECK(lit[2] > 4.0f * dark[2]);
    CHECK(dark[2] == Approx(0.1f * 0.9f).margin(0.005f)); // ambient times the wall's blue

    // Where the card is solid, the image is the solid card's, bit for bit.
    for (const auto& [x, y] : {std::pair{0.75f, 0.0f}, {0.0f, -0.8f}, {-0.9f, 0.9f}})
        for (int c = 0; c < 3; ++c)
            CHECK(pixel_at_card(b.beauty, x, y)[c] == pixel_at_card(a.beauty, x, y)[c]);
}

TEST_CASE("a cut-out's threshold moves its edge, and its scale repeats it", "[cutout][render]") {
    const ScratchDir dir("inkgrid-cutout-threshold");
    // One row, left empty, right full: coverage rises from 0 to 1 between the texel centres
    // at u = 0.25 and 0.75 (and falls again across the wrap).
    const auto ramp = write_codes(dir.path() / "ramp.png", 2, 1, 1, {0, 255});
    const auto wall = [&](const std::string& more, float x) {
        const RenderResult r = render_with(card_scene(material_with(ramp, more)), {Aov::object});
        return sees_wall(*r.aov(Aov::object), x, 0.0f);
    };
    // u = (x + 1) / 2 on the card. Coverage at u: 0.25 -> 0, 0.5 -> 0.5, 0.75 -> 1.
    CHECK(wall("", -0.4f));      // u 0.3: coverage 0.1
    CHECK_FALSE(wall("", 0.1f)); // u 0.55: 0.6
    CHECK(wall(R"(, "threshold": 0.9)", 0.1f));
    CHECK_FALSE(wall(R"(, "threshold": 0.9)", 0.5f)); // u 0.75: 1
    CHECK_FALSE(wall(R"(, "threshold": 0)", -0.4f));
    // Twice across u: the hole at u 0.25 comes back at 0.125 and 0.625.
    CHECK(wall(R"(, "scale": [2, 1])", -0.75f));       // u 0.125
    CHECK(wall(R"(, "scale": [2, 1])", 0.25f));        // u 0.625
    CHECK_FALSE(wall(R"(, "scale": [2, 1])", -0.25f)); // u 0.375
    // Moved by half: u 0.3 reads 0.8, where the coverage is 0.9.
    CHECK_FALSE(wall(R"(, "offset": [0.5, 0])", -0.4f));
    CHECK(wall(R"(, "offset": [0.5, 0])", 0.5f)); // u 0.75 reads 0.25
}

TEST_CASE("a texture's offset moves it across the surface, after its scale", "[texture][render]") {
    const ScratchDir dir("inkgrid-texture-offset");
    // Black on the left half, white on the right (as codes, sRGB 0 and 255).
    const auto halves = write_codes(dir.path() / "halves.png", 2, 1, 1, {0, 255});
    const auto brightness = [&](const std::string& placement, float x) {
        Scene scene = card_scene(R"({ "diffuse": [1, 1, 1], "diffuse_texture": { "file": ")" +
                                 halves.string() + "\"" + placement + " } }");
        scene.ambient = glm::vec3(1.0f), scene.lights.clear(); // the texture's colour, unlit
        return pixel_at_card(render_with(scene, {}).beauty, x, 0.0f)[0];
    };
    // u = (x + 1) / 2; the texel centres at u 0.25 (black) and 0.75 (white).
    CHECK(brightness("", -0.5f) == Approx(0.0f).margin(0.1f));
    CHECK(brightness("", 0.5f) == Approx(1.0f).margin(0.1f));
    CHECK(brightness(R"(, "offset": [0.5, 0])", -0.5f) == Approx(1.0f).margin(0.1f));
    CHECK(brightness(R"(, "offset": [0.5, 0])", 0.5f) == Approx(0.0f).margin(0.1f));
    // Scaled twice, then moved by a quarter: u 0.25 reads 0.75, u 0.5 reads 1.25 (0.25).
    CHECK(brightness(R"(, "scale": [2, 1], "offset": [0.25, 0])", -0.5f) ==
          Approx(1.0f).margin(0.1f));
    CHECK(brightness(R"(, "scale": [2, 1], "offset": [0.25, 0])", 0.0f) ==
          Approx(0.0f).margin(0.1f));

    // Packets on one triangle and lanes on their own (and spheres) place it alike.
    for (const bool sphere : {false, true}) {
        Scene scene =
            card_scene(R"({ "diffuse": [1, 1, 1], "diffuse_texture": { "file": ")" +
                       halves.string() + R"(", "scale": [3, 2], "offset": [0.3, 0.6] } })");
        if (sphere) {
            scene.objects[0].kind = ShapeKind::sphere;
            scene.objects[0].sphere = {glm::vec3(0.0f), 1.0f};
        }
        RenderOptions lane_by_lane;
        lane_by_lane.shared_triangles = false;
        const Image shared = render(scene).beauty;
        CHECK(identical(shared, render(scene, lane_by_lane).beauty));
        scene.materials[scene.objects[0].material].uv_offset = glm::vec2(0.0f);
        CHECK(max_abs_difference(shared, render(scene).beauty) > 0.5f);
    }
}

TEST_CASE("a cut-out at threshold 0 draws the image without it, bit for bit", "[cutout][render]") {
    // Every hit then passes the filter: only the filter's cost differs.
    const ScratchDir dir("inkgrid-cutout-none");
    const auto hole = square_hole(dir);
    const std::string outline = R"({ "width": 2, "units": "pixels" })";
    const Scene solid = card_scene(R"({ "diffuse": [0.9, 0.3, 0.3] })", outline);
    const Scene filtered = card_scene(material_with(hole, R"(, "threshold": 0)"), outline);
    REQUIRE(filtered.materials[filtered.objects[0].material].cutout != kNoTexture);
    const RenderResult a = render_with(solid, {Aov::outline});
    const RenderResult b = render_with(filtered, {Aov::outline});
    CHECK(identical(a.beauty, b.beauty));
    CHECK(identical(*a.aov(Aov::outline), *b.aov(Aov::outline)));
    CHECK(a.stats.shadow_rays == b.stats.shadow_rays);
    CHECK(a.stats.probe_rays == b.stats.probe_rays);
}

TEST_CASE("outline probes see through a cut-out: its holes are outlined", "[cutout][outline]") {
    const ScratchDir dir("inkgrid-cutout-outline");
    const auto hole = square_hole(dir);
    const Scene scene =
        card_scene(material_with(hole), R"({ "width": 2, "units": "pixels", "crease": false })");
    const RenderResult r = render_with(scene, {Aov::outline});
    const Image& ink = *r.aov(Aov::outline);
    // The hole's edge at x = 0.5 (its middle row): ink there, none in the hole or on the card.
    float edge = 0.0f;
    for (const float x : {0.47f, 0.5f, 0.53f})
        edge = std::max(edge, pixel_at_card(ink, x, 0.0f)[0]);
    CHECK(edge > 0.5f);
    CHECK(pixel_at_card(ink, 0.0f, 0.0f)[0] == 0.0f);
    CHECK(pixel_at_card(ink, 0.75f, 0.0f)[0] == 0.0f);
}

TEST_CASE("a soft cut-out's coverage is the chance a sample stops there, times the opacity",
          "[cutout][opacity][render]") {
    // A flat card before a flat wall (pattern 00000000: each sample is its surface's colour),
    // under a uniform mask, at 16 samples a pixel.
    const ScratchDir dir("inkgrid-cutout-soft");
    const auto grey = write_codes(dir.path() / "grey.png", 2, 2, 1, {64, 64, 64, 64});
    const auto render_card = [&](const std::string& card) {
        return render_with(scene_from_json(R"({
          "camera": { "position": [0, 0, 4], "look_at": [0, 0, 0], "fov": 40 },
          "image": { "width": 48, "height": 48, "spp": 16 },
          "default_style": { "pattern": "flat" },
          "objects": [
            { "type": "plane", "point": [0, 0, 1], "normal": [0, 0, 1], "size": [1.2, 1.2], "material": )" +
                                           card + R"( },
            { "type": "plane", "point": [0, 0, -1], "normal": [0, 0, 1], "size": [20, 20], "material": { "diffuse": [0, 0.2, 1] } }
          ]
        })"),
                           {})
            .beauty;
    };
    const std::string file = std::string(1, '"').append(grey.string()).append(1, '"');
    const auto middle = [](const Image& image, int c) {
        double sum = 0;
        for (int y = 16; y < 32; ++y)
            for (int x = 16; x < 32; ++x) sum += image.at(x, y)[c];
        return sum / 256.0;
    };
    const double coverage = 64.0 / 255.0;
    const glm::dvec3 card(1, 0.8, 0), wall(0, 0.2, 1);
    const Image soft = render_card(R"({ "diffuse": [1, 0.8, 0], "cutout": { "file": )" + file +
                                   R"(, "soft": true } })");
    const Image faded =
        render_card(R"({ "diffuse": [1, 0.8, 0], "opacity": 0.5, "cutout": { "file": )" + file +
                    R"(, "soft": true } })");
    const Image held = render_card(R"({ "diffuse": [1, 0.8, 0], "cutout": )" + file + " }");
    for (int c = 0; c < 3; ++c) {
        INFO("channel " << c);
        CHECK(middle(soft, c) ==
              Approx(coverage * card[c] + (1 - coverage) * wall[c]).margin(0.01));
        CHECK(middle(faded, c) ==
              Approx(0.5 * coverage * card[c] + (1 - 0.5 * coverage) * wall[c]).margin(0.01));
        // Held to the threshold (0.5), a coverage of 0.25 is a hole.
        CHECK(middle(held, c) == Approx(wall[c]).margin(1e-6));
    }
}

TEST_CASE("a soft cut-out's outlines are those of its threshold at 0.5", "[cutout][outline]") {
    // The probes take a soft cut-out as there where its coverage is at least 0.5, as a cut-out
    // at the default threshold: the same lines, while its edge's samples stop in proportion.
    const ScratchDir dir("inkgrid-cutout-soft-outline");
    const auto hole = square_hole(dir);
    const std::string outline = R"({ "width": 2, "units": "pixels" })";
    const RenderResult held = render_with(card_scene(material_with(hole), outline), {Aov::outline});
    const RenderResult soft =
        render_with(card_scene(material_with(hole, R"(, "soft": true)"), outline), {Aov::outline});
    CHECK(identical(*held.aov(Aov::outline), *soft.aov(Aov::outline)));
    CHECK_FALSE(identical(held.beauty, soft.beauty));
}

TEST_CASE("a sphere's cut-out follows its texture coordinates", "[cutout][render]") {
    const ScratchDir dir("inkgrid-cutout-sphere");
    // Empty for u < 0.5, full beyond: u = 0.5 faces the camera (+z), so the half towards +x
    // (u above 0.5) stays and the half towards -x is gone, front and back.
    const auto half = write_codes(dir.path() / "half.png", 4, 1, 1, {0, 0, 255, 255});
    Scene scene = card_scene(R"({ "diffuse": [0.9, 0.3, 0.3] })");
    scene.objects[0].kind = ShapeKind::sphere;
    scene.objects[0].sphere = {glm::vec3(0.0f), 1.0f};
    scene.textures.push_back({half.string(), TextureFilter::coverage});
    scene.materials[scene.objects[0].material].cutout = std::int32_t(scene.textures.size() - 1);
    const RenderResult r = render_with(scene, {Aov::object});
    const Image& objects = *r.aov(Aov::object);
    CHECK_FALSE(sees_wall(objects, 0.5f, 0.0f));
    CHECK(sees_wall(objects, -0.5f, 0.0f));
}

TEST_CASE("a material whose cut-out is not a coverage texture is refused", "[cutout]") {
    Scene scene = card_scene(R"({ "diffuse": [0.9, 0.3, 0.3] })");
    scene.textures.push_back({"wallpaper.png", TextureFilter::mipmap});
    scene.materials[scene.objects[0].material].cutout = 0;
    CHECK_THROWS_WITH(render_with(scene, {}), Catch::Contains("is not a coverage texture"));
}
