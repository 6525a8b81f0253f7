// Normals made for meshes whose file gives none: smooth across gentle edges, split at creases and
// between smoothing groups, and the same on either side of a texture seam.
#include "io/obj_loader.h"
#include "io/scene_loader.h"
#include "io/vertex_normals.h"

#include <cmath>
#include <string>

#include <catch2/catch.hpp>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "input_error_of.h"
#include "scratch_dir.h"

using namespace inkgrid;
using Catch::Matchers::Contains;

namespace {

const inkgrid::test::ScratchDir kScratch("inkgrid-test-normals");

/// A unit cube of 8 corners and 12 triangles wound outwards, without normals.
Mesh cube() {
    Mesh mesh;
    for (int i = 0; i < 8; ++i) mesh.positions.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
    mesh.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                      {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
    mesh.normals.assign(8, glm::vec3(0.0f));
    return mesh;
}

glm::vec3 facet(const Mesh& mesh, const glm::uvec3& t) {
    return glm::normalize(glm::cross(mesh.positions[t.y] - mesh.positions[t.x],
                                     mesh.positions[t.z] - mesh.positions[t.x]));
}

/// Two triangles sharing the edge from (0,0,0) to (1,0,0), their facets `degrees` apart: the
/// first's normal is +z, the second's (0, sin, cos) of the angle.
Mesh hinge(float degrees) {
    const float a = glm::radians(degrees);
    Mesh mesh;
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0.5f, 1, 0}, {0.5f, -std::cos(a), std::sin(a)}};
    mesh.triangles = {{0, 1, 2}, {1, 0, 3}};
    mesh.normals.assign(4, glm::vec3(0.0f));
    return mesh;
}

bool near(glm::vec3 a, glm::vec3 b) {
    return glm::length(a - b) < 1e-6f;
}

/// The OBJ text of a ridge: two triangles meeting at 30 degrees along the edge of positions 1 and
/// 2, each with its own texture coordinates (a seam along the ridge).
const std::string kRidge = "v 0 0 0\nv 1 0 0\nv 0.5 1 0\nv 0.5 -0.866025 0.5\n"
                           "vt 0 0\nvt 1 0\nvt 0.5 1\nvt 0 0.5\nvt 1 0.5\nvt 0.5 0\n";

/// The normal of each corner of each triangle of `mesh`.
std::vector<glm::vec3> corner_normals(const Mesh& mesh) {
    std::vector<glm::vec3> out;
    for (const glm::uvec3& t : mesh.triangles)
        for (int j = 0; j < 3; ++j) out.push_back(mesh.normals[t[j]]);
    return out;
}

Mesh load(const std::string& name, const std::string& text, float smooth_angle) {
    return load_obj(kScratch.write(name, text), {.smooth_angle = smooth_angle}).mesh;
}

} // namespace

TEST_CASE("a cube keeps flat faces at the default angle and rounds its corners at 180",
          "[normals]") {
    Mesh flat = cube();
    fill_missing_normals(flat, {}, {}, kDefaultSmoothAngle);
    CHECK(flat.positions.size() == 24); // each corner once per face
    CHECK(flat.normals.size() == 24);
    for (const glm::uvec3& t : flat.triangles)
        for (int j = 0; j < 3; ++j) CHECK(flat.normals[t[j]] == facet(flat, t));

    // At 180 degrees every edge is smooth: the area-weighted mean of all the triangles at a
    // vertex, as smooth_normals() gives, bit for bit.
    Mesh round = cube();
    const std::vector<glm::vec3> expected = smooth_normals(round);
    fill_missing_normals(round, {}, {}, 180.0f);
    CHECK(round.positions.size() == 8);
    CHECK(round.normals == expected);

    Mesh none = cube();
    fill_missing_normals(none, {}, {}, 0.0f);
    CHECK(none.positions.size() == 24);
}

TEST_CASE("facets are smooth across an edge up to the smooth angle and split beyond it",
          "[normals]") {
    Mesh gentle = hinge(59.0f);
    fill_missing_normals(gentle, {}, {}, 60.0f);
    REQUIRE(gentle.positions.size() == 4);
    const float half = glm::radians(59.0f) / 2;
    const glm::vec3 mean(0.0f, std::sin(half), std::cos(half));
    CHECK(near(gentle.normals[0], mean));
    CHECK(near(gentle.normals[1], mean));
    CHECK(gentle.normals[2] == glm::vec3(0, 0, 1)); // a corner of one triangle only
    CHECK(near(gentle.normals[3], facet(gentle, gentle.triangles[1])));

    Mesh sharp = hinge(61.0f);
    fill_missing_normals(sharp, {}, {}, 60.0f);
    REQUIRE(sharp.positions.size() == 6);
    for (const glm::uvec3& t : sharp.triangles)
        for (int j = 0; j < 3; ++j) CHECK(near(sharp.normals[t[j]], facet(sharp, t)));
    // The copies keep their vertex's position.
    CHECK(sharp.positions[sharp.triangles[1][0]] == glm::vec3(1, 0, 0));
    CHECK(sharp.positions[sharp.triangles[1][1]] == glm::vec3(0, 0, 0));

    // Only missing normals are made: a vertex with one keeps it, and the mesh is not split there.
    Mesh given = hinge(61.0f);
    given.normals[0] = glm::vec3(1, 0, 0);
    fill_missing_normals(given, {}, {}, 60.0f);
    CHECK(given.positions.size() == 5);
    CHECK(given.normals[0] == glm::vec3(1, 0, 0));
}

