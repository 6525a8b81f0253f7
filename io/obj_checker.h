// The strict passes over an OBJ file and its MTL files that run before tinyobjloader reads them.
// tinyobjloader is lenient: it reads "1.0x" as 1 and "nan" as a number, turns 1e39 into infinity,
// and passes on indices before the first vertex or past the last. This pass refuses all of those
// with their line, and counts what the file defines.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

namespace inkgrid {

/// What the strict pass found in a file it accepted.
struct ObjLines {
    std::vector<int> faces; ///< line of face k, in file order
    /// The smoothing group (`s`) of face k, 0 for `s off`; empty when the file has no `s`.
    std::vector<std::uint32_t> smoothing_groups;
    long positions = 0, texcoords = 0, normals = 0;
    /// The file names of each `mtllib` statement, split as tinyobjloader splits them (at spaces;
    /// "\ " is a space in a name).
    std::vector<std::vector<std::string>> material_libraries;
    /// Every `v` statement's coordinates as the file writes them, in double precision; only when
    /// check_obj() is asked to keep them.
    std::vector<glm::dvec3> exact_positions;
};

/// Checks every `v`, `vt`, `vn`, `f` and `s` statement of `text`: numbers plain, finite and within
/// limits::kMaxCoordinate; every face corner's indices defined before the face; at most
/// limits::kMaxFaceVertices corners. Lines end as tinyobjloader ends them ("\n", "\r\n" or a
/// lone "\r"). Throws InputError naming `file` and the line.
/// `keep_positions`: also fill ObjLines::exact_positions.
ObjLines check_obj(const std::string& file, std::string_view text, bool keep_positions = false);

/// The strict pass over an MTL file, for the statements inkgrid uses: `Kd` and `Ks` take one
/// number or three, `Ns` one, each plain and finite (tinyobjloader reads "nan" and "abc" as 0,
/// and "0.5x" as 0.5). Returns the text for tinyobjloader, with a one-number colour written out
/// as three: in MTL "Kd 0.5" is grey, where tinyobjloader would read (0.5, 0, 0), and a
/// `map_Kd`'s or `map_d`'s `-o`, `-s` and `-t` with all three numbers (`-s` > 0), which
/// tinyobjloader needs to find the file name after them. Throws InputError naming `file` and the
/// line.
std::string check_mtl(const std::string& file, std::string_view text);

} // namespace inkgrid
