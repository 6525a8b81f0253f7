// Scene files: the shipped scenes load, and every kind of bad input gives one clear message that
// names the file, the place and the problem.
#include "io/far_hatching.h"
#include "io/image_file.h"
#include "io/input_error.h"
#include "io/obj_loader.h"
#include "io/scene_loader.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <catch2/catch.hpp>

#include "input_error_of.h"
#include "scratch_dir.h"

using namespace inkgrid;
using Catch::Matchers::Contains;
using Catch::Matchers::EndsWith;
using Catch::Matchers::StartsWith;

namespace {
const std::filesystem::path kScenes = std::filesystem::path(INKGRID_SOURCE_DIR) / "assets/scenes";

std::string error_of(const std::string& json) {
    return inkgrid::test::input_error_of([&] { parse_scene(json, "bad.json", kScenes); });
}

/// The folder for files a test writes.
const inkgrid::test::ScratchDir kScratch("inkgrid-test-loader");

std::string obj_error(const std::string& obj_text) {
    return inkgrid::test::obj_error(kScratch, obj_text);
}
} // namespace

TEST_CASE("the shipped scenes load", "[scene]") {
    const LoadedScene example = load_scene(kScenes / "example.json");
    REQUIRE(example.scene.objects.size() == 3);
    CHECK(example.scene.objects[0].kind == ShapeKind::sphere);
    CHECK(example.scene.objects[2].mesh.triangles.size() > 3000);
    CHECK(example.scene.lights.size() == 2);
    CHECK(example.warnings.empty());
    // The bunny is scaled by 0.1 and moved 1.5 along x.
    float min_x = 1e9f, max_y = -1e9f;
    for (const glm::vec3& p : example.scene.objects[2].mesh.positions)
        min_x = std::min(min_x, p.x), max_y = std::max(max_y, p.y);
    CHECK(min_x > 0.9f);
    CHECK(max_y < 1.1f);

    const LoadedScene kitchen = load_default_scene();
    CHECK(kitchen.scene.objects.size() >= 3);
    CHECK(kitchen.scene.lights.size() == 1);
}

TEST_CASE("defaults: only objects are required", "[scene]") {
    const Scene s = parse_scene(R"({"objects": [{"type": "sphere"}]})", "min.json", kScenes).scene;
    CHECK(s.image.width == 640);
    CHECK(s.image.height == 480);
    CHECK(s.image.spp == 4);
    CHECK(s.lights.size() == 1);
    CHECK(s.objects[0].sphere.radius == 1.0f);
    CHECK(s.styles[s.objects[0].style].hatch.pattern.table == 0xfe); // crosshatch
    CHECK_THAT(error_of("{}"),
               Contains("bad.json") && Contains("missing required field \"objects\""));
}

TEST_CASE("malformed JSON names the line and column", "[scene][error]") {
    CHECK_THAT(error_of("{\n  \"objects\": [\n    {\"type\": \"sphere\",}\n  ]\n}"),
               Contains("bad.json: line 3") && Contains("malformed JSON"));
    CHECK_THAT(error_of(""), Contains("bad.json") && Contains("malformed JSON"));
}

TEST_CASE("unknown keys are errors naming the key and its place", "[scene][error]") {
    CHECK_THAT(error_of(R"({"objects": [], "camara": {}})"),
               Contains("bad.json: /camara: unknown key \"camara\""));
    CHECK_THAT(error_of(R"({"objects": [{"type": "sphere", "radious": 2}]})"),
               Contains("/objects/0/radious: unknown key"));
    CHECK_THAT(
        error_of(
            R"({"objects": [], "styles": {"s": {"pattern": "crosshatch", "grid": {"rotation": [0,0,0]}}}})"),
        Contains("/styles/s/grid/rotation: unknown key"));
}

TEST_CASE("a key given twice in one object is an error naming it and its place", "[scene][error]") {
    const std::string twice = " given twice in one object (the second would replace the first)";
    CHECK(error_of(R"({"objects": [], "camera": {"fov": 30}, "camera": {"fov": 60}})") ==
          "bad.json: /camera: key \"camera\"" + twice);
    CHECK(error_of(R"({"objects": [{"type": "sphere"},
                     {"type": "sphere", "radius": 1, "center": [0, 0, 0], "radius": 2}]})") ==
          "bad.json: /objects/1/radius: key \"radius\"" + twice);
    CHECK(error_of(R"({"materials": {"red": {"diffuse": [1, 0, 0]}, "red": {}}, "objects": []})") ==
          "bad.json: /materials/red: key \"red\"" + twice);
    // Nested deeper, after other objects have ended: the place is still the key's own.
    CHECK(error_of(R"({"objects": [], "styles": {"a": {"grid": {"scale": 1}},
                     "b": {"grid": {"scale": 1, "scale": 2}}}})") ==
          "bad.json: /styles/b/grid/scale: key \"scale\"" + twice);
    // The same key in different objects, or as a value, is no repeat.
    const Scene s = parse_scene(R"({"objects": [{"type": "sphere", "radius": 1},
                                               {"type": "sphere", "radius": 1}],
                                   "materials": {"radius": {"diffuse": [1, 1, 1]}}})",
                                "ok.json", kScenes)
                        .scene;
    CHECK(s.objects.size() == 2);
}

