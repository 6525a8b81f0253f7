// Closed-form Phong: the lit colour of spheres under a point light, against the formula
// evaluated independently in double precision.
#include "render_helpers.h"

#include <cmath>

#include <catch2/catch.hpp>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

using namespace inkgrid;
using namespace inkgrid::test;

namespace {
using dvec3 = glm::dvec3;

/// The camera ray through the centre of pixel (x, y), as the scene format defines the camera.
dvec3 pixel_direction(dvec3 eye, dvec3 target, dvec3 up, double fov_degrees, int w, int h, int x,
                      int y) {
    const dvec3 f = glm::normalize(target - eye);
    const dvec3 r = glm::normalize(glm::cross(f, up));
    const dvec3 u = glm::cross(r, f);
    const double half = std::tan(0.5 * fov_degrees * M_PI / 180.0);
    const double px = (x + 0.5 - 0.5 * w) * 2.0 * half / h;
    const double py = (0.5 * h - (y + 0.5)) * 2.0 * half / h;
    return glm::normalize(f + px * r + py * u);
}

// What both scenes share: a 41x41 image of the origin from (0, 0, 5), black background.
const dvec3 kEye(0, 0, 5), kAmbient(0.05, 0.06, 0.07), kLightColor(1, 0.9, 0.8);
constexpr int kSize = 41;

/// A scene with the shared camera, image and ambient light, and the given lights, materials and
/// objects (JSON members, without their names).
Scene phong_scene(const std::string& lights, const std::string& materials,
                  const std::string& objects) {
    return scene_from_json(R"({
      "camera": { "position": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov": 30 },
      "image": { "width": 41, "height": 41, "spp": 1, "jitter": false },
      "background": [0, 0, 0],
      "ambient": [0.05, 0.06, 0.07],
      "lights": )" + lights +
                           R"(,
      "materials": )" + materials +
                           R"(,
      "objects": )" + objects +
                           "}");
}

/// The camera ray through the centre of pixel (x, y) of the shared camera.
dvec3 camera_ray(int x, int y) {
    return pixel_direction(kEye, dvec3(0), dvec3(0, 1, 0), 30.0, kSize, kSize, x, y);
}

/// The nearer hit of the ray o + t d (d unit) with the sphere (c, r), or -1.
double ray_sphere(dvec3 o, dvec3 d, dvec3 c, double r) {
    const dvec3 oc = o - c;
    const double b = glm::dot(oc, d), disc = b * b - (glm::dot(oc, oc) - r * r);
    return disc < 0 ? -1.0 : -b - std::sqrt(disc);
}

/// Phong at a point with unit normal n, towards the viewer v and the light l: ambient, and the
/// light's diffuse and specular terms unless `shadowed`.
dvec3 closed_form_phong(dvec3 n, dvec3 v, dvec3 l, dvec3 kd, dvec3 ks, double shininess,
                        bool shadowed) {
    dvec3 colour = kAmbient * kd;
    const double nl = glm::dot(n, l);
    if (nl > 0 && !shadowed) {
        const dvec3 r = 2.0 * nl * n - l;
        colour += (kd * nl + ks * std::pow(std::max(0.0, glm::dot(r, v)), shininess)) * kLightColor;
    }
    return colour;
}

/// The largest difference over the channels of pixel (x, y) from `expected`.
double pixel_error(const Image& image, int x, int y, dvec3 expected) {
    double worst = 0;
    for (int ch = 0; ch < 3; ++ch)
        worst = std::max(worst, std::abs(double(image.at(x, y)[ch]) - expected[ch]));
    return worst;
}
} // namespace

