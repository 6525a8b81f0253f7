// A scene made for one model file, so that 'inkgrid render model.obj' needs no scene file.
#pragma once

#include "io/scene_loader.h"
#include "io/vertex_normals.h"

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace inkgrid {

/// How a model file is set up and seen.
struct ModelView {
    /// The model's axis that points up: "y" (OBJ's convention, the default), "z" (CAD and many
    /// scans), "x", or one of them with a minus sign for a model upside down.
    std::string up = "y";
    /// Where the camera is: this many degrees round from the model's front (+z, or -y for a "z"
    /// up model) to the viewer's right (towards +x), and this many above it.
    double azimuth_degrees = 30.0, elevation_degrees = 20.0;
    /// Whether the model stands on a floor, which catches its shadow. Without one the model is
    /// drawn on the scene's background alone (with --transparent: on a transparent one), and may be
    /// seen from below.
    bool floor = true;
    /// Where the file gives no normals: facets meeting at more than this many degrees are shaded
    /// as a crease, gentler edges smooth (the mesh's `smooth_angle`, 0 to 180).
    double smooth_angle_degrees = kDefaultSmoothAngle;
    /// Seen with parallel rays (an orthographic camera), as in a technical drawing.
    bool orthographic = false;
};

/// What is wrong with a view (an unknown axis, an elevation outside -89 to 89 degrees or below 0
/// with a floor, an azimuth that is not finite, a smooth angle outside 0 to 180), or nothing.
std::optional<std::string> model_view_problem(const ModelView& view);

/// The model, turned so that `view.up` points up, scaled so that its largest side is 1 and its
/// base centred on a floor at the origin (unless `view.floor` is false), framed whole by a camera
/// placed as `view` says, lit by a key light from the viewer's upper left and a faint fill (both
/// turning with the camera), crosshatched with ink outlines on a line-hatched floor. Its MTL
/// materials are used; without them it is a light grey. The same picture whatever the model's
/// units or position. `path` is taken from the current folder.
/// Throws InputError naming the file, as load_scene() does for its OBJ files, and
/// std::invalid_argument for a view with a problem (model_view_problem()).
LoadedScene load_model_scene(const std::filesystem::path& path, const LoadOptions& options = {},
                             const ModelView& view = {});

/// Points the camera of a scene from load_model_scene() at its model again, framed whole for the
/// scene's image size as it is now: for a width and height other than the scene's.
void frame_model(Scene& scene, const ModelView& view = {});

/// The text of a scene file that draws what `scene` draws: a scene from load_model_scene() of
/// `model` with `view`, after any changes to its image size and samples, its camera (framed
/// again, frame_model()), the model's pattern and the styles' outlines. For a user to edit:
/// numbers are written in their shortest exact form, and the model is named from the folder of
/// `scene_file`, where the text is to be written (by its absolute path when no relative path
/// leads there). Rendered, it gives the same image, to the bit.
std::string model_scene_text(const std::filesystem::path& model, const ModelView& view,
                             const Scene& scene, const std::filesystem::path& scene_file);

/// The cameras of a model sheet, one for each of `views` of a scene from load_model_scene():
/// each framed as frame_model() frames it, but all at the distance (seen orthographically: the
/// view's height) of the view that needs the most, so that the model is drawn at one scale in
/// every panel. One view is framed as frame_model() frames it.
std::vector<Camera> frame_model_sheet(const Scene& scene, std::span<const ModelView> views);

/// Places the lights of a scene from load_model_scene() for `view`: they turn with the camera.
void light_model(Scene& scene, const ModelView& view);

/// Whether `path` names a model file (.obj) rather than a scene file.
bool is_model_file(const std::filesystem::path& path);

} // namespace inkgrid
