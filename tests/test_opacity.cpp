// Partly transparent surfaces (Material::opacity): the samples of a pixel stop at such a surface
// in proportion to its opacity, shadow rays pass it in proportion to its transparency, and the
// outlines treat it as there or not, the same way for every sample.
#include "render_helpers.h"

#include "renderer/opacity.h"

#include <cmath>
#include <string>

#include <catch2/catch.hpp>

using namespace inkgrid;
using namespace inkgrid::test;

namespace {

/// How many of the `spp` samples of pixel (x, y) stop at a surface of opacity `a`.
int samples_stopped(int x, int y, int spp, float a, std::uint32_t object, bool front) {
    int stopped = 0;
    for (int s = 0; s < spp; ++s)
        stopped +=
            stops_at(threshold_id(sample_threshold(s, spp), camera_stream(x, y)), a, object, front);
    return stopped;
}

/// `scene_json` with its placeholder OPACITY replaced by `opacity`.
Scene with_opacity(std::string scene_json, const std::string& opacity) {
    scene_json.replace(scene_json.find("OPACITY"), 7, opacity);
    return scene_from_json(scene_json);
}

/// The mean of channel `c` of the beauty over the pixels [x0, x1) x [y0, y1).
double mean(const Image& image, int x0, int y0, int x1, int y1, int c) {
    double sum = 0;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) sum += image.at(x, y)[c];
    return sum / double((x1 - x0) * (y1 - y0));
}

} // namespace

TEST_CASE("a pixel's samples stop at a surface as often as its opacity says, rounded either way",
          "[opacity]") {
    for (const int spp : {1, 2, 4, 9, 16})
        for (const float a : {0.0f, 0.1f, 0.25f, 0.3f, 0.5f, 0.7f, 0.9f, 0.99f})
            for (const std::uint32_t object : {0u, 3u, 1000u})
                for (const bool front : {true, false}) {
                    int within = 0;
                    double stopped = 0;
                    for (int y = 0; y < 32; ++y)
                        for (int x = 0; x < 32; ++x) {
                            const int n = samples_stopped(x, y, spp, a, object, front);
                            within += n >= int(std::floor(a * spp)) && n <= int(std::ceil(a * spp));
                            stopped += n;
                        }
                    INFO(spp << " spp, opacity " << a << ", object " << object << ", front "
                             << front);
                    CHECK(within == 32 * 32);
                    // Over many pixels the rounding evens out: at most 1 of a pixel's samples
                    // is rounded, so the share's error shrinks with both.
                    CHECK(stopped / (1024.0 * spp) == Approx(a).margin(0.05 / spp));
                }
}

TEST_CASE("two surfaces along a ray, and a sample's camera and shadow rays, decide apart",
          "[opacity]") {
    // A ray passes two surfaces of opacity a and b in the proportion (1 - a)(1 - b) over the
    // pixels, whatever the two surfaces: a glass's front and back, two objects. And a sample
    // that passes a surface has its shadow ray pass it in the proportion 1 - a, not always.
    struct Pair {
        std::uint32_t object[2];
        bool front[2];
    };
    for (const Pair pair :
         {Pair{{4, 4}, {true, false}}, Pair{{1, 2}, {true, true}}, Pair{{7, 30}, {false, true}}})
        for (const auto& [a, b] : {std::pair{0.5f, 0.5f}, {0.35f, 0.35f}, {0.2f, 0.7f}}) {
            double both = 0, seen_and_lit = 0, seen = 0;
            const int spp = 4;
            for (int y = 0; y < 64; ++y)
                for (int x = 0; x < 64; ++x)
                    for (int s = 0; s < spp; ++s) {
                        const std::uint32_t id =
                            threshold_id(sample_threshold(s, spp), camera_stream(x, y));
                        const bool first = !stops_at(id, a, pair.object[0], pair.front[0]);
                        both += first && !stops_at(id, b, pair.object[1], pair.front[1]);
                        const std::uint32_t shadow = shadow_threshold_id(id, 0);
                        CHECK(shadow != kNoThreshold);
                        seen += first;
                        seen_and_lit +=
                            first && !stops_at(shadow, a, pair.object[0], pair.front[0]);
                    }
            const double rays = 64.0 * 64.0 * spp;
            INFO("objects " << pair.object[0] << ", " << pair.object[1] << "; opacities " << a
                            << ", " << b);
            CHECK(both / rays == Approx((1.0 - a) * (1.0 - b)).margin(0.02));
            CHECK(seen_and_lit / seen == Approx(1.0 - a).margin(0.02));
        }
    // A ray without a threshold (an outline probe) stops where the surface is at least half
    // opaque, always; no sample's id is that one.
    CHECK(stops_at(kNoThreshold, 0.5f, 7, true));
    CHECK(!stops_at(kNoThreshold, 0.49f, 7, true));
    CHECK(!stops_at(kNoThreshold, 0.2f, 7, false));
    CHECK(threshold_id(sample_threshold(4095, 4096), camera_stream(255, 255)) != kNoThreshold);
}

