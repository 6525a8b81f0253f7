// Reading outline settings from scene JSON: a scene-wide block of defaults, and overrides in
// styles and objects that change only the keys they name.
#pragma once

#include "io/json_fields.h"
#include "renderer/scene.h"

#include <string>

namespace inkgrid {

/// `base` with the outline keys of `value` applied: an object of keys, or true / false to switch
/// the inherited outline on or off. An object turns the outline on unless it says
/// "enabled": false. Throws InputError.
Outline read_outline(const Json& value, const std::string& pointer, const std::string& file,
                     const Outline& base);

/// The scene's top-level "outline": the defaults for every style, plus how lines are searched
/// for (probes, rings, depth_threshold), which only this block may set.
void read_scene_outline(const Json& value, const std::string& pointer, const std::string& file,
                        Outline& defaults, OutlineSettings& settings);

} // namespace inkgrid
