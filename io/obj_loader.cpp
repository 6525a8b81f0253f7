#include "io/obj_loader.h"

#include "io/input_error.h"
#include "io/input_file.h"
#include "io/input_limits.h"
#include "io/obj_checker.h"
#include "io/texture_search.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <istream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <streambuf>
#include <string_view>
#include <unordered_map>

#include <glm/geometric.hpp>
#include <tiny_obj_loader.h>

namespace inkgrid {

namespace {

/// `text` without the UTF-8 byte-order mark some editors put at its start: the first statement
/// would read as an unknown keyword and be skipped, and with a vertex every index after it would
/// shift.
std::string_view without_byte_order_mark(std::string_view text) {
    return text.starts_with("\xEF\xBB\xBF") ? text.substr(3) : text;
}

/// Reads the MTL files an OBJ names, from the OBJ's folder, only if they are plain files of a sane
/// size (tinyobjloader would open "mtllib /dev/zero" and read it forever).
class CheckedMtlReader : public tinyobj::MaterialReader {
  public:
    /// `obj`: the OBJ file, which errors about the MTL files it names begin with; `libraries`:
    /// the names of its `mtllib` statements (ObjLines::material_libraries).
    CheckedMtlReader(std::string obj, std::filesystem::path folder,
                     std::vector<std::vector<std::string>> libraries)
        : obj_(std::move(obj)), folder_(std::move(folder)), libraries_(std::move(libraries)) {}

    /// tinyobjloader calls this with each name of an `mtllib` statement until one loads, and
    /// reads no more of them; an `mtllib` that names several files means them all, so the first
    /// call for a statement reads every file it names.
    bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                    std::map<std::string, int>* names, std::string* warning,
                    std::string* error) override {
        const auto names_it = [&](const std::vector<std::string>& library) {
            return std::find(library.begin(), library.end(), name) != library.end();
        };
        if (next_ < libraries_.size() && names_it(libraries_[next_])) {
            bool any = false;
            for (const std::string& file : libraries_[next_++])
                any |= read_.count(file) > 0 || load(file, materials, names, warning, error);
            return any;
        }
        if (next_ > 0 && (name.empty() || names_it(libraries_[next_ - 1])))
            return false; // a later name of the statement just read, which was read with it
        return load(name, materials, names, warning, error); // not as the strict pass split it
    }

    /// Why the first MTL file refused was refused. Kept for load_obj() to throw, since
    /// tinyobjloader's frames are not for exceptions.
    const std::optional<InputError>& failure() const { return failure_; }
    /// The missing MTL files. Kept here: tinyobjloader passes on a reader's warnings only for
    /// a statement none of whose files loads.
    const std::vector<std::string>& warnings() const { return warnings_; }

  private:
    /// Reads one MTL file into `materials`; false if it is missing or refused.
    bool load(const std::string& name, std::vector<tinyobj::material_t>* materials,
              std::map<std::string, int>* names, std::string* warning, std::string* error) {
        const std::filesystem::path path = folder_ / name;
        const auto problem = input_file_problem(path, limits::kMaxObjFileBytes);
        if (problem && *problem == "no such file") {
            // A missing MTL file is only a warning: the mesh renders in the default material.
            warnings_.push_back("material file " + path.string() +
                                ": no such file (its materials are drawn in the default "
                                "material)");
            return false;
        }
        if (problem) {
            fail(InputError(obj_, "", "material file " + path.string() + ": " + *problem));
            return false;
        }
        std::string text;
        try {
            text =
                check_mtl(path.string(),
                          without_byte_order_mark(read_input_file(path, limits::kMaxObjFileBytes)));
        } catch (const InputError& e) {
            fail(e);
            return false;
        }
        std::istringstream in(std::move(text));
        tinyobj::LoadMtl(names, materials, &in, warning, error);
        read_.insert(name);
        return true;
    }

    void fail(const InputError& error) {
        if (!failure_) failure_ = error;
    }

