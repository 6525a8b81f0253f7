#include "io/scene_loader.h"

#include "io/cylinder_mesh.h"
#include "io/input_error.h"
#include "io/input_file.h"
#include "io/input_limits.h"
#include "io/json_document.h"
#include "io/json_fields.h"
#include "io/obj_loader.h"
#include "io/outline_reader.h"
#include "io/style_reader.h"
#include "io/texture_file.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>

namespace inkgrid {

namespace {

/// The colour of a texture that is missing under --missing-texture=magenta: no real material is
/// this colour, so the hole shows.
constexpr glm::vec3 kMissingTextureColor{1.0f, 0.0f, 1.0f};

/// An object's placement: scale, then rotation (degrees about x, then y, then z), then
/// translation. Only the rigid part (rotation, translation) moves an anchored grid.
struct Transform {
    glm::vec3 scale{1.0f};
    glm::mat3 rotation{1.0f};
    glm::vec3 translation{0.0f};

    glm::vec3 point(glm::vec3 p) const { return rotation * (scale * p) + translation; }
    glm::vec3 normal(glm::vec3 n) const { return glm::normalize(rotation * (n / scale)); }
};

class SceneReader {
  public:
    SceneReader(const std::string& file, std::filesystem::path base_dir, LoadOptions options)
        : file_(file), base_dir_(std::move(base_dir)), options_(options) {}

    LoadedScene read(const Json& root) {
        JsonFields top(root, "", file_);
        top.expect_only({"camera", "image", "background", "ambient", "lights", "materials",
                         "styles", "default_style", "objects", "outline"});
        if (const Json* v = top.get("camera")) read_camera(*v);
        if (const Json* v = top.get("image")) read_image(*v);
        // Relative outline widths are pixels at the height this file asks for.
        scene_.outline.reference_height = scene_.image.height;
        if (const Json* v = top.get("outline"))
            read_scene_outline(*v, "/outline", file_, outline_defaults_, scene_.outline);
        scene_.background = top.color("background", glm::vec3(1.0f));
        scene_.ambient = top.color("ambient", glm::vec3(0.08f));
        if (const Json* v = top.get("materials")) read_materials(*v);
        default_material_ =
            add_material(Material{"default", glm::vec3(0.8f), glm::vec3(0.0f), 32.0f});
        if (const Json* v = top.get("styles")) read_styles(*v);
        if (const Json* v = top.get("default_style"))
            default_style_ = style_index(*v, top.pointer_to("default_style"));
        else {
            Style fallback;
            fallback.name = "default";
            fallback.outline = outline_defaults_;
            default_style_ = add_style(std::move(fallback));
        }
        if (const Json* v = top.get("lights"))
            read_lights(*v);
        else
            add_default_light();
        const Json* objects = top.get("objects");
        if (!objects) top.require("objects");
        read_objects(*objects);
        top.finish();
        return {std::move(scene_), std::move(warnings_)};
    }

  private:
    void read_camera(const Json& value) {
        JsonFields f(value, "/camera", file_);
        Camera& c = scene_.camera;
        c.position = f.vec3("position", c.position);
        c.look_at = f.vec3("look_at", c.look_at);
        c.up = f.vec3("up", c.up);
        c.fov_degrees = float(f.number("fov", c.fov_degrees, 0.1, 179.0));
        const std::string projection = f.string("projection", "perspective");
        if (projection == "orthographic")
            c.projection = Projection::orthographic;
        else if (projection != "perspective")
            f.fail("/camera/projection",
                   "expected \"perspective\" or \"orthographic\", got " + quote(projection));
        const glm::vec3 forward = c.look_at - c.position;
        if (!(glm::length(forward) > 1e-6f)) f.fail("/camera/look_at", "must differ from position");
        // By default an orthographic view frames what the perspective one shows at look_at.
        const double framed = 2.0 * double(glm::length(forward)) *
                              std::tan(0.5 * double(c.fov_degrees) * 3.14159265358979 / 180.0);
        c.view_height = float(f.number("height", std::clamp(framed, 1e-9, limits::kMaxCoordinate),
                                       1e-9, limits::kMaxCoordinate));
        f.finish();
        if (!(glm::length(glm::cross(glm::normalize(forward), c.up)) > 1e-4f))
            f.fail("/camera/up", "must not be parallel to the view direction (or zero)");
    }

