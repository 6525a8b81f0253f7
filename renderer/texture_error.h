// A texture file found unreadable while the renderer loads it: bad input, as the scene loader's
// errors are, found later only because the renderer decodes the file once, not twice.
#pragma once

#include "renderer/scene.h"

#include <stdexcept>
#include <string>

namespace inkgrid {

class TextureFileError : public std::runtime_error {
  public:
    /// "SOURCE: texture PATH: PROBLEM", or without "SOURCE: " for a texture no file asked for.
    TextureFileError(const Texture& texture, const std::string& problem)
        : std::runtime_error((texture.source.empty() ? "" : texture.source + ": ") + "texture " +
                             texture.path + ": " + problem) {}
};

} // namespace inkgrid
