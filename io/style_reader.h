// Reading a style (pattern, grid and colours) from scene JSON.
#pragma once

#include "io/json_fields.h"
#include "renderer/scene.h"

#include <string>

namespace inkgrid {

/// Reads one style object at `pointer` of `file`; its outline starts from `outline_defaults`.
/// Throws InputError.
Style read_style(const Json& value, const std::string& pointer, const std::string& file,
                 const Outline& outline_defaults);

/// The names a pattern may be given by, for messages: "phong, crosshatch, ...".
std::string pattern_name_list();

} // namespace inkgrid
