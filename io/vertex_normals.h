// Vertex normals for meshes whose file gives none: smooth across gentle edges, split at creases.
#pragma once

#include "renderer/scene.h"

#include <cstdint>
#include <span>
#include <vector>

namespace inkgrid {

/// A mesh's `smooth_angle` when nothing else gives one, in degrees: the outlines' default
/// `crease_angle`, so that an edge drawn as a crease is also shaded as one. (In a scene file the
/// default is the object's own `crease_angle`.)
inline constexpr float kDefaultSmoothAngle = Outline{}.crease_degrees;

/// Area-weighted vertex normals of a mesh (zero where no triangle has area), smooth across every
/// edge: for generated meshes that have no creases.
std::vector<glm::vec3> smooth_normals(const Mesh& mesh);

/// Gives every vertex of `mesh` whose normal is zero (an OBJ corner without `vn`) the normal of
/// its smooth fan: the triangles around its point that are joined to the corner's own triangle
/// through shared edges across which the facets turn by at most `smooth_angle` degrees (180:
/// every edge; 0: flat facets), and that are in its smoothing group. The normal is the
/// area-weighted mean of the fan's facet normals. A vertex whose triangles fall into more than
/// one fan is split, one copy per fan (each with the vertex's position and texture coordinate).
///
/// `points`: per vertex, the point it stands for (an OBJ file's `v`, which the corners either side
/// of a texture seam share as different vertices), or empty for a point per vertex. Points at
/// exactly the same position are one point: a file that writes each face's corners anew (a
/// converted STL file) is smoothed as if it shared them.
/// `groups`: per triangle, its OBJ smoothing group (`s N`; 0 for `s off`, which shares no
/// normal), or empty for one group holding every triangle. Facet normals follow the triangles'
/// winding, so a triangle wound against its neighbours meets them at more than 90 degrees.
void fill_missing_normals(Mesh& mesh, std::span<const std::uint32_t> points,
                          std::span<const std::uint32_t> groups, float smooth_angle);

} // namespace inkgrid