    void read_image(const Json& value) {
        JsonFields f(value, "/image", file_);
        ImageSettings& im = scene_.image;
        im.width = f.integer("width", im.width, 1, limits::kMaxImageSide);
        im.height = f.integer("height", im.height, 1, limits::kMaxImageSide);
        im.spp = f.integer("spp", im.spp, 1, limits::kMaxSpp);
        im.seed = std::uint32_t(f.integer("seed", 0, 0, 2147483647));
        im.jitter = f.boolean("jitter", im.jitter);
        f.finish();
        if (const auto problem = image_settings_problem(im)) f.fail("/image", *problem);
    }

    void read_materials(const Json& value) {
        if (!value.is_object())
            throw InputError(file_, "/materials", "expected an object of named materials");
        for (const auto& [name, material] : value.items())
            material_names_[name] = add_material(
                read_material(material, "/materials/" + escape_json_pointer(name), name));
    }

    Material read_material(const Json& value, const std::string& pointer, const std::string& name) {
        JsonFields f(value, pointer, file_);
        Material m;
        m.name = name;
        m.diffuse = f.color("diffuse", m.diffuse);
        m.specular = f.color("specular", m.specular);
        m.shininess = float(f.number("shininess", m.shininess, 0.0, 1e6));
        if (const Json* t = f.get("diffuse_texture"))
            read_texture(*t, f.pointer_to("diffuse_texture"), m);
        if (const Json* c = f.get("cutout")) read_cutout(*c, f.pointer_to("cutout"), m);
        m.opacity = float(f.number("opacity", m.opacity, 0.0, 1.0));
        f.finish();
        return m;
    }

    /// "diffuse_texture": "file.png" or {"file": ..., "filter": "mipmap" | "oiio" | "sat",
    /// "scale": [su, sv], "offset": [ou, ov]}.
    void read_texture(const Json& value, const std::string& pointer, Material& m) {
        std::string file;
        TextureFilter filter = TextureFilter::mipmap;
        if (value.is_string()) {
            file = value.get<std::string>();
        } else {
            JsonFields f(value, pointer, file_);
            const std::string name = f.string("filter", "mipmap");
            if (name == "sat")
                filter = TextureFilter::sat;
            else if (name == "oiio")
                filter = TextureFilter::oiio;
            else if (name != "mipmap")
                f.fail(f.pointer_to("filter"),
                       "expected \"mipmap\", \"oiio\" or \"sat\", got " + quote(name));
            m.uv_scale = f.positive_vec2("scale", m.uv_scale);
            m.uv_offset = f.vec2("offset", m.uv_offset);
            file = f.required_string("file"); // last, so that a misspelt key is the hint
            f.finish();
        }
        check_path_text(file, value.is_string() ? pointer : pointer + "/file");
        m.diffuse_texture = add_texture((base_dir_ / file).string(), filter,
                                        file_ + ": " + pointer + ": material " + quote(m.name));
        if (m.diffuse_texture == kNoTexture) m.diffuse = kMissingTextureColor;
    }

    /// "cutout": "file.png" or {"file": ..., "threshold": 0.5 or "soft": true, "scale": [su,
    /// sv], "offset": [ou, ov]}; the scale and offset default to the diffuse texture's, so that
    /// one image can be both.
    void read_cutout(const Json& value, const std::string& pointer, Material& m) {
        std::string file;
        m.cutout_scale = m.uv_scale;
        m.cutout_offset = m.uv_offset;
        if (value.is_string()) {
            file = value.get<std::string>();
        } else {
            JsonFields f(value, pointer, file_);
            m.cutout_soft = f.boolean("soft", false);
            if (m.cutout_soft && f.has("threshold"))
                f.fail(f.pointer_to("threshold"), "a soft cut-out has no threshold");
            m.cutout_threshold = float(f.number("threshold", m.cutout_threshold, 0.0, 1.0));
            m.cutout_scale = f.positive_vec2("scale", m.cutout_scale);
            m.cutout_offset = f.vec2("offset", m.cutout_offset);
            file = f.required_string("file");
            f.finish();
        }
        check_path_text(file, value.is_string() ? pointer : pointer + "/file");
        m.cutout = add_texture((base_dir_ / file).string(), TextureFilter::coverage,
                               file_ + ": " + pointer + ": material " + quote(m.name));
    }

