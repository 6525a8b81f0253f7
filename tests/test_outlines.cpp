// Outlines on real renders: where the lines fall (against geometry projected analytically), which
// kinds appear, how wide they are, and what they leave alone.
#include "render_helpers.h"

#include "hatch/pattern.h"
#include "io/scene_loader.h"
#include "renderer/outline.h"
#include "renderer/outline_tracer.h"
#include "renderer/transparent.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <catch2/catch.hpp>

using namespace inkgrid;
using namespace inkgrid::test;

namespace {

/// Projects world points to pixel coordinates exactly as the renderer's pinhole camera does.
struct Projector {
    glm::vec3 eye, forward, right, up;
    float pixel;
    int width, height;

    explicit Projector(const Scene& scene)
        : eye(scene.camera.position), width(scene.image.width), height(scene.image.height) {
        forward = glm::normalize(scene.camera.look_at - eye);
        right = glm::normalize(glm::cross(forward, scene.camera.up));
        up = glm::cross(right, forward);
        pixel = 2.0f * std::tan(0.5f * glm::radians(scene.camera.fov_degrees)) / float(height);
    }
    glm::vec2 operator()(glm::vec3 p) const {
        const glm::vec3 v = p - eye;
        const float z = glm::dot(v, forward);
        return {0.5f * float(width) + glm::dot(v, right) / (z * pixel),
                0.5f * float(height) - glm::dot(v, up) / (z * pixel)};
    }
};

struct Segment {
    glm::vec2 a, b;
};

float distance_to_segment(glm::vec2 p, const Segment& s) {
    const glm::vec2 d = s.b - s.a;
    const float t = std::clamp(glm::dot(p - s.a, d) / glm::dot(d, d), 0.0f, 1.0f);
    return glm::length(p - (s.a + t * d));
}

float distance_to_any(glm::vec2 p, const std::vector<Segment>& segments) {
    float best = std::numeric_limits<float>::infinity();
    for (const Segment& s : segments) best = std::min(best, distance_to_segment(p, s));
    return best;
}

/// The edges of an axis-aligned box, each with whether it is on the silhouette (one adjacent
/// face towards the eye, one away) or inside the outline (both towards it); hidden edges left out.
struct BoxEdges {
    std::vector<Segment> silhouette, inner;
};

BoxEdges box_edges(glm::vec3 center, glm::vec3 size, glm::vec3 eye, const Projector& project) {
    BoxEdges edges;
    const glm::vec3 half = 0.5f * size;
    const auto faces_eye = [&](glm::vec3 n) {
        return glm::dot(n, eye - (center + n * half)) > 0.0f;
    };
    for (int i = 0; i < 3; ++i)
        for (int j = i + 1; j < 3; ++j)
            for (float si : {-1.0f, 1.0f})
                for (float sj : {-1.0f, 1.0f}) {
                    glm::vec3 a(0.0f), b(0.0f);
                    a[i] = si, b[j] = sj;
                    const int k = 3 - i - j;
                    glm::vec3 p = center + a * half + b * half, q = p;
                    p[k] -= half[k], q[k] += half[k];
                    const bool fa = faces_eye(a), fb = faces_eye(b);
                    if (!fa && !fb) continue;
                    (fa && fb ? edges.inner : edges.silhouette).push_back({project(p), project(q)});
                }
    return edges;
}

float sum(const Image& image) {
    double total = 0;
    for (float v : image.pixels) total += v;
    return float(total);
}

/// A unit cube on a plain floor, a wall far behind, seen from above one corner.
std::string cube_scene(const std::string& outline, int width = 200, int height = 150) {
    return R"({
      "camera": { "position": [2.2, 1.9, 3.1], "look_at": [0, 0.45, 0], "fov": 35 },
      "image": { "width": )" +
           std::to_string(width) + R"(, "height": )" + std::to_string(height) +
           R"(, "spp": 4 },
      "outline": )" +
           outline +
           R"(,
      "objects": [
        { "type": "box", "center": [0, 0.5, 0], "size": [1, 1, 1] },
        { "type": "plane", "point": [0, 0, -4], "normal": [0, 0, 1], "size": [40, 40] }
      ]
    })";
}

} // namespace

