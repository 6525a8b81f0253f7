#include "io/far_hatching.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <glm/trigonometric.hpp>

namespace inkgrid {

namespace {

/// The largest coordinate, in magnitude, of any point of the object.
float reach(const Object& object) {
    if (object.kind == ShapeKind::sphere) {
        const glm::vec3 c = object.sphere.center;
        return std::max({std::abs(c.x), std::abs(c.y), std::abs(c.z)}) + object.sphere.radius;
    }
    float largest = 0.0f;
    for (const glm::vec3& p : object.mesh.positions)
        largest = std::max({largest, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
    return largest;
}

/// The largest coordinate, in magnitude, of a point.
float largest_coordinate(glm::vec3 p) {
    return std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)});
}

/// The step between floats at `value`.
float float_step(float value) {
    return std::nextafter(value, std::numeric_limits<float>::infinity()) - value;
}

std::string number(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", value);
    return text;
}

} // namespace

std::optional<std::string> far_hatching_warning(const Scene& scene) {
    std::optional<std::string> first;
    int others = 0;
    // A pixel's width at unit distance, at the image's centre (wider towards its edges); an
    // orthographic pixel's at any distance.
    const bool orthographic = scene.camera.projection == Projection::orthographic;
    const float pixel_angle = 2.0f * std::tan(glm::radians(0.5f * scene.camera.fov_degrees)) /
                              float(std::max(1, scene.image.height));
    const float pixel = scene.camera.view_height / float(std::max(1, scene.image.height));
    for (const Object& object : scene.objects) {
        const Style& style = scene.styles[object.style];
        if (style.hatch.pattern.constant()) continue;
        const float gap = style.hatch.gap * style.grid.scale;
        // Lines show only where a pixel is narrower than their gap: within gap / pixel_angle of
        // the camera. Beyond, each pixel filters them to their mean density, and broken lines
        // look the same as whole ones, so the far end of a huge floor is no reason to warn.
        const float resolved = gap / pixel_angle;
        const float far =
            orthographic
                ? (gap > pixel ? reach(object) : 0.0f)
                : std::min(reach(object), largest_coordinate(scene.camera.position) + resolved);
        const float step = float_step(far);
        if (!(step > gap / 8.0f)) continue;
        if (first) {
            ++others;
            continue;
        }
        first = "object \"" + object.name + "\" reaches " + number(far) +
                " units from the origin, where a float's step (" + number(step) +
                ") is more than an eighth of its hatching's gap (" + number(gap) +
                "): its lines will break up; move the scene nearer the origin";
    }
    if (first && others > 0)
        *first +=
            " (and " + std::to_string(others) + " more object" + (others == 1 ? "" : "s") + ")";
    return first;
}

} // namespace inkgrid