    /// A path string must name something: "" would be the scene's folder, and the operating
    /// system would read a path with a NUL as the part before it.
    void check_path_text(const std::string& path, const std::string& pointer) const {
        if (path.empty()) throw InputError(file_, pointer, "the path is empty");
        if (path.find('\0') != std::string::npos)
            throw InputError(file_, pointer, "the path contains a NUL character");
    }

    /// Registers a texture once per (path, filter); `owner` names who asked, for messages.
    /// kNoTexture when the file is missing and options_ say to draw it magenta.
    std::int32_t add_texture(const std::string& path, TextureFilter filter,
                             const std::string& owner) {
        for (std::size_t i = 0; i < scene_.textures.size(); ++i)
            if (scene_.textures[i].path == path && scene_.textures[i].filter == filter)
                return std::int32_t(i);
        if (const auto problem = texture_file_problem(path, filter, texture_budget_)) {
            const std::string message = owner + ": texture " + path + ": " + problem->what;
            if (!problem->missing || options_.missing_texture == MissingTexture::error)
                throw InputError(owner, "", "texture " + path + ": " + problem->what);
            warnings_.push_back(printable(message) + (filter == TextureFilter::coverage
                                                          ? "; drawn without its cut-out"
                                                          : "; drawn in magenta"));
            return kNoTexture;
        }
        scene_.textures.push_back({path, filter, owner});
        return std::int32_t(scene_.textures.size() - 1);
    }

    std::uint32_t add_material(Material m) {
        scene_.materials.push_back(std::move(m));
        return std::uint32_t(scene_.materials.size() - 1);
    }

    std::uint32_t material_index(const Json& value, const std::string& pointer,
                                 const std::string& object) {
        if (value.is_string()) {
            const auto it = material_names_.find(value.get<std::string>());
            if (it == material_names_.end())
                throw InputError(file_, pointer,
                                 "no material named " + quote(value.get<std::string>()) +
                                     " in /materials");
            return it->second;
        }
        return add_material(read_material(value, pointer, object));
    }

    void read_styles(const Json& value) {
        if (!value.is_object())
            throw InputError(file_, "/styles", "expected an object of named styles");
        for (const auto& [name, style] : value.items()) {
            Style s =
                read_style(style, "/styles/" + escape_json_pointer(name), file_, outline_defaults_);
            s.name = name;
            style_names_[name] = add_style(std::move(s));
        }
    }

    std::uint32_t add_style(Style s) {
        scene_.styles.push_back(std::move(s));
        return std::uint32_t(scene_.styles.size() - 1);
    }

    std::uint32_t style_index(const Json& value, const std::string& pointer) {
        if (value.is_string()) {
            const auto it = style_names_.find(value.get<std::string>());
            if (it == style_names_.end())
                throw InputError(file_, pointer,
                                 "no style named " + quote(value.get<std::string>()) +
                                     " in /styles");
            return it->second;
        }
        return add_style(read_style(value, pointer, file_, outline_defaults_));
    }

    void read_lights(const Json& value) {
        if (!value.is_array()) throw InputError(file_, "/lights", "expected an array of lights");
        if (value.size() > limits::kMaxLights)
            throw InputError(file_, "/lights",
                             "at most " + std::to_string(limits::kMaxLights) + " lights, got " +
                                 std::to_string(value.size()));
        for (std::size_t i = 0; i < value.size(); ++i) {
            JsonFields f(value[i], "/lights/" + std::to_string(i), file_);
            Light light;
            const std::string type = f.required_string("type");
            if (type == "point") {
                light.type = LightType::point;
                light.position = f.required_vec3("position");
            } else if (type == "directional") {
                light.type = LightType::directional;
                light.direction = light_direction(f);
            } else if (type == "spot") {
                light.type = LightType::spot;
                light.position = f.required_vec3("position");
                light.direction = spot_direction(f, light.position);
                light.spot_angle = float(f.number("angle", light.spot_angle, 1.0, 179.0));
                light.spot_blend = float(f.number("blend", light.spot_blend, 0.0, 1.0));
            } else {
                f.fail(f.pointer_to("type"), "unknown light type " + quote(type) +
                                                 " (expected point, directional or spot)");
            }
            const glm::vec3 color = f.color("color", glm::vec3(1.0f));
            const float intensity = float(f.number("intensity", 1.0, 0.0, 1e6));
            light.color = color * intensity;
            f.finish();
            scene_.lights.push_back(light);
        }
    }

