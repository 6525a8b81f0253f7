#include "io/model_scene.h"

#include "hatch/pattern.h"
#include "io/input_error.h"
#include "io/input_file.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <nlohmann/json.hpp>

namespace inkgrid {

namespace {

/// Everything but the camera, for a model whose largest side is 1 with its base centred on the
/// origin: the hatching's gaps are sized for that, as in assets/scenes/bunny.json. The floor lies
/// a thousandth below the base, so that a flat model (a sheet, a plate's underside) does not
/// share its plane and flicker into it; its far edge draws no line.
constexpr const char* kModelScene = R"({
  "image": { "width": 800, "height": 600, "spp": 4 },
  "outline": { "width": 2 },
  "ambient": [0.05, 0.05, 0.05],
  "lights": [
    { "type": "point", "position": [-2.5, 4.0, 3.0], "intensity": 0.95 },
    { "type": "point", "position": [3.0, 1.5, 2.0], "intensity": 0.2 }
  ],
  "materials": {
    "model": { "diffuse": [0.85, 0.85, 0.85], "specular": [0.15, 0.15, 0.15], "shininess": 24 },
    "paper": { "diffuse": [0.93, 0.91, 0.86] }
  },
  "styles": {
    "model": { "pattern": "crosshatch", "gap": 0.018, "width": 0.0085, "k": 3 },
    "floor": { "pattern": "lines-u", "gap": 0.035, "width": 0.016, "k": 3,
               "grid": { "rotate": [0, 30, 0] } }
  },
  "objects": [
    { "name": "model", "type": "mesh", "style": "model" },
    { "name": "floor", "type": "plane", "point": [0, -0.001, 0], "size": [40, 40],
      "material": "paper", "style": "floor", "outline": { "silhouette": false } }
  ]
})";

/// The camera's vertical field of view.
constexpr float kFovDegrees = 30.0f;

/// The model's rotation (scene-file "rotate", degrees about x, then y, then z) that turns each
/// axis it may have up to +y. A "z" up model's front, -y as in Blender, comes to face +z.
struct UpAxis {
    const char* name;
    double rotate[3];
};
constexpr UpAxis kUpAxes[] = {{"y", {0, 0, 0}},    {"z", {-90, 0, 0}}, {"x", {0, 0, 90}},
                              {"-y", {180, 0, 0}}, {"-z", {90, 0, 0}}, {"-x", {0, 0, -90}}};

const UpAxis* up_axis(const std::string& name) {
    for (const UpAxis& axis : kUpAxes)
        if (name == axis.name) return &axis;
    return nullptr;
}
/// The model's box fills at most this fraction of the picture's height and width.
constexpr double kFill = 0.85;

/// The model's box in world space.
struct Bounds {
    glm::dvec3 low{std::numeric_limits<double>::infinity()};
    glm::dvec3 high{-std::numeric_limits<double>::infinity()};
};

Bounds bounds_of(const Mesh& mesh) {
    Bounds b;
    for (const glm::vec3& p : mesh.positions) {
        b.low = glm::min(b.low, glm::dvec3(p));
        b.high = glm::max(b.high, glm::dvec3(p));
    }
    return b;
}

/// The model scene as load_model_scene() reads it, its camera and lights not yet placed: the
/// model in `file`, which stays in the file's own coordinates until the loader fits it. As
/// nlohmann::json to read, as ordered_json to write with its keys in the template's order.
template <class Json>
Json model_json(const std::string& file, const ModelView& view) {
    Json scene = Json::parse(kModelScene);
    Json& model = scene["objects"][0];
    model["file"] = file;
    // The model's creases are inked at this angle, and so shaded (a mesh's smooth_angle follows
    // its crease_angle); the floor has none.
    model["outline"] = {{"crease_angle", view.smooth_angle_degrees}};
    if (!view.floor) scene["objects"].erase(1);
    const double* rotate = up_axis(view.up)->rotate;
    model["transform"]["rotate"] = {rotate[0], rotate[1], rotate[2]};
    model["fit"] = true; // in double precision, before the rounding to float
    return scene;
}