TEST_CASE("wrong types and values name the JSON pointer", "[scene][error]") {
    CHECK_THAT(error_of(R"({"objects": {}})"), Contains("/objects: expected an array"));
    CHECK_THAT(error_of(R"({"objects": [], "image": {"width": "640"}})"),
               Contains("/image/width: expected an integer, got a string"));
    CHECK_THAT(error_of(R"({"objects": [], "image": {"width": 64.5}})"), Contains("/image/width"));
    CHECK_THAT(error_of(R"({"objects": [], "camera": {"position": [0, 1]}})"),
               Contains("/camera/position: expected an array of three numbers"));
    CHECK_THAT(error_of(R"({"objects": [], "camera": {"position": [0, 1, "x"]}})"),
               Contains("/camera/position/2"));
    CHECK_THAT(
        error_of(R"({"objects": [], "camera": {"position": [0, 0, 0], "look_at": [0, 0, 0]}})"),
        Contains("/camera/look_at: must differ from position"));
    CHECK_THAT(error_of(R"({"objects": [{"type": "teapot"}]})"),
               Contains("/objects/0/type: unknown object type \"teapot\""));
    CHECK_THAT(error_of(R"({"objects": [{"type": "sphere", "material": "gold"}]})"),
               Contains("/objects/0/material: no material named \"gold\""));
    CHECK_THAT(error_of(R"({"objects": [{"type": "sphere", "style": "ink"}]})"),
               Contains("/objects/0/style: no style named \"ink\""));
    CHECK_THAT(error_of(R"({"objects": [{"type": "sphere", "style": {"pattern": "0101"}}]})"),
               Contains("/objects/0/style/pattern: \"0101\" is not a pattern"));
    CHECK_THAT(error_of(R"({"objects": [], "lights": [{"type": "area", "position": [0,0,0]}]})"),
               Contains("/lights/0/type: unknown light type \"area\" (expected point, "
                        "directional or spot)"));
    CHECK_THAT(error_of(R"({"objects": [], "lights": [{"type": "point"}]})"),
               Contains("/lights/0: missing required field \"position\""));
}

TEST_CASE("spot lights: aimed by direction or look_at, with a cone of 1 to 179 degrees",
          "[scene][light]") {
    const auto lights_of = [](const std::string& lights) {
        return parse_scene(R"({"objects": [], "lights": [)" + lights + "]}", "spot.json", kScenes)
            .scene.lights;
    };
    const std::vector<Light> aimed = lights_of(
        R"({"type": "spot", "position": [1, 4, 2], "look_at": [1, 0, -1], "angle": 30, "blend": 0.4},
           {"type": "spot", "position": [0, 3, 0], "direction": [0, -2, 0], "color": [1, 0.5, 0.25], "intensity": 2})");
    REQUIRE(aimed.size() == 2);
    CHECK(aimed[0].type == LightType::spot);
    CHECK(aimed[0].position == glm::vec3(1, 4, 2));
    CHECK(aimed[0].direction.x == 0.0f);
    CHECK(aimed[0].direction.y == Approx(-0.8f));
    CHECK(aimed[0].direction.z == Approx(-0.6f));
    CHECK(aimed[0].spot_angle == 30.0f);
    CHECK(aimed[0].spot_blend == 0.4f);
    // The defaults, and the direction normalised.
    CHECK(aimed[1].direction == glm::vec3(0, -1, 0));
    CHECK(aimed[1].spot_angle == 45.0f);
    CHECK(aimed[1].spot_blend == 0.15f);
    CHECK(aimed[1].color == glm::vec3(2, 1, 0.5));

    const auto error = [](const std::string& light) {
        return error_of(R"({"objects": [], "lights": [)" + light + "]}");
    };
    CHECK_THAT(error(R"({"type": "spot", "direction": [0, -1, 0]})"),
               Contains("bad.json: /lights/0: missing required field \"position\""));
    CHECK_THAT(error(R"({"type": "spot", "position": [0, 3, 0]})"),
               Contains("bad.json: /lights/0: missing required field \"direction\" or "
                        "\"look_at\""));
    CHECK_THAT(error(R"({"type": "spot", "position": [0, 3, 0], "lookat": [0, 0, 0]})"),
               Contains("/lights/0: missing required field \"direction\" or \"look_at\" "
                        "(unknown key \"lookat\" is a typo for \"look_at\"?)"));
    CHECK_THAT(
        error(
            R"({"type": "spot", "position": [0, 3, 0], "direction": [0, -1, 0], "look_at": [0, 0, 0]})"),
        Contains("/lights/0/look_at: give \"direction\" or \"look_at\", not both"));
    CHECK_THAT(error(R"({"type": "spot", "position": [0, 3, 0], "look_at": [0, 3, 0]})"),
               Contains("/lights/0/look_at: must differ from position"));
    CHECK_THAT(error(R"({"type": "spot", "position": [0, 3, 0], "direction": [0, 0, 0]})"),
               Contains("/lights/0/direction: must not be zero"));
    CHECK_THAT(
        error(R"({"type": "spot", "position": [0, 3, 0], "direction": [0, -1, 0], "angle": 180})"),
        Contains("/lights/0/angle: expected a number from 1 to 179, got 180"));
    CHECK_THAT(
        error(R"({"type": "spot", "position": [0, 3, 0], "direction": [0, -1, 0], "angle": 0.5})"),
        Contains("/lights/0/angle: expected a number from 1 to 179, got 0.5"));
    CHECK_THAT(
        error(R"({"type": "spot", "position": [0, 3, 0], "direction": [0, -1, 0], "blend": -0.1})"),
        Contains("/lights/0/blend: expected a number from 0 to 1, got -0.1"));
    // The cone's keys belong to spot lights alone.
    CHECK_THAT(error(R"({"type": "point", "position": [0, 3, 0], "angle": 30})"),
               Contains("/lights/0/angle: unknown key \"angle\""));
    CHECK_THAT(error(R"({"type": "directional", "direction": [0, -1, 0], "look_at": [0, 0, 0]})"),
               Contains("/lights/0/look_at: unknown key \"look_at\""));
}

