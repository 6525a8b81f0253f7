// TextureSampler's worker slots: each reads OpenImageIO's textures through a file record of its
// own, and every slot looks a texture up exactly alike.
#include "renderer/texture_sampler.h"

#include "scratch_dir.h"

#include <filesystem>
#include <string>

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
