// Closed-form Phong: the lit colour of spheres under a point light, and of a plane under a spot
// light, against the formula evaluated independently in double precision.
#include "render_helpers.h"

#include "renderer/spot_light.h"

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

/// The fraction of a spot light of full opening `angle_degrees` that reaches a point whose
/// direction from the light has cosine `along` with its axis: none beyond the edge, all from
/// `blend` of the way (in cosine) from the edge to the axis, a smoothstep between.
double closed_form_spot(double along, double angle_degrees, double blend) {
    const double cos_edge = std::cos(0.5 * angle_degrees * M_PI / 180.0);
    const double soft = (1.0 - cos_edge) * blend;
    if (along <= cos_edge) return 0.0;
    if (along >= cos_edge + soft) return 1.0;
    const double t = (along - cos_edge) / soft;
    return t * t * (3.0 - 2.0 * t);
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

TEST_CASE("spot_factor: none on and beyond the cone's edge, all inside its soft edge, a "
          "smoothstep between",
          "[phong][spot]") {
    Light light;
    light.type = LightType::spot;
    light.direction = {0.0f, 0.0f, -3.0f}; // normalised by the cone
    light.spot_angle = 60.0f, light.spot_blend = 0.5f;
    const SpotCone cone = SpotCone::of(light);
    CHECK(cone.axis == glm::vec3(0, 0, -1));
    const float edge = std::cos(glm::radians(30.0f)), full = edge + (1.0f - edge) * 0.5f;
    CHECK(cone.cos_edge == edge);
    CHECK(spot_factor(cone, -1.0f) == 0.0f);
    CHECK(spot_factor(cone, edge - 1e-3f) == 0.0f);
    CHECK(spot_factor(cone, edge) == 0.0f);
    CHECK(spot_factor(cone, 0.5f * (edge + full)) == Approx(0.5f).margin(1e-5));
    CHECK(spot_factor(cone, full + 1e-5f) == 1.0f);
    CHECK(spot_factor(cone, 1.0f) == 1.0f);
    float before = 0.0f;
    for (int i = 0; i <= 1000; ++i) {
        const float along = edge + (full - edge) * float(i) / 1000.0f;
        const float f = spot_factor(cone, along);
        INFO("cosine " << along);
        CHECK(f >= before);
        CHECK(f == Approx(closed_form_spot(along, 60.0, 0.5)).margin(1e-5));
        before = f;
    }
    // A hard edge: everything past it is full light.
    light.spot_blend = 0.0f;
    const SpotCone hard = SpotCone::of(light);
    CHECK(spot_factor(hard, edge) == 0.0f);
    CHECK(spot_factor(hard, std::nextafter(edge, 2.0f)) == 1.0f);
    CHECK(spot_factor(hard, 1.0f) == 1.0f);
}

TEST_CASE("a spot light's pool on a plane, across its soft edge, matches the closed form to 2e-5",
          "[phong][spot][render]") {
    const dvec3 light(0.4, 0.3, 2.0), axis = glm::normalize(-light);
    const double angle = 50.0, blend = 0.5;
    const Scene scene = phong_scene(
        R"([ { "type": "spot", "position": [0.4, 0.3, 2], "look_at": [0, 0, 0], "angle": 50, "blend": 0.5, "color": [1, 0.9, 0.8] } ])",
        R"({ "m": { "diffuse": [0.7, 0.5, 0.3], "specular": [0.4, 0.4, 0.4], "shininess": 12 } })",
        R"([ { "type": "plane", "normal": [0, 0, 1], "size": [10, 10], "material": "m", "style": { "pattern": "phong" } } ])");
    const RenderResult result = render_with(scene, {Aov::phong});
    const Image& phong = *result.aov(Aov::phong);

    const dvec3 kd(0.7, 0.5, 0.3), ks(0.4), n(0, 0, 1);
    int dark = 0, soft = 0, full = 0;
    double worst = 0;
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            const dvec3 d = camera_ray(x, y);
            const dvec3 p = kEye - (kEye.z / d.z) * d;
            const dvec3 l = glm::normalize(light - p);
            const double spot = closed_form_spot(glm::dot(-l, axis), angle, blend);
            dark += spot == 0.0, soft += spot > 0.0 && spot < 1.0, full += spot == 1.0;
            // The cone scales the light's diffuse and specular terms, not the ambient.
            const dvec3 ambient = kAmbient * kd;
            const dvec3 expected =
                ambient + spot * (closed_form_phong(n, -d, l, kd, ks, 12.0, false) - ambient);
            worst = std::max(worst, pixel_error(phong, x, y, expected));
        }
    INFO("largest error " << worst << "; pixels dark " << dark << ", in the soft edge " << soft
                          << ", in full light " << full);
    CHECK(dark > 300);
    CHECK(soft > 150);
    CHECK(full > 150);
    CHECK(worst < 2e-5);
}

