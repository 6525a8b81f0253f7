// The camera's rays: a perspective camera's from one eye, an orthographic camera's in parallel
// from a plane, and the views each makes.
#include "io/model_scene.h"
#include "renderer/camera.h"

#include "render_helpers.h"

#include <cmath>

#include <catch2/catch.hpp>
#include <glm/geometric.hpp>

using namespace inkgrid;
using namespace inkgrid::test;

namespace {

Camera looking_down_z(Projection projection) {
    Camera c;
    c.position = {1.0f, 2.0f, 10.0f};
    c.look_at = {1.0f, 2.0f, 0.0f};
    c.up = {0.0f, 1.0f, 0.0f};
    c.projection = projection;
    c.view_height = 4.0f;
    return c;
}

/// A unit ball at the origin seen along -z, 64 x 64 pixels, from `distance` away, in flat
/// colours (pattern "flat") and black outlines 2 pixels wide.
Scene ball_from(float distance, const std::string& camera) {
    return scene_from_json(R"({
      "camera": { "position": [0, 0, )" +
                           std::to_string(distance) + R"(], "look_at": [0, 0, 0], )" + camera +
                           R"( },
      "image": { "width": 64, "height": 64, "spp": 4 },
      "lights": [ { "type": "directional", "direction": [0, 0, -1] } ],
      "default_style": { "pattern": "flat" },
      "outline": { "width": 2, "units": "pixels" },
      "objects": [ { "type": "sphere", "center": [0, 0, 0], "radius": 1 } ]
    })");
}

/// Pixels of `objects` (the object AOV) that see something.
int covered(const Image& objects) {
    int count = 0;
    for (int y = 0; y < objects.height; ++y)
        for (int x = 0; x < objects.width; ++x) count += objects.at(x, y)[0] > 0.0f;
    return count;
}

} // namespace

TEST_CASE("a perspective camera's rays all leave its eye, to the bit", "[camera]") {
    const CameraRays camera(looking_down_z(Projection::perspective), 64, 48);
    CHECK_FALSE(camera.orthographic());
    for (const glm::vec2 at : {glm::vec2(0, 0), glm::vec2(31.7f, 12.2f), glm::vec2(64, 48)}) {
        CHECK(camera.origin(at.x, at.y) == camera.origin());
        CHECK(glm::length(camera.direction(at.x, at.y)) == Approx(1.0f));
    }
    CHECK(camera.origin() == glm::vec3(1, 2, 10));
    CHECK(camera.origin_step_x() == glm::vec3(0.0f));
    CHECK(camera.origin_step_y() == glm::vec3(0.0f));
}

TEST_CASE("an orthographic camera's rays run in parallel from the plane through its position",
          "[camera]") {
    const CameraRays camera(looking_down_z(Projection::orthographic), 64, 48);
    CHECK(camera.orthographic());
    const float pixel = 4.0f / 48.0f; // the view's height over the image's
    for (const glm::vec2 at : {glm::vec2(0, 0), glm::vec2(31.7f, 12.2f), glm::vec2(64, 48)}) {
        const glm::vec3 d = camera.direction(at.x, at.y);
        CHECK(d.x == Approx(0.0f).margin(1e-6));
        CHECK(d.y == Approx(0.0f).margin(1e-6));
        CHECK(d.z == Approx(-1.0f));
        glm::vec3 ddx, ddy;
        camera.direction_differentials(d, ddx, ddy);
        CHECK(glm::length(ddx) == Approx(0.0f).margin(1e-6));
        CHECK(glm::length(ddy) == Approx(0.0f).margin(1e-6));
        // x right, y down, the image's middle on the camera's position.
        const glm::vec3 o = camera.origin(at.x, at.y);
        CHECK(o.x == Approx(1.0f + (at.x - 32.0f) * pixel).margin(1e-5));
        CHECK(o.y == Approx(2.0f - (at.y - 24.0f) * pixel).margin(1e-5));
        CHECK(o.z == Approx(10.0f));
    }
    CHECK(glm::length(camera.origin_step_x()) == Approx(pixel));
}

TEST_CASE("an orthographic view keeps an object's size at any distance, a perspective one does "
          "not",
          "[camera][render]") {
    // Height 4 over 64 pixels: the unit ball is 32 pixels across, pi 16^2 = 804 pixels.
    const std::string orthographic = R"("projection": "orthographic", "height": 4)";
    const RenderResult near = render_with(ball_from(3.0f, orthographic), {Aov::object});
    const RenderResult far = render_with(ball_from(300.0f, orthographic), {Aov::object});
    const int area = covered(*near.aov(Aov::object));
    CHECK(area == Approx(3.14159 * 256).epsilon(0.05));
    CHECK(identical(*near.aov(Aov::object), *far.aov(Aov::object)));
    // The same picture, outlines and all, but for the last bits of the hit points.
    CHECK(max_abs_difference(near.beauty, far.beauty) < 0.02f);
    const std::string perspective = R"("fov": 40)";
    const int near_area =
        covered(*render_with(ball_from(3.0f, perspective), {Aov::object}).aov(Aov::object));
    const int far_area =
        covered(*render_with(ball_from(6.0f, perspective), {Aov::object}).aov(Aov::object));
    CHECK(near_area > 3 * far_area);
}