TEST_CASE("silhouette pixels of a cube lie within a pixel of its projected outline",
          "[outline][render]") {
    const Scene scene = scene_from_json(cube_scene(
        R"({ "width": 1, "units": "pixels", "crease": false, "boundary": false,
             "intersection": false })"));
    const RenderResult r = render_with(scene, {Aov::outline});
    const Image& outline = *r.aov(Aov::outline);
    const Projector project(scene);
    const BoxEdges edges = box_edges({0, 0.5f, 0}, glm::vec3(1.0f), scene.camera.position, project);
    REQUIRE(edges.silhouette.size() == 6);
    REQUIRE(edges.inner.size() == 3);

    float perimeter = 0, worst = 0;
    for (const Segment& s : edges.silhouette) perimeter += glm::length(s.b - s.a);
    for (int y = 0; y < outline.height; ++y)
        for (int x = 0; x < outline.width; ++x) {
            const float ink = outline.at(x, y)[0];
            if (ink < 0.25f) continue;
            const float d = distance_to_any({x + 0.5f, y + 0.5f}, edges.silhouette);
            worst = std::max(worst, d);
        }
    INFO("farthest inked pixel centre from the projected silhouette: " << worst << " px");
    CHECK(worst <= 1.0f);
    // And the line is all there: the ink adds up to its length times its width.
    INFO("ink " << sum(outline) << " for a perimeter of " << perimeter << " px");
    CHECK(sum(outline) == Approx(perimeter * 1.0f).epsilon(0.05));
}

TEST_CASE("a box's visible edges are creased at 90 degrees; its flat faces stay clean",
          "[outline][render]") {
    const Scene scene = scene_from_json(cube_scene(R"({ "width": 2, "units": "pixels" })"));
    const RenderResult r = render_with(scene, {Aov::outline});
    const Image& outline = *r.aov(Aov::outline);
    const Projector project(scene);
    const BoxEdges edges = box_edges({0, 0.5f, 0}, glm::vec3(1.0f), scene.camera.position, project);

    // Along each inner edge, away from its ends, the line is solid.
    for (const Segment& s : edges.inner)
        for (float t = 0.2f; t <= 0.8f; t += 0.05f) {
            const glm::vec2 p = s.a + t * (s.b - s.a);
            float darkest = 0;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    darkest = std::max(darkest, outline.at(int(p.x) + dx, int(p.y) + dy)[0]);
            INFO("inner edge at (" << p.x << ", " << p.y << ")");
            CHECK(darkest > 0.9f);
        }
    // Pixels of the faces more than 1.5 px from any visible edge carry no ink at all; the
    // floor-less wall behind is clean too, except where the cube meets nothing.
    std::vector<Segment> all = edges.silhouette;
    all.insert(all.end(), edges.inner.begin(), edges.inner.end());
    int inked_away = 0, checked = 0;
    for (int y = 0; y < outline.height; ++y)
        for (int x = 0; x < outline.width; ++x) {
            if (distance_to_any({x + 0.5f, y + 0.5f}, all) <= 1.5f + 0.71f) continue;
            ++checked;
            inked_away += outline.at(x, y)[0] > 0.0f;
        }
    CHECK(checked > 20000);
    CHECK(inked_away == 0);

    // With creases off, the inner edges carry no line.
    Scene no_crease = scene;
    for (Style& style : no_crease.styles) style.outline.crease = false;
    const Image plain = *render_with(no_crease, {Aov::outline}).aov(Aov::outline);
    for (const Segment& s : edges.inner) {
        const glm::vec2 p = s.a + 0.5f * (s.b - s.a);
        CHECK(plain.at(int(p.x), int(p.y))[0] == 0.0f);
    }
}

namespace {
/// A latitude-longitude sphere of `rings` x 2 `rings` quads, flat-faceted.
Mesh tessellated_sphere(glm::vec3 center, float radius, int rings) {
    Mesh mesh;
    const int segments = 2 * rings;
    for (int i = 0; i <= rings; ++i)
        for (int j = 0; j <= segments; ++j) {
            const float theta = 3.14159265f * float(i) / float(rings);
            const float phi = 2.0f * 3.14159265f * float(j) / float(segments);
            mesh.positions.push_back(center + radius * glm::vec3(std::sin(theta) * std::cos(phi),
                                                                 std::cos(theta),
                                                                 std::sin(theta) * std::sin(phi)));
        }
    const auto at = [&](int i, int j) { return std::uint32_t(i * (segments + 1) + j); };
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < segments; ++j) {
            if (i > 0) mesh.triangles.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
            if (i < rings - 1)
                mesh.triangles.push_back({at(i, j + 1), at(i + 1, j), at(i + 1, j + 1)});
        }
    return mesh;
}

