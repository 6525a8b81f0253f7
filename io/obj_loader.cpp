#include "io/obj_loader.h"

#include "io/input_error.h"
#include "io/input_file.h"
#include "io/input_limits.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>
#include <unordered_map>

#include <glm/geometric.hpp>
#include <tiny_obj_loader.h>

namespace inkgrid {

namespace {

/// Line numbers of the `f` statements, from a strict pass over the file that tinyobjloader
/// would be lenient about: it reads "1.0x" as 1 and "nan" as a number, turns 1e39 into infinity,
/// returns relative indices before the first vertex as negative indices and out-of-range ones
/// with no more than a warning.
struct ObjLines {
    std::vector<int> faces; ///< line of face k, in file order
};

/// Splits off the next whitespace-separated token of `rest`.
std::string_view next_token(std::string_view& rest) {
    std::size_t begin = 0;
    while (begin < rest.size() && (rest[begin] == ' ' || rest[begin] == '\t')) ++begin;
    std::size_t end = begin;
    while (end < rest.size() && rest[end] != ' ' && rest[end] != '\t') ++end;
    const std::string_view token = rest.substr(begin, end - begin);
    rest.remove_prefix(end);
    return token;
}

/// The next line of `text` from `start`, ended as tinyobjloader ends lines: "\n", "\r\n" or a
/// lone "\r" (so that both passes count the same lines).
std::string_view next_line(std::string_view text, std::size_t& start) {
    std::size_t stop = start;
    while (stop < text.size() && text[stop] != '\n' && text[stop] != '\r') ++stop;
    const std::string_view line = text.substr(start, stop - start);
    start = stop;
    if (start < text.size())
        start += text[start] == '\r' && start + 1 < text.size() && text[start + 1] == '\n' ? 2 : 1;
    return line;
}

/// Counts of the attributes defined so far, which face indices refer to.
struct AttributeCounts {
    long positions = 0, texcoords = 0, normals = 0;
};

class ObjChecker {
  public:
    ObjChecker(std::string file) : file_(std::move(file)) {}

    ObjLines check(std::string_view text) {
        ObjLines lines;
        std::size_t start = 0;
        for (line_ = 1; start < text.size(); ++line_) {
            std::string_view rest = next_line(text, start);
            const std::string_view keyword = next_token(rest);
            if (keyword == "v") {
                numbers(rest, 3, 3, "a vertex needs three coordinates", "vertex coordinate");
                ++counts_.positions;
            } else if (keyword == "vt") {
                numbers(rest, 1, 2, "a texture coordinate needs at least one number",
                        "texture coordinate");
                ++counts_.texcoords;
            } else if (keyword == "vn") {
                numbers(rest, 3, 3, "a normal needs three numbers", "normal coordinate");
                ++counts_.normals;
            } else if (keyword == "f") {
                face(rest);
                lines.faces.push_back(line_);
            }
        }
        return lines;
    }

  private:
    [[noreturn]] void fail(const std::string& problem) const {
        throw InputError(file_, "line " + std::to_string(line_), problem);
    }

    /// Checks the first `checked` numbers of a statement (`required` of them must be there):
    /// each a plain decimal number, finite, at most limits::kMaxCoordinate in magnitude.
    void numbers(std::string_view rest, int required, int checked, const char* too_few,
                 const char* what) const {
        for (int count = 0; count < checked; ++count) {
            const std::string_view token = next_token(rest);
            if (token.empty()) {
                if (count < required) fail(too_few);
                return;
            }
            const std::string_view digits = token[0] == '+' ? token.substr(1) : token;
            double x = 0;
            const auto [end, error] =
                std::from_chars(digits.data(), digits.data() + digits.size(), x);
            if (error == std::errc::invalid_argument || end != digits.data() + digits.size())
                fail(std::string(what) + " " + quote(token) + " is not a number");
            if (error == std::errc::result_out_of_range || !std::isfinite(x))
                fail(std::string(what) + " " + quote(token) + " is not finite");
            if (std::abs(x) > limits::kMaxCoordinate)
                fail(std::string(what) + " " + quote(token) + " is out of range (|x| > 1e15)");
        }
    }

    /// Checks one index of a face corner against the count of what it refers to; OBJ indices
    /// start at 1 and negative ones count back from the last defined.
    void index(std::string_view token, std::string_view digits, long count,
               const char* what) const {
        long value = 0;
        const char* first = digits.data() + (!digits.empty() && digits[0] == '+' ? 1 : 0);
        const auto [end, error] = std::from_chars(first, digits.data() + digits.size(), value);
        if (digits.empty() || error != std::errc() || end != digits.data() + digits.size())
            fail("face vertex " + quote(token) + " is not an index");
        if (value == 0) fail(std::string("face refers to ") + what + " 0 (OBJ indices start at 1)");
        if (value > count || -value > count)
            fail(std::string("face refers to ") + what + " " + std::to_string(value) +
                 " but only " + std::to_string(count) + " are defined before it");
    }