TEST_CASE("a scene's camera: projection and the orthographic view's height", "[camera][scene]") {
    const auto camera = [](const std::string& keys) {
        return scene_from_json(R"({ "camera": { "position": [0, 0, 10], "look_at": [0, 0, 0], )" +
                               keys + R"( }, "objects": [] })")
            .camera;
    };
    CHECK(camera(R"("fov": 40)").projection == Projection::perspective);
    const Camera framed = camera(R"("fov": 40, "projection": "orthographic")");
    CHECK(framed.projection == Projection::orthographic);
    // What the perspective camera frames at look_at, 10 units away.
    CHECK(framed.view_height == Approx(2.0 * 10.0 * std::tan(20.0 * 3.14159265358979 / 180.0)));
    CHECK(camera(R"("projection": "orthographic", "height": 3.5)").view_height == 3.5f);
    const auto error = [&](const std::string& keys) {
        try {
            camera(keys);
        } catch (const std::exception& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    CHECK_THAT(error(R"("projection": "fisheye")"),
               Catch::Contains("/camera/projection: expected \"perspective\" or "
                               "\"orthographic\", got \"fisheye\""));
    CHECK_THAT(error(R"("projection": "orthographic", "height": 0)"),
               Catch::Contains("/camera/height: expected a number from 1e-09 to 1e+15, got 0"));
}

TEST_CASE("a model seen orthographically is framed whole, and in front of its camera",
          "[camera][model]") {
    for (const bool floor : {true, false})
        for (const auto& [azimuth, elevation] :
             {std::pair{30.0, 20.0}, {45.0, 35.264}, {-120.0, 5.0}}) {
            INFO("view " << azimuth << "," << elevation << (floor ? "" : " without the floor"));
            ModelView view;
            view.orthographic = true;
            view.floor = floor;
            view.azimuth_degrees = azimuth, view.elevation_degrees = elevation;
            const Scene scene =
                load_model_scene(std::string(INKGRID_SOURCE_DIR) + "/assets/models/bunny.obj", {},
                                 view)
                    .scene;
            const Camera& c = scene.camera;
            REQUIRE(c.projection == Projection::orthographic);
            const glm::vec3 forward = glm::normalize(c.look_at - c.position);
            const glm::vec3 right = glm::normalize(glm::cross(forward, c.up));
            const glm::vec3 up = glm::cross(right, forward);
            const float half_h = 0.5f * c.view_height;
            const float half_w = half_h * float(scene.image.width) / float(scene.image.height);
            float widest = 0.0f, tallest = 0.0f;
            for (const glm::vec3& p : scene.objects.front().mesh.positions) {
                const glm::vec3 q = p - c.position;
                CHECK(glm::dot(q, forward) > 0.0f); // in front of the rays' plane
                widest = std::max(widest, std::abs(glm::dot(q, right)) / half_w);
                tallest = std::max(tallest, std::abs(glm::dot(q, up)) / half_h);
            }
            CHECK(widest <= 1.0f);
            CHECK(tallest <= 1.0f);
            CHECK(std::max(widest, tallest) > 0.5f); // and not lost in the middle
            // The frame's lower edge is above the floor, which would cut it off.
            if (floor) CHECK((c.position - half_h * up).y > 0.0f);
        }
}

TEST_CASE("an orthographic view draws its outlines and hatching as a perspective one does",
          "[camera][outline]") {
    const RenderResult r = render_with(
        ball_from(5.0f, R"("projection": "orthographic", "height": 4)"), {Aov::outline});
    const Image& ink = *r.aov(Aov::outline);
    // The silhouette: 16 pixels from the middle, all round; none inside or far outside.
    int ringed = 0;
    for (int k = 0; k < 16; ++k) {
        const float angle = 6.2831853f * float(k) / 16.0f;
        float darkest = 0.0f;
        for (float radius = 15.0f; radius <= 17.0f; radius += 0.5f)
            darkest = std::max(darkest, ink.at(int(32.0f + radius * std::cos(angle)),
                                               int(32.0f + radius * std::sin(angle)))[0]);
        ringed += darkest > 0.5f;
    }
    CHECK(ringed == 16);
    CHECK(ink.at(32, 32)[0] == 0.0f);
    CHECK(ink.at(32, 44)[0] == 0.0f);
    CHECK(ink.at(41, 32)[0] == 0.0f);
    CHECK(ink.at(2, 2)[0] == 0.0f);
}
