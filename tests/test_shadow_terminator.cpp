// The shadow terminator of smooth meshes: shadow rays near it start on the curved surface that
// the vertex normals describe (terminator_lift(), Object::terminator_offset), so that a coarse
// mesh's facets do not shadow the parts of it that its shading says are lit.
#include "render_helpers.h"

#include "renderer/surface_hit.h"

#include <cmath>
#include <cstring>

#include <catch2/catch.hpp>
#include <glm/geometric.hpp>

using namespace inkgrid;
using namespace inkgrid::test;

namespace {

/// A coarse smooth sphere on a floor, lit from the side by one white directional light, with no
/// ambient light: a lit point's energy is N.L, a shadowed one's 0.
Scene terminator_scene(float terminator_offset) {
    Scene scene = scene_from_json(R"({
      "camera": { "position": [0, 1.2, 4.5], "look_at": [0, 0.9, 0], "fov": 36 },
      "image": { "width": 160, "height": 120, "spp": 1, "jitter": false },
      "background": [0, 0, 0],
      "ambient": [0, 0, 0],
      "lights": [ { "type": "directional", "direction": [-1, -0.35, -0.25] } ],
      "materials": { "white": { "diffuse": [1, 1, 1] } },
      "objects": [ { "type": "plane", "point": [0, 0, 0], "size": [8, 8], "material": "white" } ]
    })");
    Object sphere;
    sphere.mesh = latitude_longitude_sphere(8, 12);
    for (glm::vec3& p : sphere.mesh.positions) p.y += 1.0f;
    sphere.material = scene.objects[0].material;
    sphere.style = scene.objects[0].style;
    sphere.terminator_offset = terminator_offset;
    scene.objects.push_back(sphere);
    return scene;
}

struct TerminatorCount {
    int sphere_pixels = 0; ///< the sphere's pixels whose shading normal faces the light
    int dark = 0;          ///< of those, the ones whose energy is not even half of N.L
};

/// Counts the sphere's pixels that its shading says are lit but that are drawn in shadow.
TerminatorCount count_dark(const RenderResult& r, glm::vec3 to_light) {
    const Image& normal = *r.aov(Aov::normal);
    const Image& energy = *r.aov(Aov::energy);
    TerminatorCount count;
    for (int y = 0; y < normal.height; ++y)
        for (int x = 0; x < normal.width; ++x) {
            const float* n = normal.at(x, y);
            // The floor's normal is +y; the sphere's pixels are the others that hit something.
            const bool sphere = n[0] * n[0] + n[2] * n[2] > 1e-4f;
            const float cosine = glm::dot(glm::vec3(n[0], n[1], n[2]), to_light);
            if (!sphere || cosine <= 0.02f) continue;
            ++count.sphere_pixels;
            count.dark += energy.at(x, y)[0] < 0.5f * cosine;
        }
    return count;
}

const glm::vec3 kToLight = -glm::normalize(glm::vec3(-1, -0.35f, -0.25f));

} // namespace

TEST_CASE("terminator_lift is 0 at the vertices and on flat triangles", "[terminator]") {
    // A triangle in the plane z = 0, so that every product with its normal is exact.
    const glm::vec3 e1(2, 0, 0), e2(0.5f, 1.5f, 0);
    const glm::vec3 up(0, 0, 1), tilted0 = glm::normalize(glm::vec3(-1, -0.4f, 1)),
                                 tilted1 = glm::normalize(glm::vec3(1, -0.2f, 1)),
                                 tilted2 = glm::normalize(glm::vec3(0, 1, 1));
    for (float side : {1.0f, -1.0f}) {
        INFO("side " << side);
        // Flat: the vertex normals are the facet's.
        for (glm::vec2 b : {glm::vec2(0.2f, 0.3f), glm::vec2(0.6f, 0.1f), glm::vec2(0.0f, 0.5f)})
            CHECK(terminator_lift(e1, e2, up, up, up, b.x, b.y, side) == glm::vec3(0.0f));
        // At each vertex the point is the vertex, on its own tangent plane, whatever the normals.
        for (glm::vec2 b : {glm::vec2(0, 0), glm::vec2(1, 0), glm::vec2(0, 1)})
            CHECK(terminator_lift(e1, e2, tilted0, tilted1, tilted2, b.x, b.y, side) ==
                  glm::vec3(0.0f));
    }
}

