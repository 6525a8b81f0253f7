// A scene made for one model file, so that 'inkgrid render model.obj' needs no scene file.
#pragma once

#include "io/scene_loader.h"

#include <filesystem>

namespace inkgrid {

/// The model, scaled so that its largest side is 1 and its base centred on a floor at the
/// origin (y up, as OBJ files are), framed whole by a camera in front, to the right and above,
/// lit by a key light from the upper left and a faint fill, crosshatched with ink outlines on a
/// line-hatched floor. Its MTL materials are used; without them it is a light grey. The same
/// picture whatever the model's units or position. `path` is taken from the current folder.
/// Throws InputError naming the file, as load_scene() does for its OBJ files.
LoadedScene load_model_scene(const std::filesystem::path& path, const LoadOptions& options = {});

/// Points the camera of a scene from load_model_scene() at its model again, framed whole for the
/// scene's image size as it is now: for a width and height other than the scene's.
void frame_model(Scene& scene);

/// Whether `path` names a model file (.obj) rather than a scene file.
bool is_model_file(const std::filesystem::path& path);

} // namespace inkgrid