Scene sphere_scene(int rings) {
    Scene scene = scene_from_json(R"({
      "camera": { "position": [0, 0, 4], "look_at": [0, 0, 0], "fov": 40 },
      "image": { "width": 160, "height": 120, "spp": 4 },
      "outline": { "width": 2, "units": "pixels" },
      "objects": [ { "type": "sphere", "radius": 1 } ]
    })");
    scene.objects[0].kind = ShapeKind::mesh;
    scene.objects[0].mesh = tessellated_sphere(glm::vec3(0.0f), 1.0f, rings);
    return scene;
}
} // namespace

TEST_CASE("a finely tessellated sphere has no line but its silhouette", "[outline][render]") {
    // 48 x 96 quads: neighbouring facets meet at under 8 degrees, far below the 60 default.
    const Scene scene = sphere_scene(48);
    const RenderResult r = render_with(scene, {Aov::outline, Aov::object});
    const Image& outline = *r.aov(Aov::outline);
    const Image& object = *r.aov(Aov::object);
    const auto on_sphere = [&](int x, int y) { return object.at(x, y)[0] > 0.0f; };
    int interior = 0, inked_interior = 0;
    for (int y = 4; y < outline.height - 4; ++y)
        for (int x = 4; x < outline.width - 4; ++x) {
            bool deep = true; // every pixel within 3 px sees only the sphere
            for (int dy = -3; dy <= 3 && deep; ++dy)
                for (int dx = -3; dx <= 3 && deep; ++dx)
                    deep = on_sphere(x + dx, y + dy) &&
                           object.at(x + dx, y + dy)[0] == object.at(x, y)[0];
            if (!deep) continue;
            ++interior;
            inked_interior += outline.at(x, y)[0] > 0.0f;
        }
    CHECK(interior > 3000);
    CHECK(inked_interior == 0);
    // The silhouette is there: a circle of radius about 1 / (4 tan 20 deg) of the half height.
    const float radius_px = 60.0f / (std::tan(glm::radians(20.0f)) * std::sqrt(15.0f));
    const float circumference = 2.0f * 3.14159265f * radius_px;
    INFO("ink " << sum(outline) << ", circumference " << circumference);
    CHECK(sum(outline) == Approx(2.0f * circumference).epsilon(0.1));

    // A coarse sphere (8 x 16 quads, 22.5 degrees between facets) creases at a 20 degree angle.
    Scene coarse = sphere_scene(8);
    for (Style& style : coarse.styles) style.outline.crease_degrees = 20.0f;
    const Image creased = *render_with(coarse, {Aov::outline}).aov(Aov::outline);
    CHECK(sum(creased) > 2.0f * sum(outline));
}

TEST_CASE("the alpha AOV covers the scene and the ink outside it, and nothing else",
          "[outline][render][aov]") {
    // Without outlines, alpha is the sphere's coverage: its area in pixels, within the sampling
    // error of 4 spp along its edge.
    Scene plain = sphere_scene(48);
    for (Style& style : plain.styles) style.outline.enabled = false;
    const Image bare = *render_with(plain, {Aov::alpha}).aov(Aov::alpha);
    const float radius_px = 60.0f / (std::tan(glm::radians(20.0f)) * std::sqrt(15.0f));
    const float area = 3.14159265f * radius_px * radius_px;
    INFO("alpha " << sum(bare) << ", disc " << area);
    CHECK(sum(bare) == Approx(area).epsilon(0.01));
    CHECK(bare.at(0, 0)[0] == 0.0f);
    CHECK(bare.at(80, 60)[0] == 1.0f);

    // With them, the ink beyond the silhouette counts too: alpha is at least the outline's
    // coverage and at least the bare coverage everywhere, and it adds the ink that falls outside,
    // half the line's, since a silhouette's line is centred on it (measured: 0.495).
    const RenderResult inked = render_with(sphere_scene(48), {Aov::alpha, Aov::outline});
    const Image& alpha = *inked.aov(Aov::alpha);
    const Image& outline = *inked.aov(Aov::outline);
    int below = 0, above_one = 0;
    for (int y = 0; y < alpha.height; ++y)
        for (int x = 0; x < alpha.width; ++x) {
            const float a = alpha.at(x, y)[0];
            below += a < outline.at(x, y)[0] - 1e-6f || a < bare.at(x, y)[0] - 1e-6f;
            above_one += a > 1.0f + 1e-6f;
        }
    CHECK(below == 0);
    CHECK(above_one == 0);
    CHECK(sum(alpha) - sum(bare) == Approx(0.5f * sum(outline)).epsilon(0.1));
    CHECK(alpha.at(0, 0)[0] == 0.0f);
}

