#include "io/cylinder_mesh.h"

#include <cmath>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

namespace inkgrid {

Mesh make_cylinder(const CylinderShape& shape) {
    const glm::vec3 axis = glm::normalize(shape.axis);
    // The frame round the axis: `front` and `right` play the parts of +z and +x for an upright
    // cylinder, as sphere_uv() has them.
    const glm::vec3 reference = std::abs(axis.z) < 0.999f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
    const glm::vec3 front = glm::normalize(reference - glm::dot(reference, axis) * axis);
    const glm::vec3 right = glm::cross(axis, front);
    const float half = 0.5f * shape.height;
    const glm::vec3 bottom = shape.center - half * axis, top = shape.center + half * axis;
    const float r0 = shape.bottom_radius, r1 = shape.top_radius;
    const int n = shape.segments;

    // The angles round the axis, from behind (-front) through `right`, as (sine, cosine): the
    // side's columns and the caps' rims, the first again at the end.
    std::vector<glm::vec2> around(std::size_t(n) + 1);
    for (int j = 0; j <= n; ++j) {
        const double angle = std::numbers::pi * (2.0 * j / n - 1.0);
        around[std::size_t(j)] = {float(std::sin(angle)), float(std::cos(angle))};
    }
    const auto out_at = [&](int j) {
        return around[std::size_t(j)].x * right + around[std::size_t(j)].y * front;
    };

    Mesh mesh;
    // The side: a column of two vertices per angle, the seam's column twice (u 0 and 1). The
    // normal leans along the axis as far as the radius shrinks over the height.
    for (int j = 0; j <= n; ++j) {
        const glm::vec3 out = out_at(j);
        const glm::vec3 normal = glm::normalize(out * shape.height + axis * (r0 - r1));
        const float u = float(j) / float(n);
        mesh.positions.push_back(bottom + r0 * out);
        mesh.positions.push_back(top + r1 * out);
        mesh.normals.insert(mesh.normals.end(), {normal, normal});
        mesh.uvs.insert(mesh.uvs.end(), {{u, 0.0f}, {u, 1.0f}});
    }
    for (std::uint32_t j = 0; j < std::uint32_t(n); ++j) {
        const std::uint32_t b = 2 * j, t = b + 1, b_next = b + 2, t_next = b + 3;
        // A tip's triangles would have no area: only the other one of each quad is kept.
        if (r0 > 0.0f) mesh.triangles.push_back({b, b_next, t_next});
        if (r1 > 0.0f) mesh.triangles.push_back({b, t_next, t});
    }
    if (!shape.caps) return mesh;
    // Each cap a fan about its centre, in the side's angles; seen from outside, u runs towards
    // the right and v away from the viewer for the top (towards the front for the bottom).
    const auto cap = [&](glm::vec3 centre, float radius, float sign) {
        if (!(radius > 0.0f)) return;
        const glm::vec3 normal = sign * axis;
        const std::uint32_t middle = std::uint32_t(mesh.positions.size());
        mesh.positions.push_back(centre);
        mesh.normals.push_back(normal);
        mesh.uvs.emplace_back(0.5f, 0.5f);
        for (int j = 0; j < n; ++j) {
            const float s = around[std::size_t(j)].x, c = around[std::size_t(j)].y;
            mesh.positions.push_back(centre + radius * out_at(j));
            mesh.normals.push_back(normal);
            mesh.uvs.emplace_back(0.5f + 0.5f * s, 0.5f - 0.5f * sign * c);
        }
        for (std::uint32_t j = 0; j < std::uint32_t(n); ++j) {
            const std::uint32_t a = middle + 1 + j, b = middle + 1 + (j + 1) % std::uint32_t(n);
            if (sign > 0.0f)
                mesh.triangles.push_back({middle, a, b});
            else
                mesh.triangles.push_back({middle, b, a});
        }
    };
    cap(top, r1, 1.0f);
    cap(bottom, r0, -1.0f);
    return mesh;
}

} // namespace inkgrid