/// A float as the double of its shortest decimal form, which JSON prints as that form ("0.1",
/// not "0.10000000149011612") and which reads back as the same float.
double shortest(float value) {
    char text[32];
    const auto end = std::to_chars(text, text + sizeof text, value).ptr;
    double result = 0.0;
    std::from_chars(text, end, result);
    return result;
}

nlohmann::ordered_json vector_json(glm::vec3 v) {
    return {shortest(v.x), shortest(v.y), shortest(v.z)};
}

/// The path of `file` as a scene file in `scene_file`'s folder names it: relative, so that the
/// two can move together, unless they have no folder in common but the root.
std::string path_from(const std::filesystem::path& file, const std::filesystem::path& scene_file) {
    const std::filesystem::path target = std::filesystem::absolute(file).lexically_normal();
    const std::filesystem::path folder =
        std::filesystem::absolute(scene_file).lexically_normal().parent_path();
    const auto first_below_root = [](const std::filesystem::path& p) {
        auto part = p.begin();
        return part == p.end() || ++part == p.end() ? std::filesystem::path() : *part;
    };
    if (first_below_root(target) != first_below_root(folder)) return target.generic_string();
    const std::filesystem::path relative = target.lexically_relative(folder);
    return (relative.empty() ? target : relative).generic_string();
}

/// JSON as a person would write it: two spaces an indent, and an array of numbers on one line.
std::string readable(const nlohmann::ordered_json& json) {
    const std::string text = json.dump(2);
    std::string out;
    bool in_string = false; // a path may hold "[1,2]" too
    for (std::size_t i = 0; i < text.size();) {
        if (in_string && text[i] == '\\') { // an escape, and what it escapes
            out.append(text, i, 2);
            i += 2;
            continue;
        }
        if (text[i] == '"') in_string = !in_string;
        const std::size_t end = text.find(']', i);
        if (!in_string && text[i] == '[' && end != std::string::npos &&
            text.find_first_not_of("0123456789.-+e, \n", i + 1) == end) {
            // The array's numbers, without the line breaks and indents between them.
            out += '[';
            for (std::size_t k = i + 1; k < end; ++k)
                if (text[k] == ',')
                    out += ", ";
                else if (text[k] != ' ' && text[k] != '\n')
                    out += text[k];
            out += ']';
            i = end + 1;
        } else {
            out += text[i++];
        }
    }
    return out + "\n";
}

} // namespace

std::string model_scene_text(const std::filesystem::path& model, const ModelView& view,
                             const Scene& scene, const std::filesystem::path& scene_file) {
    nlohmann::ordered_json json;
    const Camera& c = scene.camera;
    json["camera"] = {{"position", vector_json(c.position)},
                      {"look_at", vector_json(c.look_at)},
                      {"up", vector_json(c.up)},
                      {"fov", shortest(c.fov_degrees)}};
    if (c.projection == Projection::orthographic) {
        json["camera"]["projection"] = "orthographic";
        json["camera"]["height"] = shortest(c.view_height);
    }
    const auto drawn = model_json<nlohmann::ordered_json>(path_from(model, scene_file), view);
    for (const auto& [key, value] : drawn.items()) json[key] = value;
    json["image"] = {
        {"width", scene.image.width}, {"height", scene.image.height}, {"spp", scene.image.spp}};
    // The lines' width is relative to the height the scene asks for, which now is the height
    // drawn: the same width in pixels, by the same product the renderer takes.
    const int reference = scene.outline.reference_height;
    if (reference > 0)
        json["outline"]["width"] = shortest(json["outline"]["width"].get<float>() *
                                            (float(scene.image.height) / float(reference)));
    if (view.up == ModelView{}.up) json["objects"][0].erase("transform");
    for (std::size_t i = 0; i < scene.lights.size(); ++i)
        json["lights"][i]["position"] = vector_json(scene.lights[i].position);
    const Object& fitted = scene.objects.front();
    json["styles"]["model"]["pattern"] = hatch::to_column(scene.styles[fitted.style].hatch.pattern);
    // Without MTL materials the model is drawn in "model"; a "material" key would ignore them.
    if (fitted.mesh.materials.empty()) json["objects"][0]["material"] = "model";
    for (std::size_t i = 0; i < scene.objects.size(); ++i)
        if (!scene.styles[scene.objects[i].style].outline.enabled)
            json["objects"][i]["outline"]["enabled"] = false;
    try {
        return readable(json);
    } catch (const nlohmann::json::type_error&) { // what dump() says of a string not UTF-8
        throw InputError(scene_file.string(), "",
                         "cannot name the model: its path is not UTF-8, which a scene file must "
                         "be (rename its file or folder)");
    }
}