    std::string obj_;
    std::filesystem::path folder_;
    std::vector<std::vector<std::string>> libraries_;
    std::size_t next_ = 0;       ///< the next statement of libraries_ to read
    std::set<std::string> read_; ///< the files read so far
    std::vector<std::string> warnings_;
    std::optional<InputError> failure_;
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
    // tinyobjloader gives a Tr as 1 - Tr.
    if (!(m.dissolve >= 0 && m.dissolve <= 1))
        throw InputError(file, "",
                         "material " + quote(m.name) + ": d (or 1 - Tr) must be from 0 to 1");
    Material out;
    out.name = m.name;
    out.diffuse = glm::vec3(m.diffuse[0], m.diffuse[1], m.diffuse[2]);
    out.specular = glm::vec3(m.specular[0], m.specular[1], m.specular[2]);
    out.shininess = m.shininess > 0 ? float(m.shininess) : 32.0f;
    out.opacity = float(m.dissolve);
    if (!m.diffuse_texname.empty()) {
        // `map_Kd -s u v -o u v`: the texture repeats u times across and v times up, then
        // moves, as a scene texture's "scale" and "offset" do (and as other OBJ readers take
        // them); check_mtl() checked the numbers.
        out.uv_scale = glm::vec2(m.diffuse_texopt.scale[0], m.diffuse_texopt.scale[1]);
        out.uv_offset =
            glm::vec2(m.diffuse_texopt.origin_offset[0], m.diffuse_texopt.origin_offset[1]);
    }
    if (!m.alpha_texname.empty()) {
        out.cutout_scale = glm::vec2(m.alpha_texopt.scale[0], m.alpha_texopt.scale[1]);
        out.cutout_offset =
            glm::vec2(m.alpha_texopt.origin_offset[0], m.alpha_texopt.origin_offset[1]);
    }
    return out;
}

/// An input stream over text already in memory: std::istringstream would copy it first.
class TextStreamBuffer : public std::streambuf {
  public:
    explicit TextStreamBuffer(std::string_view text) {
        // The get area is only read from; std::streambuf has no const form of it.
        char* begin = const_cast<char*>(text.data());
        setg(begin, begin, begin + text.size());
    }
};

/// The mesh vertex of each distinct (position, normal, texture coordinate) triple of OBJ
/// indices. Most positions come with one triple only, found by position index in an array; a
/// hash map holds the others (a position on a crease, say, with one normal per side).
class VertexIndex {
  public:
    struct Key {
        int v, n, t;
        bool operator==(const Key&) const = default;
    };

    void reserve(std::size_t positions) { first_.reserve(positions); }

    /// Called for each position the file defines, in order.
    void add_position() { first_.push_back({{-1, -1, -1}, 0}); }

    /// The vertex of `key` and true when it is new (then it is `next`), or the one it has.
    /// key.v must be a position already added.
    std::pair<std::uint32_t, bool> find_or_add(const Key& key, std::uint32_t next) {
        auto& [first_key, first_vertex] = first_[std::size_t(key.v)];
        if (first_key == key) return {first_vertex, false};
        if (first_key.v < 0) {
            first_key = key, first_vertex = next;
            return {next, true};
        }
        const auto [it, inserted] = others_.try_emplace(key, next);
        return {it->second, inserted};
    }