TEST_CASE("opacity: a JSON material's, from 0 to 1, opaque unless given", "[scene][opacity]") {
    const Scene s = parse_scene(R"({"materials": {"glass": {"opacity": 0.3}, "wall": {}},
                                    "objects": [{"type": "sphere", "material": "glass"},
                                                {"type": "sphere", "material": "wall"}]})",
                                "glass.json", kScenes)
                        .scene;
    CHECK(s.materials[s.objects[0].material].opacity == 0.3f);
    CHECK(s.materials[s.objects[1].material].opacity == 1.0f);
    CHECK_THAT(error_of(R"({"materials": {"m": {"opacity": 1.2}}, "objects": []})"),
               Contains("bad.json: /materials/m/opacity: expected a number from 0 to 1, got 1.2"));
    CHECK_THAT(error_of(R"({"materials": {"m": {"opacity": -0.1}}, "objects": []})"),
               Contains("/materials/m/opacity: expected a number from 0 to 1, got -0.1"));
    CHECK_THAT(error_of(R"({"materials": {"m": {"opacity": "half"}}, "objects": []})"),
               Contains("/materials/m/opacity: expected a number"));
}

TEST_CASE("zero, negative and absurd sizes are rejected", "[scene][error]") {
    CHECK_THAT(error_of(R"({"objects": [{"type": "sphere", "radius": 0}]})"),
               Contains("/objects/0/radius: must be > 0"));
    CHECK_THAT(error_of(R"({"objects": [{"type": "sphere", "radius": -1}]})"),
               Contains("/objects/0/radius"));
    CHECK_THAT(error_of(R"({"objects": [{"type": "box", "size": [1, 0, 1]}]})"),
               Contains("/objects/0/size"));
    CHECK_THAT(error_of(R"({"objects": [{"type": "plane", "size": [1, -2]}]})"),
               Contains("/objects/0/size"));
    CHECK_THAT(error_of(R"({"objects": [{"type": "sphere", "transform": {"scale": 0}}]})"),
               Contains("/objects/0/transform/scale"));
    CHECK_THAT(error_of(R"({"objects": [{"type": "sphere", "transform": {"scale": [1, 2, 1]}}]})"),
               Contains("a sphere takes a uniform scale only"));
    CHECK_THAT(error_of(R"({"objects": [], "image": {"width": 100000}})"),
               Contains("/image/width: expected an integer from 1 to 16384"));
    CHECK_THAT(error_of(R"({"objects": [], "image": {"width": 16000, "height": 16000}})"),
               Contains("/image: width x height"));
    CHECK_THAT(error_of(R"({"objects": [], "image": {"spp": 0}})"), Contains("/image/spp"));
    CHECK_THAT(error_of(R"({"objects": [{"type": "sphere", "style": {"gap": 0}}]})"),
               Contains("/objects/0/style/gap"));
}

TEST_CASE("missing and malformed OBJ files", "[scene][obj][error]") {
    CHECK_THAT(error_of(R"({"objects": [{"type": "mesh", "file": "nowhere.obj"}]})"),
               Contains("nowhere.obj: no such file"));
    CHECK_THAT(obj_error("v 0 0 0\nv 1 0 0\nv 0 1 nan\nf 1 2 3\n"),
               Contains("bad.obj: line 3") && Contains("not finite"));
    CHECK_THAT(obj_error("v 0 0 0\nv 1 0 0\nv 0 1 inf\nf 1 2 3\n"),
               Contains("line 3") && Contains("not finite"));
    CHECK_THAT(obj_error("v 0 0 0\nv 1 0 zero\n"),
               Contains("line 2") && Contains("\"zero\" is not a number"));
    CHECK_THAT(obj_error("v 0 0\n"), Contains("line 1") && Contains("three coordinates"));
    CHECK_THAT(obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"),
               Contains("line 4") && Contains("vertex 9"));
    CHECK_THAT(obj_error("v 0 0 0\nv 1 0 0\nf 1 2\n"),
               Contains("line 3") && Contains("at least three"));
    CHECK_THAT(obj_error("# nothing here\n"), Contains("no usable triangles"));
    CHECK_THAT(obj_error("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n"), Contains("no usable triangles"));
}

TEST_CASE("degenerate triangles are dropped with a warning", "[scene][obj]") {
    const auto path = kScratch.write(
        "degenerate.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 2 4\nf 1 1 3\n");
    const ObjMesh mesh = load_obj(path);
    CHECK(mesh.mesh.triangles.size() == 1);
    REQUIRE(mesh.warnings.size() == 1);
    CHECK_THAT(mesh.warnings[0], Contains("dropped 2 degenerate triangles") && Contains("line 6"));
}