TEST_CASE("the transparent image over another background is the render with that background",
          "[outline][render][aov][transparent]") {
    // Every sample is linear in the background, so taking it out with the alpha AOV and putting
    // another in its place must give what rendering with the other gives: along the silhouette,
    // in the ink beyond it, and in the open background alike. A red ink shows the line's colour
    // is kept.
    Scene scene = sphere_scene(48);
    for (Style& style : scene.styles) style.outline.color = glm::vec3(0.8f, 0.1f, 0.1f);
    Scene other = scene;
    scene.background = glm::vec3(0.2f, 0.5f, 0.9f);
    other.background = glm::vec3(1.0f, 0.9f, 0.0f);
    const RenderResult first = render_with(scene, {Aov::alpha});
    const Image rgba = transparent_image(first.beauty, *first.aov(Aov::alpha), scene.background);
    const Image expected = render_with(other, {}).beauty;
    REQUIRE(rgba.channels == 4);
    Image composite(rgba.width, rgba.height, 3);
    int edge = 0; // pixels partly covered, where the test has something to check
    for (int y = 0; y < rgba.height; ++y)
        for (int x = 0; x < rgba.width; ++x) {
            const float* p = rgba.at(x, y);
            edge += p[3] > 0.0f && p[3] < 1.0f;
            for (int c = 0; c < 3; ++c)
                composite.at(x, y)[c] = p[c] + (1.0f - p[3]) * other.background[c];
        }
    CHECK(edge > 300);
    CHECK(max_abs_difference(composite, expected) < 1e-5f);
    // Where only the background shows, nothing is left.
    for (int c = 0; c < 4; ++c) CHECK(rgba.at(0, 0)[c] == 0.0f);
    CHECK_THROWS_AS(transparent_image(first.beauty, first.beauty, scene.background),
                    std::invalid_argument);
}

TEST_CASE("line width matches the request at two resolutions, relative or in pixels",
          "[outline][render]") {
    // A wall's left edge, seen straight on, in front of the background: a vertical silhouette.
    const auto measure = [](const std::string& units, int height) {
        Scene scene = scene_from_json(R"({
          "camera": { "position": [0, 0, 5], "look_at": [0, 0, 0], "fov": 40 },
          "image": { "width": 128, "height": 128, "spp": 4 },
          "outline": { "width": 3, "units": ")" +
                                      units + R"(" },
          "objects": [ { "type": "plane", "point": [2, 0, 0], "normal": [0, 0, 1],
                         "size": [4, 10] } ]
        })");
        scene.image.width = scene.image.height = height; // as --width/--height would
        const Image outline = *render_with(scene, {Aov::outline}).aov(Aov::outline);
        // Integrated ink across the edge, averaged over the middle rows.
        double total = 0;
        int rows = 0;
        for (int y = height / 4; y < 3 * height / 4; ++y, ++rows)
            for (int x = 0; x < outline.width; ++x) total += outline.at(x, y)[0];
        return float(total / rows);
    };
    const float relative_128 = measure("relative", 128), relative_256 = measure("relative", 256);
    const float pixels_128 = measure("pixels", 128), pixels_256 = measure("pixels", 256);
    INFO("relative: " << relative_128 << " px at 128, " << relative_256 << " px at 256");
    INFO("pixels: " << pixels_128 << " px at 128, " << pixels_256 << " px at 256");
    CHECK(relative_128 == Approx(3.0f).epsilon(0.05));
    CHECK(relative_256 == Approx(6.0f).epsilon(0.05));
    CHECK(pixels_128 == Approx(3.0f).epsilon(0.05));
    CHECK(pixels_256 == Approx(3.0f).epsilon(0.05));
}

