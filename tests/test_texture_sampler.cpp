// TextureSampler's worker slots: each reads OpenImageIO's textures through a file record of its
// own, and every slot looks a texture up exactly alike.
#include "renderer/texture_error.h"
#include "renderer/texture_sampler.h"

#include "scratch_dir.h"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <OpenImageIO/texture.h>
#include <catch2/catch.hpp>

using namespace inkgrid;

namespace {

namespace OIIO = OIIO_NAMESPACE;

const std::filesystem::path kWallpaper =
    std::filesystem::path(INKGRID_SOURCE_DIR) / "assets/textures/wallpaper.png";

/// Makes `dir` the working directory until it goes out of scope.
class WorkingDirectory {
  public:
    explicit WorkingDirectory(const std::filesystem::path& dir)
        : before_(std::filesystem::current_path()) {
        std::filesystem::current_path(dir);
    }
    ~WorkingDirectory() { std::filesystem::current_path(before_); }
    WorkingDirectory(const WorkingDirectory&) = delete;
    WorkingDirectory& operator=(const WorkingDirectory&) = delete;

  private:
    std::filesystem::path before_;
};

} // namespace

TEST_CASE("a worker slot names a texture file with as many ./ before its file name", "[texture]") {
    CHECK(texture_name_for_slot("/a/b/t.png", 0) == "/a/b/t.png");
    CHECK(texture_name_for_slot("/a/b/t.png", 1) == "/a/b/./t.png");
    CHECK(texture_name_for_slot("/a/b/t.png", 3) == "/a/b/./././t.png");
    CHECK(texture_name_for_slot("t.png", 2) == "././t.png");
    CHECK(texture_name_for_slot("b/t.png", 1) == "b/./t.png");
}

TEST_CASE("OpenImageIO keeps a record per name: two names of one file, two handles", "[texture]") {
    // What the slots rely on. Should OpenImageIO ever merge the names, every slot would share
    // slot 0's record again: still correct, but the lookups would contend once more.
    OIIO::TextureSystem* system = OIIO::TextureSystem::create(false);
    const OIIO::ustring first(texture_name_for_slot(kWallpaper.string(), 0));
    const OIIO::ustring second(texture_name_for_slot(kWallpaper.string(), 1));
    const auto* a = system->get_texture_handle(first);
    const auto* b = system->get_texture_handle(second);
    CHECK(a != nullptr);
    CHECK(b != nullptr);
    CHECK(a != b);
    OIIO::ImageSpec spec_a, spec_b;
    CHECK(system->get_imagespec(first, 0, spec_a));
    CHECK(system->get_imagespec(second, 0, spec_b));
    CHECK(spec_a.width == spec_b.width);
    CHECK(spec_a.width > 0);
    OIIO::TextureSystem::destroy(system);
}

TEST_CASE("every worker slot looks a texture up exactly alike, with every filter", "[texture]") {
    const test::ScratchDir dir("inkgrid-texture-slots");
    std::filesystem::copy_file(kWallpaper, dir.path() / "wall.png");
    const WorkingDirectory here(dir.path()); // so that the bare file name below opens too
    for (const std::string& path : {(dir.path() / "wall.png").string(), std::string("wall.png")})
        for (TextureFilter filter :
             {TextureFilter::mipmap, TextureFilter::oiio, TextureFilter::sat}) {
            INFO("path " << path << ", filter " << int(filter));
            Scene scene;
            scene.textures = {{path, filter}};
            const TextureSampler sampler(scene);
            const auto slot0 = sampler.make_thread_state(0);
            const auto slot1 = sampler.make_thread_state(1);
            const auto slot5 = sampler.make_thread_state(5);
            int differing = 0;
            glm::vec3 first(-1.0f);
            for (int i = 0; i < 40; ++i) {
                const glm::vec2 uv(0.037f * float(i), 0.71f - 0.053f * float(i));
                const glm::vec2 dx(0.001f * float(i % 7), 0.0005f), dy(0.0f, 0.002f * float(i % 5));
                const glm::vec3 c = sampler.lookup(*slot0, 0, uv, dx, dy);
                CHECK(sampler.lookup(*slot1, 0, uv, dx, dy) == c);
                CHECK(sampler.lookup(*slot5, 0, uv, dx, dy) == c);
                if (i == 0) first = c;
                differing += c != first;
            }
            // The lookups read the wallpaper, not a missing texture's constant colour.
            CHECK(differing > 20);
        }
}