TEST_CASE("terminator_lift moves a convex triangle's points towards the curved surface, and "
          "leaves a concave one's",
          "[terminator]") {
    // A triangle inscribed in the unit sphere, its vertex normals the sphere's.
    const glm::vec3 p0 = glm::normalize(glm::vec3(0.3f, 0.2f, 1)),
                    p1 = glm::normalize(glm::vec3(-0.4f, 0.5f, 1)),
                    p2 = glm::normalize(glm::vec3(0.1f, -0.6f, 1));
    const glm::vec3 e1 = p1 - p0, e2 = p2 - p0;
    for (glm::vec2 b : {glm::vec2(1 / 3.0f, 1 / 3.0f), glm::vec2(0.5f, 0.25f),
                        glm::vec2(0.1f, 0.7f), glm::vec2(0.5f, 0.0f)}) {
        INFO("barycentrics " << b.x << ", " << b.y);
        const glm::vec3 p = p0 + b.x * e1 + b.y * e2;
        // Seen from outside, the sphere bulges over the facet: the point rises towards it.
        const glm::vec3 lift = terminator_lift(e1, e2, p0, p1, p2, b.x, b.y, 1.0f);
        // Out to the vertices' tangent planes, which lie outside the sphere: the point ends up
        // above it, but by less than the facet was below it.
        const float below = 1.0f - glm::length(p), above = glm::length(p + lift) - 1.0f;
        CHECK(glm::dot(lift, glm::cross(e1, e2)) > 0.0f);
        CHECK(above > 0.0f);
        CHECK(above < below);
        // Normals turned the other way describe a surface that curves away from that side.
        CHECK(terminator_lift(e1, e2, -p0, -p1, -p2, b.x, b.y, 1.0f) == glm::vec3(0.0f));
        // `side` -1 with the same normals is the other side of the surface: the same hollow.
        CHECK(terminator_lift(e1, e2, p0, p1, p2, b.x, b.y, -1.0f) == glm::vec3(0.0f));
        // ...and -1 with the normals turned is the first case seen with its normals reversed.
        CHECK(terminator_lift(e1, e2, -p0, -p1, -p2, b.x, b.y, -1.0f) == lift);
    }
}

TEST_CASE("a coarse smooth sphere is not shadowed by its own facets where its shading faces "
          "the light",
          "[terminator][render]") {
    const std::vector<Aov> aovs = {Aov::normal, Aov::energy};
    const RenderResult facets = render_with(terminator_scene(0.0f), aovs);
    const RenderResult lifted = render_with(terminator_scene(0.3f), aovs);
    const TerminatorCount before = count_dark(facets, kToLight);
    const TerminatorCount after = count_dark(lifted, kToLight);
    INFO("pixels facing the light: " << before.sphere_pixels << "; dark without the lift "
                                     << before.dark << ", with it " << after.dark);
    REQUIRE(before.sphere_pixels > 1000);
    REQUIRE(after.sphere_pixels == before.sphere_pixels);
    // Without the lift, the facets that turn away from the light are dark: the jagged band.
    CHECK(before.dark > 100);
    CHECK(after.dark == 0);

    // The floor's own shadow rays never lift: its pixels, the sphere's shadow included, are the
    // same bit for bit.
    const Image& n = *lifted.aov(Aov::normal);
    int floor_pixels = 0, floor_differs = 0;
    for (int y = 0; y < n.height; ++y)
        for (int x = 0; x < n.width; ++x) {
            if (n.at(x, y)[1] != 1.0f) continue;
            ++floor_pixels;
            floor_differs +=
                std::memcmp(facets.beauty.at(x, y), lifted.beauty.at(x, y), 3 * sizeof(float)) != 0;
        }
    CHECK(floor_pixels > 1000);
    CHECK(floor_differs == 0);
}

TEST_CASE("lifted shadow rays give the same image on 1 and 2 threads, in packets of 16 or 8, "
          "and the unshaded frame traces them too",
          "[terminator][render]") {
    Scene scene = terminator_scene(0.3f);
    scene.image.width = 101, scene.image.height = 75, scene.image.spp = 4; // partial blocks
    scene.image.jitter = true;
    const PreparedScene prepared(scene, 2);
    RenderOptions options;
    options.threads = 1;
    const RenderResult one = render(scene, prepared, options);
    options.threads = 2;
    const RenderResult two = render(scene, prepared, options);
    CHECK(identical(one.beauty, two.beauty));
    CHECK(one.stats.shadow_rays == two.stats.shadow_rays);
    options.packet_call = PacketCall::eight;
    const RenderResult eight = render(scene, prepared, options);
    CHECK(identical(eight.beauty, two.beauty));
    options.shade = false;
    const RenderResult unshaded = render(scene, prepared, options);
    CHECK(unshaded.stats.shadow_rays == two.stats.shadow_rays);
    // The lifted rays are traced a second time: more shadow rays than without the lift.
    Scene flat = scene;
    flat.objects.back().terminator_offset = 0.0f;
    options.shade = true;
    const RenderResult without = render(flat, PreparedScene(flat, 2), options);
    CHECK(two.stats.shadow_rays > without.stats.shadow_rays);
}
