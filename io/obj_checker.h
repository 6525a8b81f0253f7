// The strict pass over an OBJ file that runs before tinyobjloader reads it. tinyobjloader is
// lenient: it reads "1.0x" as 1 and "nan" as a number, turns 1e39 into infinity, and passes on
// indices before the first vertex or past the last. This pass refuses all of those with their
// line, and counts what the file defines.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace inkgrid {

/// What the strict pass found in a file it accepted.
struct ObjLines {
    std::vector<int> faces; ///< line of face k, in file order
    long positions = 0, texcoords = 0, normals = 0;
};

/// Checks every `v`, `vt`, `vn` and `f` statement of `text`: numbers plain, finite and within
/// limits::kMaxCoordinate; every face corner's indices defined before the face; at most
/// limits::kMaxFaceVertices corners. Lines end as tinyobjloader ends them ("\n", "\r\n" or a
/// lone "\r"). Throws InputError naming `file` and the line.
ObjLines check_obj(const std::string& file, std::string_view text);

} // namespace inkgrid
