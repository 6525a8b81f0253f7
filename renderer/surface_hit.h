// What the renderer knows about one ray's hit while it shades it: the surface point, its normals
// and texture coordinates, and the helpers that derive them. Internal to renderer/.
#pragma once

#include "hatch/hatch.h"
#include "renderer/scene.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace inkgrid {

/// What shading needs of one object, gathered once per render.
struct ObjectShading {
    const Object* object;
    const Style* style;
    hatch::GridFrame grid; ///< in world space
    glm::vec3 id_color;
};

/// Hit data of one lane, gathered from the packet for shading. The ray, the surface point and
/// normals stay in structure-of-arrays form (the packet, render.cpp's LaneHits), and which lanes
/// hit is a bit mask beside them.
struct Hit {
    const ObjectShading* object = nullptr;
    const Material* material = nullptr;
    glm::vec2 uv{0.0f}; ///< on textured spheres (meshes keep theirs in the packet's lanes)
};

/// Distinct colours for neighbouring ids: hues spaced by the golden ratio.
glm::vec3 object_id_color(std::size_t index);

/// Coordinate of the point at barycentrics (u, v) of a triangle with first vertex coordinate
/// `v0` and edge coordinates `e1`, `e2`: interpolated from the vertices, as Waechter and Binder
/// do, its error is a few units in the last place of the vertex coordinates, whatever the
/// distance along the ray. Per coordinate, so that loops over a packet vectorise.
inline float triangle_point(float v0, float e1, float e2, float u, float v) {
    return v0 + u * e1 + v * e2;
}

/// Coordinate of a vertex attribute (a normal's, texture coordinates') at barycentrics (u, v) of
/// a triangle whose vertices hold `a0`, `a1`, `a2`. Written as a0 + u (a1 - a0) + v (a2 - a0)
/// rather than as the weighted sum w a0 + u a1 + v a2: a compiler that fuses multiply-adds can
/// then fuse it one way only, so that a lane computed alone and a packet's lanes computed in one
/// vector loop get the same bits.
inline float triangle_attribute(float a0, float a1, float a2, float u, float v) {
    return triangle_point(a0, a1 - a0, a2 - a0, u, v);
}

/// The hit point recomputed on the object's surface: the traced point o + t d carries an error
/// of the size of |o| + t along the ray, the recomputed one only that of its own coordinates,
/// which is the error offset_point() is sized for. `prim` is the triangle of a mesh and
/// `barycentric` Embree's (u, v) on it; a sphere projects `traced` onto itself.
glm::vec3 surface_point(const Object& object, std::uint32_t prim, glm::vec2 barycentric,
                        glm::vec3 traced);

/// The material of triangle `prim` of `object` (an index into Scene::materials).
inline std::uint32_t material_index(const Object& object, std::uint32_t prim) {
    return object.mesh.materials.empty() ? object.material : object.mesh.materials[prim];
}

/// Moves coordinate `p` of a surface point off its surface by the matching coordinate `n` of the
/// geometric normal (unit, on the side the new ray leaves by), so that rays spawned there cannot
/// hit the surface they start on: Waechter and Binder, "A Fast and Robust Method for Avoiding
/// Self-Intersection" (Ray Tracing Gems, ch. 6). The offset is a fixed number of units in the
/// last place, so it follows the rounding error of the point at any scale and distance from the
/// origin. Inline and branch-free, so that loops over a packet's lanes vectorise.
inline float offset_coordinate(float p, float n) {
    // The chapter's constants: below kOrigin the spacing of floats shrinks towards zero faster
    // than the error of a point does, so a fixed offset takes over there.
    constexpr float kOrigin = 1.0f / 32.0f;
    constexpr float kFloatScale = 1.0f / 65536.0f;
    constexpr float kIntScale = 256.0f;
    // Tricky: for a negative float a larger integer pattern is a larger magnitude, so moving
    // along +n means subtracting; finite inputs stay clear of integer overflow.
    const auto ulps = std::int32_t(kIntScale * n);
    const std::int32_t bits = std::bit_cast<std::int32_t>(p);
    const float moved = std::bit_cast<float>(bits + (p < 0.0f ? -ulps : ulps));
    return std::abs(p) < kOrigin ? p + kFloatScale * n : moved;
}

