// Input validation in-process: the checks the corpus of tests/bad/ leaves to fast unit tests
// (variants of its cases), the texture budget and --missing-texture's magenta, Embree's count of
// the triangles it would ignore, and messages that stay one printable line.
#include "io/image_file.h"
#include "io/input_error.h"
#include "io/input_file.h"
#include "io/obj_loader.h"
#include "io/printable_text.h"
#include "io/scene_loader.h"
#include "io/texture_file.h"
#include "renderer/coverage_mask.h"
#include "renderer/embree_scene.h"
#include "renderer/mip_pyramid.h"
#include "renderer/render.h"
#include "renderer/texture_error.h"
#include "renderer/texture_sampler.h"

#include <filesystem>
#include <fstream>
#include <limits>

#include <catch2/catch.hpp>

#include "input_error_of.h"
#include "scratch_dir.h"

using namespace inkgrid;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

/// The folder for files a test writes.
const inkgrid::test::ScratchDir kScratch("inkgrid-test-validation");

std::string error_of(const std::string& json, const LoadOptions& options = {}) {
    return inkgrid::test::input_error_of(
        [&] { parse_scene(json, "bad.json", kScratch.path(), options); });
}

std::string obj_error(const std::string& obj_text) {
    return inkgrid::test::obj_error(kScratch, obj_text);
}

constexpr const char* kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

/// What decoding the file at `path` as a texture with `filter` before a render reports: the
/// message of its TextureFileError, or "(no error)".
std::string decode_error(const std::filesystem::path& path, TextureFilter filter) {
    const Texture texture{path.string(), filter, "bad.json: /materials/m: material \"m\""};
    try {
        if (filter == TextureFilter::coverage) {
            (void)CoverageMask::read(texture);
        } else {
            Scene scene;
            scene.textures = {texture};
            const TextureSampler sampler(scene);
        }
    } catch (const TextureFileError& e) {
        return e.what();
    }
    return "(no error)";
}

/// The problem the file at `path` has, found once whatever the filter: by the check at load for
/// the TextureSystem, which reads the file as the render asks, and else as the renderer decodes
/// it before the render, with the same words. Empty if none is found.
std::string problem_found_once(const std::filesystem::path& path) {
    TextureBudget budget{64, 0.0};
    const auto at_load = texture_file_problem(path, TextureFilter::oiio, budget);
    if (!at_load) return {};
    for (TextureFilter filter :
         {TextureFilter::mipmap, TextureFilter::sat, TextureFilter::coverage}) {
        INFO("filter " << int(filter));
        CHECK_FALSE(texture_file_problem(path, filter, budget)); // the header is fine
        CHECK(decode_error(path, filter) == "bad.json: /materials/m: material \"m\": texture " +
                                                path.string() + ": " + at_load->what);
    }
    return at_load->what;
}

} // namespace