TEST_CASE("two crossing boxes get a line along their intersection", "[outline][render]") {
    // A thin slab through the middle of a cube: its top face meets the cube's front face along
    // y = 0.6, z = 0.5.
    const std::string json = R"({
      "camera": { "position": [0.6, 2.0, 3.5], "look_at": [0, 0.5, 0], "fov": 35 },
      "image": { "width": 200, "height": 150, "spp": 4 },
      "outline": { "width": 2, "units": "pixels" },
      "objects": [
        { "type": "box", "center": [0, 0.5, 0], "size": [1, 1, 1] },
        { "type": "box", "center": [0, 0.5, 0], "size": [2.4, 0.2, 2] }
      ]
    })";
    Scene scene = scene_from_json(json);
    const Projector project(scene);
    const Segment crossing{project({-0.4f, 0.6f, 0.5f}), project({0.4f, 0.6f, 0.5f})};
    const auto ink_along = [&](const Scene& s) {
        const Image outline = *render_with(s, {Aov::outline}).aov(Aov::outline);
        float weakest = 1.0f;
        for (float t = 0.0f; t <= 1.0f; t += 0.05f) {
            const glm::vec2 p = crossing.a + t * (crossing.b - crossing.a);
            float darkest = 0;
            for (int dy = -1; dy <= 1; ++dy)
                darkest = std::max(darkest, outline.at(int(p.x), int(p.y) + dy)[0]);
            weakest = std::min(weakest, darkest);
        }
        return weakest;
    };
    CHECK(ink_along(scene) > 0.9f);
    for (Style& style : scene.styles) style.outline.intersection = false;
    CHECK(ink_along(scene) == 0.0f);
}

TEST_CASE("outlines ink over the hatching and nothing else", "[outline][invariant][render]") {
    Scene scene = small_kitchen(96, 72, 1);
    scene.image.jitter = false;
    for (Style& style : scene.styles) style.hatch.pattern = *hatch::parse_pattern("11111111");
    const RenderResult plain = render_with(scene, {Aov::phong});

    // Enabled with every kind switched off: the very same image.
    Scene no_kinds = scene;
    for (Style& style : no_kinds.styles) {
        style.outline.enabled = true;
        style.outline.silhouette = style.outline.boundary = false;
        style.outline.crease = style.outline.intersection = false;
    }
    CHECK(identical(render_with(no_kinds, {}).beauty, plain.beauty));

    // On: at one sample per pixel the beauty is the Phong colour mixed towards the ink colour
    // by exactly the outline coverage.
    Scene inked = scene;
    for (Style& style : inked.styles) {
        style.outline.enabled = true;
        style.outline.width_relative = false;
        style.outline.color = glm::vec3(0.1f, 0.2f, 0.9f);
    }
    const RenderResult r = render_with(inked, {Aov::phong, Aov::outline});
    const Image& phong = *r.aov(Aov::phong);
    const Image& outline = *r.aov(Aov::outline);
    CHECK(sum(outline) > 100.0f);
    float worst = 0;
    for (int y = 0; y < r.beauty.height; ++y)
        for (int x = 0; x < r.beauty.width; ++x)
            for (int c = 0; c < 3; ++c) {
                const float a = outline.at(x, y)[0];
                const float expected =
                    phong.at(x, y)[c] + a * (inked.styles[0].outline.color[c] - phong.at(x, y)[c]);
                worst = std::max(worst, std::abs(r.beauty.at(x, y)[c] - expected));
            }
    CHECK(worst < 1e-5f);
}

TEST_CASE("outlined images are the same for 1 and 2 threads", "[outline][render]") {
    Scene scene = small_kitchen(150, 101, 4);
    for (Style& style : scene.styles) style.outline.enabled = true;
    // The tiles are chosen per thread count (32 pixels for one thread here, 16 for two), and
    // the probes traced depend on them; with the tiles fixed, so do the probes.
    const PreparedScene prepared(scene, 2);
    RenderOptions options;
    options.aovs = {Aov::outline};
    for (int tile_size : {0, 16}) {
        INFO("tile size " << tile_size);
        options.tile_size = tile_size;
        options.threads = 1;
        const RenderResult one = render(scene, prepared, options);
        options.threads = 2;
        const RenderResult two = render(scene, prepared, options);
        CHECK(identical(one.beauty, two.beauty));
        CHECK(identical(*one.aov(Aov::outline), *two.aov(Aov::outline)));
        if (tile_size != 0) CHECK(one.stats.probe_rays == two.stats.probe_rays);
        CHECK(one.stats.probe_rays >= 150 * 101 * 2); // the screen around every block, at least
    }
}