    /// A light's "direction": a vector, not zero, normalised.
    static glm::vec3 light_direction(JsonFields& f) {
        const glm::vec3 direction = f.required_vec3("direction");
        if (!(glm::length(direction) > 0.0f)) f.fail(f.pointer_to("direction"), "must not be zero");
        return glm::normalize(direction);
    }

    /// Where a spot light at `position` points: its "direction", or towards its "look_at".
    static glm::vec3 spot_direction(JsonFields& f, glm::vec3 position) {
        if (f.has("direction") && f.has("look_at"))
            f.fail(f.pointer_to("look_at"), "give \"direction\" or \"look_at\", not both");
        f.require_one_of({"direction", "look_at"});
        if (!f.has("look_at")) return light_direction(f);
        const glm::vec3 forward = f.vec3("look_at", position) - position;
        if (!(glm::length(forward) > 1e-6f))
            f.fail(f.pointer_to("look_at"), "must differ from position");
        return glm::normalize(forward);
    }

    /// Without "lights": one white point light above and to the right of the camera.
    void add_default_light() {
        const Camera& c = scene_.camera;
        const glm::vec3 forward = glm::normalize(c.look_at - c.position);
        const glm::vec3 right = glm::normalize(glm::cross(forward, c.up));
        const glm::vec3 up = glm::cross(right, forward);
        const float distance = glm::length(c.look_at - c.position);
        scene_.lights.push_back({LightType::point,
                                 c.position + distance * (0.5f * right + 0.75f * up),
                                 glm::vec3(0, -1, 0), glm::vec3(1.0f)});
    }

    Transform read_transform(const Json& value, const std::string& pointer) {
        JsonFields f(value, pointer, file_);
        Transform t;
        t.translation = f.vec3("translate", t.translation);
        t.rotation = make_grid_frame_rotation(f.vec3("rotate", glm::vec3(0.0f)));
        if (const Json* s = f.get("scale")) {
            if (s->is_number())
                t.scale = glm::vec3(float(f.number("scale", 1.0, 1e-12, 1e12)));
            else
                t.scale = read_vec3(*s, f.pointer_to("scale"), file_);
            // Normals are divided by the scale: a factor near the float minimum would make them
            // infinite.
            for (int i = 0; i < 3; ++i)
                if (!(t.scale[i] >= 1e-12f && t.scale[i] <= 1e12f))
                    f.fail(f.pointer_to("scale"), "scale factors must be from 1e-12 to 1e12");
        }
        f.finish();
        return t;
    }

    static glm::mat3 make_grid_frame_rotation(glm::vec3 degrees) {
        return hatch::make_grid_frame(degrees, 1.0f, glm::vec3(0.0f)).axes;
    }

    void read_objects(const Json& value) {
        if (!value.is_array()) throw InputError(file_, "/objects", "expected an array of objects");
        for (std::size_t i = 0; i < value.size(); ++i)
            read_object(value[i], "/objects/" + std::to_string(i), i);
    }