  private:
    struct KeyHash {
        std::size_t operator()(const Key& k) const {
            return std::hash<std::uint64_t>()((std::uint64_t(std::uint32_t(k.v)) << 32) ^
                                              (std::uint64_t(std::uint32_t(k.n)) << 16) ^
                                              std::uint32_t(k.t));
        }
    };
    std::vector<std::pair<Key, std::uint32_t>> first_; ///< by position index; v -1: none yet
    std::unordered_map<Key, std::uint32_t, KeyHash> others_;
};

/// Builds the mesh from what tinyobjloader's callbacks hand over, in file order: positions,
/// normals and texture coordinates as the file defines them, each face fanned into triangles of
/// mesh vertices as it comes. No face is kept: tinyobjloader's LoadObj would keep each as a
/// vector of its own (1.3 million allocations for a 1.3M-triangle mesh), then copy them all.
class ObjBuilder {
  public:
    /// `warnings`: where tinyobjloader writes its warnings, so that the builder's come in order.
    /// When `lines` holds the exact positions (fit_unit_box), triangles are tested for area and
    /// the mesh fitted (fit_unit_box()) in those.
    ObjBuilder(std::string file, const ObjLines& lines, Mesh& mesh, std::string& warnings)
        : file_(std::move(file)), lines_(lines), mesh_(mesh), warnings_(warnings),
          exact_(lines.exact_positions) {
        source_.reserve(std::size_t(lines.positions));
        positions_.reserve(std::size_t(lines.positions));
        normals_.reserve(std::size_t(lines.normals));
        texcoords_.reserve(std::size_t(lines.texcoords));
        vertex_of_.reserve(std::size_t(lines.positions));
        // A triangle per face and a vertex per position, as in most meshes; more grow.
        mesh.triangles.reserve(lines.faces.size());
        triangle_materials_.reserve(lines.faces.size());
        if (!lines.smoothing_groups.empty()) triangle_groups_.reserve(lines.faces.size());
        mesh.positions.reserve(std::size_t(lines.positions));
        mesh.normals.reserve(std::size_t(lines.positions));
        if (lines.texcoords > 0) mesh.uvs.reserve(std::size_t(lines.positions));
    }

    /// The callbacks, each passed this builder as its user data.
    static tinyobj::callback_t callbacks() {
        tinyobj::callback_t c;
        using tinyobj::real_t;
        c.vertex_cb = [](void* self, real_t x, real_t y, real_t z, real_t) {
            of(self).guarded([&](ObjBuilder& b) {
                b.positions_.emplace_back(x, y, z);
                b.vertex_of_.add_position();
            });
        };
        c.normal_cb = [](void* self, real_t x, real_t y, real_t z) {
            of(self).guarded([&](ObjBuilder& b) { b.normals_.emplace_back(x, y, z); });
        };
        c.texcoord_cb = [](void* self, real_t u, real_t v, real_t) {
            of(self).guarded([&](ObjBuilder& b) { b.texcoords_.emplace_back(u, v); });
        };
        c.index_cb = [](void* self, tinyobj::index_t* corners, int count) {
            of(self).guarded([&](ObjBuilder& b) { b.face(corners, std::size_t(count)); });
        };
        c.usemtl_cb = [](void* self, const char* name, int) {
            of(self).guarded([&](ObjBuilder& b) { b.use_material(name); });
        };
        c.mtllib_cb = [](void* self, const tinyobj::material_t* materials, int count) {
            of(self).guarded(
                [&](ObjBuilder& b) { b.materials_.assign(materials, materials + count); });
        };
        return c;
    }

    /// Throws the first error a callback met, if any.
    void rethrow_failure() const {
        if (failure_) std::rethrow_exception(failure_);
    }

    /// With exact positions: the mesh's vertices as (p - centre) / largest side of their box,
    /// in double precision until they are stored.
    void fit_unit_box() {
        if (exact_.empty()) return;
        glm::dvec3 low(std::numeric_limits<double>::infinity()), high(-low);
        for (const std::uint32_t i : source_) {
            low = glm::min(low, exact_[i]);
            high = glm::max(high, exact_[i]);
        }
        const glm::dvec3 size = high - low;
        const double largest = std::max({size.x, size.y, size.z});
        const glm::dvec3 centre = (low + high) * 0.5;
        const double scale = largest > 0.0 ? 1.0 / largest : 1.0;
        for (std::size_t k = 0; k < source_.size(); ++k)
            mesh_.positions[k] = glm::vec3((exact_[source_[k]] - centre) * scale);
    }