TEST_CASE("the screen only saves rays: every block tracing its rings gives the same image",
          "[outline][render]") {
    // Scenes with silhouettes, creases, intersections, material boundaries, spheres and thin
    // features; at 1 spp the samples sit at the pixel centres, at 4 they are jittered. The last
    // case traces two rings of 12 probes a pixel instead of the scenes' one ring of 8.
    const std::filesystem::path scenes =
        std::filesystem::path(INKGRID_SOURCE_DIR) / "assets/scenes";
    struct Case {
        const char* name;
        int spp;
        bool two_rings;
    };
    for (const Case& c : {Case{"kitchen.json", 1, false}, Case{"kitchen.json", 4, false},
                          Case{"outlines.json", 1, false}, Case{"outlines.json", 4, false},
                          Case{"suzanne.json", 1, false}, Case{"suzanne.json", 4, false},
                          Case{"showcase.json", 1, false}, Case{"showcase.json", 4, false},
                          Case{"outlines.json", 4, true}}) {
        INFO(c.name << " at " << c.spp << " spp" << (c.two_rings ? ", two rings of 12" : ""));
        Scene scene = load_scene(scenes / c.name).scene;
        scene.image.spp = c.spp; // at the scenes' own 640x480
        if (c.two_rings) scene.outline.probes = 12, scene.outline.rings = 2;
        const PreparedScene prepared(scene, 2);
        RenderOptions options;
        options.threads = 2;
        options.aovs = {Aov::outline};
        const RenderResult screened = render(scene, prepared, options);
        options.outline_screen = false;
        const RenderResult everywhere = render(scene, prepared, options);
        CHECK(max_abs_difference(*screened.aov(Aov::outline), *everywhere.aov(Aov::outline)) ==
              0.0f);
        CHECK(max_abs_difference(screened.beauty, everywhere.beauty) == 0.0f);
        CHECK(screened.stats.probe_rays < everywhere.stats.probe_rays);
        CHECK(max_abs_difference(*screened.aov(Aov::outline), Image(640, 480, 1)) > 0.0f);
    }
}

TEST_CASE("a feature the screen's lattice passes over still gets its line where it is seen",
          "[outline][render]") {
    // A post 0.3 pixels wide in front of a wall, between two columns of the screen's lattice
    // (1.25 pixels apart): every screen ray near it sees the wall. The samples that see the post
    // must find that out themselves and trace their rings: in a block the screen finds plain, and
    // in one where it saw another line (the edge of a box 3.4 pixels to the left), beyond the
    // reach of the post's pixel.
    const std::string post =
        R"({ "type": "box", "center": [-0.0087, 0, 0.25], "size": [0.0066, 1, 0.5] })";
    const std::string box =
        R"({ "type": "box", "center": [-0.5415, 0, 0.25], "size": [0.917, 1, 0.5] })";
    for (bool beside_a_line : {false, true}) {
        INFO((beside_a_line ? "beside another line" : "alone"));
        const Scene scene = scene_from_json(R"({
          "camera": { "position": [0, 0, 5], "look_at": [0, 0, 0], "fov": 40 },
          "image": { "width": 200, "height": 150, "spp": 1, "jitter": false },
          "outline": { "width": 2, "units": "pixels" },
          "objects": [
            { "type": "plane", "point": [0, 0, 0], "normal": [0, 0, 1], "size": [20, 20] },
            )" + post + (beside_a_line ? ", " + box : std::string()) +
                                            "]}");
        const Projector project(scene);
        const auto span = [&](float x0, float x1) {
            float left = std::numeric_limits<float>::infinity(), right = -left;
            for (float x : {x0, x1})
                for (float z : {0.0f, 0.5f}) {
                    const float at = project({x, 0.0f, z}).x;
                    left = std::min(left, at), right = std::max(right, at);
                }
            return std::pair{left, right};
        };
        const auto [left, right] = span(-0.0087f - 0.0033f, -0.0087f + 0.0033f);
        INFO("the post spans x = " << left << " to " << right);
        REQUIRE(right - left < 0.5f);
        REQUIRE(std::floor(right / OutlineTracer::kScreenSpacing) ==
                std::floor(left / OutlineTracer::kScreenSpacing)); // no lattice column on it
        const int column = int(std::floor(left));
        const float centre = float(column) + 0.5f; // where the pixel's sample is
        REQUIRE(centre > left);
        REQUIRE(centre < right);
        if (beside_a_line) {
            // The box's edge lies in the post's 4x4 block, but more than the rings' radius and
            // a lattice step from the post's pixel centre.
            const float edge = span(-0.5415f + 0.4585f, -0.5415f + 0.4585f).second;
            INFO("the box's edge is at x = " << edge);
            REQUIRE(int(edge) / 4 == column / 4);
            REQUIRE(edge < centre - probe_radius(2.0f, 1.0f) - OutlineTracer::kScreenSpacing);
        }

        // The post covers rows of about 60 to 90. Its pixels get the ink that rings everywhere
        // give them: ink where the ring finds the post's edges (a ring that lands on the post
        // itself sees a sliver, which the edge model inks less).
        const PreparedScene prepared(scene, 2);
        RenderOptions options;
        options.aovs = {Aov::outline};
        const Image screened = *render(scene, prepared, options).aov(Aov::outline);
        options.outline_screen = false;
        const Image everywhere = *render(scene, prepared, options).aov(Aov::outline);
        int inked = 0;
        for (int y = 65; y <= 85; ++y) {
            INFO("row " << y);
            CHECK(screened.at(column, y)[0] == everywhere.at(column, y)[0]);
            inked += screened.at(column, y)[0] > 0.5f;
        }
        CHECK(inked >= 18);
    }
}