TEST_CASE("OBJ polygons, normals and MTL materials", "[scene][obj]") {
    kScratch.write(
        "two.mtl",
        "newmtl red\nKd 0.8 0.1 0.1\nKs 0.5 0.5 0.5\nNs 50\nnewmtl blue\nKd 0.1 0.1 0.8\n");
    const auto path = kScratch.write(
        "quad.obj", "mtllib two.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nvn 0 0 1\n"
                    "usemtl red\nf 1//1 2//1 3//1 4//1\nusemtl blue\nf 2 5 3\n");
    const ObjMesh mesh = load_obj(path);
    CHECK(mesh.mesh.triangles.size() == 3); // the quad fanned into two
    REQUIRE(mesh.materials.size() == 2);
    CHECK(mesh.materials[0].name == "red");
    CHECK(mesh.materials[0].shininess == 50.0f);
    CHECK(mesh.mesh.materials == std::vector<std::uint32_t>{0, 0, 1});
    for (const glm::vec3& n : mesh.mesh.normals) CHECK(n.z == Approx(1.0f));

    // Objects that name no material take the MTL's; the others keep theirs.
    const std::string dir = kScratch.path().string();
    const Scene s = parse_scene(R"({"materials": {"m": {}}, "objects": [
        {"type": "mesh", "file": "quad.obj"}, {"type": "mesh", "file": "quad.obj", "material": "m"}]})",
                                "mtl.json", dir)
                        .scene;
    CHECK(s.materials[s.objects[0].mesh.materials[2]].name == "blue");
    CHECK(s.objects[1].mesh.materials.empty());
    CHECK(s.materials[s.objects[1].material].name == "m");
}

TEST_CASE("terminator_offset: meshes only, 0.3 unless given, from 0 to 1", "[scene][obj]") {
    const std::string dir = kScratch.path().string();
    kScratch.write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const Scene s = parse_scene(R"({"objects": [{"type": "mesh", "file": "tri.obj"},
        {"type": "mesh", "file": "tri.obj", "terminator_offset": 0},
        {"type": "mesh", "file": "tri.obj", "terminator_offset": 1}, {"type": "plane"},
        {"type": "box"}, {"type": "sphere"}]})",
                                "t.json", dir)
                        .scene;
    CHECK(s.objects[0].terminator_offset == 0.3f);
    CHECK(s.objects[1].terminator_offset == 0.0f);
    CHECK(s.objects[2].terminator_offset == 1.0f);
    for (int i : {3, 4, 5}) CHECK(s.objects[std::size_t(i)].terminator_offset == 0.0f);

    const auto error = [&](const std::string& object) {
        return inkgrid::test::input_error_of(
            [&] { parse_scene(R"({"objects": [)" + object + "]}", "t.json", dir); });
    };
    CHECK_THAT(error(R"({"type": "mesh", "file": "tri.obj", "terminator_offset": 1.5})"),
               Contains("t.json: /objects/0/terminator_offset: expected a number from 0 to 1"));
    CHECK_THAT(error(R"({"type": "mesh", "file": "tri.obj", "terminator_offset": -0.1})"),
               Contains("/objects/0/terminator_offset"));
    CHECK_THAT(error(R"({"type": "mesh", "file": "tri.obj", "terminator_offset": "on"})"),
               Contains("/objects/0/terminator_offset: expected a number"));
    // Planes and boxes are flat, spheres exact: the key would do nothing there.
    CHECK_THAT(error(R"({"type": "plane", "terminator_offset": 0.3})"),
               Contains("/objects/0/terminator_offset: unknown key"));
    CHECK_THAT(error(R"({"type": "sphere", "terminator_offset": 0.3})"),
               Contains("/objects/0/terminator_offset: unknown key"));
}

TEST_CASE("OBJ corners: one vertex per distinct index triple, however the file writes it",
          "[scene][obj]") {
    kScratch.write("two.mtl", "newmtl red\nKd 0.8 0.1 0.1\nnewmtl blue\nKd 0.1 0.1 0.8\n");
    const auto path = kScratch.write(
        "corners.obj",
        "mtllib two.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nvn 1 0 0\n"
        "vt 0 0\nvt 1 1\n"
        "f 1 2 3\n"                // before any usemtl: the default material
        "usemtl blue  \t\n"        // the name is the first word, as LoadObj reads it
        "f -4/1/1 -2/2/1 -1/1/1\n" // counting back from the 4th position: 1, 3 and 4
        "f 1/1/2 3/2/1 4/1/1\n"    // position 1 again with another normal; 3 and 4 shared
        "usemtl green\n"           // not in the MTL file: a warning, the default material
        "f 1 2 4\n");              // positions 1 and 2 as in the first face
    const ObjMesh obj = load_obj(path);
    const Mesh& mesh = obj.mesh;
    CHECK(mesh.triangles == std::vector<glm::uvec3>{{0, 1, 2}, {3, 4, 5}, {6, 4, 5}, {0, 1, 7}});
    REQUIRE(mesh.positions.size() == 8);
    const std::vector<glm::vec3> positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 0},
                                              {1, 1, 0}, {0, 1, 0}, {0, 0, 0}, {0, 1, 0}};
    CHECK(mesh.positions == positions);
    // The file's normals where a corner names one, the faces' smooth normal elsewhere.
    REQUIRE(mesh.normals.size() == 8);
    CHECK(mesh.normals[3] == glm::vec3(0, 0, 1));
    CHECK(mesh.normals[6] == glm::vec3(1, 0, 0));
    CHECK(mesh.normals[0] == glm::vec3(0, 0, 1));
    REQUIRE(mesh.uvs.size() == 8);
    CHECK(mesh.uvs[4] == glm::vec2(1, 1));
    CHECK(mesh.uvs[5] == glm::vec2(0, 0));
    REQUIRE(obj.materials.size() == 3);
    CHECK(obj.materials[2].name == "default");
    CHECK(mesh.materials == std::vector<std::uint32_t>{2, 1, 1, 2});
    REQUIRE(obj.warnings.size() == 1);
    CHECK_THAT(obj.warnings[0], Contains("corners.obj: material [ 'green' ] not found"));

    // A polygon of more than 255 corners is fanned whole (tinyobjloader's LoadObj counts a
    // face's corners in a byte: it made 42 triangles of this one).
    std::ostringstream polygon;
    for (int i = 0; i < 300; ++i) {
        const double angle = 2.0 * 3.14159265358979 * i / 300;
        polygon << "v " << std::cos(angle) << ' ' << std::sin(angle) << " 0\n";
    }
    polygon << 'f';
    for (int i = 1; i <= 300; ++i) polygon << ' ' << i;
    polygon << '\n';
    CHECK(load_obj(kScratch.write("polygon.obj", polygon.str())).mesh.triangles.size() == 298);

    // A file without texture coordinates gives a mesh without them.
    CHECK(load_obj(kScratch.write("plain.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"))
              .mesh.uvs.empty());
}

