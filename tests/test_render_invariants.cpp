// METHOD.md's invariants measured on real renders.
#include "render_helpers.h"

#include "hatch/pattern.h"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <tbb/global_control.h>

#include <catch2/catch.hpp>

using namespace inkgrid;
using namespace inkgrid::test;

namespace {
void set_pattern(Scene& scene, const char* pattern) {
    for (Style& style : scene.styles) style.hatch.pattern = *hatch::parse_pattern(pattern);
}

} // namespace

TEST_CASE("pattern 11111111 reproduces the Phong image pixel for pixel", "[invariant][render]") {
    Scene scene = small_kitchen();
    set_pattern(scene, "11111111");
    const RenderResult r = render_with(scene, {Aov::phong, Aov::surface});
    CHECK(identical(r.beauty, *r.aov(Aov::phong)));
    CHECK_FALSE(identical(r.beauty, *r.aov(Aov::surface))); // the two colours do differ here
}

TEST_CASE("pattern 00000000 reproduces the surface-colour image pixel for pixel",
          "[invariant][render]") {
    Scene scene = small_kitchen();
    set_pattern(scene, "00000000");
    const RenderResult r = render_with(scene, {Aov::phong, Aov::surface});
    CHECK(identical(r.beauty, *r.aov(Aov::surface)));
    CHECK_FALSE(identical(r.beauty, *r.aov(Aov::phong)));
}

TEST_CASE("the image is the same for 1 and 2 threads", "[render]") {
    const Scene scene = small_kitchen(150, 101, 4); // not a multiple of the tile size
    const RenderResult one = render_with(scene, {Aov::ink, Aov::depth}, 1);
    const RenderResult two = render_with(scene, {Aov::ink, Aov::depth}, 2);
    CHECK(identical(one.beauty, two.beauty));
    CHECK(identical(*one.aov(Aov::ink), *two.aov(Aov::ink)));
    CHECK(identical(*one.aov(Aov::depth), *two.aov(Aov::depth)));
    CHECK(one.stats.primary_rays == 150 * 101 * 4);
    CHECK(one.stats.shadow_rays == two.stats.shadow_rays);
}

TEST_CASE("a frame runs on no more threads than TBB runs at once, and says how many", "[render]") {
    const Scene scene = small_kitchen(64, 48, 1);
    const int most = default_thread_count();
    REQUIRE(most >= 1);
    CHECK(frame_thread_count(0) == most);
    CHECK(frame_thread_count(1) == 1);
    CHECK(frame_thread_count(most + 3) == most);
    const RenderResult all = render_with(scene, {}, 0);
    const RenderResult one = render_with(scene, {}, 1);
    const RenderResult many = render_with(scene, {}, most + 3);
    CHECK(all.stats.threads == most);
    CHECK(one.stats.threads == 1);
    CHECK(many.stats.threads == most);
    CHECK(identical(one.beauty, many.beauty));
    // A BVH built on one thread leaves TBB's limit as it was (the build runs in an arena of its
    // own, where Embree's "threads=1" would lower the limit while the scene lives): its frames
    // run on every thread unless told otherwise, and draw the same image.
    {
        const PreparedScene single(scene, 1);
        CHECK(default_thread_count() == most);
        const RenderResult frame = render(scene, single, RenderOptions{});
        CHECK(frame.stats.threads == most);
        CHECK(identical(frame.beauty, one.beauty));
    }
    // A program that raises TBB's limit gets the threads it asks for, and the same image (with
    // a BVH built on all of them).
    const tbb::global_control raised(tbb::global_control::max_allowed_parallelism,
                                     std::size_t(most + 3));
    CHECK(default_thread_count() == most);
    CHECK(frame_thread_count(most + 3) == most + 3);
    const PreparedScene prepared(scene);
    RenderOptions options;
    options.threads = most + 3;
    const RenderResult oversubscribed = render(scene, prepared, options);
    CHECK(oversubscribed.stats.threads == most + 3);
    CHECK(identical(one.beauty, oversubscribed.beauty));
}

TEST_CASE("the image is the same for 1 and 2 threads with OpenImageIO's texture filter",
          "[render][texture]") {
    // The two workers read the textures through file records of their own (TextureSampler).
    Scene scene = small_kitchen(150, 101, 2);
    REQUIRE_FALSE(scene.textures.empty());
    for (Texture& texture : scene.textures) texture.filter = TextureFilter::oiio;
    const RenderResult one = render_with(scene, {}, 1);
    const RenderResult two = render_with(scene, {}, 2);
    CHECK(identical(one.beauty, two.beauty));
    // And the filter is in use: the image is not the default filter's.
    for (Texture& texture : scene.textures) texture.filter = TextureFilter::mipmap;
    CHECK_FALSE(identical(render_with(scene, {}, 2).beauty, two.beauty));
}