TEST_CASE("JSON types and ranges are checked before any conversion", "[validation][scene]") {
    CHECK_THAT(error_of(R"({"objects": [{"type": "sphere", "radius": NaN}]})"),
               Contains("bad.json: line 1, column 43: malformed JSON"));
    CHECK_THAT(error_of(R"({"objects": [{"type": "sphere", "radius": null}]})"),
               Contains("/objects/0/radius: expected a number, got null"));
    CHECK_THAT(error_of(R"({"objects": "sphere"})"),
               Contains("/objects: expected an array of objects"));
    CHECK_THAT(error_of(R"({"objects": [42]})"),
               Contains("/objects/0: expected an object, got a number"));
    CHECK_THAT(error_of(R"([{"type": "sphere"}])"), Contains("bad.json: /: expected an object"));
    // nlohmann's get<int>() would wrap these silently.
    CHECK_THAT(error_of(R"({"objects": [], "image": {"width": 1e10}})"),
               Contains("/image/width: expected an integer from 1 to 16384, got 10000000000"));
    CHECK_THAT(error_of(R"({"objects": [], "image": {"seed": -1}})"),
               Contains("/image/seed: expected an integer from 0 to 2147483647, got -1"));
    CHECK_THAT(error_of(R"({"objects": [], "image": {"seed": 18446744073709551615}})"),
               Contains("/image/seed"));
    CHECK_THAT(error_of(R"({"objects": [], "image": {"spp": 2.5}})"),
               Contains("/image/spp: expected an integer from 1 to 4096, got 2.5"));
    CHECK_THAT(error_of(R"({"objects": [], "image": {"spp": 100000}})"), Contains("/image/spp"));
    CHECK_THAT(
        error_of(R"({"objects": [], "image": {"width": 4096, "height": 4096, "spp": 1024}})"),
        Contains("/image: width x height x spp must be at most 10 billion samples"));
    CHECK_THAT(error_of(R"({"objects": [{"type": "plane", "size": []}]})"),
               Contains("/objects/0/size: expected an array of two numbers"));
    // A double beyond the float range must not be converted to float at all.
    CHECK_THAT(error_of(R"({"objects": [{"type": "plane", "size": [1e300, 1]}]})"),
               Contains("/objects/0/size: both numbers must be > 0 and at most 1e15"));
    CHECK_THAT(error_of(R"({"objects": [{"type": "sphere", "style": "ink"}]})"),
               Contains("/objects/0/style: no style named \"ink\""));
    CHECK_THAT(error_of(R"({"objects": [], "camera": {"position": [0, 0, 2e15]}})"),
               Contains("/camera/position/2: expected a number from -1e15 to 1e15, got 2e+15"));
    CHECK(error_of(R"({"objects": [], "camera": {"position": [0, 0, 1e15]}})") == "(no error)");
    std::string lights;
    for (int i = 0; i < 1025; ++i)
        lights.append(i ? ", " : "").append(R"({"type": "point", "position": [0, 1, 0]})");
    CHECK_THAT(error_of(R"({"objects": [], "lights": [)" + lights + "]}"),
               Contains("bad.json: /lights: at most 1024 lights, got 1025"));
}

TEST_CASE("JSON nesting is limited while parsing, at the pointer of the first deep value",
          "[validation][scene]") {
    const std::string deep = std::string(40, '[') + std::string(40, ']');
    CHECK_THAT(error_of(R"({"objects": [{"type": "sphere", "name": )" + deep + "}]}"),
               Contains("bad.json: /objects/0/name/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/"
                        "0/0/0/0/0/0: arrays and objects nested deeper than 32 levels"));
    // Array indices and keys on the way count: the pointer is of the value that is too deep.
    std::string object = "{\"objects\": [0, 1, {\"a~b/c\": ";
    for (int i = 0; i < 29; ++i) object += "{\"k\": ";
    object += "[]" + std::string(29, '}') + "}]}";
    CHECK_THAT(error_of(object), Contains("bad.json: /objects/2/a~0b~1c/k/") &&
                                     Contains("/k: arrays and objects nested deeper than 32"));
    // 31 levels below the top one are fine.
    std::string ok = R"({"objects": [], "materials": {"m": {"diffuse": [0, 0, 0]}}, "x": )";
    CHECK_THAT(error_of(ok + std::string(29, '[') + std::string(29, ']') + "}"),
               Contains("/x: unknown key"));
}

TEST_CASE("world-space extent: sizes, scales and translations multiply", "[validation][scene]") {
    CHECK_THAT(
        error_of(
            R"({"objects": [{"type": "box", "size": [1, 1e15, 1], "transform": {"translate": [0, 1e15, 0]}}]})"),
        Contains("/objects/0: reaches beyond 1e15 from the origin in world space"));
    CHECK_THAT(error_of(R"({"objects": [{"type": "sphere", "radius": 1e12,
                                          "transform": {"scale": 1e4}}]})"),
               Contains("/objects/0: reaches beyond 1e15"));
    CHECK_THAT(error_of(R"({"objects": [{"type": "sphere", "radius": 1e-35,
                                          "transform": {"scale": 1e-12}}]})"),
               Contains("/objects/0: the scaled radius is not > 0"));
    CHECK(error_of(R"({"objects": [{"type": "sphere", "center": [9e14, 0, 0], "radius": 1}]})") ==
          "(no error)");
    // Normals are divided by the scale: a factor near the float minimum would make them infinite.
    CHECK_THAT(error_of(R"({"objects": [{"type": "box", "transform": {"scale": [1, 1e-30, 1]}}]})"),
               Contains("/objects/0/transform/scale: scale factors must be from 1e-12 to 1e12"));
}