TEST_CASE("textures: JSON and MTL maps load, a missing file names the material and the path",
          "[scene][texture][error]") {
    const std::string dir = kScratch.path().string();
    {
        Image tiny(2, 2, 3);
        for (std::size_t i = 0; i < tiny.pixels.size(); ++i) tiny.pixels[i] = 0.2f * float(i % 3);
        write_image(kScratch.path() / "tiny.png", tiny, ImageKind::color);
    }
    const Scene s =
        parse_scene(
            R"({"materials": {"wood": {"diffuse_texture": {"file": "tiny.png", "filter": "sat", "scale": [2, 3]}}},
                                   "objects": [{"type": "plane", "material": "wood"}]})",
            "tex.json", dir)
            .scene;
    const Material& wood = s.materials[s.objects[0].material];
    REQUIRE(wood.diffuse_texture >= 0);
    CHECK(s.textures[std::size_t(wood.diffuse_texture)].filter == TextureFilter::sat);
    CHECK(wood.uv_scale == glm::vec2(2, 3));
    CHECK(s.objects[0].mesh.uvs.size() == 4);

    try {
        parse_scene(R"({"materials": {"wood": {"diffuse_texture": "nowhere.png"}}, "objects": []})",
                    "tex.json", dir);
        FAIL("no error for a missing texture");
    } catch (const InputError& e) {
        CHECK_THAT(e.what(), Contains("tex.json") && Contains("material \"wood\"") &&
                                 Contains("nowhere.png") && Contains("no such file"));
    }

    kScratch.write("mapped.mtl",
                   "newmtl skin\nKd 1 1 1\nmap_Kd tiny.png\nnewmtl lost\nmap_Kd gone.png\n");
    kScratch.write("mapped.obj",
                   "mtllib mapped.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
                   "usemtl skin\nf 1/1 2/2 3/3\n");
    try {
        parse_scene(R"({"objects": [{"type": "mesh", "file": "mapped.obj"}]})", "mtl.json", dir);
        FAIL("no error for the MTL's missing map");
    } catch (const InputError& e) {
        CHECK_THAT(e.what(),
                   Contains("mapped.obj") && Contains("material \"lost\"") && Contains("gone.png"));
    }
    kScratch.write("mapped.mtl", "newmtl skin\nKd 1 1 1\nmap_Kd tiny.png\n");
    const Scene m =
        parse_scene(R"({"objects": [{"type": "mesh", "file": "mapped.obj"}]})", "mtl.json", dir)
            .scene;
    const Material& skin = m.materials[m.objects[0].mesh.materials[0]];
    REQUIRE(skin.diffuse_texture >= 0);
    CHECK_THAT(m.textures[std::size_t(skin.diffuse_texture)].path, Contains("tiny.png"));
    REQUIRE(m.objects[0].mesh.uvs.size() == 3);
    CHECK(m.objects[0].mesh.uvs[1] == glm::vec2(1, 0));
}

TEST_CASE("an MTL's texture named by another machine's path is found beside the model",
          "[scene][obj][texture]") {
    const inkgrid::test::ScratchDir dir("inkgrid-test-texture-search");
    std::filesystem::create_directories(dir.path() / "maps");
    std::filesystem::create_directories(dir.path() / "Textures");
    dir.write("maps/bark.png", "not read here");
    dir.write("Textures/Leaf.png", "not read here");
    dir.write("moss.png", "not read here");
    dir.write("model.obj", "mtllib model.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n");
    // The texture each map_Kd finds, and the warning it gives (empty: found as written).
    const auto found = [&](const std::string& map) {
        dir.write("model.mtl", "newmtl a\nKd 1 1 1\nmap_Kd " + map + "\n");
        const ObjMesh obj = load_obj(dir.path() / "model.obj");
        REQUIRE(obj.material_files.size() == 1);
        const std::string path = obj.material_files[0].diffuse;
        const std::string warning = obj.warnings.empty() ? "" : obj.warnings[0];
        return std::pair{std::filesystem::path(path).lexically_relative(dir.path()).string(),
                         warning};
    };
    CHECK(found("maps/bark.png") == std::pair<std::string, std::string>{"maps/bark.png", ""});
    CHECK(found("maps\\bark.png").first == "maps/bark.png");
    CHECK_THAT(found("maps\\bark.png").second,
               Contains("model.obj: material \"a\": texture \"maps\\bark.png\" is not there as "
                        "written; using ") &&
                   Contains("maps/bark.png"));
    CHECK(found("C:\\Users\\someone\\Desktop\\bark.png").first == "maps/bark.png");
    CHECK(found("/home/someone/tree/moss.png").first == "moss.png");
    CHECK(found("LEAF.PNG").first == "Textures/Leaf.png"); // Windows paths ignore case
    // Nowhere: the path as written, for the error to name.
    CHECK(found("D:\\gone.png") == std::pair<std::string, std::string>{"D:\\gone.png", ""});
}