TEST_CASE("within its full cone a spot light is a point light, and beyond its edge no light, bit "
          "for bit, hatched and shadowed; it traces no shadow ray beyond its edge",
          "[phong][spot][render]") {
    // A ball on a floor, cross-hatched, its shadow inside the cone; one sample at each pixel's
    // centre, so that a pixel is inside or outside the cone as its centre is.
    const std::string scene_json = R"({
      "camera": { "position": [0, 2.5, 6], "look_at": [0, 0.5, 0], "up": [0, 1, 0], "fov": 40 },
      "image": { "width": 64, "height": 48, "spp": 1, "jitter": false },
      "ambient": [0.1, 0.1, 0.1],
      "lights": LIGHTS,
      "objects": [
        { "type": "plane", "normal": [0, 1, 0], "size": [30, 30] },
        { "type": "sphere", "center": [0, 0.8, 0], "radius": 0.8 }
      ]
    })";
    const auto render_lit = [&](const std::string& lights) {
        std::string json = scene_json;
        json.replace(json.find("LIGHTS"), 6, lights);
        return render_with(scene_from_json(json), {Aov::depth});
    };
    const RenderResult spot = render_lit(
        R"([ { "type": "spot", "position": [1.5, 5, 2], "look_at": [0, 0, 0], "angle": 40, "blend": 0.3 } ])");
    const RenderResult point = render_lit(R"([ { "type": "point", "position": [1.5, 5, 2] } ])");
    const RenderResult none = render_lit("[]");

    const dvec3 eye(0, 2.5, 6), light(1.5, 5, 2), axis = glm::normalize(-light);
    const double cos_edge = std::cos(20.0 * M_PI / 180.0);
    const double cos_full = cos_edge + (1.0 - cos_edge) * 0.3;
    const Image& depth = *spot.aov(Aov::depth);
    int inside = 0, outside = 0, edge = 0, inside_lit = 0, inside_shadowed = 0;
    bool same_inside = true, same_outside = true;
    for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 64; ++x) {
            const dvec3 d =
                pixel_direction(eye, dvec3(0, 0.5, 0), dvec3(0, 1, 0), 40.0, 64, 48, x, y);
            const dvec3 p = eye + double(depth.at(x, y)[0]) * d;
            const double along = glm::dot(glm::normalize(p - light), axis);
            const float* s = spot.beauty.at(x, y);
            const auto same = [&](const Image& other) {
                const float* o = other.at(x, y);
                return s[0] == o[0] && s[1] == o[1] && s[2] == o[2];
            };
            if (along > cos_full + 1e-4) {
                ++inside;
                same_inside &= same(point.beauty);
                // Lit, or in the ball's shadow: the point light's picture differs from no light's
                // where the light reaches.
                (same(none.beauty) ? inside_shadowed : inside_lit)++;
            } else if (along < cos_edge - 1e-4) {
                ++outside;
                same_outside &= same(none.beauty);
            } else {
                ++edge;
            }
        }
    INFO("pixels inside the full cone " << inside << " (" << inside_lit << " lit, "
                                        << inside_shadowed << " in shadow or facing away), outside "
                                        << outside << ", on the edge " << edge);
    CHECK(inside > 400);
    CHECK(inside_lit > 300);
    CHECK(inside_shadowed > 20);
    CHECK(outside > 800);
    CHECK(same_inside);
    CHECK(same_outside);
    // Every shadow ray starts inside the cone: at most one a pixel not beyond its edge, and
    // fewer than the point light's, which starts them everywhere it faces.
    CHECK(spot.stats.shadow_rays > 0);
    CHECK(spot.stats.shadow_rays <= inside + edge);
    CHECK(spot.stats.shadow_rays < point.stats.shadow_rays);
}