TEST_CASE("the image is the same for every tile size; larger tiles trace fewer outline probes",
          "[render]") {
    Scene scene = load_default_scene().scene; // outlined, so tiles trace their own screens
    scene.image.width = 150, scene.image.height = 101, scene.image.spp = 2;
    const PreparedScene prepared(scene, 2);
    const std::vector<Aov> aovs = {Aov::ink, Aov::outline, Aov::normal};
    const auto render_tiled = [&](int tile_size) {
        RenderOptions options;
        options.threads = 2;
        options.aovs = aovs;
        options.tile_size = tile_size;
        return render(scene, prepared, options);
    };
    const RenderResult reference = render_tiled(16);
    std::int64_t probes = reference.stats.probe_rays;
    for (int tile_size : {4, 20, 32, 64, 256, 0}) { // 256: one tile, larger than the image
        INFO("tile size " << tile_size);
        const RenderResult r = render_tiled(tile_size);
        CHECK(max_abs_difference(r.beauty, reference.beauty) == 0.0f);
        for (Aov aov : aovs) CHECK(max_abs_difference(*r.aov(aov), *reference.aov(aov)) == 0.0f);
        CHECK(r.stats.primary_rays == reference.stats.primary_rays);
        CHECK(r.stats.shadow_rays == reference.stats.shadow_rays);
        if (tile_size == 4) CHECK(r.stats.probe_rays > probes);
        if (tile_size == 32 || tile_size == 64 || tile_size == 256) {
            CHECK(r.stats.probe_rays < probes); // each larger than the size before
            probes = r.stats.probe_rays;
        }
    }
    for (int bad : {-4, 2, 30, 260}) CHECK_THROWS_AS(render_tiled(bad), std::invalid_argument);
}

TEST_CASE("the image is the same whether Embree gets 16-ray packets or their 8-ray halves",
          "[render]") {
    // 97 rows: the last blocks have one row of pixels, so their second half has no ray at all.
    Scene scene = load_default_scene().scene; // with its outlines, whose probes are packets too
    scene.image.width = 130, scene.image.height = 97, scene.image.spp = 2;
    const PreparedScene prepared(scene, 2);
    RenderOptions options;
    options.aovs = {Aov::depth, Aov::normal};
    options.packet_call = PacketCall::sixteen;
    const RenderResult sixteen = render(scene, prepared, options);
    options.packet_call = PacketCall::eight;
    const RenderResult eight = render(scene, prepared, options);
    CHECK(max_abs_difference(sixteen.beauty, eight.beauty) == 0.0f);
    for (Aov aov : {Aov::depth, Aov::normal})
        CHECK(max_abs_difference(*sixteen.aov(aov), *eight.aov(aov)) == 0.0f);
    CHECK(sixteen.stats.primary_rays == eight.stats.primary_rays);
    CHECK(sixteen.stats.probe_rays == eight.stats.probe_rays);
}

TEST_CASE("the image is the same to the bit whether a packet on one triangle reads it once or "
          "every lane reads its own",
          "[render]") {
    // Textured quads and spheres (the kitchen), smooth meshes on a floor (the bunny, Suzanne),
    // and all of them with materials from MTL files (the showcase); at 2 spp the samples are
    // jittered, so the lanes' barycentrics are anything.
    const std::filesystem::path scenes =
        std::filesystem::path(INKGRID_SOURCE_DIR) / "assets/scenes";
    for (const char* name : {"kitchen.json", "bunny.json", "suzanne.json", "showcase.json"}) {
        INFO(name);
        Scene scene = load_scene(scenes / name).scene;
        scene.image.width = 160, scene.image.height = 120, scene.image.spp = 2;
        const PreparedScene prepared(scene, 2);
        RenderOptions options;
        options.aovs = {Aov::energy, Aov::normal, Aov::depth};
        const RenderResult shared = render(scene, prepared, options);
        options.shared_triangles = false;
        const RenderResult each = render(scene, prepared, options);
        CHECK(identical(shared.beauty, each.beauty));
        for (Aov aov : options.aovs) CHECK(identical(*shared.aov(aov), *each.aov(aov)));
        // The kitchen's packets nearly all see one wall or the floor alone.
        const std::int64_t packets = (160 / 4) * (120 / 4) * 2;
        CHECK(shared.stats.shared_triangle_packets > packets / (name[0] == 'k' ? 2 : 10));
        CHECK(each.stats.shared_triangle_packets == 0);
    }
}

