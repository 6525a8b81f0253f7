// Shared helpers for tests that render.
#pragma once

#include "io/scene_loader.h"
#include "renderer/render.h"

#include <string>

namespace inkgrid::test {

/// Parses scene JSON written in a test (paths relative to the source tree's assets/scenes).
Scene scene_from_json(const std::string& json);

/// The built-in kitchen at a test-sized resolution, outlines off.
Scene small_kitchen(int width = 128, int height = 96, int spp = 4);

/// Renders with the given AOVs and thread count.
RenderResult render_with(const Scene& scene, std::vector<Aov> aovs, int threads = 2);

/// Whether two images have the same shape and the same pixels, bit for bit.
bool identical(const Image& a, const Image& b);

/// A unit latitude-longitude sphere at the origin, its vertex normals the exact ones: convex,
/// since its quads are planar; its facets turn by 360 / segments degrees around it. Vertices
/// from the bottom pole up, ring by ring.
Mesh latitude_longitude_sphere(int rings, int segments);

/// Largest absolute difference between two images of the same shape (infinity if the shapes
/// differ or a difference is NaN).
float max_abs_difference(const Image& a, const Image& b);

} // namespace inkgrid::test