    void face(std::string_view rest) const {
        std::size_t corners = 0;
        for (std::string_view probe = rest; !next_token(probe).empty();) ++corners;
        // Before anything else looks at the face: counting is linear, triangulating may not be.
        if (corners > limits::kMaxFaceVertices)
            fail("a face has " + std::to_string(corners) + " vertices (at most " +
                 std::to_string(limits::kMaxFaceVertices) + ")");
        if (corners < 3) fail("a face needs at least three vertices");
        for (std::string_view token = next_token(rest); !token.empty(); token = next_token(rest)) {
            // v, v/t, v//n or v/t/n
            const std::size_t slash1 = token.find('/');
            const std::size_t slash2 =
                slash1 == std::string_view::npos ? slash1 : token.find('/', slash1 + 1);
            if (slash2 != std::string_view::npos && token.find('/', slash2 + 1) != token.npos)
                fail("face vertex " + quote(token) + " is not an index");
            index(token, token.substr(0, slash1), counts_.positions, "vertex");
            if (slash1 == std::string_view::npos) continue;
            const std::string_view uv = token.substr(slash1 + 1, slash2 - slash1 - 1);
            if (!uv.empty()) index(token, uv, counts_.texcoords, "texture coordinate");
            if (slash2 == std::string_view::npos) {
                if (uv.empty()) fail("face vertex " + quote(token) + " is not an index");
                continue;
            }
            index(token, token.substr(slash2 + 1), counts_.normals, "normal");
        }
    }

    std::string file_;
    int line_ = 0;
    AttributeCounts counts_;
};

/// Reads the MTL files an OBJ names, from the OBJ's folder, only if they are plain files of a sane
/// size (tinyobjloader would open "mtllib /dev/zero" and read it forever).
class CheckedMtlReader : public tinyobj::MaterialReader {
  public:
    explicit CheckedMtlReader(std::filesystem::path folder) : folder_(std::move(folder)) {}

    bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                    std::map<std::string, int>* names, std::string* warning,
                    std::string* error) override {
        const std::filesystem::path path = folder_ / name;
        const auto problem = input_file_problem(path, limits::kMaxObjFileBytes);
        if (problem && *problem == "no such file") {
            // A missing MTL file is only a warning: the mesh renders in the default material.
            if (warning)
                *warning += "Material file [ " + name +
                            " ] not found in a path : " + folder_.string() + "\n";
            return false;
        }
        if (problem) {
            if (failure_.empty()) failure_ = "material file " + path.string() + ": " + *problem;
            return false;
        }
        std::ifstream in(path, std::ios::binary);
        tinyobj::LoadMtl(names, materials, &in, warning, error);
        return true;
    }

    /// Why an MTL file was refused, or empty.
    const std::string& failure() const { return failure_; }

  private:
    std::filesystem::path folder_;
    std::string failure_;
};

/// A material from an MTL file, with its numbers checked (tinyobjloader reads "Ns 1e39" as
/// infinity).
Material to_material(const tinyobj::material_t& m, const std::string& file) {
    const auto check = [&](const char* key, const tinyobj::real_t* values, int count) {
        for (int i = 0; i < count; ++i)
            if (!std::isfinite(values[i]) || values[i] < 0 || values[i] > 1e6)
                throw InputError(file, "",
                                 "material " + quote(m.name) + ": " + key +
                                     " must be finite, from 0 to 1e6");
    };
    check("Kd", m.diffuse, 3);
    check("Ks", m.specular, 3);
    check("Ns", &m.shininess, 1);
    Material out;
    out.name = m.name;
    out.diffuse = glm::vec3(m.diffuse[0], m.diffuse[1], m.diffuse[2]);
    out.specular = glm::vec3(m.specular[0], m.specular[1], m.specular[2]);
    out.shininess = m.shininess > 0 ? float(m.shininess) : 32.0f;
    return out;
}

/// tinyobjloader's warnings about indices would be silent garbage in the mesh: errors.
bool is_index_warning(const std::string& line) {
    return line.find("out of bounds") != std::string::npos ||
           line.find("invalid vertex index") != std::string::npos;
}

} // namespace

