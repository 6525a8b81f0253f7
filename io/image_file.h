// Writing images through OpenImageIO, atomically: a failed write never leaves a broken file over
// a good one.
#pragma once

#include "renderer/image.h"

#include <filesystem>
#include <functional>
#include <span>
#include <string>

namespace inkgrid {

/// What the values of an image mean, which decides their encoding in 8- and 16-bit files.
enum class ImageKind {
    color,  ///< linear RGB: sRGB-encoded in .png/.jpg/.tif, linear half floats in .exr
    data,   ///< 0..1 values stored as they are (float in .exr)
    normal, ///< -1..1 vectors: stored as 0.5 n + 0.5 in integer files
    depth,  ///< distances: divided by the largest in integer files
    /// linear RGB premultiplied by the fourth channel, its coverage (transparent_image()):
    /// unassociated alpha and sRGB-encoded colour in .png/.tif, premultiplied half floats in
    /// .exr, as each format's readers expect; .jpg has no alpha channel and is refused
    color_alpha,
};

/// Throws InputError unless `path` has a supported extension (.png .jpg .jpeg .tif .tiff .exr)
/// and its folder exists and is writable. Call before a long render. `with_alpha`: the image
/// will be ImageKind::color_alpha, which a .jpg cannot hold.
void check_output_path(const std::filesystem::path& path, bool with_alpha = false);

/// Writes `image` to `path` (format from the extension) via a temporary file in the same folder
/// that is renamed into place. Throws InputError (WriteError when the file system fails).
void write_image(const std::filesystem::path& path, const Image& image, ImageKind kind);

/// One image for write_images().
struct ImageToWrite {
    std::filesystem::path path;
    const Image* image;
    ImageKind kind;
};

/// Writes every image as write_image() does, and all or none: if one cannot be written, every
/// path keeps what it held (FileBatch). `before_commit`, if given, runs once every file is
/// written and none yet in place (the image for standard output): if it throws, none is.
void write_images(std::span<const ImageToWrite> images,
                  const std::function<void()>& before_commit = {});

/// How messages name standard output.
inline constexpr const char* kStandardOutputName = "<stdout>";

/// Throws InputError unless `format` (png, jpg, jpeg or exr, any case; not TIFF, which libtiff
/// writes to files only) can go to standard output, and hold an alpha channel if `with_alpha`.
void check_standard_output_format(const std::string& format, bool with_alpha = false);

/// Writes `image` to standard output as a `format` file, as write_image() encodes it: for
/// scripts that pipe the picture on. Throws InputError for a format it cannot take, WriteError
/// when the write fails (a reader that has closed the pipe).
void write_image_to_standard_output(const std::string& format, const Image& image, ImageKind kind);

/// Reads an image file as linear float (sRGB-decoded for 8/16-bit files). Throws InputError.
Image read_image(const std::filesystem::path& path);

} // namespace inkgrid
