// Anti-aliasing and tone, measured: convergence to a supersampled ground truth, tone
// reproduction, on-screen width constancy, texture filtering, and the exactness invariants for
// every mode.
#include "image_compare.h"
#include "render_helpers.h"

#include "hatch/pattern.h"
#include "io/image_file.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <catch2/catch.hpp>

using namespace inkgrid;
using namespace inkgrid::test;

namespace {

const std::filesystem::path kOut = std::filesystem::path(INKGRID_BINARY_DIR) / "antialiasing";

/// A hatched floor receding to the horizon, black lines on white: ink is 1 - brightness.
Scene receding_floor(const char* antialias, int spp) {
    Scene scene = scene_from_json(std::string(R"({
      "camera": { "position": [0, 1, 2], "look_at": [0, 0, -3], "fov": 50 },
      "image": { "width": 96, "height": 64, "spp": 4 },
      "ambient": [0, 0, 0],
      "lights": [ { "type": "directional", "direction": [0, -1, 0], "intensity": 0.5 } ],
      "objects": [ { "type": "plane", "normal": [0, 1, 0], "size": [400, 400],
        "style": { "pattern": "crosshatch", "gap": 0.15, "width": 0.02, "k": 0,
                   "grid": { "rotate": [0, 25, 0] },
                   "shadow_color": [0, 0, 0], "surface_color": [1, 1, 1], "antialias": ")") +
                                  antialias + R"(" } } ]
    })");
    scene.image.spp = spp;
    return scene;
}

/// A checkerboard texture written into the build tree.
std::filesystem::path checker_texture() {
    const auto path = kOut / "checker.png";
    Image image(64, 64, 3);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            const float v = ((x / 8 + y / 8) % 2) ? 0.9f : 0.05f;
            for (int c = 0; c < 3; ++c) image.at(x, y)[c] = v;
        }
    write_image(path, image, ImageKind::color);
    return path;
}

Scene textured_floor(const std::string& texture, const char* filter, int spp) {
    Scene scene =
        scene_from_json(R"({
      "camera": { "position": [0, 1, 2], "look_at": [0, 0.55, -4], "fov": 50 },
      "image": { "width": 96, "height": 64, "spp": 4 },
      "ambient": [1, 1, 1], "lights": [],
      "materials": { "checker": { "diffuse": [1, 1, 1], "diffuse_texture": { "file": ")" +
                        texture + R"(", "filter": ")" + filter + R"(", "scale": [60, 60] } } },
      "objects": [ { "type": "plane", "normal": [0, 1, 0], "size": [400, 400], "material": "checker",
                     "style": { "pattern": "flat" } } ]
    })");
    scene.image.spp = spp;
    scene.image.jitter = spp > 1; // one sample: the pixel centre, with the pixel's footprint
    return scene;
}

double rmse(const Image& a, const Image& b) {
    return compare_images(a, b).rmse;
}

void save(const Image& image, const std::string& name) {
    std::filesystem::create_directories(kOut);
    write_image(kOut / name, image, ImageKind::color);
}

} // namespace

TEST_CASE("coverage at 4 spp converges closer to the 1024-spp truth than the paper blend and than "
          "point sampling at 16 spp",
          "[antialias][render]") {
    std::filesystem::create_directories(kOut);
    const Image truth = render_with(receding_floor("none", 1024), {}).beauty;
    const Image coverage = render_with(receding_floor("coverage", 4), {}).beauty;
    const Image paper = render_with(receding_floor("paper", 4), {}).beauty;
    const Image none4 = render_with(receding_floor("none", 4), {}).beauty;
    const Image none16 = render_with(receding_floor("none", 16), {}).beauty;
    save(truth, "floor-truth-1024spp.png");
    save(coverage, "floor-coverage-4spp.png");
    save(paper, "floor-paper-4spp.png");
    save(none16, "floor-none-16spp.png");
    const Comparison c = compare_images(coverage, truth), p = compare_images(paper, truth);
    const Comparison n4 = compare_images(none4, truth), n16 = compare_images(none16, truth);
    WARN("hatched floor against 1024 spp: coverage@4 " << describe(c) << "; paper@4 " << describe(p)
                                                       << "; none@4 " << describe(n4)
                                                       << "; none@16 " << describe(n16));
    CHECK(c.rmse < p.rmse);
    CHECK(c.rmse < n16.rmse);
    CHECK(c.rmse < n4.rmse);
    // Threshold 0.025 (measured 0.017): well under half of point sampling's error at 16 spp
    // (0.066 here), so coverage at 4 spp must beat four times the samples by a wide margin. What
    // remains is the linearised footprint far away and line crossings, where the coverage of
    // two slab sets inside one footprint is not quite independent.
    CHECK(c.rmse < 0.025);
}