TEST_CASE("the coverage of a line and the distance to an edge", "[outline]") {
    // Coverage of a box footprint by a line: exact values, and the integral is the width.
    CHECK(line_coverage(0.0f, 2.0f, 1.0f) == 1.0f);
    CHECK(line_coverage(1.0f, 2.0f, 1.0f) == Approx(0.5f));
    CHECK(line_coverage(-1.0f, 2.0f, 1.0f) == Approx(0.5f));
    CHECK(line_coverage(1.5f, 2.0f, 1.0f) == 0.0f);
    CHECK(line_coverage(0.0f, 0.5f, 1.0f) == Approx(0.5f)); // thinner than the footprint
    for (float width : {0.5f, 1.0f, 2.5f}) {
        double integral = 0;
        for (float d = -5.0f; d < 5.0f; d += 0.001f)
            integral += 0.001 * line_coverage(d, width, 0.7f);
        CHECK(integral == Approx(width).epsilon(0.002));
    }
    CHECK(distance_to_line({0, 0}, {1, -1}, {1, 1}) == Approx(1.0f));
}

TEST_CASE("a sample the packet test lets through is one line_owner finds no line for",
          "[outline]") {
    // Two objects: a sphere-like curved one (0) and a creasing mesh (1), every kind of line on.
    std::vector<OutlineRule> rules(2);
    for (OutlineRule& r : rules) {
        r.silhouette = r.boundary = r.crease = r.intersection = true;
        r.cos_crease = std::cos(glm::radians(30.0f));
    }
    const glm::vec3 eye(0.0f);
    DepthTolerance threshold; // 0.02 of the distance (orthographic: of 3 units)
    std::uint32_t state = 5;
    const auto uniform = [&](float lo, float hi) {
        state = state * 1664525u + 1013904223u;
        return lo + (hi - lo) * float(state >> 8) * 0x1p-24f;
    };
    // Rays from one eye, or (half the rounds) an orthographic camera's, parallel to +z from
    // the plane z = 0.
    bool orthographic = false;
    const auto surface = [&](std::uint32_t object, glm::vec3 point, glm::vec3 normal) {
        ProbeSurface s;
        s.object = object;
        s.curved = object == 0;
        s.origin = orthographic ? glm::vec3(point.x, point.y, 0.0f) : eye;
        s.dir = orthographic ? glm::vec3(0.0f, 0.0f, 1.0f) : glm::normalize(point - eye);
        s.t = glm::length(point - s.origin);
        s.position = point;
        s.ng = glm::dot(normal, s.dir) > 0.0f ? -normal : normal;
        return s;
    };
    int accepted = 0, compared = 0;
    for (int round = 0; round < 8000; ++round) {
        orthographic = round / 2 % 2 == 1;
        threshold.per_distance = orthographic ? 0.0f : 1.0f;
        threshold.fixed = orthographic ? 3.0f : 0.0f;
        // A plain surface, and a sample near it: same or other object and material, on the same
        // plane or off it, tilted a little or a lot, now and then the background.
        const glm::vec3 normal = glm::normalize(glm::vec3(uniform(-1, 1), uniform(-1, 1), 1.0f));
        const glm::vec3 point(uniform(-1, 1), uniform(-1, 1), uniform(4, 6));
        ProbeSurface plain = surface(round % 2, point, normal);
        if (round % 11 == 0) plain = ProbeSurface{};
        glm::vec3 along = glm::cross(normal, glm::vec3(0.3f, 1.0f, 0.2f));
        along = glm::normalize(along) * uniform(0.0f, 0.05f);
        const float lift = round % 3 == 0 ? uniform(-0.3f, 0.3f) : 0.0f;
        const float tilt = round % 4 == 0 ? uniform(0.0f, 1.5f) : uniform(0.0f, 0.1f);
        const glm::vec3 tilted = glm::normalize(normal + tilt * glm::normalize(along + 1e-6f));
        ProbeSurface lane = surface(plain.object == kNoHit ? std::uint32_t(round % 2)
                                                           : plain.object ^ (round % 7 == 0),
                                    point + along + lift * normal, tilted);
        lane.curved = lane.object == 0;
        lane.material = round % 13 == 0 ? 1 : 0;
        if (round % 17 == 0) lane = ProbeSurface{};
        const OutlineLanes lanes{&lane.object,
                                 &lane.material,
                                 {&lane.position.x, &lane.position.y, &lane.position.z},
                                 {&lane.ng.x, &lane.ng.y, &lane.ng.z},
                                 {&lane.origin.x, &lane.origin.y, &lane.origin.z},
                                 {&lane.dir.x, &lane.dir.y, &lane.dir.z},
                                 &lane.t};
        const float cos_crease = plain.object == kNoHit ? 1.0f : rules[plain.object].cos_crease;
        const bool shares = shares_surface(plain, lanes, 0, threshold, cos_crease);
        INFO("round " << round);
        if (shares) {
            CHECK(line_owner(plain, lane, rules, threshold).object == kNoHit);
            ++accepted;
        }
        ++compared;
    }
    // The test lets most same-surface samples through, or it would save nothing.
    CHECK(accepted > compared / 4);
    CHECK(accepted < compared);
}