TEST_CASE("both sides of a texture seam get one smooth normal", "[normals]") {
    // Each corner has its own texture coordinate: six vertices, two pairs at the same points.
    const Mesh seam = load("seam.obj", kRidge + "f 1/1 2/2 3/3\nf 2/4 1/5 4/6\n", 60.0f);
    REQUIRE(seam.positions.size() == 6);
    REQUIRE(seam.uvs.size() == 6);
    const glm::vec3 mean = glm::normalize(
        glm::vec3(0.0f, std::sin(glm::radians(15.0f)), std::cos(glm::radians(15.0f))));
    const std::vector<glm::vec3> normals = corner_normals(seam);
    CHECK(near(normals[0], mean));                               // position 1, first side
    CHECK(near(normals[1], mean));                               // position 2
    CHECK(near(normals[3], mean));                               // position 2, second side
    CHECK(near(normals[4], mean));                               // position 1
    CHECK(seam.uvs[seam.triangles[1][0]] == glm::vec2(0, 0.5f)); // kept through the copy
}

TEST_CASE("corners at one position meet there though the file names each anew", "[normals]") {
    // A ridge whose second face writes its corners anew, as converted STL files do: smoothed as
    // if it shared them.
    const Mesh ridge = load("ridge-soup.obj",
                            "v 0 0 0\nv 1 0 0\nv 0.5 1 0\nv 1 0 0\nv 0 0 0\n"
                            "v 0.5 -0.866025 0.5\nf 1 2 3\nf 4 5 6\n",
                            60.0f);
    const glm::vec3 mean = glm::normalize(
        glm::vec3(0.0f, std::sin(glm::radians(15.0f)), std::cos(glm::radians(15.0f))));
    for (const glm::vec3& n : {corner_normals(ridge)[0], corner_normals(ridge)[1],
                               corner_normals(ridge)[3], corner_normals(ridge)[4]})
        CHECK(near(n, mean));

    // The cube, every triangle with three `v` of its own, some zeros written as -0: flat faces at
    // the default angle, and at 180 the normals of the cube that shares its corners.
    const Mesh shared = cube();
    std::string text;
    for (std::size_t t = 0; t < shared.triangles.size(); ++t) {
        for (int j = 0; j < 3; ++j) {
            const glm::vec3 p = shared.positions[shared.triangles[t][j]];
            text += "v";
            for (int axis = 0; axis < 3; ++axis)
                text += p[axis] == 0 && t % 2 ? " -0" : p[axis] == 0 ? " 0" : " 1";
            text += "\n";
        }
        text += "f " + std::to_string(3 * t + 1) + " " + std::to_string(3 * t + 2) + " " +
                std::to_string(3 * t + 3) + "\n";
    }
    const std::vector<glm::vec3> flat = corner_normals(load("cube-soup.obj", text, 60.0f));
    const std::vector<glm::vec3> round = corner_normals(load("cube-soup.obj", text, 180.0f));
    const std::vector<glm::vec3> smooth = smooth_normals(shared);
    REQUIRE(flat.size() == 36);
    REQUIRE(round.size() == 36);
    for (std::size_t t = 0; t < shared.triangles.size(); ++t)
        for (int j = 0; j < 3; ++j) {
            CHECK(near(flat[3 * t + j], facet(shared, shared.triangles[t])));
            CHECK(near(round[3 * t + j], smooth[shared.triangles[t][j]]));
        }
}