TEST_CASE("a frame drawn into an earlier frame's images is the same as one drawn into new ones",
          "[render]") {
    // The default kitchen with its outlines, at partial tiles and blocks, with AOVs that sum
    // their samples (energy, depth) and one that does not (normal).
    Scene scene = load_default_scene().scene;
    scene.image.width = 130, scene.image.height = 97, scene.image.spp = 2;
    const PreparedScene prepared(scene, 2);
    RenderOptions options;
    options.aovs = {Aov::energy, Aov::normal, Aov::depth};
    const RenderResult fresh = render(scene, prepared, options);

    // What an earlier frame left in the images must not show through: they are filled with a
    // colour no pixel of the kitchen has.
    const auto stale = [&](const RenderOptions& with) {
        RenderResult earlier = render(scene, prepared, with);
        std::fill(earlier.beauty.pixels.begin(), earlier.beauty.pixels.end(), 7.0f);
        for (auto& [aov, image] : earlier.aovs)
            std::fill(image.pixels.begin(), image.pixels.end(), 7.0f);
        return earlier;
    };
    const auto same_as_fresh = [&](const RenderResult& again) {
        CHECK(identical(again.beauty, fresh.beauty));
        for (Aov aov : options.aovs) CHECK(identical(*again.aov(aov), *fresh.aov(aov)));
    };

    SECTION("the same images: drawn into, not allocated again") {
        RenderResult earlier = stale(options);
        const float* beauty = earlier.beauty.pixels.data();
        const float* depth = earlier.aov(Aov::depth)->pixels.data();
        const RenderResult again = render(scene, prepared, options, std::move(earlier));
        CHECK(again.beauty.pixels.data() == beauty);
        CHECK(again.aov(Aov::depth)->pixels.data() == depth);
        same_as_fresh(again);
    }
    SECTION("other AOVs, in another order, and some missing") {
        RenderOptions other = options;
        other.aovs = {Aov::depth, Aov::phong};
        const RenderResult again = render(scene, prepared, options, stale(other));
        REQUIRE(again.aovs.size() == 3);
        same_as_fresh(again);
        CHECK(again.aov(Aov::phong) == nullptr);
    }
    SECTION("images of another size are not drawn into") {
        Scene larger = scene;
        larger.image.width = 131;
        RenderResult earlier = render(larger, prepared, options);
        const RenderResult again = render(scene, prepared, options, std::move(earlier));
        same_as_fresh(again);
    }
    SECTION("an unshaded frame leaves them black") {
        RenderOptions unshaded = options;
        unshaded.shade = false;
        const RenderResult again = render(scene, prepared, unshaded, stale(options));
        CHECK(max_abs_difference(again.beauty, Image(130, 97, 3)) == 0.0f);
    }
    SECTION("a frame cancelled before its first block leaves them black") {
        std::atomic<bool> cancel{true};
        RenderOptions cancelled = options;
        cancelled.cancel = &cancel;
        const RenderResult again = render(scene, prepared, cancelled, stale(options));
        CHECK_FALSE(again.complete);
        CHECK(max_abs_difference(again.beauty, Image(130, 97, 3)) == 0.0f);
        CHECK(max_abs_difference(*again.aov(Aov::depth), Image(130, 97, 1)) == 0.0f);
    }
}

TEST_CASE("nesting on a render: dimming the light never takes a pixel off the grid",
          "[invariant][render]") {
    for (const char* pattern : {"01111111", "00010111", "01011111", "00111111"}) {
        INFO("pattern " << pattern);
        Scene bright = small_kitchen(96, 72, 1);
        bright.image.jitter = false;
        set_pattern(bright, pattern);
        for (Style& s : bright.styles) s.hatch.antialias = hatch::Antialias::none;
        // Lines a pixel wide on screen: the width scales with depth, the nesting must not care.
        if (pattern[2] == '1')
            for (Style& s : bright.styles) s.width_in_pixels = true, s.hatch.width = 1.2f;
        Scene dim = bright;
        for (Light& light : dim.lights) light.color *= 0.55f;
        const Image bright_ink = *render_with(bright, {Aov::ink}).aov(Aov::ink);
        const Image dim_ink = *render_with(dim, {Aov::ink}).aov(Aov::ink);
        int on = 0, kept = 0, gained = 0;
        for (std::size_t i = 0; i < bright_ink.pixels.size(); ++i) {
            if (bright_ink.pixels[i] == 1.0f) {
                ++on;
                kept += dim_ink.pixels[i] == 1.0f;
            } else {
                gained += dim_ink.pixels[i] == 1.0f;
            }
        }
        CHECK(on > 25);
        CHECK(kept == on);
        CHECK(gained > 0); // darker light does draw more
    }
}