TEST_CASE("filtered textures on a receding checker floor converge to the supersampled truth",
          "[antialias][texture][render]") {
    std::filesystem::create_directories(kOut);
    const std::string texture = checker_texture().string();
    const Image truth = render_with(textured_floor(texture, "mipmap", 1024), {}).beauty;
    const Image mip4 = render_with(textured_floor(texture, "mipmap", 4), {}).beauty;
    const Image sat4 = render_with(textured_floor(texture, "sat", 4), {}).beauty;
    const Image mip1 = render_with(textured_floor(texture, "mipmap", 1), {}).beauty;
    const Image sat1 = render_with(textured_floor(texture, "sat", 1), {}).beauty;
    const Image oiio4 = render_with(textured_floor(texture, "oiio", 4), {}).beauty;
    const Image oiio1 = render_with(textured_floor(texture, "oiio", 1), {}).beauty;
    save(truth, "checker-truth-1024spp.png");
    save(mip1, "checker-mipmap-1spp.png");
    save(sat1, "checker-sat-1spp.png");
    WARN("checker floor against 1024 spp: mipmap@4 "
         << describe(compare_images(mip4, truth)) << "; sat@4 "
         << describe(compare_images(sat4, truth)) << "; mipmap@1 "
         << describe(compare_images(mip1, truth)) << "; sat@1 "
         << describe(compare_images(sat1, truth)) << "; oiio@4 "
         << describe(compare_images(oiio4, truth)) << "; oiio@1 "
         << describe(compare_images(oiio1, truth)));
    // No shimmer: one filtered sample per pixel is already close to the 1024-spp truth
    // (measured: MIP pyramid 0.017, SAT 0.043, TextureSystem 0.090). What remains is the filters'
    // extra blur (all are wider than the pixel's box), not aliasing, which would cost several
    // times more near the horizon. The TextureSystem is furthest: it averages the file's sRGB
    // codes and decodes the average, which darkens a contrasty checker wherever it is filtered.
    CHECK(rmse(mip1, truth) < 0.025);
    CHECK(rmse(sat1, truth) < 0.06);
    CHECK(rmse(oiio1, truth) < 0.11);
    CHECK(rmse(mip4, truth) < 0.02);
    CHECK(rmse(sat4, truth) < 0.03);
    CHECK(rmse(oiio4, truth) < 0.085);
}

TEST_CASE("constant patterns stay exact in every anti-aliasing and tone mode",
          "[antialias][invariant]") {
    for (auto antialias :
         {hatch::Antialias::coverage, hatch::Antialias::paper, hatch::Antialias::none})
        for (auto tone : {hatch::Tone::stepped, hatch::Tone::smooth}) {
            for (const char* pattern : {"11111111", "00000000"}) {
                Scene scene = small_kitchen(64, 48, 4);
                for (Style& s : scene.styles) {
                    s.hatch.antialias = antialias;
                    s.hatch.tone = tone;
                    s.hatch.pattern = *hatch::parse_pattern(pattern);
                }
                const RenderResult r = render_with(scene, {Aov::phong, Aov::surface});
                const Image& expected = *r.aov(pattern[0] == '1' ? Aov::phong : Aov::surface);
                INFO("pattern " << pattern << ", mode " << int(antialias) << ", tone "
                                << int(tone));
                CHECK(std::memcmp(r.beauty.pixels.data(), expected.pixels.data(),
                                  expected.pixels.size() * sizeof(float)) == 0);
            }
        }
}