std::optional<std::string> model_view_problem(const ModelView& view) {
    if (!up_axis(view.up))
        return "unknown up axis \"" + view.up + "\" (expected y, z, x, -y, -z or -x)";
    if (!std::isfinite(view.azimuth_degrees))
        return "the azimuth must be a finite number of degrees";
    if (!(std::abs(view.elevation_degrees) <= 89.0))
        return "the elevation must be from -89 to 89 degrees";
    if (view.floor && view.elevation_degrees < 0.0)
        return "a negative elevation puts the camera under the floor (without one, --no-floor, "
               "the model can be seen from below)";
    if (!(view.smooth_angle_degrees >= 0.0 && view.smooth_angle_degrees <= 180.0))
        return "the smooth angle must be from 0 to 180 degrees";
    return std::nullopt;
}

namespace {

/// Where one view's camera stands to frame the model whole, before the views of a sheet agree on
/// one scale.
struct Framing {
    glm::dvec3 centre, towards_camera;
    double distance = 0.0;    ///< perspective: from the box's centre
    double half_height = 0.0; ///< orthographic: half the view's height
    double front = 0.0;       ///< how far the box reaches towards the camera from its centre
};

Framing framing_of(const Scene& scene, const ModelView& view) {
    if (const auto problem = model_view_problem(view)) throw std::invalid_argument(*problem);
    const Bounds box = bounds_of(scene.objects.front().mesh);
    Framing f;
    f.centre = (box.low + box.high) * 0.5;
    const double azimuth = glm::radians(view.azimuth_degrees);
    const double elevation = glm::radians(view.elevation_degrees);
    f.towards_camera = glm::dvec3(std::sin(azimuth) * std::cos(elevation), std::sin(elevation),
                                  std::cos(azimuth) * std::cos(elevation));
    const glm::dvec3 right = glm::normalize(glm::cross(-f.towards_camera, glm::dvec3(0, 1, 0)));
    const glm::dvec3 up = glm::cross(right, -f.towards_camera);
    const double tan_half_height = std::tan(glm::radians(0.5 * double(kFovDegrees)));
    const double tan_half_width =
        tan_half_height * double(scene.image.width) / double(scene.image.height);
    // Far enough that every corner of the box lies inside the frame with its margin: a corner q
    // (from the centre) seen from distance d lies at depth d - q.towards, and at q.up and
    // q.right off the axis. An orthographic view, whose size does not change with distance,
    // needs the same margins: every corner within kFill of its half height and half width.
    for (int i = 0; i < 8; ++i) {
        const glm::dvec3 corner(i & 1 ? box.high.x : box.low.x, i & 2 ? box.high.y : box.low.y,
                                i & 4 ? box.high.z : box.low.z);
        const glm::dvec3 q = corner - f.centre;
        const double in_front = glm::dot(q, f.towards_camera);
        const double along_up = std::abs(glm::dot(q, up));
        const double along_right = std::abs(glm::dot(q, right));
        f.distance = std::max({f.distance, in_front + along_up / (kFill * tan_half_height),
                               in_front + along_right / (kFill * tan_half_width)});
        f.front = std::max(f.front, in_front);
        f.half_height = std::max({f.half_height, along_up / kFill,
                                  along_right / kFill * tan_half_height / tan_half_width});
    }
    return f;
}

/// The camera of `view` framed as `f` says.
Camera camera_of(const Framing& f, const ModelView& view) {
    Camera camera;
    camera.fov_degrees = kFovDegrees;
    camera.look_at = glm::vec3(f.centre);
    camera.position = glm::vec3(f.centre + f.towards_camera * f.distance);
    camera.up = glm::vec3(0.0f, 1.0f, 0.0f);
    camera.projection = view.orthographic ? Projection::orthographic : Projection::perspective;
    if (!view.orthographic) return camera;
    camera.view_height = float(2.0 * f.half_height);
    // The rays leave a plane in front of the model, and high enough that the frame's lower
    // edge is above the floor (y = 0), which would otherwise cut it off below the horizon.
    double back = f.front + 1.0;
    const double elevation = glm::radians(view.elevation_degrees);
    if (view.floor && std::sin(elevation) > 1e-3)
        back = std::max(
            back, (f.half_height * std::cos(elevation) - f.centre.y) / std::sin(elevation) + 1.0);
    camera.position = glm::vec3(f.centre + f.towards_camera * back);
    return camera;
}

} // namespace