TEST_CASE("a slanted line's ink integrates to its width with every ring layout and refinement",
          "[outline][render]") {
    // The wall's left edge, seen straight on with the camera rolled by 20 degrees: a straight
    // silhouette 3 pixels wide, crossing the rows at 20 degrees, so each row holds 3 / cos(20)
    // pixels of ink. Few probes make wide arcs to bisect, several rings make inner rings, and
    // no refinement leaves the edge where the probes first placed it.
    struct Layout {
        int probes, rings, refine;
    };
    const Layout layout = GENERATE(Layout{8, 1, 6}, Layout{3, 1, 8}, Layout{12, 2, 6},
                                   Layout{5, 3, 4}, Layout{8, 1, 0});
    INFO("probes " << layout.probes << ", rings " << layout.rings << ", refine " << layout.refine);
    Scene scene = scene_from_json(R"({
      "camera": { "position": [0, 0, 5], "look_at": [0, 0, 0], "up": [0.34202, 0.93969, 0],
                  "fov": 40 },
      "image": { "width": 128, "height": 128, "spp": 4 },
      "outline": { "width": 3, "units": "pixels" },
      "objects": [ { "type": "plane", "point": [2, 0, 0], "normal": [0, 0, 1],
                     "size": [4, 10] } ]
    })");
    scene.outline.probes = layout.probes;
    scene.outline.rings = layout.rings;
    scene.outline.refine = layout.refine;
    const Image outline = *render_with(scene, {Aov::outline}).aov(Aov::outline);
    double total = 0;
    int rows = 0;
    for (int y = 32; y < 96; ++y, ++rows)
        for (int x = 0; x < outline.width; ++x) total += outline.at(x, y)[0];
    const float per_row = float(total / rows);
    INFO("ink per row " << per_row);
    // Measured: within 2.6 % (the fewest probes) of the exact 3.19; a broken edge search is off
    // by far more.
    CHECK(per_row == Approx(3.0f / std::cos(glm::radians(20.0f))).epsilon(0.04));
}