namespace {

/// A horizontal ramp from 0 (left) to 1 (right), linear float, written into the build tree.
std::filesystem::path ramp_texture() {
    const auto path = kOut / "ramp.exr";
    Image image(1024, 4, 3);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 1024; ++x)
            for (int c = 0; c < 3; ++c) image.at(x, y)[c] = (float(x) + 0.5f) / 1024.0f;
    std::filesystem::create_directories(kOut);
    write_image(path, image, ImageKind::data);
    return path;
}

/// Mean ink in `bins` bins of E over a plane whose diffuse colour is a ramp from 0 to 1 under a
/// white light falling straight on it, so E runs evenly from 0 to 1 across the view. Each bin
/// averages many rows of crossing lines: the ink blurred over far more than one grid gap.
std::vector<double> tone_curve(const char* tone, int bins) {
    const Scene scene = scene_from_json(std::string(R"({
      "camera": { "position": [0, 0, 3], "look_at": [0, 0, 0], "fov": 40 },
      "image": { "width": 480, "height": 240, "spp": 4 },
      "ambient": [0, 0, 0],
      "lights": [ { "type": "directional", "direction": [0, 0, -1] } ],
      "materials": { "ramp": { "diffuse": [1, 1, 1], "diffuse_texture": ")") +
                                        ramp_texture().string() + R"(" } },
      "objects": [ { "type": "plane", "normal": [0, 0, 1], "size": [4.4, 2.2], "material": "ramp",
        "style": { "pattern": "crosshatch", "gap": 0.01, "width": 0.004, "k": 4, "tone": ")" +
                                        tone + R"(", "grid": { "rotate": [0, 0, 35] } } } ]
    })");
    const RenderResult r = render_with(scene, {Aov::ink, Aov::energy});
    std::vector<double> sum(bins, 0.0), count(bins, 0.0);
    const Image& ink = *r.aov(Aov::ink);
    const Image& energy = *r.aov(Aov::energy);
    for (std::size_t i = 0; i < ink.pixels.size(); ++i) {
        const int bin = std::min(bins - 1, int(energy.pixels[i] * bins));
        sum[bin] += ink.pixels[i];
        count[bin] += 1;
    }
    std::vector<double> curve(bins);
    for (int b = 0; b < bins; ++b) curve[b] = count[b] >= 200 ? sum[b] / count[b] : std::nan("");
    return curve;
}

} // namespace

TEST_CASE("tone: smooth tone falls monotonically with E, without the stepped mode's jumps",
          "[tone][render]") {
    constexpr int kBins = 40;
    const std::vector<double> stepped = tone_curve("stepped", kBins);
    const std::vector<double> smooth = tone_curve("smooth", kBins);
    std::filesystem::create_directories(kOut);
    std::ofstream csv(kOut / "tone-curve.csv");
    csv << "energy,stepped,smooth\n";
    double stepped_jump = 0, smooth_jump = 0;
    int compared = 0;
    for (int b = 0; b < kBins; ++b) {
        csv << (b + 0.5) / kBins << "," << stepped[b] << "," << smooth[b] << "\n";
        if (b == 0 || std::isnan(smooth[b]) || std::isnan(smooth[b - 1])) continue;
        ++compared;
        // Monotone: allow sampling noise of 0.005 in a bin's mean.
        CHECK(smooth[b] <= smooth[b - 1] + 0.005);
        smooth_jump = std::max(smooth_jump, smooth[b - 1] - smooth[b]);
        stepped_jump = std::max(stepped_jump, stepped[b - 1] - stepped[b]);
    }
    INFO("largest drop between neighbouring E bins: stepped " << stepped_jump << ", smooth "
                                                              << smooth_jump);
    WARN("tone curve (build/tests/antialiasing/tone-curve.csv): largest drop between neighbouring "
         "bins "
         << "stepped " << stepped_jump << ", smooth " << smooth_jump);
    CHECK(compared > 25);
    CHECK(smooth_jump < 0.3 * stepped_jump);
}

