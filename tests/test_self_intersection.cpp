// Self-intersection: rays spawned at a hit point must not hit the surface they start on, and
// shadow rays towards a light on the visible side must not be occluded by it. Tested as Mitsuba
// tests its ray offsets: thousands of random rays per configuration, through the real Embree
// scene, on shapes scaled from 1e-3 to 1e3 and moved up to 1e4 from the origin, where a fixed
// epsilon is either too small (far from the origin) or swallows the geometry (small shapes).
#include "render_helpers.h"

#include "renderer/embree_scene.h"
#include "renderer/packet.h"
#include "renderer/scene.h"
#include "renderer/surface_hit.h"

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

using namespace inkgrid;

namespace {

enum class Shape { triangle, sphere_mesh, sphere };

const char* shape_name(Shape s) {
    switch (s) {
    case Shape::triangle:
        return "triangle";
    case Shape::sphere_mesh:
        return "tessellated sphere";
    case Shape::sphere:
        return "sphere";
    }
    return "";
}

/// One shape of size `scale` centred at `center`, randomly rotated.
Object make_object(Shape shape, float scale, glm::vec3 center, std::mt19937& rng) {
    Object object;
    std::normal_distribution<float> gauss;
    const glm::quat q = glm::normalize(glm::quat(gauss(rng), gauss(rng), gauss(rng), gauss(rng)));
    const glm::mat3 rotation = glm::mat3_cast(q);
    if (shape == Shape::sphere) {
        object.kind = ShapeKind::sphere;
        object.sphere = {center, scale};
        return object;
    }
    Mesh& mesh = object.mesh;
    if (shape == Shape::triangle) {
        // One triangle, not a quad: two triangles of a quad far from the origin round to a fold,
        // which may rightly hit itself.
        for (glm::vec3 v : {glm::vec3(-1, 0, -1), glm::vec3(1, 0, -0.5f), glm::vec3(0, 0, 1)})
            mesh.positions.push_back(center + scale * (rotation * v));
        mesh.triangles.push_back({0, 1, 2});
        return object;
    }
    // A latitude-longitude sphere: its quads are planar, so the polyhedron is convex. Flat
    // shaded: the shadow rays here must start on its facets.
    mesh = test::latitude_longitude_sphere(12, 24);
    mesh.normals.clear();
    for (glm::vec3& p : mesh.positions) p = center + scale * (rotation * p);
    return object;
}

glm::vec3 random_direction(std::mt19937& rng) {
    std::normal_distribution<float> gauss;
    glm::vec3 d;
    do d = glm::vec3(gauss(rng), gauss(rng), gauss(rng));
    while (glm::dot(d, d) < 1e-6f);
    return glm::normalize(d);
}

/// A direction on the side of `n`, at least a little away from the tangent plane.
glm::vec3 random_direction_above(glm::vec3 n, std::mt19937& rng) {
    glm::vec3 d = random_direction(rng);
    if (glm::dot(d, n) < 0.0f) d = -d;
    return glm::dot(d, n) < 1e-3f ? n : d;
}

struct Counts {
    int hits = 0;         ///< primary rays that hit the shape
    int self_hits = 0;    ///< spawned rays (reflected or random) that hit it again
    int occluded = 0;     ///< shadow rays it blocked
    int raw_self_hit = 0; ///< the same rays from the unmoved point: shows the hazard is real
};

/// Fires `batches` packets of 16 primary rays at the shape and checks the rays spawned at hits.
Counts run_configuration(Shape shape, float scale, float distance, int batches,
                         std::uint32_t seed) {
    std::mt19937 rng(seed);
    const glm::vec3 center = distance * random_direction(rng);
    Scene scene;
    scene.objects.push_back(make_object(shape, scale, center, rng));
    const Object& object = scene.objects[0];
    const EmbreeScene embree(scene, 1);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);