TEST_CASE("a cast shadow gets more ink than the lit floor around it", "[invariant][render]") {
    // The ball's shadow: floor pixels whose lit colour drops when the ball is there.
    Scene with_ball = small_kitchen(160, 120, 4);
    Scene without_ball = with_ball;
    std::size_t ball = 0, floor = 0;
    for (std::size_t i = 0; i < with_ball.objects.size(); ++i) {
        if (with_ball.objects[i].name == "ball") ball = i;
        if (with_ball.objects[i].name == "floor") floor = i;
    }
    without_ball.objects[ball].sphere.center.x += 100.0f; // out of view and out of the light
    const RenderResult a = render_with(with_ball, {Aov::ink, Aov::phong, Aov::object});
    const RenderResult b = render_with(without_ball, {Aov::phong, Aov::object});
    const Image& ink = *a.aov(Aov::ink);
    const float* floor_id = nullptr;
    // The floor's id colour, read at the bottom centre of the image (always floor).
    floor_id = a.aov(Aov::object)->at(80, 118);
    (void)floor;
    double in_sum = 0, out_sum = 0;
    int in_count = 0, out_count = 0;
    for (int y = 0; y < 120; ++y)
        for (int x = 0; x < 160; ++x) {
            const float* id_a = a.aov(Aov::object)->at(x, y);
            const float* id_b = b.aov(Aov::object)->at(x, y);
            const bool is_floor = std::memcmp(id_a, floor_id, 3 * sizeof(float)) == 0 &&
                                  std::memcmp(id_b, floor_id, 3 * sizeof(float)) == 0;
            if (!is_floor) continue;
            const float lit_with = a.aov(Aov::phong)->at(x, y)[0];
            const float lit_without = b.aov(Aov::phong)->at(x, y)[0];
            if (lit_with < 0.5f * lit_without)
                in_sum += ink.at(x, y)[0], ++in_count;
            else if (lit_with == lit_without)
                out_sum += ink.at(x, y)[0], ++out_count;
            out_sum += ink.at(x, y)[0], ++out_count;
        }
    REQUIRE(in_count > 200);
    REQUIRE(out_count > 2000);
    const double inside = in_sum / in_count, outside = out_sum / out_count;
    INFO("mean ink inside the shadow " << inside << ", outside " << outside);
    CHECK(inside > 2.0 * outside);
}

TEST_CASE("a red light draws red lines", "[invariant][render]") {
    const Scene scene = scene_from_json(R"({
      "camera": { "position": [0, 0, 3], "look_at": [0, 0, 0], "fov": 40 },
      "image": { "width": 64, "height": 64, "spp": 4 },
      "ambient": [0, 0, 0],
      "lights": [ { "type": "directional", "direction": [0, 0, -1], "color": [1, 0, 0], "intensity": 0.3 } ],
      "materials": { "white": { "diffuse": [0.9, 0.9, 0.9] } },
      "objects": [ { "type": "plane", "normal": [0, 0, 1], "size": [4, 4], "material": "white",
                     "style": { "pattern": "crosshatch", "gap": 0.25, "width": 0.05, "k": 2,
                                "grid": { "rotate": [0, 0, 30] } } } ]
    })");
    const RenderResult r = render_with(scene, {Aov::ink});
    int lines = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            if (r.aov(Aov::ink)->at(x, y)[0] < 0.99f) continue;
            ++lines;
            const float* c = r.beauty.at(x, y);
            CHECK(c[0] > 0.2f);
            // Up to 1% of the white surface colour may show at a line's edge.
            CHECK(c[1] < 0.01f);
            CHECK(c[2] < 0.01f);
            CHECK(c[0] > 20.0f * c[1]);
        }
    CHECK(lines > 100);
}

