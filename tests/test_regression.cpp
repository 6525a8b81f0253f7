// Image regression: small renders of the reference scenes against stored references.
//
// Each scene of assets/scenes named below (or model of assets/models, for a name "model-MODEL",
// rendered alone as 'inkgrid render MODEL.obj' does) is rendered in-process at 256x192, 4 spp,
// encoded to an 8-bit sRGB PNG in the build tree exactly as `inkgrid render` writes it, read back,
// and compared with tests/refs/NAME.png in that encoded space. The rule is the OpenImageIO
// testsuite's, minus its any-pixel limit (see kFailThreshold and kMaxFailFraction). On failure the
// render and an amplified difference image are left in build/tests/regression/ and named in the
// message.
//
// References are regenerated on purpose only, never by the test: bash tools/update-references.sh
// (see docs/gallery.md), then look at the new images before committing them.
#include "io/image_file.h"
#include "io/model_scene.h"
#include "io/scene_loader.h"
#include "renderer/render.h"

#include <cstdio>
#include <filesystem>
#include <string>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <catch2/catch.hpp>

using namespace inkgrid;

namespace {

namespace OIIO = OIIO_NAMESPACE;

const std::filesystem::path kScenes = std::filesystem::path(INKGRID_SOURCE_DIR) / "assets/scenes";
const std::filesystem::path kRefs = std::filesystem::path(INKGRID_SOURCE_DIR) / "tests/refs";
const std::filesystem::path kOut = std::filesystem::path(INKGRID_BINARY_DIR) / "regression";

// Must match tools/update-references.sh.
constexpr int kWidth = 256, kHeight = 192, kSpp = 4;

/// A pixel fails when a channel differs by more than this, in encoded 0..1 units: one 8-bit step
/// is 1/255 = 0.0039, which a last-bit difference in the float render can cause by rounding the
/// other way; two steps cannot come from rounding.
constexpr float kFailThreshold = 0.004f;

/// The test fails when more than this fraction of pixels fail (OIIO's 0.02 %: 9 of 49,152).
/// OIIO also fails on any single pixel above 0.012; we do not. Where the image is discontinuous
/// (silhouettes, shadow edges, the tone steps at E = n / k), a sample can land on the other side
/// after a perturbation in the last bits, and at 4 spp that moves its pixel by up to a quarter of
/// the local contrast, far above 0.012 after sRGB encoding. Measured on these scenes: moving the
/// camera by 1e-6 or 1e-5 units changes at most 2 pixels by more than one step (by up to 0.15, in
/// suzanne) and every other pixel by one step at most, while real changes fail hundreds: in
/// kitchen-comic a light 1 % brighter fails 501 pixels, room lines 5 % wider 1,374.
constexpr double kMaxFailFraction = 0.0002;

/// Reads an 8-bit image as its encoded values in 0..1 (no colour conversion).
OIIO::ImageBuf read_encoded(const std::filesystem::path& path) {
    OIIO::ImageBuf image(path.string());
    if (!image.read(0, 0, true, OIIO::TypeDesc::FLOAT)) FAIL("cannot read " << path.string());
    return image;
}

/// Renders `name` as tools/update-references.sh does and compares it with its reference.
void check_scene(const std::string& name) {
    const std::string model_prefix = "model-";
    const bool model = name.starts_with(model_prefix);
    const std::filesystem::path scene_file =
        model ? kScenes / ".." / "models" / (name.substr(model_prefix.size()) + ".obj")
              : kScenes / (name + ".json");
    const std::filesystem::path reference = kRefs / (name + ".png");
    const std::string update_hint = "regenerate on purpose with: bash tools/update-references.sh " +
                                    name + " (see docs/gallery.md)";
    REQUIRE(std::filesystem::exists(scene_file));
    if (!std::filesystem::exists(reference))
        FAIL("no reference " << reference.string() << "; " << update_hint);

    LoadedScene loaded = model ? load_model_scene(scene_file) : load_scene(scene_file);
    Scene& scene = loaded.scene;
    scene.image.width = kWidth;
    scene.image.height = kHeight;
    scene.image.spp = kSpp;
    if (model) frame_model(scene); // as the CLI does after --width and --height
    RenderOptions options;
    options.threads = 2;
    const Image beauty = render(scene, options).beauty;

    std::filesystem::create_directories(kOut);
    const std::filesystem::path rendered = kOut / (name + ".png");
    write_image(rendered, beauty, ImageKind::color);

    const OIIO::ImageBuf got = read_encoded(rendered);
    const OIIO::ImageBuf want = read_encoded(reference);
    const OIIO::ImageSpec &gs = got.spec(), &ws = want.spec();
    INFO("render: " << rendered.string() << "\nreference: " << reference.string());
    if (gs.width != ws.width || gs.height != ws.height || gs.nchannels != ws.nchannels)
        FAIL("the reference is " << ws.width << "x" << ws.height << "x" << ws.nchannels
                                 << ", the render " << gs.width << "x" << gs.height << "x"
                                 << gs.nchannels << "; " << update_hint);

    const auto result = OIIO::ImageBufAlgo::compare(got, want, kFailThreshold, kFailThreshold);
    // Tricky: result.error is also set when pixels fail, so it says nothing about the call.
    const double pixels = double(gs.width) * gs.height;
    const double fail_fraction = double(result.nfail) / pixels;
    char summary[256];
    std::snprintf(summary, sizeof summary,
                  "%llu of %.0f pixels (%.4f %%) differ by more than %.3f (allowed: %.4f %%); "
                  "largest difference %.4f at (%d, %d); RMS %.6f",
                  static_cast<unsigned long long>(result.nfail), pixels, 100.0 * fail_fraction,
                  double(kFailThreshold), 100.0 * kMaxFailFraction, result.maxerror, result.maxx,
                  result.maxy, result.rms_error);
    if (fail_fraction > kMaxFailFraction) {
        // Differences times 8, so that a few 8-bit steps are visible.
        const std::filesystem::path diff = kOut / (name + "-diff.png");
        OIIO::ImageBuf amplified =
            OIIO::ImageBufAlgo::mul(OIIO::ImageBufAlgo::absdiff(got, want), 8.0f);
        amplified.write(diff.string(), OIIO::TypeDesc::UINT8);
        FAIL(name << ": " << summary << "\nrender: " << rendered.string()
                  << "\ndifference (x8): " << diff.string() << "\n"
                  << update_hint);
    }
    SUCCEED(name << ": " << summary);
}

} // namespace