    bool has_texcoords() const { return !texcoords_.empty(); }
    /// The materials of the last `mtllib` (tinyobjloader's list holds every file read so far).
    const std::vector<tinyobj::material_t>& materials() const { return materials_; }
    /// The material in force for each triangle of the mesh: an index into materials(), or -1.
    const std::vector<int>& triangle_materials() const { return triangle_materials_; }
    /// The file's position (`v`, from 0) of each mesh vertex.
    const std::vector<std::uint32_t>& vertex_positions() const { return source_; }
    /// The smoothing group of each triangle of the mesh, or empty when the file has no `s`.
    const std::vector<std::uint32_t>& triangle_groups() const { return triangle_groups_; }
    std::size_t degenerate() const { return degenerate_; }
    int first_degenerate_line() const { return first_degenerate_line_; }

  private:
    static ObjBuilder& of(void* self) { return *static_cast<ObjBuilder*>(self); }

    /// Runs `work` unless a callback has failed already, and keeps what it throws: the
    /// exception would otherwise have to unwind through tinyobjloader's parser.
    template <class Work>
    void guarded(Work&& work) {
        if (failure_) return;
        try {
            work(*this);
        } catch (...) {
            failure_ = std::current_exception();
        }
    }

    /// `usemtl`, as LoadObj reads it: the name is the statement's first word (tinyobjloader hands
    /// the callback the rest of the line, trailing blanks and all), and names the first material
    /// of that name.
    void use_material(std::string_view rest) {
        const std::size_t begin = std::min(rest.find_first_not_of(" \t"), rest.size());
        const std::string_view name =
            rest.substr(begin, rest.find_first_of(" \t\r", begin) - begin);
        material_ = -1;
        for (std::size_t i = 0; i < materials_.size() && material_ < 0; ++i)
            if (materials_[i].name == name) material_ = int(i);
        if (material_ < 0)
            warnings_ += "material [ '" + std::string(name) + "' ] not found in .mtl\n";
    }

    /// The 0-based index of a 1-based or negative (counting back) OBJ index into `count`
    /// things, or -1 when it names none of them. Raw 0 is tinyobjloader's "not given".
    static int resolve(int raw, std::size_t count) {
        const long index = raw > 0 ? long(raw) - 1 : raw < 0 ? long(count) + raw : -1;
        return index >= 0 && std::size_t(index) < count ? int(index) : -1;
    }

    void face(const tinyobj::index_t* raw, std::size_t count) {
        const std::size_t face = faces_++;
        vertices_.clear();
        for (std::size_t c = 0; c < count; ++c) {
            // The strict pass checked every index; this checks again before anything is
            // dereferenced, in case the two ever read a line differently.
            const VertexIndex::Key key{resolve(raw[c].vertex_index, positions_.size()),
                                       resolve(raw[c].normal_index, normals_.size()),
                                       resolve(raw[c].texcoord_index, texcoords_.size())};
            if (key.v < 0 || (raw[c].normal_index != 0 && key.n < 0) ||
                (raw[c].texcoord_index != 0 && key.t < 0))
                throw InputError(file_,
                                 face < lines_.faces.size()
                                     ? "line " + std::to_string(lines_.faces[face])
                                     : "face " + std::to_string(face + 1),
                                 "face refers to a vertex, normal or texture coordinate that does "
                                 "not exist");
            vertices_.push_back(key);
        }
        for (std::size_t c = 1; c + 1 < count; ++c) {
            const VertexIndex::Key& a = vertices_[0];
            const VertexIndex::Key& b = vertices_[c];
            const VertexIndex::Key& d = vertices_[c + 1];
            if (!has_area(a.v, b.v, d.v)) {
                if (degenerate_++ == 0 && face < lines_.faces.size())
                    first_degenerate_line_ = lines_.faces[face];
                continue;
            }
            // In turn: the vertices are numbered in the order the file names them.
            const std::uint32_t va = vertex(a), vb = vertex(b), vd = vertex(d);
            mesh_.triangles.emplace_back(va, vb, vd);
            triangle_materials_.push_back(material_);
            if (!lines_.smoothing_groups.empty())
                triangle_groups_.push_back(
                    face < lines_.smoothing_groups.size() ? lines_.smoothing_groups[face] : 0);
        }
    }

