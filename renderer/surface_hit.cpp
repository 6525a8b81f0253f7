#include "renderer/surface_hit.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>
#include <glm/vec3.hpp>

namespace inkgrid {

glm::vec3 object_id_color(std::size_t index) {
    const float hue = std::fmod(0.13f + 0.618034f * float(index), 1.0f) * 6.0f;
    const float saturation = 0.65f, value = 0.95f;
    const auto channel = [&](float n) {
        const float k = std::fmod(n + hue, 6.0f);
        return value - value * saturation * std::clamp(std::min(k, 4.0f - k), 0.0f, 1.0f);
    };
    return {channel(5.0f), channel(3.0f), channel(1.0f)};
}

glm::vec3 surface_point(const Object& object, std::uint32_t prim, glm::vec2 barycentric,
                        glm::vec3 traced) {
    if (object.kind == ShapeKind::sphere) {
        // In double precision, so that the only error left is the final rounding to float.
        const glm::dvec3 c(object.sphere.center);
        const glm::dvec3 d = glm::dvec3(traced) - c;
        const double length = glm::length(d);
        if (!(length > 0.0)) return traced;
        return glm::vec3(c + d * (double(object.sphere.radius) / length));
    }
    const Mesh& mesh = object.mesh;
    if (prim >= mesh.triangles.size()) return traced;
    const glm::uvec3 tri = mesh.triangles[prim];
    const glm::vec3 v0 = mesh.positions[tri.x];
    const glm::vec3 e1 = mesh.positions[tri.y] - v0, e2 = mesh.positions[tri.z] - v0;
    glm::vec3 p;
    for (int c = 0; c < 3; ++c)
        p[c] = triangle_point(v0[c], e1[c], e2[c], barycentric.x, barycentric.y);
    return p;
}

glm::vec2 sphere_uv(glm::vec3 local) {
    constexpr float kPi = 3.14159265358979f;
    return {0.5f + std::atan2(local.x, local.z) / (2.0f * kPi),
            0.5f + std::asin(std::clamp(local.y, -1.0f, 1.0f)) / kPi};
}

UvDifferentials sphere_uv_differentials(const Object& sphere, glm::vec2 uv, glm::vec3 position,
                                        glm::vec3 dpdx, glm::vec3 dpdy) {
    const glm::mat3 to_local = glm::transpose(sphere.rotation);
    const auto change = [&](glm::vec3 dp) {
        const glm::vec3 moved = glm::normalize(position + dp - sphere.sphere.center);
        glm::vec2 d = sphere_uv(to_local * moved) - uv;
        d.x -= std::round(d.x); // across the seam
        return d;
    };
    return {change(dpdx), change(dpdy)};
}

} // namespace inkgrid