namespace {

/// A 4x4 texture file of one pixel value repeated, written as `type` exactly (no conversion).
template <class T>
void write_flat(const std::filesystem::path& path, OIIO::TypeDesc type, std::vector<T> pixel) {
    const int channels = int(pixel.size());
    std::vector<T> pixels;
    for (int i = 0; i < 16; ++i) pixels.insert(pixels.end(), pixel.begin(), pixel.end());
    const auto out = OIIO::ImageOutput::create(path.string());
    REQUIRE(out);
    OIIO::ImageSpec spec(4, 4, channels, type);
    spec.attribute("oiio:UnassociatedAlpha", 1); // else PNG's writer divides colour by alpha
    REQUIRE(out->open(path.string(), spec));
    REQUIRE(out->write_image(type, pixels.data()));
    REQUIRE(out->close());
}

/// The sRGB curve's linear value of an integer code, in double precision.
double srgb_code_to_linear(double code, double largest) {
    const double c = code / largest;
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

} // namespace

TEST_CASE("texels decode to the sRGB curve's linear values for every kind of file and filter, "
          "whatever their alpha",
          "[texture]") {
    const test::ScratchDir dir("inkgrid-texture-decode");
    struct Case {
        std::string name;
        glm::dvec3 expected;
    };
    const double r = srgb_code_to_linear(200, 255), g = srgb_code_to_linear(100, 255),
                 b = srgb_code_to_linear(50, 255), grey = srgb_code_to_linear(150, 255);
    write_flat<std::uint8_t>(dir.path() / "rgb.png", OIIO::TypeDesc::UINT8, {200, 100, 50});
    write_flat<std::uint8_t>(dir.path() / "grey.png", OIIO::TypeDesc::UINT8, {150});
    write_flat<std::uint8_t>(dir.path() / "rgba.png", OIIO::TypeDesc::UINT8, {200, 100, 50, 255});
    // A colour is as stored whatever its alpha says: OpenImageIO would multiply it by the alpha.
    write_flat<std::uint8_t>(dir.path() / "faint.png", OIIO::TypeDesc::UINT8, {200, 100, 50, 40});
    write_flat<std::uint8_t>(dir.path() / "clear.tif", OIIO::TypeDesc::UINT8, {200, 100, 50, 0});
    write_flat<std::uint16_t>(dir.path() / "deep.tif", OIIO::TypeDesc::UINT16,
                              {40000, 20000, 10000});
    write_flat<float>(dir.path() / "linear.exr", OIIO::TypeDesc::FLOAT, {0.25f, 0.5f, 2.0f});
    const std::vector<Case> cases = {
        {"rgb.png", {r, g, b}},
        {"grey.png", {grey, grey, grey}},
        {"rgba.png", {r, g, b}},
        {"faint.png", {r, g, b}},
        {"clear.tif", {r, g, b}},
        {"deep.tif",
         {srgb_code_to_linear(40000, 65535), srgb_code_to_linear(20000, 65535),
          srgb_code_to_linear(10000, 65535)}},
        {"linear.exr", {0.25, 0.5, 2.0}}, // float files hold linear values
    };
    for (const Case& c : cases)
        for (TextureFilter filter :
             {TextureFilter::mipmap, TextureFilter::sat, TextureFilter::oiio}) {
            INFO(c.name << ", filter " << int(filter));
            Scene scene;
            scene.textures = {{(dir.path() / c.name).string(), filter}};
            const TextureSampler sampler(scene);
            const auto slot = sampler.make_thread_state(0);
            const glm::vec3 got =
                sampler.lookup(*slot, 0, {0.3f, 0.6f}, {0.01f, 0.0f}, {0.0f, 0.01f});
            // MIP levels keep half floats: 11 significant bits.
            for (int k = 0; k < 3; ++k) CHECK(got[k] == Approx(c.expected[k]).epsilon(1e-3));
        }
}

TEST_CASE("textures read on several threads look up as on one, and the first file that cannot "
          "be read is named",
          "[texture]") {
    const test::ScratchDir dir("inkgrid-texture-threads");
    write_flat<std::uint8_t>(dir.path() / "red.png", OIIO::TypeDesc::UINT8, {200, 10, 10});
    write_flat<std::uint8_t>(dir.path() / "green.png", OIIO::TypeDesc::UINT8, {10, 200, 10});
    Scene scene;
    scene.textures = {{kWallpaper.string(), TextureFilter::mipmap},
                      {(dir.path() / "red.png").string(), TextureFilter::sat},
                      {(dir.path() / "green.png").string(), TextureFilter::mipmap},
                      {kWallpaper.string(), TextureFilter::sat}};
    const TextureSampler one(scene, 1), two(scene, 2);
    const auto slot_one = one.make_thread_state(0), slot_two = two.make_thread_state(0);
    for (int t = 0; t < 4; ++t)
        for (int i = 0; i < 20; ++i) {
            const glm::vec2 uv(0.05f * float(i), 0.9f - 0.04f * float(i));
            const glm::vec2 dx(0.002f * float(i % 3), 0.0f), dy(0.0f, 0.003f);
            CHECK(one.lookup(*slot_one, t, uv, dx, dy) == two.lookup(*slot_two, t, uv, dx, dy));
        }
    CHECK(one.lookup(*slot_one, 2, {0.5f, 0.5f}, {}, {}).g > 0.5f); // the green file's

    scene.textures.insert(scene.textures.begin() + 1,
                          {(dir.path() / "gone.png").string(), TextureFilter::mipmap});
    CHECK_THROWS_AS(TextureSampler(scene, 2), TextureFileError);
    // With a second bad file after it, the first in the scene's order is named, whichever
    // thread finds its own first.
    scene.textures.push_back({(dir.path() / "gone-too.png").string(), TextureFilter::sat});
    for (int threads : {1, 2})
        CHECK_THROWS_WITH(TextureSampler(scene, threads),
                          Catch::StartsWith("texture " + (dir.path() / "gone.png").string() +
                                            ": cannot open it: "));
}
