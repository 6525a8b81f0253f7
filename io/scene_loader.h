// Scene files: JSON (see docs/scene-format.md) into a plain Scene in world space.
#pragma once

#include "renderer/scene.h"

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace inkgrid {

struct LoadedScene {
    Scene scene;
    std::vector<std::string> warnings; ///< one line each, for the user
};

/// Loads a scene file. Paths inside it are relative to its folder. Throws InputError.
LoadedScene load_scene(const std::filesystem::path& path);

/// Parses scene JSON text. `file` names it in messages; `base_dir` resolves relative paths.
LoadedScene parse_scene(std::string_view text, const std::string& file,
                        const std::filesystem::path& base_dir);

/// The built-in default scene (the report's kitchen), as JSON text.
std::string_view default_scene_json();

/// Where the built-in scene's files (textures) are: the source tree's or the installed
/// assets/scenes.
std::filesystem::path default_scene_dir();

/// The built-in default scene, parsed.
LoadedScene load_default_scene();

} // namespace inkgrid