/// offset_coordinate() of each coordinate.
inline glm::vec3 offset_point(glm::vec3 p, glm::vec3 ng) {
    return {offset_coordinate(p.x, ng.x), offset_coordinate(p.y, ng.y),
            offset_coordinate(p.z, ng.z)};
}

/// How far to move the point at barycentrics (u, v) of a smooth mesh's triangle (edges `e1`, `e2`
/// from its first vertex; unit vertex normals `n0`, `n1`, `n2`) out to the curved surface that
/// the vertex normals describe, for the shadow rays that start there: Hanika, "Hacking the
/// Shadow Terminator" (Ray Tracing Gems II, ch. 4, 2021). Without it a coarse mesh shades its
/// facets as a smooth surface but shadows them as flat ones, and where the light grazes the
/// surface, facets that the shading says are lit lie in their neighbours' shadow: the jagged
/// "shadow terminator". Each vertex's tangent plane lifts the point by how far it lies below
/// that plane, and the lifts are blended by the barycentrics. The lift is 0 at the vertices, on
/// flat parts and where the surface is concave (the planes are then above the facet); on a
/// sphere it puts the point above the sphere, by less than the facet lay below it (the tangent
/// planes lie outside). `side` (+1 or -1) turns the normals to the side the shadow rays leave
/// by.
inline glm::vec3 terminator_lift(glm::vec3 e1, glm::vec3 e2, glm::vec3 n0, glm::vec3 n1,
                                 glm::vec3 n2, float u, float v, float side) {
    const auto dot = [](glm::vec3 a, glm::vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; };
    const glm::vec3 q = u * e1 + v * e2; // the point, from the first vertex
    const float w = 1.0f - u - v;
    // How far the point lies below each vertex's tangent plane, on the shadow rays' side.
    const float below0 = std::max(0.0f, -side * dot(q, n0));
    const float below1 = std::max(0.0f, side * dot(e1 - q, n1));
    const float below2 = std::max(0.0f, side * dot(e2 - q, n2));
    return side * (w * below0 * n0 + u * below1 * n1 + v * below2 * n2);
}

/// Longitude-latitude coordinates of a unit direction in an object's frame: u around the y
/// axis from +z, v from the bottom pole (0) to the top (1).
glm::vec2 sphere_uv(glm::vec3 local);

/// The change of texture coordinates across each of two surface displacements (in the tangent
/// plane).
struct UvDifferentials {
    glm::vec2 dx, dy;
};

/// On a triangle with edges `e1`, `e2`, along which the texture coordinates change by `duv1`,
/// `duv2`: dp = a e1 + b e2 in the least-squares sense, and uv changes by a duv1 + b duv2. The
/// normal equations' matrix is the triangle's, shared by both displacements; a degenerate
/// triangle gives 0. Inline and branch-free, so that loops over a packet vectorise.
inline UvDifferentials triangle_uv_differentials(glm::vec3 e1, glm::vec3 e2, glm::vec2 duv1,
                                                 glm::vec2 duv2, glm::vec3 dpdx, glm::vec3 dpdy) {
    const auto dot = [](glm::vec3 a, glm::vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; };
    const float e11 = dot(e1, e1), e12 = dot(e1, e2), e22 = dot(e2, e2);
    const float det = e11 * e22 - e12 * e12;
    const bool solvable = std::abs(det) > 0.0f; // false for NaN too
    const auto change = [&](glm::vec3 dp) {
        const float p1 = dot(dp, e1), p2 = dot(dp, e2);
        const float a = (p1 * e22 - p2 * e12) / det, b = (p2 * e11 - p1 * e12) / det;
        const glm::vec2 d = a * duv1 + b * duv2;
        return glm::vec2(solvable ? d.x : 0.0f, solvable ? d.y : 0.0f);
    };
    return {change(dpdx), change(dpdy)};
}

/// The same on a sphere whose hit at `position` has texture coordinates `uv` (sphere_uv()).
UvDifferentials sphere_uv_differentials(const Object& sphere, glm::vec2 uv, glm::vec3 position,
                                        glm::vec3 dpdx, glm::vec3 dpdy);

} // namespace inkgrid
