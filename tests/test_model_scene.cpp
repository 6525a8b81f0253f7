// 'inkgrid render model.obj': a model alone is fitted, framed and lit the same whatever its units.
#include "hatch/pattern.h"
#include "io/input_error.h"
#include "io/model_scene.h"
#include "renderer/surface_hit.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include <catch2/catch.hpp>

#include "input_error_of.h"
#include "render_helpers.h"
#include "scratch_dir.h"

using namespace inkgrid;
using Catch::Matchers::Contains;
using inkgrid::test::render_with;

namespace {

const inkgrid::test::ScratchDir kScratch("inkgrid-test-model");

/// An OBJ file of an L-shaped block (two boxes, 2 x 1 x 1 and 1 x 1 x 1 on top of one end),
/// scaled by `scale` and moved by `offset`: lopsided, so that a wrong fit or a mirrored view
/// shows.
std::filesystem::path write_block(const std::string& name, double scale, glm::dvec3 offset) {
    const auto path = kScratch.path() / name;
    std::ofstream out(path);
    out.precision(17);
    int base = 0;
    const auto box = [&](glm::dvec3 low, glm::dvec3 high) {
        for (int i = 0; i < 8; ++i) {
            const glm::dvec3 corner(i & 1 ? high.x : low.x, i & 2 ? high.y : low.y,
                                    i & 4 ? high.z : low.z);
            const glm::dvec3 p = corner * scale + offset;
            out << "v " << p.x << ' ' << p.y << ' ' << p.z << '\n';
        }
        // Quads of corners (bit 0: x, bit 1: y, bit 2: z), wound outwards.
        const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                 {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
        for (const auto& f : faces)
            out << "f " << base + f[0] + 1 << ' ' << base + f[1] + 1 << ' ' << base + f[2] + 1
                << ' ' << base + f[3] + 1 << '\n';
        base += 8;
    };
    box({0, 0, 0}, {2, 1, 1});
    box({0, 1, 0}, {1, 2, 1});
    return path;
}

struct Box {
    glm::vec3 low{std::numeric_limits<float>::infinity()};
    glm::vec3 high{-std::numeric_limits<float>::infinity()};
};

Box box_of(const Mesh& mesh) {
    Box b;
    for (const glm::vec3& p : mesh.positions)
        b.low = glm::min(b.low, p), b.high = glm::max(b.high, p);
    return b;
}

/// Pixels of the object AOV showing object 0 (the model).
int model_pixels(const Image& object, bool border_only) {
    const glm::vec3 model = object_id_color(0);
    int n = 0;
    for (int y = 0; y < object.height; ++y)
        for (int x = 0; x < object.width; ++x) {
            const bool border = x == 0 || y == 0 || x == object.width - 1 || y == object.height - 1;
            if (border_only && !border) continue;
            const float* p = object.at(x, y);
            n += glm::length(glm::vec3(p[0], p[1], p[2]) - model) < 1e-4f;
        }
    return n;
}

} // namespace

TEST_CASE("a model alone is fitted: its largest side 1, its base centred on the floor",
          "[model][scene]") {
    const auto path = write_block("far.obj", 250.0, {1000.0, -50.0, 20.0});
    const LoadedScene loaded = load_model_scene(path);
    const Scene& scene = loaded.scene;
    REQUIRE(scene.objects.size() == 2);
    const Box box = box_of(scene.objects[0].mesh);
    const glm::vec3 size = box.high - box.low;
    CHECK(std::max({size.x, size.y, size.z}) == Approx(1.0f).margin(1e-6));
    CHECK(size.y == Approx(1.0f).margin(1e-6)); // 2 x 2 x 1 in its own units
    CHECK(size.z == Approx(0.5f).margin(1e-6));
    CHECK(box.low.y == Approx(0.0f).margin(1e-6));
    CHECK(box.low.x + box.high.x == Approx(0.0f).margin(1e-6));
    CHECK(box.low.z + box.high.z == Approx(0.0f).margin(1e-6));
    // The floor is the plane a thousandth under the model's base, facing up, under all of it.
    const Box floor = box_of(scene.objects[1].mesh);
    CHECK(floor.low.y == -0.001f);
    CHECK(floor.high.y == -0.001f);
    CHECK(floor.low.x < -5.0f);
    CHECK(floor.high.z > 5.0f);
    // Looked at from in front, to the right and above, at the middle of its box.
    const Camera& camera = scene.camera;
    CHECK(camera.look_at.y == Approx(0.5f).margin(1e-6));
    CHECK(camera.position.x > 0.0f);
    CHECK(camera.position.y > camera.look_at.y);
    CHECK(camera.position.z > 0.0f);
    // No MTL: the model's own light grey, and its outlines are drawn.
    CHECK(scene.materials[scene.objects[0].material].name == "model");
    CHECK(scene.styles[scene.objects[0].style].outline.enabled);
    CHECK(loaded.warnings.empty());
}

TEST_CASE("a model is framed whole, and drawn the same whatever its units and position",
          "[model][render]") {
    const auto small = load_model_scene(write_block("unit.obj", 1.0, {0.0, 0.0, 0.0})).scene;
    const auto render_small = [](Scene scene) {
        scene.image.width = 160, scene.image.height = 120, scene.image.spp = 4;
        return render_with(scene, {Aov::object});
    };
    const RenderResult a = render_small(small);
    const Image& object = *a.aov(Aov::object);
    // In the picture, not cut by its edges, and filling a good part of it.
    const int pixels = model_pixels(object, false);
    INFO("model pixels " << pixels);
    CHECK(pixels > object.width * object.height / 8);
    CHECK(model_pixels(object, true) == 0);
    // The same picture in millimetres far out, 1e8 out (a scan in world coordinates, where a
    // float's step is 8 units) and a trillion times smaller: read in double precision and fitted
    // before they are floats, they differ from the unit block by rounding only, which moves a
    // sample at an edge or a hatch line's border now and then.
    const struct {
        const char* name;
        double scale;
        glm::dvec3 offset;
    } variants[] = {{"large.obj", 1000.0, {5000.0, 20.0, -300.0}},
                    {"far.obj", 1.0, {1e8, 1e8, -1e8}},
                    {"tiny.obj", 1e-12, {0.0, 0.0, 0.0}}};
    for (const auto& v : variants) {
        INFO(v.name);
        const LoadedScene other = load_model_scene(write_block(v.name, v.scale, v.offset));
        CHECK(other.warnings.empty());
        const RenderResult b = render_small(other.scene);
        int differing = 0;
        for (std::size_t i = 0; i < a.beauty.pixels.size(); ++i)
            differing += std::abs(a.beauty.pixels[i] - b.beauty.pixels[i]) > 0.05f;
        CHECK(differing < int(a.beauty.pixels.size() / 500));
    }
}

TEST_CASE("a model is framed again for a picture of another shape", "[model][render]") {
    // Wide side to the camera: the block's 2-unit length, in a tall, narrow picture.
    Scene scene = load_model_scene(write_block("tall.obj", 1.0, {0.0, 0.0, 0.0})).scene;
    scene.image.width = 60, scene.image.height = 160, scene.image.spp = 1;
    const auto border_pixels = [&] {
        return model_pixels(*render_with(scene, {Aov::object}).aov(Aov::object), true);
    };
    REQUIRE(border_pixels() > 0); // framed for 4:3, the model is cut at the sides
    frame_model(scene);
    CHECK(border_pixels() == 0);
    CHECK(model_pixels(*render_with(scene, {Aov::object}).aov(Aov::object), false) > 60 * 160 / 8);
}

TEST_CASE("a model's up axis and the camera's view", "[model][scene]") {
    const auto path = write_block("axes.obj", 1.0, {0.0, 0.0, 0.0}); // 2 x 2 x 1
    const auto fitted_size = [&](const std::string& up) {
        ModelView view;
        view.up = up;
        const Box box = box_of(load_model_scene(path, {}, view).scene.objects[0].mesh);
        CHECK(box.low.y == Approx(0.0f).margin(1e-6));
        return box.high - box.low;
    };
    // Up z: the file's z (1 deep) is the height, its y the depth.
    const glm::vec3 z_up = fitted_size("z");
    CHECK(z_up.x == Approx(1.0f).margin(1e-6));
    CHECK(z_up.y == Approx(0.5f).margin(1e-6));
    CHECK(z_up.z == Approx(1.0f).margin(1e-6));
    const glm::vec3 x_up = fitted_size("-x");
    CHECK(x_up.y == Approx(1.0f).margin(1e-6));
    CHECK(x_up.z == Approx(0.5f).margin(1e-6));
    // -y turns the block over: its tall part, over x = 0 to 1 in the file, now hangs below.
    ModelView over;
    over.up = "-y";
    const LoadedScene upside_down = load_model_scene(path, {}, over);
    const Mesh& flipped = upside_down.scene.objects[0].mesh;
    Mesh first_box; // the file's first 8 vertices
    first_box.positions.assign(flipped.positions.begin(), flipped.positions.begin() + 8);
    const Box top_box = box_of(first_box);
    CHECK(top_box.high.y == Approx(1.0f).margin(1e-6)); // the 2 x 1 x 1 box is on top now

    // The view: straight from the front, and from the right.
    ModelView front;
    front.azimuth_degrees = 0, front.elevation_degrees = 0;
    Camera camera = load_model_scene(path, {}, front).scene.camera;
    CHECK(camera.position.x == Approx(camera.look_at.x).margin(1e-5));
    CHECK(camera.position.y == Approx(camera.look_at.y).margin(1e-5));
    CHECK(camera.position.z > camera.look_at.z + 1.0f);
    ModelView side;
    side.azimuth_degrees = 90, side.elevation_degrees = 45;
    camera = load_model_scene(path, {}, side).scene.camera;
    const glm::vec3 from = glm::normalize(camera.position - camera.look_at);
    CHECK(from.x == Approx(std::sqrt(0.5f)).margin(1e-5));
    CHECK(from.y == Approx(std::sqrt(0.5f)).margin(1e-5));
    CHECK(from.z == Approx(0.0f).margin(1e-5));

    // The lights turn with the camera: from behind, the key light is where it was from the
    // front, relative to the viewer.
    const auto key_light_as_seen = [&](double azimuth) {
        ModelView v;
        v.azimuth_degrees = azimuth;
        const Scene scene = load_model_scene(path, {}, v).scene;
        const glm::vec3 to_camera = glm::normalize(scene.camera.position - scene.camera.look_at);
        const glm::vec3 to_light = glm::normalize(scene.lights[0].position - scene.camera.look_at);
        const glm::vec3 right = glm::normalize(glm::cross(glm::vec3(0, 1, 0), to_camera));
        return glm::vec3(glm::dot(to_light, right), to_light.y, glm::dot(to_light, to_camera));
    };
    const glm::vec3 seen_front = key_light_as_seen(30), seen_behind = key_light_as_seen(210);
    CHECK(seen_front.x < 0.0f); // from the viewer's left
    for (int c = 0; c < 3; ++c) CHECK(seen_behind[c] == Approx(seen_front[c]).margin(1e-5));

    ModelView bad;
    bad.up = "up";
    CHECK_THAT(*model_view_problem(bad), Contains("unknown up axis \"up\""));
    bad = ModelView{};
    bad.elevation_degrees = 90;
    CHECK_THAT(*model_view_problem(bad), Contains("from -89 to 89"));
    bad.elevation_degrees = 0, bad.azimuth_degrees = std::nan("");
    CHECK_THAT(*model_view_problem(bad), Contains("finite"));
    CHECK_FALSE(model_view_problem(ModelView{}));
    CHECK_THROWS_AS(load_model_scene(path, {}, bad), std::invalid_argument);
}

TEST_CASE("a model without a floor, seen from below", "[model][scene]") {
    const auto path = write_block("floorless.obj", 1.0, {0.0, 0.0, 0.0});
    ModelView below;
    below.elevation_degrees = -30;
    CHECK_THAT(*model_view_problem(below), Contains("puts the camera under the floor"));
    below.floor = false;
    CHECK_FALSE(model_view_problem(below));
    const Scene scene = load_model_scene(path, {}, below).scene;
    CHECK(scene.objects.size() == 1);
    CHECK(scene.camera.position.y < scene.camera.look_at.y);
    // With a floor, it lies just under the model's base: a flat model does not share its plane.
    const Scene floored = load_model_scene(path).scene;
    REQUIRE(floored.objects.size() == 2);
    CHECK(box_of(floored.objects[1].mesh).high.y < 0.0f);
    CHECK(box_of(floored.objects[1].mesh).high.y > -0.01f);
}

TEST_CASE("a model without normals has flat sides at its creases, or is smooth at 180",
          "[model][render]") {
    const auto path = write_block("creased.obj", 1.0, {0.0, 0.0, 0.0});
    // The normals the model's pixels show, one sample a pixel: the block's faces are planes, so
    // flat shading gives one normal for each face the camera sees.
    const auto normals_seen = [&](double smooth_angle) {
        ModelView view;
        view.smooth_angle_degrees = smooth_angle;
        Scene scene = load_model_scene(path, {}, view).scene;
        scene.image.width = 160, scene.image.height = 120, scene.image.spp = 1;
        const RenderResult r = render_with(scene, {Aov::normal, Aov::object});
        const Image& object = *r.aov(Aov::object);
        const Image& normal = *r.aov(Aov::normal);
        std::vector<glm::vec3> seen;
        for (int y = 0; y < object.height; ++y)
            for (int x = 0; x < object.width; ++x) {
                const float* o = object.at(x, y);
                if (glm::length(glm::vec3(o[0], o[1], o[2]) - object_id_color(0)) > 1e-4f) continue;
                const float* n = normal.at(x, y);
                const glm::vec3 v(n[0], n[1], n[2]);
                if (std::find(seen.begin(), seen.end(), v) == seen.end()) seen.push_back(v);
            }
        return seen.size();
    };
    CHECK(normals_seen(kDefaultSmoothAngle) == 3); // front, side and top
    CHECK(normals_seen(0.0) == 3);
    CHECK(normals_seen(180.0) > 100); // rounded across every edge
    // The outlines ink the model's creases at the same angle; the floor keeps the default.
    ModelView gentle;
    gentle.smooth_angle_degrees = 30.0;
    const Scene creased = load_model_scene(path, {}, gentle).scene;
    CHECK(creased.styles[creased.objects[0].style].outline.crease_degrees == 30.0f);
    CHECK(creased.styles[creased.objects[1].style].outline.crease_degrees == kDefaultSmoothAngle);
    ModelView bad;
    bad.smooth_angle_degrees = 181.0;
    CHECK_THAT(*model_view_problem(bad),
               Contains("the smooth angle must be from 0 to 180 degrees"));
}

TEST_CASE("a model keeps its MTL materials", "[model][scene]") {
    const auto path = std::filesystem::path(INKGRID_SOURCE_DIR) / "assets/models/two-tone-box.obj";
    const Scene scene = load_model_scene(path).scene;
    const Mesh& mesh = scene.objects[0].mesh;
    REQUIRE_FALSE(mesh.materials.empty());
    const auto [low, high] = std::minmax_element(mesh.materials.begin(), mesh.materials.end());
    CHECK(*low != *high); // two colours
    for (std::uint32_t m : mesh.materials) CHECK(scene.materials[m].name != "model");
}

TEST_CASE("a model with no area, or a broken one, is refused naming the file", "[model][error]") {
    const auto point = kScratch.path() / "point.obj";
    std::ofstream(point) << "v 1 2 3\nv 1 2 3\nv 1 2 3\nf 1 2 3\n";
    CHECK_THAT(inkgrid::test::input_error_of([&] { load_model_scene(point); }),
               Contains("point.obj: the file has no usable triangles"));
    const auto broken = kScratch.path() / "broken.obj";
    std::ofstream(broken) << "v 0 0 0\nv 1 0 0\nf 1 2 9\n";
    CHECK_THAT(inkgrid::test::input_error_of([&] { load_model_scene(broken); }),
               Contains("broken.obj: line 3: face refers to vertex 9"));
    CHECK_THAT(inkgrid::test::input_error_of([&] { load_model_scene(kScratch.path() / "no.obj"); }),
               Contains("no.obj: no such file"));
    CHECK(is_model_file("x.OBJ"));
    CHECK_FALSE(is_model_file("x.json"));
}

TEST_CASE("a model's scene file draws the same picture, to the bit", "[model][scene][render]") {
    // The block far out (1e8, where a float's step is 8 units), so that only a scene file that
    // fits the model in double precision, as the model file is, can draw it the same.
    const auto model = write_block("saved.obj", 1.0, {1e8, 1e8, -1e8});
    std::filesystem::create_directories(kScratch.path() / "scenes");
    const auto scene_file = kScratch.path() / "scenes" / "saved.json";
    ModelView turned;
    turned.up = "z", turned.azimuth_degrees = 200, turned.elevation_degrees = 35;
    ModelView drawing;
    drawing.orthographic = true, drawing.floor = false, drawing.smooth_angle_degrees = 20;
    for (const ModelView& view : {ModelView{}, turned, drawing}) {
        INFO("up " << view.up << ", azimuth " << view.azimuth_degrees);
        Scene scene = load_model_scene(model, {}, view).scene;
        // As the command line changes it: another size and shape, framed again, and a pattern.
        scene.image.width = 150, scene.image.height = 130, scene.image.spp = 2;
        frame_model(scene, view);
        scene.styles[scene.objects[0].style].hatch.pattern = *hatch::parse_pattern("halftone");
        const std::string text = model_scene_text(model, view, scene, scene_file);
        const nlohmann::json json = nlohmann::json::parse(text);
        CHECK(json["objects"][0]["file"] == "../saved.obj"); // from the scene file's folder
        CHECK(json["objects"][0]["fit"] == true);
        CHECK(json["styles"]["model"]["pattern"] == "00010111");
        std::ofstream(scene_file) << text;
        const LoadedScene saved = load_scene(scene_file);
        CHECK(saved.warnings.empty());
        const RenderResult a = render_with(scene, {Aov::object, Aov::outline});
        const RenderResult b = render_with(saved.scene, {Aov::object, Aov::outline});
        CHECK(test::identical(a.beauty, b.beauty));
        CHECK(test::identical(*a.aov(Aov::object), *b.aov(Aov::object)));
        CHECK(test::identical(*a.aov(Aov::outline), *b.aov(Aov::outline)));
        // Not a picture that any scene would match: the model fills part of it, lines and all.
        CHECK(model_pixels(*a.aov(Aov::object), false) > 150 * 130 / 10);
    }
}

TEST_CASE("a scene file's fitted mesh is placed as a model file is, then moved", "[model][scene]") {
    write_block("fit-me.obj", 1000.0, {5000.0, 20.0, -300.0}); // 2000 x 2000 x 1000 units
    const auto scene_with = [](const std::string& mesh) {
        const auto path = kScratch.path() / "fit.json";
        std::ofstream(path) << R"({"objects": [)" + mesh + "]}";
        return load_scene(path);
    };
    const Box box = box_of(scene_with(R"({"type": "mesh", "file": "fit-me.obj", "fit": true,
        "transform": {"rotate": [-90, 0, 0], "scale": 3, "translate": [1, 2, 3]}})")
                               .scene.objects[0]
                               .mesh);
    // Turned z up first (the file's 1000 of z is now the height), then a largest side of 1 with
    // its base centred on the origin, then 3 times that, moved by (1, 2, 3).
    CHECK(box.low.y == Approx(2.0f).margin(1e-5));
    CHECK(box.high.y - box.low.y == Approx(1.5f).margin(1e-5));
    CHECK(box.high.x - box.low.x == Approx(3.0f).margin(1e-5));
    CHECK((box.low.x + box.high.x) * 0.5f == Approx(1.0f).margin(1e-5));
    CHECK((box.low.z + box.high.z) * 0.5f == Approx(3.0f).margin(1e-5));
    CHECK_THAT(test::input_error_of(
                   [&] { scene_with(R"({"type": "mesh", "file": "fit-me.obj", "fit": "yes"})"); }),
               Contains("/objects/0/fit: expected true or false"));
    CHECK_THAT(test::input_error_of([&] { scene_with(R"({"type": "sphere", "fit": true})"); }),
               Contains("/objects/0/fit: unknown key \"fit\""));
}