TEST_CASE("OBJ: every index, coordinate and face size is checked", "[validation][obj]") {
    CHECK_THAT(obj_error(std::string(kTriangle) + "f 0 1 2\n"),
               Contains("line 4: face refers to vertex 0 (OBJ indices start at 1)"));
    CHECK_THAT(obj_error(std::string(kTriangle) + "f -1 -2 -4\n"),
               Contains("line 4: face refers to vertex -4 but only 3 are defined before it"));
    CHECK(obj_error(std::string(kTriangle) + "f -1 -2 -3\n") == "(no error)");
    CHECK_THAT(obj_error(std::string(kTriangle) + "vn 0 0 1\nf 1//1 2//1 3//4\n"),
               Contains("line 5: face refers to normal 4 but only 1 are defined before it"));
    CHECK_THAT(obj_error(std::string(kTriangle) + "vt 0 0\nf 1/1 2/-2 3/1\n"),
               Contains("line 5: face refers to texture coordinate -2 but only 1"));
    CHECK_THAT(obj_error(std::string(kTriangle) + "f 1/1/1/1 2 3\n"),
               Contains("line 4: face vertex \"1/1/1/1\" is not an index"));
    CHECK_THAT(obj_error(std::string(kTriangle) + "f 1/ 2 3\n"),
               Contains("line 4: face vertex \"1/\" is not an index"));
    CHECK_THAT(obj_error(std::string(kTriangle) + "vn 0 0 nan\nf 1//1 2//1 3//1\n"),
               Contains("line 4: normal coordinate \"nan\" is not finite"));
    CHECK_THAT(obj_error(std::string(kTriangle) + "vt 0 -inf\nf 1/1 2/1 3/1\n"),
               Contains("line 4: texture coordinate \"-inf\" is not finite"));
    CHECK_THAT(obj_error("v 0 0 0\nv -2e15 0 0\n"),
               Contains("line 2: vertex coordinate \"-2e15\" is out of range"));
    CHECK(obj_error("v 0 0 0\nv 1e15 0 0\nv 0 1 0\nf 1 2 3\n") == "(no error)");
    // Counted before anything triangulates: 1024 corners pass, 1025 do not.
    std::string vertices, face = "f";
    for (int i = 1; i <= 1025; ++i) {
        vertices.append("v ").append(std::to_string(i % 7)).append(" ");
        vertices.append(std::to_string(i % 5)).append(" 0\n");
        if (i <= 1024) face.append(" ").append(std::to_string(i));
    }
    CHECK_THAT(obj_error(vertices + face + "\n"), !Contains("at most 1024"));
    CHECK_THAT(obj_error(vertices + face + " 1025\n"),
               Contains("line 1026: a face has 1025 vertices (at most 1024)"));
    // Lines end at "\n", "\r\n" or a lone "\r", as tinyobjloader counts them.
    CHECK_THAT(obj_error("v 0 0 0\r\nv 1 0 0\rv 0 1 0\nf 1 2 4\n"),
               Contains("line 4: face refers to vertex 4"));
}

