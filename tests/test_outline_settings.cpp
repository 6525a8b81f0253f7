// Outline settings in scene files: the scene-wide block, style and object overrides, and the
// errors for bad values.
#include "io/input_error.h"
#include "io/scene_loader.h"

#include <catch2/catch.hpp>

#include "input_error_of.h"

using namespace inkgrid;
using Catch::Matchers::Contains;

namespace {
Scene parse(const std::string& json) {
    return parse_scene(json, "outline.json", ".").scene;
}

std::string error_of(const std::string& json) {
    return inkgrid::test::input_error_of([&] { parse(json); });
}

const Style& style_of(const Scene& scene, std::size_t object) {
    return scene.styles[scene.objects[object].style];
}
} // namespace

TEST_CASE("outlines are off unless a scene asks for them", "[scene][outline]") {
    const Scene scene = parse(R"({ "objects": [ { "type": "sphere" } ] })");
    CHECK_FALSE(style_of(scene, 0).outline.enabled);
}

TEST_CASE("the scene's outline block is every style's default; styles and objects override",
          "[scene][outline]") {
    const Scene scene = parse(R"({
      "image": { "width": 320, "height": 200 },
      "outline": { "width": 3, "color": [0.1, 0.1, 0.3], "crease_angle": 45, "probes": 12,
                   "rings": 2, "refine": 4, "depth_threshold": 0.05 },
      "styles": {
        "red": { "outline": { "color": [0.8, 0, 0] } },
        "off": { "outline": false }
      },
      "objects": [
        { "type": "sphere" },
        { "type": "sphere", "style": "red" },
        { "type": "sphere", "style": "off" },
        { "type": "sphere", "style": "red", "outline": { "width": 1, "units": "pixels",
                                                         "crease": false } },
        { "type": "sphere", "outline": { "taper": { "near": 2, "far": 8, "scale": 0.5 } } }
      ]
    })");
    const Outline& base = style_of(scene, 0).outline;
    CHECK(base.enabled);
    CHECK(base.width == 3.0f);
    CHECK(base.width_relative);
    CHECK(base.crease_degrees == 45.0f);
    CHECK(base.color.b == Approx(0.3f));
    CHECK(scene.outline.probes == 12);
    CHECK(scene.outline.rings == 2);
    CHECK(scene.outline.refine == 4);
    CHECK(scene.outline.depth_threshold == Approx(0.05f));
    CHECK(scene.outline.reference_height == 200); // relative widths are pixels at this height

    const Outline& red = style_of(scene, 1).outline;
    CHECK(red.enabled);
    CHECK(red.color.r == Approx(0.8f));
    CHECK(red.width == 3.0f); // inherited

    CHECK_FALSE(style_of(scene, 2).outline.enabled);

    // An object's own outline is a private copy of its style: the style itself is unchanged.
    const Outline& own = style_of(scene, 3).outline;
    CHECK(own.width == 1.0f);
    CHECK_FALSE(own.width_relative);
    CHECK_FALSE(own.crease);
    CHECK(own.color.r == Approx(0.8f));
    CHECK(scene.objects[3].style != scene.objects[1].style);
    CHECK(style_of(scene, 1).outline.crease);

    const Outline& tapered = style_of(scene, 4).outline;
    CHECK(tapered.taper_near == 2.0f);
    CHECK(tapered.taper_far == 8.0f);
    CHECK(tapered.taper_scale == 0.5f);
}

TEST_CASE("bad outline settings name the place and the problem", "[scene][outline][error]") {
    const auto scene_with = [](const std::string& outline) {
        return R"({ "outline": )" + outline + R"(, "objects": [ { "type": "sphere" } ] })";
    };
    CHECK_THAT(error_of(scene_with(R"({ "units": "cm" })")),
               Contains("outline.json: /outline/units") &&
                   Contains(R"(expected "relative" or "pixels", got "cm")"));
    CHECK_THAT(error_of(scene_with("3")),
               Contains("/outline") && Contains("expected true, false or an object"));
    CHECK_THAT(error_of(scene_with(R"({ "probes": 16, "rings": 8 })")),
               Contains("/outline/probes") && Contains("probes x rings must be at most 64"));
    CHECK_THAT(error_of(scene_with(R"({ "probes": 2 })")), Contains("/outline/probes"));
    CHECK_THAT(error_of(scene_with(R"({ "width": -1 })")), Contains("/outline/width"));
    CHECK_THAT(error_of(scene_with(R"({ "taper": { "near": 5, "far": 2 } })")),
               Contains("/outline/taper/far") && Contains("greater than"));
    CHECK_THAT(error_of(scene_with(R"({ "colour": [0, 0, 0] })")), Contains("colour"));
    // Search settings belong to the whole image, not to a style.
    CHECK_THAT(error_of(R"({ "styles": { "s": { "outline": { "probes": 4 } } },
                           "objects": [ { "type": "sphere", "style": "s" } ] })"),
               Contains("/styles/s/outline/probes"));
    CHECK_THAT(error_of(R"({ "objects": [ { "type": "sphere", "outline": "yes" } ] })"),
               Contains("/objects/0/outline") && Contains("got a string"));
}
