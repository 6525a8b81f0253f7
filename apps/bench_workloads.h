// Workloads of the benchmark harness: scenes generated in memory.
#pragma once

#include "renderer/scene.h"

#include <filesystem>

namespace inkgrid::bench {

/// An icosphere subdivided `levels` times (20 * 4^levels triangles) with a bumpy radial
/// displacement, so that its BVH is like a scanned model's rather than a perfect sphere's.
Mesh make_displaced_sphere(int levels);

/// A scene around `mesh`: the mesh standing on a floor quad, one point light, a camera framing
/// it, crosshatch on the mesh and lines on the floor.
Scene make_mesh_scene(Mesh mesh, int width, int height, int spp);

/// Writes a mesh as a plain OBJ (v and f lines), for timing the loader.
void write_obj(const Mesh& mesh, const std::filesystem::path& path);

} // namespace inkgrid::bench
