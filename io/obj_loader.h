// Wavefront OBJ (+ MTL) meshes through tinyobjloader, checked line by line first so that bad
// numbers and indices are reported with their line.
#pragma once

#include "io/vertex_normals.h"
#include "renderer/scene.h"

#include <filesystem>
#include <string>
#include <vector>

namespace inkgrid {

/// How load_obj() places the vertices and makes the normals the file does not give.
struct ObjOptions {
    /// Read the vertices in double precision and store them as (p - centre) / largest side of the
    /// box of those the faces use, rounded to float only then: for a model whose place and size
    /// in its file do not matter (load_model_scene()), which neither far coordinates (a scan at
    /// 1e8) nor a tiny size then strip of detail. Off: the file's coordinates, as floats.
    bool fit_unit_box = false;
    /// Where the file gives no `vn`, faces meeting at more than this many degrees get normals of
    /// their own at the edge (fill_missing_normals()).
    float smooth_angle = kDefaultSmoothAngle;
};

/// The image files an MTL material names, found (find_mtl_texture()); empty where it names none.
struct ObjMaterialFiles {
    std::string diffuse; ///< map_Kd
    std::string cutout;  ///< map_d, for Material::cutout
};

/// A mesh in its own coordinates, with the materials its MTL files define.
struct ObjMesh {
    Mesh mesh; ///< normals made where the file has none; materials index `materials`
    std::vector<Material> materials;              ///< empty when the file uses no MTL material
    std::vector<ObjMaterialFiles> material_files; ///< one per material
    std::vector<std::string> warnings;
};

/// Loads and validates an OBJ file and its MTL files: every number finite and within
/// limits::kMaxCoordinate, every index of every face corner defined before the face, at most
/// limits::kMaxFaceVertices corners (docs/robustness.md). Polygons are fanned into triangles;
/// degenerate triangles are dropped with a warning. Throws InputError naming the file and line of
/// the first problem.
ObjMesh load_obj(const std::filesystem::path& path, const ObjOptions& options = {});

} // namespace inkgrid