TEST_CASE("Phong on a sphere lit by a point light matches the closed form to 1e-5",
          "[phong][render]") {
    const Scene scene = phong_scene(
        R"([ { "type": "point", "position": [2, 3, 4], "color": [1, 0.9, 0.8], "intensity": 1 } ])",
        R"({ "m": { "diffuse": [0.7, 0.5, 0.3], "specular": [0.4, 0.4, 0.4], "shininess": 12 } })",
        R"([ { "type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m", "style": { "pattern": "phong" } } ])");
    const RenderResult result = render_with(scene, {Aov::phong});
    const Image& phong = *result.aov(Aov::phong);

    const dvec3 light(2, 3, 4), kd(0.7, 0.5, 0.3), ks(0.4);
    int lit = 0, checked = 0;
    double worst = 0;
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            const dvec3 d = camera_ray(x, y);
            const double t = ray_sphere(kEye, d, dvec3(0), 1.0);
            if (t < 0) continue;
            const dvec3 p = kEye + t * d;
            const dvec3 n = glm::normalize(p), v = -d;
            if (glm::dot(n, v) < 0.3) continue; // keep away from the silhouette's float error
            const dvec3 l = glm::normalize(light - p);
            lit += glm::dot(n, l) > 0;
            worst = std::max(
                worst, pixel_error(phong, x, y, closed_form_phong(n, v, l, kd, ks, 12.0, false)));
            ++checked;
        }
    INFO("largest error " << worst << " over " << checked << " pixels, " << lit << " lit");
    CHECK(checked > 400);
    CHECK(lit > 200);
    CHECK(worst < 1e-5);
}

TEST_CASE("Phong of a matte and a shiny sphere matches the closed form, in packets that see one "
          "material or both",
          "[phong][render]") {
    // The renderer skips the specular power for packets whose materials have none: whole packets
    // of either sphere and packets that see both must all match the formula.
    const Scene scene = phong_scene(
        R"([ { "type": "point", "position": [-3, 2, 6], "color": [1, 0.9, 0.8] } ])", R"({
        "matte": { "diffuse": [0.3, 0.6, 0.8] },
        "shiny": { "diffuse": [0.7, 0.5, 0.3], "specular": [0.5, 0.5, 0.5], "shininess": 3 }
      })",
        R"([
        { "type": "sphere", "center": [-0.55, 0.1, -0.8], "radius": 0.9, "material": "matte", "style": { "pattern": "phong" } },
        { "type": "sphere", "center": [0.35, -0.1, 0], "radius": 0.7, "material": "shiny", "style": { "pattern": "phong" } }
      ])");
    const RenderResult result = render_with(scene, {Aov::phong});
    const Image& phong = *result.aov(Aov::phong);

    struct Ball {
        dvec3 centre;
        double radius;
        dvec3 kd, ks;
    };
    const Ball balls[2] = {{dvec3(-0.55, 0.1, -0.8), 0.9, dvec3(0.3, 0.6, 0.8), dvec3(0.0)},
                           {dvec3(0.35, -0.1, 0.0), 0.7, dvec3(0.7, 0.5, 0.3), dvec3(0.5)}};
    const dvec3 light(-3, 2, 6);
    int checked[2] = {0, 0}, shadowed = 0;
    unsigned seen[11][11] = {}; // per 4x4 block: bit b set if a checked pixel showed ball b
    double worst = 0;
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            const dvec3 d = camera_ray(x, y);
            int which = -1;
            double t = 1e30;
            for (int b = 0; b < 2; ++b) {
                const double tb = ray_sphere(kEye, d, balls[b].centre, balls[b].radius);
                if (tb > 0 && tb < t) t = tb, which = b;
            }
            if (which < 0) continue;
            const Ball& ball = balls[which];
            const dvec3 p = kEye + t * d;
            const dvec3 n = glm::normalize(p - ball.centre), v = -d;
            if (glm::dot(n, v) < 0.3) continue; // keep away from the silhouettes' float error
            const dvec3 l = glm::normalize(light - p);
            // The other ball's shadow; points whose shadow ray grazes it are left out.
            const Ball& other = balls[1 - which];
            const double along = glm::dot(other.centre - p, l);
            const double miss = glm::length(other.centre - p - along * l);
            if (along > 0 && std::abs(miss - other.radius) < 0.02) continue;
            const bool in_shadow = along > 0 && miss < other.radius;
            shadowed += in_shadow;
            worst = std::max(
                worst, pixel_error(phong, x, y,
                                   closed_form_phong(n, v, l, ball.kd, ball.ks, 3.0, in_shadow)));
            ++checked[which];
            seen[y / 4][x / 4] |= 1u << which;
        }
    int mixed_blocks = 0;
    for (const auto& row : seen)
        for (unsigned bits : row) mixed_blocks += bits == 3u;
    INFO("largest error " << worst << "; matte " << checked[0] << ", shiny " << checked[1]
                          << " pixels, " << shadowed << " in shadow, " << mixed_blocks
                          << " blocks with both");
    CHECK(checked[0] > 150);
    CHECK(checked[1] > 150);
    CHECK(mixed_blocks >= 3);
    CHECK(worst < 1e-5);
}
