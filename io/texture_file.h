// Texture files: which formats inkgrid reads, and whether a file is one it can afford (decided
// from its header, before any pixel is decoded) and, for the TextureSystem, can decode.
#pragma once

#include "renderer/scene.h"

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

namespace inkgrid {

/// Why a file cannot be a texture.
struct TextureProblem {
    bool missing = false; ///< the file does not exist (the one problem --missing-texture covers)
    std::string what;     ///< "no such file", "unsupported texture format ...", ...
};

/// The memory a scene's textures may take together; each texture that passes the checks is
/// charged to it.
struct TextureBudget {
    std::size_t megabytes = 0;
    double used_bytes = 0; ///< by the textures checked so far
};

/// The texture formats, by extension, for messages: ".png, .jpg, ...".
std::string texture_extension_list();

/// Checks `path` as a texture: a plain file whose extension is one of texture_extension_list(),
/// opened by that format's reader only (never by another reader that happens to accept the
/// bytes), with one 2D image of 1 to 4 channels whose decoded size (float texels, plus the
/// summed-area table for `TextureFilter::sat`) fits in what is left of `budget`. For
/// `TextureFilter::oiio`, whose TextureSystem reads the file during the render, every pixel is
/// then decoded, a band at a time, so that a truncated file or a texel that is not finite is
/// found before the render; the other filters' files are decoded whole before the render
/// (decoded_before_render()), which finds the same problems, and are decoded once. A texture
/// that passes is charged to `budget`.
std::optional<TextureProblem> texture_file_problem(const std::filesystem::path& path,
                                                   TextureFilter filter, TextureBudget& budget);

/// Sets OpenImageIO's process-wide reading options: a file is read only by the reader its
/// extension names (try_all_readers 0), within OpenImageIO's own size limits. Idempotent.
void configure_image_reading();

} // namespace inkgrid