    void read_object(const Json& value, const std::string& pointer, std::size_t index) {
        JsonFields f(value, pointer, file_);
        Object object;
        const std::string type = f.required_string("type");
        object.name = f.string("name", type + " " + std::to_string(index));
        const Transform transform =
            f.has("transform") ? read_transform(*f.get("transform"), f.pointer_to("transform"))
                               : Transform{};
        object.rotation = transform.rotation;
        object.translation = transform.translation;
        object.style =
            f.has("style") ? style_index(*f.get("style"), f.pointer_to("style")) : default_style_;
        if (const Json* outline = f.get("outline")) {
            // An object's own outline makes it a private copy of its style.
            Style own = scene_.styles[object.style];
            own.outline = read_outline(*outline, f.pointer_to("outline"), file_, own.outline);
            object.style = add_style(std::move(own));
        }
        const bool names_material = f.has("material");
        bool fit = false; // a mesh placed as a model file alone is (fit_model())
        object.material = names_material ? material_index(*f.get("material"),
                                                          f.pointer_to("material"), object.name)
                                         : default_material_;

        if (type == "sphere") {
            object.kind = ShapeKind::sphere;
            const glm::vec3 center = f.vec3("center", glm::vec3(0.0f));
            const float radius = float(f.number("radius", 1.0, 0.0, 1e12));
            if (!(radius > 0)) f.fail(f.pointer_to("radius"), "must be > 0");
            if (transform.scale.x != transform.scale.y || transform.scale.y != transform.scale.z)
                f.fail(f.pointer_to("transform") + "/scale", "a sphere takes a uniform scale only");
            object.sphere = {transform.point(center), radius * transform.scale.x};
            object.translation = object.sphere.center; // an anchored grid follows the centre
        } else if (type == "plane") {
            const glm::vec3 point = f.vec3("point", glm::vec3(0.0f));
            glm::vec3 normal = f.vec3("normal", glm::vec3(0, 1, 0));
            if (!(glm::length(normal) > 0)) f.fail(f.pointer_to("normal"), "must not be zero");
            const glm::vec2 size = f.positive_vec2("size", glm::vec2(10.0f));
            object.mesh = make_plane(point, glm::normalize(normal), size);
            object.translation = transform.point(point);
        } else if (type == "box") {
            const glm::vec3 center = f.vec3("center", glm::vec3(0.0f));
            const glm::vec3 size = f.vec3("size", glm::vec3(1.0f));
            if (!(size.x > 0 && size.y > 0 && size.z > 0))
                f.fail(f.pointer_to("size"), "all sizes must be > 0");
            object.mesh = make_box(center, size);
            object.translation = transform.point(center);
        } else if (type == "cylinder") {
            CylinderShape c;
            c.center = f.vec3("center", c.center);
            c.axis = f.vec3("axis", c.axis);
            if (!(glm::length(c.axis) > 0)) f.fail(f.pointer_to("axis"), "must not be zero");
            c.height = float(f.number("height", 1.0, 0.0, 1e12));
            if (!(c.height > 0)) f.fail(f.pointer_to("height"), "must be > 0");
            c.bottom_radius = float(f.number("radius", 0.5, 0.0, 1e12));
            c.top_radius = float(f.number("top_radius", c.bottom_radius, 0.0, 1e12));
            if (!(c.bottom_radius > 0 || c.top_radius > 0))
                f.fail(f.pointer_to(f.has("top_radius") ? "top_radius" : "radius"),
                       "radius and top_radius cannot both be 0");
            c.segments = f.integer("segments", c.segments, 3, 4096);
            c.caps = f.boolean("caps", c.caps);
            object.mesh = make_cylinder(c);
            object.translation = transform.point(c.center);
            object.terminator_offset = kMeshTerminatorOffset; // its side is smooth
        } else if (type == "mesh") {
            const std::string relative = f.required_string("file");
            check_path_text(relative, f.pointer_to("file"));
            const std::filesystem::path path = base_dir_ / relative;
            object.terminator_offset =
                float(f.number("terminator_offset", kMeshTerminatorOffset, 0.0, 1.0));
            // By default an edge is shaded as a crease where the object's outline draws one.
            const float smooth_angle = float(f.number(
                "smooth_angle", scene_.styles[object.style].outline.crease_degrees, 0.0, 180.0));
            fit = f.boolean("fit", false);
            ObjMesh obj = load_obj(path, {.fit_unit_box = fit, .smooth_angle = smooth_angle});
            for (std::string& w : obj.warnings) warnings_.push_back(std::move(w));
            object.mesh = std::move(obj.mesh);
            if (!names_material && !obj.materials.empty()) {
                const std::uint32_t first = std::uint32_t(scene_.materials.size());
                for (std::size_t i = 0; i < obj.materials.size(); ++i) {
                    Material& m = obj.materials[i];
                    const std::string owner = path.string() + ": material " + quote(m.name);
                    const ObjMaterialFiles& files = obj.material_files[i];
                    if (!files.diffuse.empty()) {
                        m.diffuse_texture =
                            add_texture(files.diffuse, TextureFilter::mipmap, owner);
                        if (m.diffuse_texture == kNoTexture) m.diffuse = kMissingTextureColor;
                    }
                    if (!files.cutout.empty())
                        m.cutout = add_texture(files.cutout, TextureFilter::coverage, owner);
                    add_material(std::move(m));
                }
                for (std::uint32_t& m : object.mesh.materials) m += first;
            } else {
                object.mesh.materials.clear();
            }
        } else {
            f.fail(f.pointer_to("type"), "unknown object type " + quote(type) +
                                             " (expected mesh, sphere, plane, box or cylinder)");
        }
        f.finish();

        if (fit) {
            fit_model(object.mesh, transform);
        } else if (object.kind == ShapeKind::mesh) {
            for (glm::vec3& p : object.mesh.positions) p = transform.point(p);
            for (glm::vec3& n : object.mesh.normals) n = transform.normal(n);
        }
        check_world_extent(object, pointer);
        scene_.objects.push_back(std::move(object));
    }