TEST_CASE("a model whose path is not UTF-8 renders, and its scene file is refused",
          "[model][scene][error]") {
    // Linux names files in bytes; a folder in Latin-1, as older systems wrote them.
    const auto folder = kScratch.path() / "caf\xe9";
    std::filesystem::create_directories(folder);
    const auto block = write_block("latin.obj", 1.0, {0.0, 0.0, 0.0});
    const auto model = folder / "latin.obj";
    std::filesystem::rename(block, model);
    const Scene scene = load_model_scene(model).scene;
    CHECK(scene.objects[0].mesh.triangles.size() == 24);
    CHECK_THAT(test::input_error_of(
                   [&] { model_scene_text(model, {}, scene, kScratch.path() / "latin.json"); }),
               Contains("latin.json: cannot name the model: its path is not UTF-8"));
}

TEST_CASE("a model sheet's views are framed at one scale", "[model][render]") {
    const auto path = write_block("sheet.obj", 1.0, {0.0, 0.0, 0.0}); // 1 x 1 x 0.5 fitted
    ModelView front, top;
    front.floor = top.floor = false;
    front.orthographic = top.orthographic = true;
    front.azimuth_degrees = top.azimuth_degrees = 0;
    front.elevation_degrees = 0, top.elevation_degrees = 89;
    Scene scene = load_model_scene(path, {}, front).scene;
    scene.image.width = 160, scene.image.height = 120, scene.image.spp = 1;
    // One view is framed as frame_model() frames it.
    const ModelView one[] = {top};
    frame_model(scene, top);
    const Camera alone = scene.camera;
    const Camera framed = frame_model_sheet(scene, one)[0];
    CHECK(framed.position == alone.position);
    CHECK(framed.view_height == alone.view_height);
    // The model's width in pixels, from the object AOV: the block's 1 unit along x.
    const auto model_width = [&](const Camera& camera) {
        Scene s = scene;
        s.camera = camera;
        const RenderResult r = render_with(s, {Aov::object});
        const Image& object = *r.aov(Aov::object);
        int low = object.width, high = -1;
        const glm::vec3 model = object_id_color(0);
        for (int y = 0; y < object.height; ++y)
            for (int x = 0; x < object.width; ++x) {
                const float* p = object.at(x, y);
                if (glm::length(glm::vec3(p[0], p[1], p[2]) - model) < 1e-4f)
                    low = std::min(low, x), high = std::max(high, x);
            }
        return high - low + 1;
    };
    // Framed alone, the top view (the block 0.5 deep) is drawn larger than the front one.
    frame_model(scene, front);
    const int front_alone = model_width(scene.camera), top_alone = model_width(alone);
    CHECK(top_alone > front_alone + 10);
    // In a sheet both are at the scale of the view that needs the most room, the front one.
    const ModelView views[] = {front, top};
    const std::vector<Camera> sheet = frame_model_sheet(scene, views);
    REQUIRE(sheet.size() == 2);
    CHECK(sheet[0].view_height == sheet[1].view_height);
    CHECK(model_width(sheet[0]) == front_alone);
    CHECK(std::abs(model_width(sheet[1]) - front_alone) <= 1);
}