    Counts counts;
    LaneMask all{};
    for (int& lane : all.lane) lane = -1;
    for (int batch = 0; batch < batches; ++batch) {
        // Packets and single rays go through different Embree code: check both.
        const bool packets = batch % 2 == 0;
        RayHitPacket primary{};
        for (int lane = 0; lane < kPacketSize; ++lane) {
            glm::vec3 target = center, outward;
            if (shape == Shape::triangle) {
                const Mesh& m = object.mesh;
                float a = unit(rng), b = unit(rng);
                if (a + b > 1.0f) a = 1.0f - a, b = 1.0f - b;
                // Uniform on the triangle shrunk to 90 % about its centroid: clear of the edges.
                a = 1.0f / 30.0f + 0.9f * a, b = 1.0f / 30.0f + 0.9f * b;
                target = m.positions[0] + a * (m.positions[1] - m.positions[0]) +
                         b * (m.positions[2] - m.positions[0]);
                outward = glm::normalize(
                    glm::cross(m.positions[1] - m.positions[0], m.positions[2] - m.positions[0]));
                if (unit(rng) < 0.5f) outward = -outward; // both sides
            } else {
                outward = random_direction(rng);
                target = center + 0.8f * scale * unit(rng) * random_direction(rng);
            }
            const glm::vec3 origin = target + 4.0f * scale * random_direction_above(outward, rng);
            set_ray(primary.ray, lane, origin, glm::normalize(target - origin),
                    std::numeric_limits<float>::infinity());
            primary.geom_id[lane] = kNoHit;
        }
        if (packets)
            embree.intersect(all, primary, false);
        else
            embree.intersect_each(all, primary);

        RayHitPacket spawned{}, raw{};
        RayPacket shadow{};
        LaneMask hit{};
        for (int lane = 0; lane < kPacketSize; ++lane) {
            if (primary.geom_id[lane] == kNoHit) continue;
            hit.lane[lane] = -1;
            ++counts.hits;
            const glm::vec3 o(primary.ray.org_x[lane], primary.ray.org_y[lane],
                              primary.ray.org_z[lane]);
            const glm::vec3 d(primary.ray.dir_x[lane], primary.ray.dir_y[lane],
                              primary.ray.dir_z[lane]);
            // As render.cpp does: the point on the surface, the normal facing the ray.
            const glm::vec3 p =
                surface_point(object, primary.prim_id[lane], {primary.u[lane], primary.v[lane]},
                              o + primary.ray.tfar[lane] * d);
            glm::vec3 ng = shape == Shape::sphere
                               ? glm::normalize(p - center)
                               : glm::normalize(glm::vec3(primary.ng_x[lane], primary.ng_y[lane],
                                                          primary.ng_z[lane]));
            if (glm::dot(ng, d) > 0.0f) ng = -ng;
            const glm::vec3 start = offset_point(p, ng);
            // Every second lane leaves by the mirror direction, the others at random.
            const glm::vec3 out = lane % 2 ? glm::reflect(d, ng) : random_direction_above(ng, rng);
            set_ray(spawned.ray, lane, start, out, std::numeric_limits<float>::infinity());
            spawned.geom_id[lane] = kNoHit;
            set_ray(raw.ray, lane, p, out, std::numeric_limits<float>::infinity());
            raw.geom_id[lane] = kNoHit;
            // A light on the visible side, near or far; the shadow ray as render.cpp makes it.
            const float reach = scale * std::exp2(unit(rng) * 10.0f - 2.0f);
            const glm::vec3 light = p + reach * random_direction_above(ng, rng);
            glm::vec3 to_light = light - p;
            const float length = glm::length(to_light);
            if (!(length > 0.0f) || glm::dot(to_light, ng) <= 0.0f) {
                set_ray(shadow, lane, start, ng, 0.0f);
                continue;
            }
            to_light /= length;
            set_ray(shadow, lane, start, to_light, length * (1.0f - 1e-4f));
        }
        if (packets) {
            embree.intersect(hit, spawned, false);
            embree.intersect(hit, raw, false);
            embree.occluded(hit, shadow, true);
        } else {
            embree.intersect_each(hit, spawned);
            embree.intersect_each(hit, raw);
            embree.occluded_each(hit, shadow);
        }
        for (int lane = 0; lane < kPacketSize; ++lane) {
            if (!hit.lane[lane]) continue;
            counts.self_hits += spawned.geom_id[lane] != kNoHit;
            counts.raw_self_hit += raw.geom_id[lane] != kNoHit;
            counts.occluded += shadow.tfar[lane] == -std::numeric_limits<float>::infinity();
        }
    }
    return counts;
}

} // namespace

TEST_CASE("no self-intersection at scales 1e-3..1e3 and up to 1e4 from the origin",
          "[offset][self-intersection]") {
    constexpr int kBatches = 128; // 2,048 primary rays per configuration
    const float scales[] = {1e-3f, 1e-2f, 1e-1f, 1.0f, 1e1f, 1e2f, 1e3f};
    const float distances[] = {0.0f, 1.0f, 1e2f, 1e4f};
    int raw_self_hits = 0;
    std::uint32_t seed = 1;
    for (Shape shape : {Shape::triangle, Shape::sphere_mesh, Shape::sphere})
        for (float scale : scales)
            for (float distance : distances) {
                // Tricky: 1e7 times smaller than its distance from the origin, a tessellated
                // sphere's vertices round to a grid as coarse as its facets and the polyhedron
                // is no longer convex: a ray may rightly hit another facet.
                if (shape == Shape::sphere_mesh && distance > 1e4f * scale) continue;
                const Counts c = run_configuration(shape, scale, distance, kBatches, seed++);
                INFO(shape_name(shape) << ", scale " << scale << ", " << distance
                                       << " from the origin: " << c.hits << " hits");
                CHECK(c.hits >= kBatches * kPacketSize / 4);
                CHECK(c.self_hits == 0);
                CHECK(c.occluded == 0);
                raw_self_hits += c.raw_self_hit;
            }
    // Without the offset the same rays do hit their own surface: the test can fail.
    CHECK(raw_self_hits > 0);
}

TEST_CASE("offset_point moves a point by whole units in the last place, and near zero by a "
          "fixed amount",
          "[offset]") {
    const glm::vec3 n = glm::normalize(glm::vec3(1, -1, 0.5f));
    for (float magnitude : {1.0f, 1e2f, 1e4f, -1e4f, 3e7f}) {
        const glm::vec3 p(magnitude, magnitude, magnitude);
        const glm::vec3 q = offset_point(p, n);
        for (int i = 0; i < 3; ++i) {
            // The step along each axis has the normal's sign and grows with the magnitude.
            const float step = q[i] - p[i];
            CHECK((step > 0.0f) == (n[i] > 0.0f));
            CHECK(std::abs(step) >= 64.0f * std::abs(std::nextafter(p[i], 0.0f) - p[i]));
            CHECK(std::abs(step) <= 256.0f * 2.0f * std::abs(std::nextafter(p[i], 0.0f) - p[i]));
        }
    }
    const glm::vec3 q = offset_point(glm::vec3(0.0f), n);
    CHECK(glm::length(q - n / 65536.0f) < 1e-9f);
}