TEST_CASE("OBJ: a byte-order mark is skipped, and an all-degenerate file says so",
          "[validation][obj]") {
    // The mark would make the first "v" an unknown keyword: the face's 3 would be undefined.
    const auto marked =
        kScratch.write("bom.obj", "\xEF\xBB\xBFv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const ObjMesh mesh = load_obj(marked);
    CHECK(mesh.mesh.positions.size() == 3);
    CHECK(mesh.mesh.triangles.size() == 1);
    CHECK_THAT(obj_error("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 3 2 1\n"),
               Contains("bad.obj: the file has no usable triangles (all 2 have zero area; the "
                        "first at line 4)"));
}

TEST_CASE("OBJ: a fitted mesh keeps its detail at any place and size", "[validation][obj]") {
    // The same triangle 1e8 out, and a billion times smaller: floats hold neither (the far one
    // collapses to a line, the small one keeps 2 digits), double precision before the fit does.
    const auto far = kScratch.write("far.obj", "v 100000000 0 0\nv 100000001 0 0\n"
                                               "v 100000000 0.5 0\nf 1 2 3\n");
    const auto tiny = kScratch.write("tiny.obj", "v 0 0 0\nv 1e-9 0 0\nv 0 0.5e-9 0\nf 1 2 3\n");
    for (const auto& path : {far, tiny}) {
        INFO(path.string());
        const Mesh mesh = load_obj(path, {.fit_unit_box = true}).mesh;
        REQUIRE(mesh.positions.size() == 3);
        // Centred on its box, its largest side 1: (-0.5, -0.25), (0.5, -0.25), (-0.5, 0.25).
        CHECK(mesh.positions[0] == glm::vec3(-0.5f, -0.25f, 0.0f));
        CHECK(mesh.positions[1] == glm::vec3(0.5f, -0.25f, 0.0f));
        CHECK(mesh.positions[2] == glm::vec3(-0.5f, 0.25f, 0.0f));
    }
    // Read as floats, the far one has no area left.
    CHECK_THAT(inkgrid::test::input_error_of([&] { load_obj(far); }),
               Contains("no usable triangles"));
}

TEST_CASE("input files: read whole, and refused past the limit while reading", "[validation]") {
    const auto path = kScratch.write("exact.txt", std::string(100000, 'x'));
    CHECK(read_input_file(path, 100000) == std::string(100000, 'x'));
    CHECK_THAT(inkgrid::test::input_error_of([&] { read_input_file(path, 99999); }),
               Contains("exact.txt: too large: 100000 bytes (at most 99999)"));
    // A file in /proc says it is empty and is not: the limit holds as it is read.
    CHECK_THAT(read_input_file("/proc/self/status", 1 << 20), Contains("Name:"));
    CHECK_THAT(inkgrid::test::input_error_of([] { read_input_file("/proc/self/status", 10); }),
               Contains("/proc/self/status: too large: more than 10 bytes"));
}

TEST_CASE("OBJ: MTL files are opened only when they are plain files, and checked",
          "[validation][obj]") {
    std::filesystem::create_directories(kScratch.path() / "folder.mtl");
    CHECK_THAT(obj_error(std::string("mtllib folder.mtl\n") + kTriangle + "f 1 2 3\n"),
               Contains("bad.obj: material file") && Contains("folder.mtl: a folder, not a file"));
    kScratch.write("nan.mtl", "newmtl red\nKd 0.5 -1 0\n");
    CHECK_THAT(obj_error(std::string("mtllib nan.mtl\n") + kTriangle + "usemtl red\nf 1 2 3\n"),
               Contains("material \"red\": Kd must be finite, from 0 to 1e6"));
    // The numbers inkgrid reads from an MTL file are checked as an OBJ's are: tinyobjloader
    // would read "nan" and "abc" as 0 and "0.5x" as 0.5.
    const std::vector<std::pair<std::string, std::string>> bad_lines = {
        {"Kd nan 0 0", "line 2: Kd \"nan\" is not a finite number"},
        {"Kd abc 0 0", "line 2: Kd \"abc\" is not a finite number"},
        {"Kd 0.5x 0 0", "line 2: Kd \"0.5x\" is not a finite number"},
        {"Ks 0 -inf 0", "line 2: Ks \"-inf\" is not a finite number"},
        {"Kd 0.5 0.5", "line 2: Kd needs one number or three"},
        {"Kd", "line 2: Kd needs one number or three"},
        {"Ns 10 20", "line 2: Ns needs one number"},
    };
    for (const auto& [line, message] : bad_lines) {
        kScratch.write("lines.mtl", "newmtl red\n" + line + "\n");
        INFO(line);
        CHECK_THAT(
            obj_error(std::string("mtllib lines.mtl\n") + kTriangle + "usemtl red\nf 1 2 3\n"),
            Contains("lines.mtl: " + message));
    }
    // One number is a grey, as the MTL format has it; lines inkgrid does not read are left alone.
    kScratch.write("grey.mtl",
                   "newmtl grey\r\nKa xyz 1 1 1\r\nKd 0.25\r\nKs 0.5 0.5 0.5\r\nNs 8\r\n");
    const ObjMesh grey = load_obj(kScratch.write(
        "grey.obj", std::string("mtllib grey.mtl\n") + kTriangle + "usemtl grey\nf 1 2 3\n"));
    REQUIRE_FALSE(grey.materials.empty());
    CHECK(grey.materials[0].diffuse == glm::vec3(0.25f));
    CHECK(grey.materials[0].specular == glm::vec3(0.5f));
    CHECK(grey.materials[0].shininess == 8.0f);

    // A missing MTL file stays a warning: the mesh is drawn in the default material.
    const auto path =
        kScratch.write("nomtl.obj", std::string("mtllib nowhere.mtl\n") + kTriangle + "f 1 2 3\n");
    const ObjMesh mesh = load_obj(path);
    REQUIRE_FALSE(mesh.warnings.empty());
    REQUIRE(mesh.warnings.size() == 1);
    CHECK_THAT(mesh.warnings[0],
               Contains("nomtl.obj: material file ") &&
                   Contains("nowhere.mtl: no such file (its materials are drawn in the default "
                            "material)"));
    // An mtllib of several files reads them all (tinyobjloader stops at the first that loads),
    // a missing one among them with its warning.
    kScratch.write("first.mtl", "newmtl a\nKd 1 0 0\n");
    kScratch.write("second.mtl", "newmtl b\nKd 0 1 0\n");
    const ObjMesh both = load_obj(
        kScratch.write("both.obj", std::string("mtllib first.mtl gone.mtl second.mtl\n") +
                                       kTriangle + "usemtl b\nf 1 2 3\nusemtl a\nf 1 2 3\n"));
    REQUIRE(both.warnings.size() == 1);
    CHECK_THAT(both.warnings[0], Contains("gone.mtl: no such file"));
    REQUIRE(both.mesh.materials.size() == 2);
    CHECK(both.materials[both.mesh.materials[0]].diffuse == glm::vec3(0, 1, 0));
    CHECK(both.materials[both.mesh.materials[1]].diffuse == glm::vec3(1, 0, 0));
    // A name with an escaped space is one name.
    kScratch.write("with space.mtl", "newmtl s\nKd 0 0 1\n");
    const ObjMesh spaced =
        load_obj(kScratch.write("spaced.obj", std::string("mtllib with\\ space.mtl\n") + kTriangle +
                                                  "usemtl s\nf 1 2 3\n"));
    CHECK(spaced.warnings.empty());
    REQUIRE_FALSE(spaced.materials.empty());
    CHECK(spaced.materials[spaced.mesh.materials[0]].diffuse == glm::vec3(0, 0, 1));
}

TEST_CASE("textures: format list, budget from the header, missing ones magenta on request",
          "[validation][texture]") {
    Image tiny(4, 2, 3);
    write_image(kScratch.path() / "tiny.png", tiny, ImageKind::color);
    const std::string scene =
        R"({"materials": {"m": {"diffuse": [0.2, 0.3, 0.4], "diffuse_texture": "tiny.png"}},
            "objects": [{"type": "plane", "material": "m"}]})";
    CHECK(error_of(scene) == "(no error)");
    // A 4 x 2 texture needs under 2 KB: over a budget of 0 MB (the need rounded up), within 1 MB.
    LoadOptions no_budget;
    no_budget.texture_budget_mb = 0;
    CHECK_THAT(error_of(scene, no_budget),
               Contains("texture ") && Contains("tiny.png: 4 x 2 x 3 channels needs 1 MB, more "
                                                "than the texture budget of 0 MB"));
    // The extension picks the reader: a PNG named .exr is not read as a PNG.
    std::filesystem::copy_file(kScratch.path() / "tiny.png", kScratch.path() / "tiny.exr",
                               std::filesystem::copy_options::overwrite_existing);
    TextureBudget budget{64, 0.0};
    const auto exr =
        texture_file_problem(kScratch.path() / "tiny.exr", TextureFilter::mipmap, budget);
    REQUIRE(exr);
    CHECK_THAT(exr->what, Contains("not a readable openexr image"));
    CHECK_FALSE(exr->missing);
    CHECK_THAT(texture_extension_list(), Contains(".png") && Contains(".exr"));
    CHECK(budget.used_bytes == 0);
    CHECK_FALSE(texture_file_problem(kScratch.path() / "tiny.png", TextureFilter::mipmap, budget));
    // The MIP levels' texels, 8 bytes each, in 8 x 8 tiles (the 4x2, 2x1 and 1x1 levels take one
    // each), the float copies while they are built, the file's two rows of 4 x 3 bytes, and a
    // row of 4 float texels.
    CHECK(budget.used_bytes == 3 * 64 * 8 + MipPyramid::build_bytes(4, 2) + 2 * 4 * 3 + 4 * 12);

    // A JPEG cut short: libjpeg would draw its missing rows grey and call it a success.
    Image noise(64, 64, 3);
    for (std::size_t i = 0; i < noise.pixels.size(); ++i)
        noise.pixels[i] = float((i * 2654435761u) % 1000) / 1000.0f;
    const auto jpeg = kScratch.path() / "cut.jpg";
    write_image(jpeg, noise, ImageKind::color);
    CHECK(problem_found_once(jpeg).empty());
    for (TextureFilter filter : {TextureFilter::mipmap, TextureFilter::coverage})
        CHECK(decode_error(jpeg, filter) == "(no error)");
    std::filesystem::resize_file(jpeg, std::filesystem::file_size(jpeg) / 2);
    CHECK_THAT(problem_found_once(jpeg),
               StartsWith("cannot decode the pixels: the file is cut short") &&
                   Contains("Premature end of JPEG file"));

    // The budget is for the scene's textures together: 2 MB holds one 288 x 288 RGB texture (its
    // MIP levels, 871 KB; two of them in float while they are built, 304 KB; the file's bytes,
    // 243 KB) but not two. The need is rounded up and what is left down.
    Image quarter(288, 288, 3);
    write_image(kScratch.path() / "a.png", quarter, ImageKind::color);
    write_image(kScratch.path() / "b.png", quarter, ImageKind::color);
    LoadOptions two_mb;
    two_mb.texture_budget_mb = 2;
    const std::string two =
        R"({"materials": {"a": {"diffuse_texture": "a.png"}, "b": {"diffuse_texture": "b.png"}},
            "objects": []})";
    CHECK_THAT(error_of(two, two_mb),
               Contains("/materials/b/diffuse_texture: material \"b\": texture") &&
                   Contains("b.png: 288 x 288 x 3 channels needs 2 MB, more than the 0 MB left of "
                            "the texture budget of 2 MB after the textures before it"));
    // The same file twice is one texture, charged once.
    CHECK(error_of(R"({"materials": {"a": {"diffuse_texture": "a.png"},
                                     "b": {"diffuse_texture": "a.png"}}, "objects": []})",
                   two_mb) == "(no error)");

    const std::string missing =
        R"({"materials": {"m": {"diffuse": [0.2, 0.3, 0.4], "diffuse_texture": "gone.png"}},
            "objects": [{"type": "plane", "material": "m"}]})";
    CHECK_THAT(error_of(missing),
               Contains("/materials/m/diffuse_texture: material \"m\": texture") &&
                   Contains("gone.png: no such file"));
    LoadOptions magenta;
    magenta.missing_texture = MissingTexture::magenta;
    const LoadedScene loaded = parse_scene(missing, "bad.json", kScratch.path(), magenta);
    REQUIRE(loaded.warnings.size() == 1);
    CHECK_THAT(loaded.warnings[0], Contains("gone.png: no such file; drawn in magenta"));
    const Material& m = loaded.scene.materials[loaded.scene.objects[0].material];
    CHECK(m.diffuse_texture == kNoTexture);
    CHECK(m.diffuse == glm::vec3(1, 0, 1));
    CHECK(loaded.scene.textures.empty());
    // Every texel is decoded before the render: one that is not finite is an error, as are
    // channels the renderer cannot use.
    Image hdr(2, 2, 3);
    hdr.pixels[4] = std::numeric_limits<float>::quiet_NaN();
    write_image(kScratch.path() / "nan.exr", hdr, ImageKind::data);
    CHECK(problem_found_once(kScratch.path() / "nan.exr") == "texel values must be finite");
    Image below(3, 2, 3);
    below.pixels[3 * 4 + 1] = -0.25f; // pixel (1, 1), green
    write_image(kScratch.path() / "below.exr", below, ImageKind::data);
    CHECK(problem_found_once(kScratch.path() / "below.exr") ==
          "texel values must not be negative (the first: -0.25 at pixel (1, 1)); clamp them, for "
          "example: oiiotool IN --clamp:min=0 -o OUT");
    TextureBudget fresh{64, 0.0};
    write_image(kScratch.path() / "six.exr", Image(2, 2, 6), ImageKind::data);
    const auto six = texture_file_problem(kScratch.path() / "six.exr", TextureFilter::sat, fresh);
    REQUIRE(six);
    CHECK(six->what == "the image has 6 channels (1 to 4 are allowed)");
    CHECK(fresh.used_bytes == 0);

    // Magenta covers files that do not exist, not files that are broken.
    kScratch.write("broken.png", "not a png");
    CHECK_THAT(error_of(R"({"materials": {"m": {"diffuse_texture": "broken.png"}}, "objects": []})",
                        magenta),
               Contains("broken.png: not a readable png image"));
}