    /// A mesh with "fit": its points, read about the centre of their box and scaled to a
    /// largest side of 1 in double precision, are turned by the transform's rotation, set with
    /// the base of their box centred on the origin at a largest side of 1 again, and only then
    /// scaled and moved: placed as 'inkgrid render model.obj' places a model, whatever its
    /// units or place in its file.
    static void fit_model(Mesh& mesh, const Transform& transform) {
        glm::dvec3 low(std::numeric_limits<double>::infinity()), high(-low);
        for (glm::vec3& p : mesh.positions) {
            p = transform.rotation * p;
            low = glm::min(low, glm::dvec3(p));
            high = glm::max(high, glm::dvec3(p));
        }
        const glm::dvec3 size = high - low;
        // Never 0: the OBJ loader refuses a mesh without a triangle of some area.
        const double scale = 1.0 / std::max({size.x, size.y, size.z});
        const glm::dvec3 base((low.x + high.x) * 0.5, low.y, (low.z + high.z) * 0.5);
        for (glm::vec3& p : mesh.positions)
            p = transform.scale * glm::vec3((glm::dvec3(p) - base) * scale) + transform.translation;
        for (glm::vec3& n : mesh.normals)
            n = glm::normalize(transform.rotation * n / transform.scale);
    }

    /// Every file value is in range, but sizes, scales and translations multiply: what Embree
    /// receives must be finite and within limits::kMaxCoordinate (it silently drops geometry
    /// beyond about 1.8e18).
    void check_world_extent(const Object& object, const std::string& pointer) const {
        const auto inside = [](glm::vec3 p, float margin) {
            for (int i = 0; i < 3; ++i)
                if (!(std::abs(double(p[i])) + margin <= limits::kMaxCoordinate)) return false;
            return true;
        };
        const char* problem = "reaches beyond 1e15 from the origin in world space (check its "
                              "size, scale and translation)";
        if (object.kind == ShapeKind::sphere) {
            if (!(object.sphere.radius > 0) || !inside(object.sphere.center, object.sphere.radius))
                throw InputError(file_, pointer,
                                 object.sphere.radius > 0 ? problem
                                                          : "the scaled radius is not > 0");
            return;
        }
        for (const glm::vec3& p : object.mesh.positions)
            if (!inside(p, 0.0f)) throw InputError(file_, pointer, problem);
    }

    static Mesh make_plane(glm::vec3 point, glm::vec3 normal, glm::vec2 size) {
        // size[0] and u run along t1, size[1] and v along t2: for a floor (normal +y) that is +x
        // and -z (away from a camera looking down -z), for a wall facing +z it is +x and +y.
        const glm::vec3 reference =
            std::abs(normal.y) < 0.999f ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, -1);
        const glm::vec3 t1 = glm::normalize(glm::cross(reference, normal)) * (0.5f * size.x);
        const glm::vec3 t2 = glm::normalize(glm::cross(normal, t1)) * (0.5f * size.y);
        Mesh mesh;
        mesh.positions = {point - t1 - t2, point + t1 - t2, point + t1 + t2, point - t1 + t2};
        mesh.normals.assign(4, normal);
        mesh.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
        return mesh;
    }