    /// Whether the triangle of positions a, b, d has an area: in the precision the mesh is read
    /// in (fit_unit_box(): a model far out or tiny in float is not degenerate in double).
    bool has_area(int a, int b, int d) const {
        if (!exact_.empty()) {
            const glm::dvec3 pa = exact_[std::size_t(a)];
            const glm::dvec3 area =
                glm::cross(exact_[std::size_t(b)] - pa, exact_[std::size_t(d)] - pa);
            return glm::dot(area, area) > 0.0;
        }
        const glm::vec3 pa = positions_[std::size_t(a)];
        const glm::vec3 area =
            glm::cross(positions_[std::size_t(b)] - pa, positions_[std::size_t(d)] - pa);
        return glm::dot(area, area) > 0.0f;
    }

    /// The mesh vertex of a face corner: OBJ indexes positions, normals and texture coordinates
    /// separately, Embree cannot.
    std::uint32_t vertex(const VertexIndex::Key& key) {
        const auto [found, inserted] =
            vertex_of_.find_or_add(key, std::uint32_t(mesh_.positions.size()));
        if (inserted) {
            mesh_.positions.push_back(positions_[std::size_t(key.v)]);
            source_.push_back(std::uint32_t(key.v));
            mesh_.normals.push_back(key.n >= 0 ? normals_[std::size_t(key.n)] : glm::vec3(0.0f));
            // Every vertex gets one; load_obj() drops them all when the file has none.
            mesh_.uvs.push_back(key.t >= 0 ? texcoords_[std::size_t(key.t)] : glm::vec2(0.0f));
        }
        return found;
    }

    std::string file_;
    const ObjLines& lines_;
    Mesh& mesh_;
    std::vector<glm::vec3> positions_, normals_; ///< as the file defines them
    std::vector<glm::vec2> texcoords_;
    VertexIndex vertex_of_;
    std::vector<VertexIndex::Key> vertices_; ///< the current face's corners, resolved
    std::vector<tinyobj::material_t> materials_;
    std::vector<int> triangle_materials_;
    std::vector<std::uint32_t> triangle_groups_;
    int material_ = -1; ///< the `usemtl` in force
    std::size_t faces_ = 0, degenerate_ = 0;
    int first_degenerate_line_ = 0;
    std::string& warnings_;
    std::exception_ptr failure_;
    const std::vector<glm::dvec3>& exact_; ///< the file's positions in double, or empty
    std::vector<std::uint32_t> source_;    ///< the file's position (`v`) of each mesh vertex
};

} // namespace