TEST_CASE("the image budget and size limits of the command line's overrides",
          "[validation][scene]") {
    ImageSettings image;
    CHECK_FALSE(image_settings_problem(image));
    image.width = 8192, image.height = 8192, image.spp = 149;
    CHECK_FALSE(image_settings_problem(image));
    image.spp = 150;
    CHECK_THAT(*image_settings_problem(image), Contains("at most 10 billion samples"));
    image.width = 16384, image.spp = 1;
    CHECK_THAT(*image_settings_problem(image), Contains("8192 x 8192"));
    image.width = 0;
    CHECK(image_settings_problem(image));
}

TEST_CASE("Embree: the triangles it would ignore are counted", "[validation][embree]") {
    Scene scene;
    Object object;
    object.mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}, {1e19f, 0, 0}};
    object.mesh.triangles = {{0, 1, 2}, {0, 1, 3}, {0, 1, 4}, {0, 1, 9}};
    scene.objects.push_back(object);
    // Zero area, a vertex beyond Embree's 1.8e18, an index past the vertices.
    const EmbreeScene embree(scene, 1);
    CHECK(embree.dropped_triangles() == 3);
    object.mesh.triangles.resize(1);
    scene.objects[0] = object;
    CHECK(EmbreeScene(scene, 1).dropped_triangles() == 0);
}

TEST_CASE("messages stay one printable line", "[validation]") {
    CHECK(printable("a\nb\tc\x7f") == "a\\x0Ab\\x09c\\x7F");
    CHECK(printable("caf\xc3\xa9 \xe2\x82\xac") == "caf\xc3\xa9 \xe2\x82\xac"); // UTF-8 stays
    CHECK(printable("caf\xe9") == "caf\\xE9");                                  // Latin-1 does not
    CHECK(printable("\xc0\xaf") == "\\xC0\\xAF");                               // overlong
    CHECK(printable("\xed\xa0\x80") == "\\xED\\xA0\\x80");                      // a surrogate
    CHECK(quote(std::string(100, 'k'), 8) == "\"kkkkkkkk...\"");
    CHECK(quote("\xc3\xa9\xc3\xa9", 3) == "\"\xc3\xa9...\""); // cut between characters
    const InputError error("f\nile", std::string(1000, 'p'), "what\r");
    const std::string what = error.what();
    CHECK(what.find('\n') == std::string::npos);
    CHECK(what.find('\r') == std::string::npos);
    CHECK(what.size() < 300);
}