namespace {

/// Mean on-screen width (pixels) of the vertical lines crossing row `y` between columns x0..x1.
double line_width_on_screen(const Image& ink, int y, int x0, int x1) {
    double total = 0;
    int runs = 0;
    bool inside = false;
    for (int x = x0; x < x1; ++x) {
        const float v = ink.at(x, y)[0];
        total += v;
        if (v > 0.05f && !inside) ++runs;
        inside = v > 0.05f;
    }
    return runs ? total / runs : 0.0;
}

/// Two walls facing the camera, one at depth 2 (left half of the view) and one at depth 6 (right).
Scene two_depths(const char* units, double width) {
    return scene_from_json(std::string(R"({
      "camera": { "position": [0, 0, 0], "look_at": [0, 0, -1], "fov": 40 },
      "image": { "width": 320, "height": 160, "spp": 4 },
      "ambient": [0.3, 0.3, 0.3], "lights": [],
      "styles": { "lines": { "pattern": "lines-u", "gap": 0.25, "k": 0, "width_units": ")") +
                           units + R"(", "width": )" + std::to_string(width) + R"( } },
      "objects": [
        { "type": "plane", "point": [-1, 0, -2], "normal": [0, 0, 1], "size": [2, 2], "style": "lines" },
        { "type": "plane", "point": [3, 0, -6], "normal": [0, 0, 1], "size": [6, 6], "style": "lines" } ]
    })");
}

} // namespace

TEST_CASE("width in pixels: a line is as wide on screen near and far", "[antialias][render]") {
    const RenderResult px = render_with(two_depths("pixels", 1.5), {Aov::ink});
    const double near_px = line_width_on_screen(*px.aov(Aov::ink), 80, 10, 150);
    const double far_px = line_width_on_screen(*px.aov(Aov::ink), 80, 170, 310);
    INFO("pixels: near " << near_px << ", far " << far_px);
    CHECK(near_px == Approx(3.0).epsilon(0.15)); // half-width 1.5 px: 3 px across
    CHECK(std::abs(near_px - far_px) < 0.15 * near_px);

    // The same measurement sees world-unit widths shrink with distance (three times farther).
    const RenderResult world = render_with(two_depths("world", 0.02), {Aov::ink});
    const double near_w = line_width_on_screen(*world.aov(Aov::ink), 80, 10, 150);
    const double far_w = line_width_on_screen(*world.aov(Aov::ink), 80, 170, 310);
    INFO("world: near " << near_w << ", far " << far_w);
    CHECK(near_w > 2.0 * far_w);
}

TEST_CASE("a sphere under a constant texture renders as the untextured sphere of its colour, with "
          "every filter",
          "[antialias][texture][render]") {
    // Magenta decodes from sRGB to linear exactly, so the texture scales the diffuse colour by
    // exactly (1, 0, 1).
    std::filesystem::create_directories(kOut);
    const auto path = kOut / "magenta.png";
    Image texture(8, 4, 3);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 8; ++x)
            texture.at(x, y)[0] = 1, texture.at(x, y)[1] = 0, texture.at(x, y)[2] = 1;
    write_image(path, texture, ImageKind::color);
    const auto sphere_scene = [&](const std::string& material, const char* pattern) {
        return scene_from_json(R"({
          "camera": { "position": [0, 0.3, 3], "look_at": [0, 0, 0], "fov": 40 },
          "image": { "width": 48, "height": 40, "spp": 4 },
          "lights": [ { "type": "point", "position": [2, 3, 3] } ],
          "materials": { "m": )" +
                               material + R"( },
          "objects": [ { "type": "sphere", "center": [0, 0, 0], "radius": 0.8, "material": "m",
                         "transform": { "rotate": [20, 30, 0] }, "style": { "pattern": ")" +
                               pattern + R"(" } } ]
        })");
    };
    for (const char* pattern : {"flat", "phong", "crosshatch"}) {
        const Image plain =
            render_with(sphere_scene(R"({ "diffuse": [0.8, 0, 0.4], "specular": [0.2, 0.2, 0.2] })",
                                     pattern),
                        {})
                .beauty;
        for (const char* filter : {"mipmap", "sat", "oiio"}) {
            const Image textured =
                render_with(
                    sphere_scene(R"({ "diffuse": [0.8, 0.6, 0.4], "specular": [0.2, 0.2, 0.2],
                                           "diffuse_texture": { "file": ")" +
                                     path.string() + R"(", "filter": ")" + filter +
                                     R"(", "scale": [3, 2] } })",
                                 pattern),
                    {})
                    .beauty;
            INFO("pattern " << pattern << ", filter " << filter);
            CHECK(max_abs_difference(plain, textured) < 1e-4f);
        }
    }
}