TEST_CASE("OBJ smoothing groups decide which faces share normals", "[normals][obj]") {
    const glm::vec3 up(0, 0, 1);
    const auto shared = [](const Mesh& m) { return corner_normals(m)[0] == corner_normals(m)[4]; };
    const std::string faces = "f 1 2 3\nf 2 1 4\n";

    // `s off` (or 0) shares nothing, even where every edge may be smooth.
    for (const char* off : {"s off\n", "s 0\n"}) {
        const Mesh flat = load("off.obj", kRidge + off + faces, 180.0f);
        CHECK(flat.positions.size() == 6);
        CHECK(corner_normals(flat)[0] == up);
    }
    CHECK(shared(load("one.obj", kRidge + "s 1\n" + faces, 60.0f)));
    CHECK_FALSE(shared(load("two.obj", kRidge + "s 1\nf 1 2 3\ns 2\nf 2 1 4\n", 180.0f)));
    // Faces before the first `s` are in no group, as the format has it.
    CHECK_FALSE(shared(load("before.obj", kRidge + "f 1 2 3\ns 1\nf 2 1 4\n", 180.0f)));
    // Without any `s` every face is in one group; the angle still applies within a group.
    CHECK(shared(load("none.obj", kRidge + faces, 60.0f)));
    CHECK_FALSE(shared(load("angle.obj", kRidge + "s 1\n" + faces, 20.0f)));
    // Normals the file gives are used whatever the groups.
    const Mesh given =
        load("given.obj", kRidge + "vn 1 0 0\ns off\nf 1//1 2//1 3//1\nf 2//1 1//1 4//1\n", 60.0f);
    CHECK(given.positions.size() == 4);
    CHECK(corner_normals(given)[0] == glm::vec3(1, 0, 0));
}

TEST_CASE("a bad smoothing group names its line", "[normals][obj][errors]") {
    const auto error = [](const std::string& statement) {
        return inkgrid::test::obj_error(kScratch, kRidge + "f 1 2 3\n" + statement + "\n");
    };
    CHECK_THAT(error("s abc"),
               Contains("bad.obj: line 12: smoothing group \"abc\" is not \"off\" or a whole "
                        "number from 0 to 4294967295"));
    CHECK_THAT(error("s -1"), Contains("line 12: smoothing group \"-1\""));
    CHECK_THAT(error("s 4294967296"), Contains("line 12: smoothing group \"4294967296\""));
    CHECK_THAT(error("s"),
               Contains("line 12: a smoothing group statement needs \"off\" or a number"));
    CHECK(error("s 4294967295") == "(no error)");
}

TEST_CASE("a scene's mesh takes smooth_angle from 0 to 180, by default its crease_angle",
          "[normals][scene]") {
    kScratch.write("cube.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\n"
                               "v 1 1 1\nf 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\n"
                               "f 2 4 8 6\n");
    const auto scene_with = [](const std::string& angle) {
        return R"({"objects": [{"type": "mesh", "file": "cube.obj")" + angle + "}]}";
    };
    const auto vertices = [&](const std::string& angle) {
        return parse_scene(scene_with(angle), "s.json", kScratch.path())
            .scene.objects.at(0)
            .mesh.positions.size();
    };
    CHECK(vertices("") == 24);
    CHECK(vertices(R"(, "smooth_angle": 89.9)") == 24);
    CHECK(vertices(R"(, "smooth_angle": 90.1)") == 8);
    CHECK(vertices(R"(, "smooth_angle": 180)") == 8);
    // Without smooth_angle, the object's outline crease_angle, from whichever level sets it.
    const auto outlined = [&](const std::string& outline, const std::string& object) {
        const std::string scene = R"({"outline": )" + outline +
                                  R"(, "objects": [{"type": "mesh", "file": "cube.obj")" + object +
                                  "}]}";
        return parse_scene(scene, "s.json", kScratch.path())
            .scene.objects.at(0)
            .mesh.positions.size();
    };
    CHECK(outlined(R"({"crease_angle": 100})", "") == 8);
    CHECK(outlined(R"({"crease_angle": 80})", "") == 24);
    CHECK(outlined("true", R"(, "outline": {"crease_angle": 100})") == 8);
    CHECK(outlined(R"({"crease_angle": 100})", R"(, "outline": {"crease_angle": 80})") == 24);
    CHECK(outlined(R"({"crease_angle": 100})", R"(, "smooth_angle": 80)") == 24);

    const auto error = [&](const std::string& angle) {
        return inkgrid::test::input_error_of(
            [&] { parse_scene(scene_with(angle), "s.json", kScratch.path()); });
    };
    CHECK_THAT(error(R"(, "smooth_angle": 181)"), Contains("s.json: /objects/0/smooth_angle"));
    CHECK_THAT(error(R"(, "smooth_angle": -1)"), Contains("/objects/0/smooth_angle"));
    CHECK_THAT(error(R"(, "smooth_angle": "flat")"), Contains("/objects/0/smooth_angle"));
    CHECK_THAT(inkgrid::test::input_error_of([&] {
                   parse_scene(R"({"objects": [{"type": "sphere", "smooth_angle": 30}]})", "s.json",
                               kScratch.path());
               }),
               Contains("unknown key \"smooth_angle\""));
}
