#include "io/obj_loader.h"

#include "io/input_error.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string_view>
#include <unordered_map>

#include <glm/geometric.hpp>
#include <tiny_obj_loader.h>

namespace inkgrid {

namespace {

/// Line numbers of the `v` and `f` statements, from a strict pass over the file that tinyobjloader
/// would be lenient about (it reads "1.0x" as 1 and "nan" as a number).
struct ObjLines {
    std::vector<int> faces; ///< line of face k, in file order
};

/// Splits off the next whitespace-separated token of `rest`.
std::string_view next_token(std::string_view& rest) {
    std::size_t begin = 0;
    while (begin < rest.size() &&
           (rest[begin] == ' ' || rest[begin] == '\t' || rest[begin] == '\r'))
        ++begin;
    std::size_t end = begin;
    while (end < rest.size() && rest[end] != ' ' && rest[end] != '\t' && rest[end] != '\r') ++end;
    const std::string_view token = rest.substr(begin, end - begin);
    rest.remove_prefix(end);
    return token;
}

ObjLines check_obj_lines(const std::filesystem::path& path) {
    const std::string file = path.string();
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(file, "", "cannot open the file");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto place = [](int number) { return "line " + std::to_string(number); };
    ObjLines lines;
    long vertices = 0;
    std::size_t start = 0;
    for (int number = 1; start < text.size(); ++number) {
        std::size_t stop = text.find('\n', start);
        if (stop == std::string::npos) stop = text.size();
        std::string_view rest(text.data() + start, stop - start);
        start = stop + 1;
        const std::string_view keyword = next_token(rest);
        if (keyword == "v") {
            for (int count = 0; count < 3; ++count) {
                std::string_view token = next_token(rest);
                if (token.empty())
                    throw InputError(file, place(number), "a vertex needs three coordinates");
                const std::string_view digits = token[0] == '+' ? token.substr(1) : token;
                double x = 0;
                const auto [end, error] =
                    std::from_chars(digits.data(), digits.data() + digits.size(), x);
                if (error == std::errc::invalid_argument || end != digits.data() + digits.size())
                    throw InputError(file, place(number),
                                     "vertex coordinate \"" + std::string(token) +
                                         "\" is not a number");
                if (error == std::errc::result_out_of_range || !std::isfinite(x))
                    throw InputError(file, place(number),
                                     "vertex coordinate \"" + std::string(token) +
                                         "\" is not finite");
            }
            ++vertices;
        } else if (keyword == "f") {
            int corners = 0;
            for (std::string_view token = next_token(rest); !token.empty();
                 token = next_token(rest), ++corners) {
                long index = 0;
                const char* first = token.data() + (token[0] == '+' ? 1 : 0);
                const auto [end, error] =
                    std::from_chars(first, token.data() + token.size(), index);
                if (error != std::errc() || (end != token.data() + token.size() && *end != '/'))
                    throw InputError(file, place(number),
                                     "face vertex \"" + std::string(token) + "\" is not an index");
                if (index == 0 || index > vertices || -index > vertices)
                    throw InputError(file, place(number),
                                     "face refers to vertex " + std::to_string(index) +
                                         " but only " + std::to_string(vertices) +
                                         " are defined before it");
            }
            if (corners < 3)
                throw InputError(file, place(number), "a face needs at least three vertices");
            lines.faces.push_back(number);
        }
    }
    return lines;
}

Material to_material(const tinyobj::material_t& m) {
    Material out;
    out.name = m.name;
    out.diffuse = glm::vec3(m.diffuse[0], m.diffuse[1], m.diffuse[2]);
    out.specular = glm::vec3(m.specular[0], m.specular[1], m.specular[2]);
    out.shininess = m.shininess > 0 ? float(m.shininess) : 32.0f;
    return out;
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
    if (!std::filesystem::is_regular_file(path))
        throw InputError(file, "",
                         std::filesystem::exists(path) ? "not a regular file" : "no such file");
    const ObjLines lines = check_obj_lines(path);

    tinyobj::ObjReaderConfig config;
    config.triangulate = false;
    config.vertex_color = false;
    config.mtl_search_path = path.parent_path().string();
    tinyobj::ObjReader reader;
    if (!reader.ParseFromFile(file, config)) {
        std::string error = reader.Error();
        while (!error.empty() && (error.back() == '\n' || error.back() == '\r')) error.pop_back();
        throw InputError(file, "", "cannot parse: " + error);
    }

    ObjMesh out;
    if (!reader.Warning().empty()) {
        std::istringstream warnings(reader.Warning());
        for (std::string line; std::getline(warnings, line);)
            if (!line.empty()) out.warnings.push_back(file + ": " + line);
    }
    const tinyobj::attrib_t& attrib = reader.GetAttrib();
    for (const tinyobj::material_t& m : reader.GetMaterials()) {
        out.materials.push_back(to_material(m));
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
    for (const tinyobj::shape_t& shape : reader.GetShapes()) {
        std::size_t offset = 0;
        for (std::size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f, ++face) {
            const std::size_t corners = shape.mesh.num_face_vertices[f];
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