TEST_CASE("an MTL's map_Kd -s repeats the texture, and -o moves it", "[scene][obj][texture]") {
    const inkgrid::test::ScratchDir dir("inkgrid-test-texture-options");
    dir.write("wood.png", "not read here");
    dir.write("model.obj", "mtllib model.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n");
    const auto load = [&](const std::string& map) {
        dir.write("model.mtl", "newmtl a\nKd 1 1 1\nmap_Kd " + map + "\n");
        return load_obj(dir.path() / "model.obj");
    };
    const ObjMesh scaled = load("-s 4 2 wood.png");
    REQUIRE(scaled.materials.size() == 1);
    CHECK(scaled.materials[0].uv_scale == glm::vec2(4, 2));
    CHECK(scaled.warnings.empty());
    CHECK_THAT(scaled.material_files[0].diffuse, EndsWith("wood.png"));
    CHECK(load("wood.png").materials[0].uv_scale == glm::vec2(1, 1));
    const ObjMesh offset = load("-s 2 2 -o 0.5 0.25 wood.png");
    CHECK(offset.warnings.empty());
    CHECK(offset.materials[0].uv_offset == glm::vec2(0.5f, 0.25f));
    CHECK(offset.materials[0].uv_scale == glm::vec2(2, 2));
    CHECK(load("wood.png").materials[0].uv_offset == glm::vec2(0, 0));
    CHECK(load("-o -3 wood.png").materials[0].uv_offset == glm::vec2(-3, 0));
    // One number or two: the others are the defaults.
    CHECK(load("-s 3 wood.png").materials[0].uv_scale == glm::vec2(3, 1));
    CHECK(load("-blendu off -s 2 5 1 -clamp off wood.png").materials[0].uv_scale ==
          glm::vec2(2, 5));
    CHECK_THAT(load("-s 2 2 my wood.png").material_files[0].diffuse, EndsWith("my wood.png"));
    CHECK_THAT(inkgrid::test::input_error_of([&] { load("-s 0 2 wood.png"); }),
               Contains("model.mtl: line 3: map_Kd -s \"0\" is not a number > 0 and at most 1e15"));
    CHECK_THAT(inkgrid::test::input_error_of([&] { load("-o nan wood.png"); }),
               Contains("model.mtl: line 3: map_Kd -o \"nan\" is not a finite number"));
    CHECK_THAT(
        inkgrid::test::input_error_of([&] { load("-o 2e15 wood.png"); }),
        Contains("model.mtl: line 3: map_Kd -o \"2e15\" is not a number from -1e15 to 1e15"));
    CHECK_THAT(inkgrid::test::input_error_of([&] { load("-s wood.png"); }),
               Contains("model.mtl: line 3: map_Kd -s needs a number"));
}