ObjMesh load_obj(const std::filesystem::path& path, const ObjOptions& options) {
    const std::string file = path.string();
    // A PLY or STL file would parse as an OBJ of no statements, and be called empty. A file that
    // is missing or no file at all is named as that first.
    if (lower_extension(path) != ".obj") {
        if (const auto problem = input_file_problem(path, limits::kMaxObjFileBytes))
            throw InputError(file, "", *problem);
        throw InputError(file, "",
                         "unsupported mesh format \"" + path.extension().string() +
                             "\" (meshes are Wavefront OBJ files, named .obj)");
    }
    // One read: both passes see the same bytes, and tinyobjloader never opens the path itself.
    const std::string file_text = read_input_file(path, limits::kMaxObjFileBytes);
    const std::string_view text = without_byte_order_mark(file_text);
    const ObjLines lines = check_obj(file, text, options.fit_unit_box);

    ObjMesh out;
    Mesh& mesh = out.mesh;
    std::string warning, error;
    ObjBuilder builder(file, lines, mesh, warning);
    CheckedMtlReader mtl_reader(file, path.parent_path(), lines.material_libraries);
    TextStreamBuffer buffer(text);
    std::istream stream(&buffer);
    const bool parsed = tinyobj::LoadObjWithCallback(stream, ObjBuilder::callbacks(), &builder,
                                                     &mtl_reader, &warning, &error);
    if (mtl_reader.failure()) throw *mtl_reader.failure();
    builder.rethrow_failure();
    if (!parsed) {
        while (!error.empty() && (error.back() == '\n' || error.back() == '\r')) error.pop_back();
        throw InputError(file, "", "cannot parse: " + error);
    }

    for (const std::string& w : mtl_reader.warnings())
        out.warnings.push_back(printable(file + ": " + w));
    {
        std::istringstream warnings(warning);
        // tinyobjloader's own line after a missing MTL file says again what the reader said.
        for (std::string line; std::getline(warnings, line);)
            if (!line.empty() && !line.starts_with("Failed to load material file(s)"))
                out.warnings.push_back(printable(file + ": " + line)); // names come from the file
    }
    for (const tinyobj::material_t& m : builder.materials()) {
        out.materials.push_back(to_material(m, file));
        const std::string material = file + ": material \"" + m.name + "\": ";
        // Texture paths in an MTL file are relative to the OBJ's folder (tinyobjloader's
        // search path for the MTL itself).
        const auto find = [&](const std::string& name) -> std::string {
            if (name.empty()) return {};
            const FoundTexture texture = find_mtl_texture(path.parent_path(), name);
            if (!texture.as_written)
                out.warnings.push_back(printable(material + "texture \"" + name +
                                                 "\" is not there as written; using " +
                                                 texture.path.string()));
            return texture.path.string();
        };
        // tinyobjloader's default channel for map_d is 'm' (the matte, its alpha); 'l', the
        // luminance, is what a grey mask without alpha gives too.
        const char channel = m.alpha_texopt.imfchan;
        if (!m.alpha_texname.empty() && channel != 'm' && channel != 'l')
            out.warnings.push_back(
                printable(material + "map_d -imfchan " + std::string(1, channel) +
                          " is ignored: a cut-out reads the alpha channel, else the mean of "
                          "the channels"));
        out.material_files.push_back({find(m.diffuse_texname), find(m.alpha_texname)});
        // Some exporters write Tr 1 for an opaque material: a material that vanishes says so.
        if (m.dissolve == 0)
            out.warnings.push_back(printable(material + "d 0 (or Tr 1) is fully transparent: "
                                                        "the material is not drawn"));
    }
    if (!out.materials.empty()) {
        const std::uint32_t fallback_material = std::uint32_t(out.materials.size());
        bool uses_fallback = false;
        mesh.materials.reserve(mesh.triangles.size());
        for (const int id : builder.triangle_materials()) {
            const bool valid = id >= 0 && std::size_t(id) < out.materials.size();
            uses_fallback |= !valid;
            mesh.materials.push_back(valid ? std::uint32_t(id) : fallback_material);
        }
        if (uses_fallback) {
            out.material_files.emplace_back();
            out.materials.push_back(Material{"default", glm::vec3(0.8f), glm::vec3(0.0f), 32.0f});
        }
    }
    const std::size_t degenerate = builder.degenerate();
    if (degenerate > 0)
        out.warnings.push_back(file + ": dropped " + std::to_string(degenerate) +
                               " degenerate triangle" + (degenerate > 1 ? "s" : "") +
                               " (zero area; the first at line " +
                               std::to_string(builder.first_degenerate_line()) + ")");
    if (mesh.triangles.empty())
        throw InputError(file, "",
                         degenerate > 0 ? "the file has no usable triangles (all " +
                                              std::to_string(degenerate) +
                                              " have zero area; the first at line " +
                                              std::to_string(builder.first_degenerate_line()) + ")"
                                        : std::string("the file has no usable triangles"));
    builder.fit_unit_box();
    if (!builder.has_texcoords()) std::vector<glm::vec2>().swap(mesh.uvs);

    // Normals where the file gave none: vertex() left those corners' normals zero.
    fill_missing_normals(mesh, builder.vertex_positions(), builder.triangle_groups(),
                         options.smooth_angle);
    for (glm::vec3& n : mesh.normals) {
        const float length = glm::length(n);
        if (length > 0 && std::isfinite(length)) n /= length;
    }
    return out;
}

} // namespace inkgrid