std::vector<glm::vec3> smooth_normals(const Mesh& mesh) {
    std::vector<glm::vec3> normals(mesh.positions.size(), glm::vec3(0.0f));
    for (const glm::uvec3& t : mesh.triangles) {
        const glm::vec3 n = glm::cross(mesh.positions[t.y] - mesh.positions[t.x],
                                       mesh.positions[t.z] - mesh.positions[t.x]);
        normals[t.x] += n, normals[t.y] += n, normals[t.z] += n;
    }
    for (glm::vec3& n : normals) {
        const float length = glm::length(n);
        n = length > 0 ? n / length : glm::vec3(0.0f);
    }
    return normals;
}

ObjMesh load_obj(const std::filesystem::path& path) {
    const std::string file = path.string();
    // One read: both passes see the same bytes, and tinyobjloader never opens the path itself.
    const std::string text = read_input_file(path, limits::kMaxObjFileBytes);
    const ObjLines lines = ObjChecker(file).check(text);

    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> materials;
    std::string warning, error;
    CheckedMtlReader mtl_reader(path.parent_path());
    std::istringstream stream(text);
    const bool parsed = tinyobj::LoadObj(&attrib, &shapes, &materials, &warning, &error, &stream,
                                         &mtl_reader, /*triangulate=*/false,
                                         /*default_vcols_fallback=*/false);
    if (!mtl_reader.failure().empty()) throw InputError(file, "", mtl_reader.failure());
    if (!parsed) {
        while (!error.empty() && (error.back() == '\n' || error.back() == '\r')) error.pop_back();
        throw InputError(file, "", "cannot parse: " + error);
    }

    ObjMesh out;
    {
        std::istringstream warnings(warning);
        for (std::string line; std::getline(warnings, line);) {
            if (line.empty()) continue;
            if (is_index_warning(line)) throw InputError(file, "", line);
            out.warnings.push_back(printable(file + ": " + line)); // names come from the file
        }
    }
    for (const tinyobj::material_t& m : materials) {
        out.materials.push_back(to_material(m, file));
        // Texture paths in an MTL file are relative to the OBJ's folder (tinyobjloader's
        // search path for the MTL itself).
        out.material_textures.push_back(m.diffuse_texname.empty()
                                            ? std::string()
                                            : (path.parent_path() / m.diffuse_texname).string());
    }
    const bool has_materials = !out.materials.empty();
    const std::uint32_t fallback_material = std::uint32_t(out.materials.size());
    bool uses_fallback = false;

    // Vertices are (position, normal, uv) triples: OBJ indexes them separately, Embree cannot.
    Mesh& mesh = out.mesh;
    const bool has_normals = !attrib.normals.empty();
    const bool has_uvs = !attrib.texcoords.empty();
    struct Key {
        int v, n, t;
        bool operator==(const Key&) const = default;
    };
    struct KeyHash {
        std::size_t operator()(const Key& k) const {
            return std::hash<std::uint64_t>()((std::uint64_t(std::uint32_t(k.v)) << 32) ^
                                              (std::uint64_t(std::uint32_t(k.n)) << 16) ^
                                              std::uint32_t(k.t));
        }
    };
    std::unordered_map<Key, std::uint32_t, KeyHash> vertex_of;
    const auto vertex = [&](const tinyobj::index_t& index) -> std::uint32_t {
        const bool with_normal = has_normals && index.normal_index >= 0;
        const bool with_uv = has_uvs && index.texcoord_index >= 0;
        // Found by fuzz_obj: the line check covers positions only, and tinyobjloader passes on
        // normal and texture indices beyond what the file defines.
        if (with_normal && std::size_t(index.normal_index) >= attrib.normals.size() / 3)
            throw InputError(file, "",
                             "a face refers to normal " + std::to_string(index.normal_index + 1) +
                                 " but only " + std::to_string(attrib.normals.size() / 3) +
                                 " are defined");
        if (with_uv && std::size_t(index.texcoord_index) >= attrib.texcoords.size() / 2)
            throw InputError(file, "",
                             "a face refers to texture coordinate " +
                                 std::to_string(index.texcoord_index + 1) + " but only " +
                                 std::to_string(attrib.texcoords.size() / 2) + " are defined");
        const Key key{index.vertex_index, with_normal ? index.normal_index : -1,
                      with_uv ? index.texcoord_index : -1};
        const auto [it, inserted] =
            vertex_of.try_emplace(key, std::uint32_t(mesh.positions.size()));
        if (inserted) {
            const float* p = &attrib.vertices[3 * std::size_t(index.vertex_index)];
            mesh.positions.emplace_back(p[0], p[1], p[2]);
            if (with_normal) {
                const float* n = &attrib.normals[3 * std::size_t(index.normal_index)];
                mesh.normals.emplace_back(n[0], n[1], n[2]);
            } else {
                mesh.normals.emplace_back(0.0f);
            }
            if (has_uvs) {
                const float* t =
                    with_uv ? &attrib.texcoords[2 * std::size_t(index.texcoord_index)] : nullptr;
                mesh.uvs.emplace_back(t ? t[0] : 0.0f, t ? t[1] : 0.0f);
            }
        }
        return it->second;
    };

    std::size_t face = 0, degenerate = 0;
    int first_degenerate_line = 0;
    // The strict pass checked every index; this checks again what tinyobjloader returned before
    // anything is dereferenced, in case the two ever read a line differently.
    const auto check_corner = [&](const tinyobj::index_t& index) {
        const auto inside = [](int i, std::size_t size, std::size_t stride) {
            return i >= 0 && std::size_t(i) < size / stride;
        };
        const bool valid =
            inside(index.vertex_index, attrib.vertices.size(), 3) &&
            (index.normal_index < 0 || inside(index.normal_index, attrib.normals.size(), 3)) &&
            (index.texcoord_index < 0 || inside(index.texcoord_index, attrib.texcoords.size(), 2));
        if (!valid)
            throw InputError(file,
                             face < lines.faces.size() ? "line " + std::to_string(lines.faces[face])
                                                       : "face " + std::to_string(face + 1),
                             "face refers to a vertex, normal or texture coordinate that does "
                             "not exist");
    };
    for (const tinyobj::shape_t& shape : shapes) {
        std::size_t offset = 0;
        for (std::size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f, ++face) {
            const std::size_t corners = shape.mesh.num_face_vertices[f];
            if (offset + corners > shape.mesh.indices.size())
                throw InputError(file, "", "face " + std::to_string(face + 1) + " is truncated");
            for (std::size_t c = 0; c < corners; ++c) check_corner(shape.mesh.indices[offset + c]);
            const int material_id =
                shape.mesh.material_ids.empty() ? -1 : shape.mesh.material_ids[f];
            for (std::size_t c = 1; c + 1 < corners; ++c) {
                const tinyobj::index_t& a = shape.mesh.indices[offset];
                const tinyobj::index_t& b = shape.mesh.indices[offset + c];
                const tinyobj::index_t& d = shape.mesh.indices[offset + c + 1];
                const float* pa = &attrib.vertices[3 * std::size_t(a.vertex_index)];
                const float* pb = &attrib.vertices[3 * std::size_t(b.vertex_index)];
                const float* pd = &attrib.vertices[3 * std::size_t(d.vertex_index)];
                const glm::vec3 area =
                    glm::cross(glm::vec3(pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]),
                               glm::vec3(pd[0] - pa[0], pd[1] - pa[1], pd[2] - pa[2]));
                if (!(glm::dot(area, area) > 0.0f)) {
                    if (degenerate++ == 0 && face < lines.faces.size())
                        first_degenerate_line = lines.faces[face];
                    continue;
                }
                mesh.triangles.emplace_back(vertex(a), vertex(b), vertex(d));
                if (has_materials) {
                    const bool valid =
                        material_id >= 0 && std::size_t(material_id) < out.materials.size();
                    uses_fallback |= !valid;
                    mesh.materials.push_back(valid ? std::uint32_t(material_id)
                                                   : fallback_material);
                }
            }
            offset += corners;
        }
    }
    if (degenerate > 0)
        out.warnings.push_back(file + ": dropped " + std::to_string(degenerate) +
                               " degenerate triangle" + (degenerate > 1 ? "s" : "") +
                               " (zero area; the first at line " +
                               std::to_string(first_degenerate_line) + ")");
    if (mesh.triangles.empty()) throw InputError(file, "", "the file has no usable triangles");
    if (uses_fallback) out.material_textures.emplace_back();
    if (uses_fallback)
        out.materials.push_back(Material{"default", glm::vec3(0.8f), glm::vec3(0.0f), 32.0f});

    // Smooth normals where the file gave none.
    bool missing_normals = !has_normals;
    if (has_normals)
        for (const glm::vec3& n : mesh.normals) missing_normals |= glm::dot(n, n) == 0.0f;
    if (missing_normals) {
        const std::vector<glm::vec3> smooth = smooth_normals(mesh);
        for (std::size_t i = 0; i < mesh.normals.size(); ++i)
            if (!has_normals || glm::dot(mesh.normals[i], mesh.normals[i]) == 0.0f)
                mesh.normals[i] = smooth[i];
    }
    for (glm::vec3& n : mesh.normals) {
        const float length = glm::length(n);
        if (length > 0 && std::isfinite(length)) n /= length;
    }
    return out;
}

} // namespace inkgrid