TEST_CASE("cut-outs: a JSON material's cutout and an MTL's map_d", "[scene][cutout]") {
    const inkgrid::test::ScratchDir dir("inkgrid-test-cutouts");
    {
        Image tiny(2, 2, 3);
        for (float& p : tiny.pixels) p = 0.5f;
        write_image(dir.path() / "leaf.png", tiny, ImageKind::color);
    }
    const auto material_of = [&](const std::string& material) {
        const Scene s = parse_scene(R"({"materials": {"leaf": )" + material +
                                        R"(}, "objects": [{"type": "plane", "material": "leaf"}]})",
                                    "cut.json", dir.path().string())
                            .scene;
        const Material& m = s.materials[s.objects[0].material];
        if (m.cutout != kNoTexture)
            CHECK(s.textures[std::size_t(m.cutout)].filter == TextureFilter::coverage);
        return m;
    };
    const Material plain = material_of(R"({"cutout": "leaf.png"})");
    CHECK(plain.cutout != kNoTexture);
    CHECK(plain.diffuse_texture == kNoTexture);
    CHECK(plain.cutout_threshold == 0.5f);
    CHECK(plain.cutout_scale == glm::vec2(1, 1));
    // One file as both colour and cut-out: two textures, the cut-out at the colour's scale.
    const Material both = material_of(
        R"({"diffuse_texture": {"file": "leaf.png", "scale": [3, 2]}, "cutout": "leaf.png"})");
    CHECK(both.cutout != both.diffuse_texture);
    CHECK(both.cutout_scale == glm::vec2(3, 2));
    const Material own = material_of(
        R"({"diffuse_texture": {"file": "leaf.png", "scale": [3, 2]},
            "cutout": {"file": "leaf.png", "threshold": 0.25, "scale": [1, 4]}})");
    CHECK(own.cutout_threshold == 0.25f);
    CHECK(own.cutout_scale == glm::vec2(1, 4));
    CHECK(own.uv_offset == glm::vec2(0, 0));
    // Offsets: the cut-out's follows the texture's unless it gives its own.
    const Material moved = material_of(
        R"({"diffuse_texture": {"file": "leaf.png", "offset": [0.5, -0.25]}, "cutout": "leaf.png"})");
    CHECK(moved.uv_offset == glm::vec2(0.5f, -0.25f));
    CHECK(moved.cutout_offset == glm::vec2(0.5f, -0.25f));
    const Material apart = material_of(
        R"({"diffuse_texture": {"file": "leaf.png", "offset": [0.5, -0.25]},
            "cutout": {"file": "leaf.png", "offset": [0, 2]}})");
    CHECK(apart.cutout_offset == glm::vec2(0, 2));
    // Soft: the coverage is a chance, not held to a threshold.
    CHECK_FALSE(plain.cutout_soft);
    CHECK_FALSE(plain.partly_transparent());
    const Material soft = material_of(R"({"cutout": {"file": "leaf.png", "soft": true}})");
    CHECK(soft.cutout_soft);
    CHECK(soft.partly_transparent());

    const auto error = [&](const std::string& material) {
        return inkgrid::test::input_error_of([&] { material_of(material); });
    };
    CHECK_THAT(error(R"({"cutout": {"file": "leaf.png", "threshold": 2}})"),
               Contains("cut.json: /materials/leaf/cutout/threshold") && Contains("1"));
    CHECK_THAT(error(R"({"cutout": {"file": "leaf.png", "soft": true, "threshold": 0.5}})"),
               Contains("cut.json: /materials/leaf/cutout/threshold: a soft cut-out has no "
                        "threshold"));
    CHECK_THAT(error(R"({"cutout": {"file": "leaf.png", "soft": 1}})"),
               Contains("/materials/leaf/cutout/soft: expected true or false"));
    CHECK_THAT(error(R"({"cutout": {"file": "leaf.png", "treshold": 0.5}})"),
               Contains("/materials/leaf/cutout") && Contains("treshold"));
    CHECK_THAT(error(R"({"cutout": "nowhere.png"})"),
               Contains("cut.json: /materials/leaf/cutout: material \"leaf\"") &&
                   Contains("nowhere.png: no such file"));
    CHECK_THAT(error(R"({"cutout": ""})"), Contains("/materials/leaf/cutout: the path is empty"));
    CHECK_THAT(error(R"({"diffuse_texture": {"file": "leaf.png", "offset": [1e16, 0]}})"),
               Contains("/materials/leaf/diffuse_texture/offset: both numbers must be from -1e15 "
                        "to 1e15"));
    CHECK_THAT(error(R"({"cutout": {"file": "leaf.png", "offset": [1]}})"),
               Contains("/materials/leaf/cutout/offset: expected an array of two numbers"));
    // Missing, drawn without it where missing textures are magenta.
    LoadOptions magenta;
    magenta.missing_texture = MissingTexture::magenta;
    const LoadedScene lost =
        parse_scene(R"({"materials": {"leaf": {"diffuse": [0, 1, 0], "cutout": "gone.png"}},
                        "objects": [{"type": "plane", "material": "leaf"}]})",
                    "cut.json", dir.path().string(), magenta);
    const Material& m = lost.scene.materials[lost.scene.objects[0].material];
    CHECK(m.cutout == kNoTexture);
    CHECK(m.diffuse == glm::vec3(0, 1, 0));
    REQUIRE(lost.warnings.size() == 1);
    CHECK_THAT(lost.warnings[0], Contains("gone.png: no such file; drawn without its cut-out"));

    // map_d, with its own -s, or the map_Kd's scale where it has none.
    dir.write("leaf.obj", "mtllib leaf.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\n"
                          "vt 0 1\nusemtl a\nf 1/1 2/2 3/3\n");
    const auto mtl = [&](const std::string& maps) {
        dir.write("leaf.mtl", "newmtl a\nKd 1 1 1\n" + maps);
        return parse_scene(R"({"objects": [{"type": "mesh", "file": "leaf.obj"}]})", "obj.json",
                           dir.path().string());
    };
    const LoadedScene scaled = mtl("map_Kd -o 0.5 0 leaf.png\nmap_d -s 2 2 -o 0 0.25 leaf.png\n");
    const Material& a = scaled.scene.materials[scaled.scene.objects[0].mesh.materials[0]];
    REQUIRE(a.cutout != kNoTexture);
    CHECK(scaled.scene.textures[std::size_t(a.cutout)].filter == TextureFilter::coverage);
    CHECK_THAT(scaled.scene.textures[std::size_t(a.cutout)].path, EndsWith("leaf.png"));
    CHECK(a.cutout_scale == glm::vec2(2, 2));
    CHECK(a.cutout_offset == glm::vec2(0, 0.25f));
    CHECK(a.uv_offset == glm::vec2(0.5f, 0));
    CHECK(a.uv_scale == glm::vec2(1, 1));
    CHECK(scaled.warnings.empty());
    const LoadedScene channel = mtl("map_d -imfchan r leaf.png\n");
    REQUIRE(channel.warnings.size() == 1);
    CHECK_THAT(channel.warnings[0],
               Contains("material \"a\": map_d -imfchan r is ignored: a cut-out reads the alpha "
                        "channel, else the mean of the channels"));
    // Partly transparent: d, or Tr as 1 - d; d 0 vanishes with a word, since some exporters
    // write Tr 1 for opaque.
    const auto opacity_of = [](const LoadedScene& loaded) {
        return loaded.scene.materials[loaded.scene.objects[0].mesh.materials[0]].opacity;
    };
    const LoadedScene glass = mtl("d 0.25\n");
    CHECK(glass.warnings.empty());
    CHECK(opacity_of(glass) == 0.25f);
    CHECK(opacity_of(mtl("Tr 0.75\n")) == 0.25f);
    CHECK(opacity_of(mtl("d 1\n")) == 1.0f);
    CHECK(opacity_of(mtl("")) == 1.0f);
    const LoadedScene gone = mtl("d 0\n");
    REQUIRE(gone.warnings.size() == 1);
    CHECK_THAT(gone.warnings[0], Contains("leaf.obj: material \"a\": d 0 (or Tr 1) is fully "
                                          "transparent: the material is not drawn"));
    CHECK(opacity_of(gone) == 0.0f);
    CHECK_THAT(inkgrid::test::input_error_of([&] { mtl("d 1.5\n"); }),
               Contains("leaf.obj: material \"a\": d (or 1 - Tr) must be from 0 to 1"));
    CHECK_THAT(inkgrid::test::input_error_of([&] { mtl("Tr 2\n"); }),
               Contains("material \"a\": d (or 1 - Tr) must be from 0 to 1"));
    CHECK_THAT(inkgrid::test::input_error_of([&] { mtl("d half\n"); }),
               Contains("leaf.mtl: line 3: d \"half\" is not a finite number"));
    CHECK_THAT(inkgrid::test::input_error_of([&] { mtl("d 0.5 0.5\n"); }),
               Contains("leaf.mtl: line 3: d needs one number"));
    CHECK_THAT(inkgrid::test::input_error_of([&] { mtl("map_d gone.png\n"); }),
               Contains("leaf.obj: material \"a\"") && Contains("gone.png: no such file"));
    CHECK_THAT(inkgrid::test::input_error_of([&] { mtl("map_d -s 0 leaf.png\n"); }),
               Contains("leaf.mtl: line 3: map_d -s \"0\" is not a number > 0"));
}

