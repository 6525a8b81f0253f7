// Scene files: JSON (see docs/scene-format.md) into a plain Scene in world space.
#pragma once

#include "io/input_limits.h"
#include "renderer/scene.h"

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace inkgrid {

struct LoadedScene {
    Scene scene;
    std::vector<std::string> warnings; ///< one line each, for the user
};

/// What to do with a texture file that does not exist.
enum class MissingTexture {
    error,   ///< stop with an InputError naming the material and the path
    magenta, ///< warn, and draw the material in flat magenta instead
};

struct LoadOptions {
    MissingTexture missing_texture = MissingTexture::error;
    /// Largest decoded size of the scene's textures together, MB (see
    /// limits::kDefaultTextureBudgetMB).
    std::size_t texture_budget_mb = limits::kDefaultTextureBudgetMB;
};

/// Loads a scene file. Paths inside it are relative to its folder. Throws InputError.
LoadedScene load_scene(const std::filesystem::path& path, const LoadOptions& options = {});

/// Loads a scene from standard input, named kStandardInputName in messages. Paths inside it are
/// relative to the current folder. Throws InputError.
LoadedScene load_scene_from_standard_input(const LoadOptions& options = {});

/// Parses scene JSON text. `file` names it in messages; `base_dir` resolves relative paths.
LoadedScene parse_scene(std::string_view text, const std::string& file,
                        const std::filesystem::path& base_dir, const LoadOptions& options = {});

/// The same for a scene already parsed, or made in code: its strings are taken as bytes, so a
/// path from the command line need not be UTF-8, as the text of a scene file must.
LoadedScene read_scene(const nlohmann::json& root, const std::string& file,
                       const std::filesystem::path& base_dir, const LoadOptions& options = {});

/// What is wrong with a resolution and sample count (sides, pixels, spp, total samples; see
/// io/input_limits.h), or nothing. For the scene's "image" and the command line's overrides.
std::optional<std::string> image_settings_problem(const ImageSettings& image);

/// The built-in default scene (the report's kitchen), as JSON text.
std::string_view default_scene_json();

/// Where the built-in scene's files (textures) are: the source tree's or the installed
/// assets/scenes.
std::filesystem::path default_scene_dir();

/// How messages name the built-in default scene.
inline constexpr const char* kDefaultSceneName = "<built-in kitchen scene>";

/// The built-in default scene, parsed.
LoadedScene load_default_scene(const LoadOptions& options = {});

} // namespace inkgrid