TEST_CASE("pixels that see only the background are exactly its colour, in every image",
          "[render]") {
    // A small sphere off-centre, its silhouette outlined, at 4 spp: whole 4x4 blocks see only
    // the background, others see both (61x47 also leaves partial blocks at the edges).
    const std::string camera_towards = R"({
      "camera": { "position": [0, 0, 6], "look_at": [LOOK], "up": [0, 1, 0], "fov": 40 },
      "image": { "width": 61, "height": 47, "spp": 4 },
      "background": [0.2, 0.45, 0.7],
      "lights": [ { "type": "point", "position": [3, 4, 5], "color": [1, 1, 1] } ],
      "materials": { "m": { "diffuse": [0.8, 0.3, 0.2], "specular": [0.3, 0.3, 0.3], "shininess": 20 } },
      "outline": { "width": 1.5 },
      "objects": [ { "type": "sphere", "center": [0.8, 0.3, 0], "radius": 0.7, "material": "m" } ]
    })";
    const auto scene_looking_at = [&](const std::string& target) {
        std::string json = camera_towards;
        json.replace(json.find("LOOK"), 4, target);
        return scene_from_json(json);
    };
    const glm::vec3 background(0.2f, 0.45f, 0.7f);
    const std::vector<Aov> aovs = {Aov::phong, Aov::surface, Aov::ink,
                                   Aov::depth, Aov::normal,  Aov::outline};

    SECTION("beside a sphere") {
        const RenderResult r = render_with(scene_looking_at("0, 0, 0"), aovs);
        int empty = 0, seen = 0;
        for (int y = 0; y < r.beauty.height; ++y)
            for (int x = 0; x < r.beauty.width; ++x) {
                if (r.aov(Aov::depth)->at(x, y)[0] > 0.0f) {
                    ++seen;
                    continue;
                }
                // No sample hit anything; a line may still cover the pixel next to the sphere.
                if (r.aov(Aov::outline)->at(x, y)[0] > 0.0f) continue;
                ++empty;
                for (int c = 0; c < 3; ++c) {
                    CHECK(r.beauty.at(x, y)[c] == background[c]);
                    CHECK(r.aov(Aov::phong)->at(x, y)[c] == background[c]);
                    CHECK(r.aov(Aov::surface)->at(x, y)[c] == background[c]);
                    CHECK(r.aov(Aov::normal)->at(x, y)[c] == 0.0f);
                }
                CHECK(r.aov(Aov::ink)->at(x, y)[0] == 0.0f);
            }
        CHECK(empty > 61 * 47 / 2); // the sphere covers a small part of the frame
        CHECK(seen > 100);
    }

    SECTION("looking away from everything") {
        const RenderResult r = render_with(scene_looking_at("0, 0, 12"), aovs);
        for (std::size_t i = 0; i < r.beauty.pixels.size(); ++i)
            REQUIRE(r.beauty.pixels[i] == background[int(i % 3)]);
        CHECK(r.stats.primary_rays == 61 * 47 * 4);
        CHECK(r.stats.shadow_rays == 0);
        CHECK(max_abs_difference(*r.aov(Aov::outline), Image(61, 47, 1)) == 0.0f);
    }
}

TEST_CASE("an unshaded frame traces the same rays as the shaded one and leaves the image black",
          "[render]") {
    // The bench's raw limit replays the unshaded frame's rays, outline probes included: the
    // rings traced late, for a sample that sees what the screen passed over, and the rays that
    // place a line's edge.
    Scene scene = small_kitchen(70, 45, 2); // partial tiles and blocks
    const bool outlines = GENERATE(false, true);
    INFO("outlines " << outlines);
    for (Style& style : scene.styles) style.outline.enabled = outlines;
    const PreparedScene prepared(scene, 2);
    RenderOptions options;
    options.threads = 2;
    options.tile_size = 16; // the probes traced depend on the tiles
    const RenderResult shaded = render(scene, prepared, options);
    options.shade = false;
    const RenderResult unshaded = render(scene, prepared, options);
    CHECK(unshaded.stats.primary_rays == shaded.stats.primary_rays);
    CHECK(unshaded.stats.shadow_rays == shaded.stats.shadow_rays);
    CHECK(unshaded.stats.probe_rays == shaded.stats.probe_rays);
    CHECK((shaded.stats.probe_rays > 0) == outlines);
    CHECK(unshaded.stats.trace_seconds > 0.0);
    CHECK(unshaded.stats.trace_seconds <= unshaded.stats.render_seconds);
    CHECK(max_abs_difference(unshaded.beauty, Image(70, 45, 3)) == 0.0f);
    CHECK(max_abs_difference(shaded.beauty, Image(70, 45, 3)) > 0.0f);

    // Untimed inside, as the bench's unshaded frame runs: the same rays, no trace time.
    options.time_trace = false;
    const RenderResult untimed = render(scene, prepared, options);
    CHECK(untimed.stats.primary_rays == shaded.stats.primary_rays);
    CHECK(untimed.stats.shadow_rays == shaded.stats.shadow_rays);
    CHECK(untimed.stats.probe_rays == shaded.stats.probe_rays);
    CHECK(untimed.stats.trace_seconds == 0.0);
    CHECK(max_abs_difference(untimed.beauty, Image(70, 45, 3)) == 0.0f);
}