void frame_model(Scene& scene, const ModelView& view) {
    scene.camera = camera_of(framing_of(scene, view), view);
}

std::vector<Camera> frame_model_sheet(const Scene& scene, std::span<const ModelView> views) {
    std::vector<Framing> framings;
    double distance = 0.0, half_height = 0.0;
    for (const ModelView& view : views) {
        framings.push_back(framing_of(scene, view));
        distance = std::max(distance, framings.back().distance);
        half_height = std::max(half_height, framings.back().half_height);
    }
    std::vector<Camera> cameras;
    for (std::size_t i = 0; i < views.size(); ++i) {
        framings[i].distance = distance, framings[i].half_height = half_height;
        cameras.push_back(camera_of(framings[i], views[i]));
    }
    return cameras;
}

void light_model(Scene& scene, const ModelView& view) {
    // The lights turn with the camera, as a turntable's stay with its camera while the model
    // turns: the model is lit alike, from the viewer's upper left, from every side.
    const nlohmann::json lights = nlohmann::json::parse(kModelScene)["lights"];
    const double turn = glm::radians(view.azimuth_degrees - ModelView{}.azimuth_degrees);
    for (std::size_t i = 0; i < scene.lights.size(); ++i) {
        const auto& at = lights.at(i).at("position");
        const glm::dvec3 p(glm::vec3(at[0].get<float>(), at[1].get<float>(), at[2].get<float>()));
        scene.lights[i].position =
            glm::vec3(glm::dvec3(p.x * std::cos(turn) + p.z * std::sin(turn), p.y,
                                 -p.x * std::sin(turn) + p.z * std::cos(turn)));
    }
}

bool is_model_file(const std::filesystem::path& path) {
    return lower_extension(path) == ".obj";
}

LoadedScene load_model_scene(const std::filesystem::path& path, const LoadOptions& options,
                             const ModelView& view) {
    if (const auto problem = model_view_problem(view)) throw std::invalid_argument(*problem);
    // Read as it is, not as text: the path need not be UTF-8, as JSON text must.
    LoadedScene loaded =
        read_scene(model_json<nlohmann::json>(path.string(), view), path.string(), "", options);
    Object& fitted = loaded.scene.objects.front();
    // The model keeps its MTL materials when it has any; a mesh without them is drawn in "model"
    // rather than the default grey, which is darker.
    if (fitted.mesh.materials.empty()) {
        const auto& materials = loaded.scene.materials;
        const auto grey = std::find_if(materials.begin(), materials.end(),
                                       [](const Material& m) { return m.name == "model"; });
        fitted.material = std::uint32_t(grey - materials.begin());
    }

    light_model(loaded.scene, view);
    frame_model(loaded.scene, view);
    return loaded;
}

} // namespace inkgrid
