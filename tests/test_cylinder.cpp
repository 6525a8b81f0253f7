// The scene file's "cylinder": cylinders, cones and frustums as closed, smooth-sided meshes.
#include "io/cylinder_mesh.h"
#include "io/input_error.h"
#include "io/scene_loader.h"
#include "renderer/surface_hit.h"

#include <cmath>
#include <numbers>
#include <string>

#include <glm/geometric.hpp>

#include <catch2/catch.hpp>

#include "input_error_of.h"
#include "render_helpers.h"

using namespace inkgrid;
using Catch::Matchers::Contains;

namespace {

double triangle_area(const Mesh& m, const glm::uvec3& t) {
    return 0.5 * double(glm::length(glm::cross(m.positions[t.y] - m.positions[t.x],
                                               m.positions[t.z] - m.positions[t.x])));
}

/// The volume a closed mesh wound outwards encloses (the divergence theorem over its triangles);
/// a hole or a triangle wound inwards makes it wrong.
double enclosed_volume(const Mesh& m) {
    double volume = 0.0;
    for (const glm::uvec3& t : m.triangles)
        volume +=
            double(glm::dot(m.positions[t.x], glm::cross(m.positions[t.y], m.positions[t.z]))) /
            6.0;
    return volume;
}

} // namespace

TEST_CASE("a cylinder's mesh is closed, wound outwards, and round to within its facets",
          "[cylinder][scene]") {
    const double pi = std::numbers::pi;
    struct Case {
        const char* name;
        float r0, r1;
        bool caps;
    };
    for (const Case c :
         {Case{"cylinder", 0.7f, 0.7f, true}, Case{"cone", 0.7f, 0.0f, true},
          Case{"frustum", 0.7f, 0.3f, true}, Case{"upside-down cone", 0.0f, 0.5f, true}}) {
        INFO(c.name);
        CylinderShape shape;
        shape.center = {1.0f, -2.0f, 0.5f};
        shape.axis = {1.0f, 2.0f, -0.5f}; // any length
        shape.height = 1.5f;
        shape.bottom_radius = c.r0, shape.top_radius = c.r1;
        shape.segments = 256;
        const Mesh mesh = make_cylinder(shape);
        const glm::vec3 axis = glm::normalize(shape.axis);
        const double h = shape.height, r0 = c.r0, r1 = c.r1;
        // Side triangles: 2 a segment, 1 where an end is a tip; a cap's fan: 1 a segment.
        const std::size_t per_end[2] = {r0 > 0 ? 256u : 0u, r1 > 0 ? 256u : 0u};
        CHECK(mesh.triangles.size() == 2 * (per_end[0] + per_end[1]));
        REQUIRE(mesh.normals.size() == mesh.positions.size());
        REQUIRE(mesh.uvs.size() == mesh.positions.size());
        for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
            const glm::vec3 d = mesh.positions[i] - shape.center;
            const float along = glm::dot(d, axis);
            const float off_axis = glm::length(d - along * axis);
            CHECK(glm::length(mesh.normals[i]) == Approx(1.0f).margin(1e-5));
            CHECK(std::abs(along) <= 0.5f * shape.height + 1e-5f);
            // On the side, or on a cap, or a cap's centre: never outside the solid.
            const float radius_here = float(r0 + (r1 - r0) * (along / h + 0.5));
            CHECK(off_axis <= radius_here + 1e-5f);
        }
        double area = 0.0;
        for (const glm::uvec3& t : mesh.triangles) {
            const double a = triangle_area(mesh, t);
            CHECK(a > 0.0);
            area += a;
            // Wound outwards: the facet's normal agrees with its vertices' normals.
            const glm::vec3 facet = glm::cross(mesh.positions[t.y] - mesh.positions[t.x],
                                               mesh.positions[t.z] - mesh.positions[t.x]);
            CHECK(glm::dot(facet, mesh.normals[t.x] + mesh.normals[t.y] + mesh.normals[t.z]) >
                  0.0f);
        }
        const double slant = std::sqrt(h * h + (r0 - r1) * (r0 - r1));
        const double exact_area = pi * (r0 + r1) * slant + pi * (r0 * r0 + r1 * r1);
        const double exact_volume = pi * h * (r0 * r0 + r0 * r1 + r1 * r1) / 3.0;
        // 256 facets fall short of the circle by (pi / 256)^2 / 6 of its area, 2.5e-5.
        CHECK(area == Approx(exact_area).epsilon(2e-4));
        CHECK(enclosed_volume(mesh) == Approx(exact_volume).epsilon(2e-4));
    }

    // Without caps only the side is left: open, and its area the side's alone.
    CylinderShape open;
    open.caps = false;
    open.segments = 256;
    const Mesh tube = make_cylinder(open);
    double area = 0.0;
    for (const glm::uvec3& t : tube.triangles) area += triangle_area(tube, t);
    CHECK(area == Approx(2.0 * pi * 1.0 * 1.0).epsilon(2e-4));
}