TEST_CASE("a scene whose hatching floats cannot hold is warned about", "[scene][precision]") {
    // A sphere and a floor at x = X, hatched with 0.1-unit gaps (times the grid's scale), and
    // the camera 4 units in front of them.
    const auto scene_at = [](const std::string& x, const std::string& style) {
        return R"({ "styles": { "s": )" + style + R"( }, "default_style": "s",
          "camera": { "position": [)" +
               x + R"(, 1, 4], "look_at": [)" + x + R"(, 0.5, 0] },
          "objects": [ { "type": "sphere", "center": [)" +
               x + R"(, 0.6, 0], "radius": 0.6 },
                       { "name": "floor", "type": "plane", "point": [)" +
               x + R"(, 0, 0] } ] })";
    };
    const std::string lines = R"({ "pattern": "crosshatch", "gap": 0.1, "width": 0.04 })";
    const auto warning = [&](const std::string& x, const std::string& style) {
        return far_hatching_warning(parse_scene(scene_at(x, style), "far.json", kScenes).scene);
    };
    CHECK_FALSE(warning("1e5", lines)); // the step there is 1/128: clean lines
    const auto far = warning("1e6", lines);
    REQUIRE(far);
    CHECK(*far == "object \"sphere 0\" reaches 1e+06 units from the origin, where a float's step "
                  "(0.0625) is more than an eighth of its hatching's gap (0.1): its lines will "
                  "break up; move the scene nearer the origin (and 1 more object)");
    // Gaps ten times wider hold; phong draws no lines.
    CHECK_FALSE(warning("1e6", R"({ "pattern": "crosshatch", "gap": 0.1, "width": 0.04,
                                  "grid": { "scale": 10 } })"));
    CHECK_FALSE(warning("1e6", R"({ "pattern": "phong" })"));

    // Only where the lines are wider than a pixel: a floor reaching 5e6 units from the camera
    // at the origin is filtered to its mean density far before its lines could break up, and
    // so is a ball a million units off.
    const auto seen_from_origin = [&](const std::string& objects) {
        return far_hatching_warning(parse_scene(R"({ "styles": { "s": )" + lines +
                                                    R"( }, "default_style": "s",
                          "objects": [)" + objects + "] }",
                                                "far.json", kScenes)
                                        .scene);
    };
    CHECK_FALSE(seen_from_origin(R"({ "type": "plane", "size": [1e7, 1e7] })"));
    CHECK_FALSE(seen_from_origin(R"({ "type": "sphere", "center": [1e6, 0, 0] })"));
    // 0.1-unit gaps are wider than a pixel (0.0017 units at unit distance, 45 degrees over 480
    // rows) out to about 60 units from the camera: a floor 1e7 units wide, seen from a million
    // units out, is warned about where it is seen, not at its edge 6e6 units out.
    const auto huge = far_hatching_warning(
        parse_scene(R"({ "styles": { "s": )" + lines + R"( }, "default_style": "s",
                      "camera": { "position": [1e6, 1, 4], "look_at": [1e6, 0.5, 0] },
                      "objects": [{ "name": "floor", "type": "plane", "point": [1e6, 0, 0],
                                    "size": [1e7, 1e7] }] })",
                    "far.json", kScenes)
            .scene);
    REQUIRE(huge);
    CHECK_THAT(*huge, StartsWith("object \"floor\" reaches 1e+06 units from the origin"));
}
