// The triangles of a cylinder, a cone or a frustum of one: the scene file's "cylinder".
#pragma once

#include "renderer/scene.h"

#include <glm/vec3.hpp>

namespace inkgrid {

/// A round solid about an axis, before its object's transform.
struct CylinderShape {
    glm::vec3 center{0.0f};           ///< the middle of the axis
    glm::vec3 axis{0.0f, 1.0f, 0.0f}; ///< from the bottom to the top; any length but 0
    float height = 1.0f;              ///< > 0
    float bottom_radius = 1.0f;       ///< >= 0
    float top_radius = 1.0f;          ///< >= 0, and not both 0 (0: a cone's tip)
    int segments = 128;               ///< >= 3, round the axis
    bool caps = true;                 ///< the discs at the ends (none at a tip)
};

/// The shape's triangles, wound outwards. The side is smooth: each of its vertices has the
/// exact normal of the round surface there, so that only the silhouette shows the facets, which
/// turn by 360 / segments degrees (less than any crease angle an outline draws from 6 segments
/// up). Each cap is flat, with normals along the axis, and meets the side at a crease. Texture
/// coordinates: on the side u runs round the axis as a sphere's does (0.5 facing `front`, the
/// seam behind, u growing towards the right seen from the front) and v from 0 at the bottom to 1
/// at the top; on a cap (u, v) maps the disc into the unit square, seen from outside.
/// `front` is +z for an axis along y, else the world direction nearest +z (or +y for an axis
/// along z) at right angles to the axis.
Mesh make_cylinder(const CylinderShape& shape);

} // namespace inkgrid