    static Mesh make_box(glm::vec3 center, glm::vec3 size) {
        Mesh mesh;
        const glm::vec3 h = 0.5f * size;
        for (int axis = 0; axis < 3; ++axis)
            for (int sign = -1; sign <= 1; sign += 2) {
                glm::vec3 n(0.0f);
                n[axis] = float(sign);
                const int a = (axis + 1) % 3, b = (axis + 2) % 3;
                const std::uint32_t base = std::uint32_t(mesh.positions.size());
                for (int corner = 0; corner < 4; ++corner) {
                    glm::vec3 p = n * h;
                    p[a] = ((corner == 1 || corner == 2) ? 1.0f : -1.0f) * h[a];
                    p[b] = (corner >= 2 ? 1.0f : -1.0f) * h[b] * float(sign);
                    mesh.positions.push_back(center + p);
                    mesh.normals.push_back(n);
                    mesh.uvs.emplace_back(corner == 1 || corner == 2 ? 1.0f : 0.0f,
                                          corner >= 2 ? 1.0f : 0.0f);
                }
                mesh.triangles.push_back({base, base + 1, base + 2});
                mesh.triangles.push_back({base, base + 2, base + 3});
            }
        return mesh;
    }

    std::string file_;
    std::filesystem::path base_dir_;
    LoadOptions options_;
    TextureBudget texture_budget_{options_.texture_budget_mb, 0.0};
    Scene scene_;
    std::vector<std::string> warnings_;
    std::map<std::string, std::uint32_t> material_names_;
    std::map<std::string, std::uint32_t> style_names_;
    std::uint32_t default_material_ = 0;
    std::uint32_t default_style_ = 0;
    Outline outline_defaults_; ///< the scene's "outline" block, which styles start from
};

} // namespace

std::optional<std::string> image_settings_problem(const ImageSettings& image) {
    if (image.width < 1 || image.height < 1 || image.width > limits::kMaxImageSide ||
        image.height > limits::kMaxImageSide)
        return "width and height must be from 1 to " + std::to_string(limits::kMaxImageSide);
    if (static_cast<long long>(image.width) * image.height > limits::kMaxImagePixels)
        return "width x height must be at most 8192 x 8192 pixels (" + std::to_string(image.width) +
               " x " + std::to_string(image.height) + " is " +
               std::to_string(static_cast<long long>(image.width) * image.height) + ")";
    if (image.spp < 1 || image.spp > limits::kMaxSpp)
        return "spp must be from 1 to " + std::to_string(limits::kMaxSpp);
    if (double(image.width) * image.height * image.spp > limits::kMaxSamples)
        return "width x height x spp must be at most 10 billion samples (" +
               std::to_string(image.width) + " x " + std::to_string(image.height) + " x " +
               std::to_string(image.spp) + " is " +
               std::to_string(static_cast<long long>(image.width) * image.height * image.spp) + ")";
    return std::nullopt;
}

LoadedScene parse_scene(std::string_view text, const std::string& file,
                        const std::filesystem::path& base_dir, const LoadOptions& options) {
    return read_scene(parse_json_document(text, file), file, base_dir, options);
}

LoadedScene read_scene(const nlohmann::json& root, const std::string& file,
                       const std::filesystem::path& base_dir, const LoadOptions& options) {
    return SceneReader(file, base_dir, options).read(root);
}

LoadedScene load_scene_from_standard_input(const LoadOptions& options) {
    const std::string text = read_standard_input(limits::kMaxSceneFileBytes);
    return parse_scene(text, kStandardInputName, "", options);
}

LoadedScene load_scene(const std::filesystem::path& path, const LoadOptions& options) {
    const std::string text = read_input_file(path, limits::kMaxSceneFileBytes);
    return parse_scene(text, path.string(), path.parent_path(), options);
}

LoadedScene load_default_scene(const LoadOptions& options) {
    return parse_scene(default_scene_json(), kDefaultSceneName, default_scene_dir(), options);
}

} // namespace inkgrid