TEST_CASE("a pixel behind a surface of opacity a is a of the surface and 1 - a of what is behind",
          "[opacity][render]") {
    // A yellow card of the given opacity before a blue wall, both flat (pattern 00000000 draws
    // the surface colour, whatever the light), filling the middle of the image.
    const std::string scene_json = R"({
      "camera": { "position": [0, 0, 4], "look_at": [0, 0, 0], "fov": 40 },
      "image": { "width": 48, "height": 48, "spp": SPP },
      "background": [0, 0, 0],
      "materials": { "card": { "diffuse": [1, 0.8, 0], "opacity": OPACITY },
                     "wall": { "diffuse": [0, 0.2, 1] } },
      "default_style": { "pattern": "flat" },
      "objects": [
        { "type": "plane", "point": [0, 0, 1], "normal": [0, 0, 1], "size": [1.2, 1.2], "material": "card" },
        { "type": "plane", "point": [0, 0, -1], "normal": [0, 0, 1], "size": [20, 20], "material": "wall" }
      ]
    })";
    const auto render_card = [&](const std::string& opacity, int spp) {
        std::string json = scene_json;
        json.replace(json.find("SPP"), 3, std::to_string(spp));
        return render_with(with_opacity(json, opacity), {}).beauty;
    };
    const glm::vec3 card(1, 0.8f, 0), wall(0, 0.2f, 1);
    // The card covers pixels 13 to 34 of each axis; 16 to 31 are well inside.
    const int lo = 16, hi = 32;
    SECTION("whole numbers of samples: every pixel is the blend, exactly") {
        for (const auto& [opacity, spp] : {std::pair{0.5f, 4}, {0.25f, 4}, {0.75f, 16}}) {
            const Image image = render_card(std::to_string(opacity), spp);
            float worst = 0.0f;
            for (int y = lo; y < hi; ++y)
                for (int x = lo; x < hi; ++x)
                    for (int c = 0; c < 3; ++c)
                        worst = std::max(
                            worst, std::abs(image.at(x, y)[c] -
                                            (opacity * card[c] + (1.0f - opacity) * wall[c])));
            INFO("opacity " << opacity << ", " << spp << " spp: largest error " << worst);
            CHECK(worst < 1e-6f);
        }
    }
    SECTION("otherwise the blend on average") {
        for (const auto& [opacity, spp] : {std::pair{0.3f, 4}, {0.8f, 4}, {0.3f, 16}}) {
            const Image image = render_card(std::to_string(opacity), spp);
            for (int c = 0; c < 3; ++c) {
                INFO("opacity " << opacity << ", " << spp << " spp, channel " << c);
                CHECK(mean(image, lo, lo, hi, hi, c) ==
                      Approx(opacity * card[c] + (1.0f - opacity) * wall[c]).margin(0.02));
            }
        }
    }
    SECTION("opacity 0 is not drawn, and 1 is opaque") {
        const Image none = render_card("0", 4), full = render_card("1", 4);
        for (int c = 0; c < 3; ++c) {
            CHECK(mean(none, lo, lo, hi, hi, c) == Approx(wall[c]).margin(1e-6));
            CHECK(mean(full, lo, lo, hi, hi, c) == Approx(card[c]).margin(1e-6));
        }
    }
}