TEST_CASE("a cylinder's side is smooth and its texture coordinates run as a sphere's",
          "[cylinder][scene]") {
    CylinderShape shape; // upright at the origin, radius 1, height 1
    shape.segments = 8;
    const Mesh mesh = make_cylinder(shape);
    // Side vertices: normals straight out from the axis, u as sphere_uv() gives at that angle.
    int side = 0;
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const glm::vec3 p = mesh.positions[i], n = mesh.normals[i];
        if (std::abs(n.y) > 0.5f) continue; // a cap's
        ++side;
        CHECK(glm::length(glm::vec3(p.x, 0.0f, p.z) - n) < 1e-5f);
        const float u = mesh.uvs[i].x;
        const float expected = sphere_uv(n).x; // 0.5 facing +z, 0.75 facing +x
        // The seam's column is there twice, at u = 0 and 1.
        CHECK((std::abs(u - expected) < 1e-5f || std::abs(std::abs(u - expected) - 1.0f) < 1e-5f));
        CHECK(mesh.uvs[i].y == (p.y > 0.0f ? 1.0f : 0.0f));
    }
    CHECK(side == 2 * 9);
    // A cone's side leans: its normals are at right angles to the slope.
    shape.top_radius = 0.0f;
    const Mesh cone = make_cylinder(shape);
    for (std::size_t i = 0; i + 1 < 2 * 9; i += 2) {
        const glm::vec3 slope = cone.positions[i + 1] - cone.positions[i];
        CHECK(std::abs(glm::dot(slope, cone.normals[i])) < 1e-5f);
        CHECK(cone.normals[i].y > 0.5f); // pi / 4 up, for radius 1 over height 1
    }
}

TEST_CASE("a cylinder in a scene: its outline seen from the side and from above",
          "[cylinder][render]") {
    // Orthographic, so that its shadow on the screen is exactly a rectangle and a disc.
    const auto pixels_of = [](const std::string& camera) {
        const Scene scene = test::scene_from_json(
            R"({"camera": )" + camera + R"(, "image": {"width": 200, "height": 200, "spp": 4},
                "objects": [{"type": "cylinder", "center": [0.2, 0.1, 0], "radius": 0.6,
                             "height": 1.2, "transform": {"translate": [-0.2, -0.1, 0]}}]})");
        const RenderResult r = test::render_with(scene, {Aov::alpha});
        double covered = 0.0;
        for (int y = 0; y < 200; ++y)
            for (int x = 0; x < 200; ++x) covered += r.aov(Aov::alpha)->at(x, y)[0];
        return covered;
    };
    // A 4 x 4 view of 200 x 200 pixels: 2500 pixels a square unit.
    const double side = pixels_of(R"({"projection": "orthographic", "position": [0, 0, 5],
                                      "look_at": [0, 0, 0], "height": 4})");
    CHECK(side == Approx(1.2 * 1.2 * 2500.0).epsilon(0.01));
    const double above = pixels_of(R"({"projection": "orthographic", "position": [0, 5, 0],
                                       "look_at": [0, 0, 0], "up": [0, 0, -1], "height": 4})");
    CHECK(above == Approx(std::numbers::pi * 0.36 * 2500.0).epsilon(0.01));
}

TEST_CASE("a cylinder's keys are checked", "[cylinder][scene][error]") {
    const auto error = [](const std::string& object) {
        return test::input_error_of(
            [&] { parse_scene(R"({"objects": [)" + object + "]}", "scene.json", "."); });
    };
    CHECK_THAT(
        error(R"({"type": "cylinder", "radius": 0, "top_radius": 0})"),
        Contains("scene.json: /objects/0/top_radius: radius and top_radius cannot both be 0"));
    CHECK_THAT(error(R"({"type": "cylinder", "radius": 0})"),
               Contains("/objects/0/radius: radius and top_radius cannot both be 0"));
    CHECK_THAT(error(R"({"type": "cylinder", "height": 0})"),
               Contains("/objects/0/height: must be > 0"));
    CHECK_THAT(error(R"({"type": "cylinder", "radius": -1})"), Contains("/objects/0/radius"));
    CHECK_THAT(error(R"({"type": "cylinder", "axis": [0, 0, 0]})"),
               Contains("/objects/0/axis: must not be zero"));
    CHECK_THAT(error(R"({"type": "cylinder", "segments": 2})"), Contains("/objects/0/segments"));
    CHECK_THAT(error(R"({"type": "cylinder", "caps": "no"})"),
               Contains("/objects/0/caps: expected true or false"));
    CHECK_THAT(error(R"({"type": "cylinder", "size": [1, 1, 1]})"),
               Contains("/objects/0/size: unknown key"));
    CHECK_THAT(error(R"({"type": "cone"})"),
               Contains("(expected mesh, sphere, plane, box or cylinder)"));
}