// One test per scene, so that CTest runs them in parallel and names the one that failed.
TEST_CASE("regression: figure3-11111111", "[regression]") {
    check_scene("figure3-11111111");
}
TEST_CASE("regression: figure3-01111111", "[regression]") {
    check_scene("figure3-01111111");
}
TEST_CASE("regression: figure3-00010111", "[regression]") {
    check_scene("figure3-00010111");
}
TEST_CASE("regression: figure3-00000000", "[regression]") {
    check_scene("figure3-00000000");
}
TEST_CASE("regression: kitchen-phong", "[regression]") {
    check_scene("kitchen-phong");
}
TEST_CASE("regression: kitchen-comic", "[regression]") {
    check_scene("kitchen-comic");
}
TEST_CASE("regression: kitchen-wide", "[regression]") {
    check_scene("kitchen-wide");
}
TEST_CASE("regression: bunny", "[regression]") {
    check_scene("bunny");
}
TEST_CASE("regression: model-bunny", "[regression]") {
    check_scene("model-bunny");
}
TEST_CASE("regression: suzanne", "[regression]") {
    check_scene("suzanne");
}
TEST_CASE("regression: showcase", "[regression]") {
    check_scene("showcase");
}
TEST_CASE("regression: kitchen", "[regression]") {
    check_scene("kitchen");
}
TEST_CASE("regression: example", "[regression]") {
    check_scene("example");
}
TEST_CASE("regression: outlines", "[regression]") {
    check_scene("outlines");
}
TEST_CASE("regression: cutouts", "[regression]") {
    check_scene("cutouts");
}
TEST_CASE("regression: isometric", "[regression]") {
    check_scene("isometric");
}