TEST_CASE("a surface of opacity a lets 1 - a of the light through to the shadow it casts",
          "[opacity][render]") {
    // Light straight down through a card above the camera, out of its view, onto the floor it
    // looks at: the floor under the card is lit by (1 - a) of the light, the rest fully.
    const std::string scene_json = R"({
      "camera": { "position": [0, 2, 0.01], "look_at": [0, 0, 0], "up": [0, 0, -1], "fov": 50 },
      "image": { "width": 40, "height": 40, "spp": 4, "jitter": false },
      "background": [0, 0, 0],
      "ambient": [0.1, 0.1, 0.1],
      "lights": [ { "type": "directional", "direction": [0, -1, 0] } ],
      "materials": { "card": { "opacity": OPACITY }, "floor": { "diffuse": [0.5, 0.5, 0.5] } },
      "default_style": { "pattern": "phong" },
      "objects": [
        { "type": "plane", "point": [-1, 3, 0], "normal": [0, -1, 0], "size": [2, 4], "material": "card" },
        { "type": "plane", "point": [0, 0, 0], "size": [10, 10], "material": "floor" }
      ]
    })";
    // The floor under the card is the image's left half (x < 0 is the image's left).
    for (const float a : {0.25f, 0.5f, 1.0f}) {
        const Image image = render_with(with_opacity(scene_json, std::to_string(a)), {}).beauty;
        const double shadowed = mean(image, 2, 2, 16, 38, 0), lit = mean(image, 24, 2, 38, 38, 0);
        INFO("opacity " << a << ": under the card " << shadowed << ", beside it " << lit);
        CHECK(lit == Approx(0.05 + 0.5).margin(1e-5));
        CHECK(shadowed == Approx(0.05 + 0.5 * (1.0 - a)).margin(1e-5));
    }
}

TEST_CASE("outlines see a surface at least half opaque as there and one less than half as "
          "absent, in every sample",
          "[opacity][render][outline]") {
    // A box behind a card, outlined: the card's outline and the box's must be those of an
    // opaque card when it is at least half opaque, those of no card at all when it is less,
    // with no speckle of ink where the samples pass it and the probes do not (or the reverse).
    const std::string scene_json = R"({
      "camera": { "position": [0, 1.2, 5], "look_at": [0, 0.5, 0], "fov": 40 },
      "image": { "width": 96, "height": 72, "spp": 4 },
      "outline": { "width": 1.5 },
      "lights": [ { "type": "point", "position": [-3, 5, 4] } ],
      "materials": { "card": { "diffuse": [0.6, 0.8, 1], "opacity": OPACITY } },
      "objects": [
        { "type": "box", "size": [1, 1, 1], "transform": { "rotate": [0, 30, 0], "translate": [0, 0.5, -0.5] } },
        { "type": "plane", "point": [0.2, 0.7, 0.8], "normal": [0, 0, 1], "size": [1.4, 1.0], "material": "card" },
        { "type": "plane", "point": [0, 0, 0], "size": [12, 12] }
      ]
    })";
    const auto outline_of = [&](const std::string& opacity) {
        return *render_with(with_opacity(scene_json, opacity), {Aov::outline}).aov(Aov::outline);
    };
    const auto ink = [](const Image& image) {
        double sum = 0;
        for (const float v : image.pixels) sum += v;
        return sum;
    };
    const Image opaque = outline_of("1"), none = outline_of("0");
    const Image mostly = outline_of("0.7"), barely = outline_of("0.3");
    INFO("ink: opaque card " << ink(opaque) << ", 0.7 " << ink(mostly) << ", 0.3 " << ink(barely)
                             << ", none " << ink(none) << "; largest differences: 0.7 "
                             << max_abs_difference(mostly, opaque) << ", 0.3 "
                             << max_abs_difference(barely, none));
    // The card draws lines of its own and hides the box's behind it: the two differ.
    CHECK(max_abs_difference(opaque, none) > 0.9f);
    // The same lines, to the bit: each sample's outline compares the surface its ray would
    // find as a probe, and the probes find the same ones with the card drawn or not.
    CHECK(identical(mostly, opaque));
    CHECK(identical(barely, none));
}

TEST_CASE("a scene with partly transparent surfaces draws the same image on 1 and 2 threads",
          "[opacity][render]") {
    const Scene scene = scene_from_json(R"({
      "camera": { "position": [0, 1.2, 5], "look_at": [0, 0.5, 0], "fov": 40 },
      "image": { "width": 64, "height": 48, "spp": 4 },
      "outline": { "width": 1.5 },
      "materials": { "card": { "diffuse": [0.6, 0.8, 1], "opacity": 0.4 } },
      "objects": [
        { "type": "sphere", "center": [0, 0.5, -0.5], "radius": 0.5 },
        { "type": "plane", "point": [0.2, 0.7, 0.8], "normal": [0, 0, 1], "size": [1.4, 1.0], "material": "card" },
        { "type": "plane", "point": [0, 0, 0], "size": [12, 12] }
      ]
    })");
    const RenderResult one = render_with(scene, {Aov::outline}, 1);
    const RenderResult two = render_with(scene, {Aov::outline}, 2);
    CHECK(identical(one.beauty, two.beauty));
    CHECK(identical(*one.aov(Aov::outline), *two.aov(Aov::outline)));
}
