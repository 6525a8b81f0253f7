#include "io/image_file.h"

#include "io/input_error.h"
#include "io/input_file.h"
#include "io/output_file.h"
#include "io/srgb8.h"
#include "io/texture_file.h"

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

namespace inkgrid {

namespace OIIO = OIIO_NAMESPACE;

namespace {

/// The largest finite half float.
constexpr float kLargestHalf = 65504.0f;

struct Format {
    const char* name; ///< OpenImageIO's format name
    OIIO::TypeDesc color_type, data_type;
    bool integer; ///< stores integers: colours are sRGB-encoded, data clamped to 0..1
};

Format format_of(const std::filesystem::path& path) {
    const std::string ext = lower_extension(path);
    if (ext == ".png") return {"png", OIIO::TypeDesc::UINT8, OIIO::TypeDesc::UINT8, true};
    if (ext == ".jpg" || ext == ".jpeg")
        return {"jpeg", OIIO::TypeDesc::UINT8, OIIO::TypeDesc::UINT8, true};
    if (ext == ".tif" || ext == ".tiff")
        return {"tiff", OIIO::TypeDesc::UINT16, OIIO::TypeDesc::UINT16, true};
    if (ext == ".exr") return {"openexr", OIIO::TypeDesc::HALF, OIIO::TypeDesc::FLOAT, false};
    throw InputError(path.string(), "",
                     "unsupported image format \"" + ext + "\" (use .png, .jpg, .tif or .exr)");
}

} // namespace

void check_output_path(const std::filesystem::path& path) {
    check_writable_file(path);
    format_of(path);
}

namespace {

/// `image` in `format`, the one `path` names, ready for OpenImageIO to write; 8-bit sRGB codes
/// are kept in `codes`, which must outlive the result. Throws InputError naming `path`.
OIIO::ImageBuf encode_image(const std::filesystem::path& path, const Format& format,
                            const Image& image, ImageKind kind, std::vector<std::uint8_t>& codes) {
    const OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::FLOAT);
    OIIO::ImageBuf linear(spec, const_cast<float*>(image.pixels.data()));
    OIIO::ImageBuf encoded;
    if (format.integer && kind == ImageKind::color && format.color_type == OIIO::TypeDesc::UINT8) {
        // Encoded here rather than by colorconvert(), which approximates pow() for every channel
        // (a code in 2,000 comes out one too low or high) and leaves floats that the writer then
        // rounds in another pass: exact, in a tenth of the time (srgb8.h).
        codes.resize(image.pixels.size());
        srgb8_encoder().encode(image.pixels, codes);
        OIIO::ImageSpec spec8(image.width, image.height, image.channels, OIIO::TypeDesc::UINT8);
        spec8.attribute("oiio:ColorSpace", "sRGB");
        encoded.reset(spec8, codes.data());
    } else if (format.integer && kind == ImageKind::color) {
        OIIO::ImageBufAlgo::colorconvert(encoded, linear, "linear", "sRGB");
    } else if (format.integer && kind == ImageKind::normal) {
        encoded = OIIO::ImageBufAlgo::mad(linear, 0.5f, 0.5f);
    } else if (format.integer && kind == ImageKind::depth) {
        const auto stats = OIIO::ImageBufAlgo::computePixelStats(linear);
        const float largest = stats.max.empty() ? 0.0f : stats.max[0];
        encoded = OIIO::ImageBufAlgo::mul(linear, largest > 0 ? 1.0f / largest : 1.0f);
    } else if (format.color_type == OIIO::TypeDesc::HALF && kind == ImageKind::color) {
        // A colour past the largest half float (a light of intensity 1e5 on a white wall) would
        // be stored as infinity, which poisons every filter and composite downstream.
        encoded = OIIO::ImageBufAlgo::clamp(linear, -kLargestHalf, kLargestHalf);
    } else {
        encoded.copy(linear);
    }
    if (encoded.has_error())
        throw InputError(path.string(), "", "cannot encode: " + encoded.geterror());

    // PNG rows unfiltered: on hatched images that is smaller than libpng's adaptive choice of row
    // filter, and faster on every image (docs/benchmarks.md, "Writing the image").
    constexpr int kPngFilterNone = 0x08; // libpng's PNG_FILTER_NONE
    if (std::string_view(format.name) == "png")
        encoded.specmod().attribute("png:filter", kPngFilterNone);

    return encoded;
}

/// Adds `image` to `batch` as the file `path`.
void add_image(FileBatch& batch, const std::filesystem::path& path, const Image& image,
               ImageKind kind) {
    const Format format = format_of(path);
    std::vector<std::uint8_t> codes; // the pixels of `encoded` when it holds 8-bit sRGB
    OIIO::ImageBuf encoded = encode_image(path, format, image, kind, codes);
    const OIIO::TypeDesc type = kind == ImageKind::color ? format.color_type : format.data_type;
    const auto error_of = [&] {
        const std::string error = encoded.geterror();
        return error.empty() ? std::string("unknown error") : error;
    };
    if (std::string_view(format.name) == "tiff") {
        // libtiff reports every failed write, but cannot write its Exif block to memory (the
        // file comes out without its image's size): it writes the temporary file itself.
        batch.add(path, [&](const std::filesystem::path& temporary) {
            errno = 0;
            if (encoded.write(temporary.string(), type, format.name)) return std::string();
            // The system's reason says more than OpenImageIO's "Could not open" with the
            // temporary file's name.
            return errno != 0 ? std::string(std::strerror(errno)) : error_of();
        });
        return;
    }
    // The others are encoded in memory and written by FileBatch, which sees every error of the
    // file system: the PNG writer lets a full disk pass, and the JPEG writer ends the program.
    std::vector<unsigned char> bytes;
    OIIO::Filesystem::IOVecOutput memory(bytes);
    encoded.set_write_ioproxy(&memory);
    if (!encoded.write(path.filename().string(), type, format.name))
        throw InputError(path.string(), "", "cannot encode: " + error_of());
    batch.add(path, bytes);
}

} // namespace

void write_images(std::span<const ImageToWrite> images) {
    FileBatch batch;
    // One encoded image in memory at a time: each goes to its temporary file before the next.
    for (const ImageToWrite& out : images) add_image(batch, out.path, *out.image, out.kind);
    batch.commit();
}

void write_image(const std::filesystem::path& path, const Image& image, ImageKind kind) {
    const ImageToWrite one{path, &image, kind};
    write_images(std::span(&one, 1));
}

Image read_image(const std::filesystem::path& path) {
    configure_image_reading();
    OIIO::ImageBuf file(path.string());
    if (!file.read(0, 0, true, OIIO::TypeDesc::FLOAT))
        throw InputError(path.string(), "", "cannot read: " + file.geterror());
    OIIO::ImageBuf linear;
    const OIIO::ImageSpec& spec = file.spec();
    const OIIO::TypeDesc stored = file.nativespec().format;
    const bool integer =
        stored.basetype == OIIO::TypeDesc::UINT8 || stored.basetype == OIIO::TypeDesc::UINT16;
    if (integer && spec.nchannels >= 3)
        OIIO::ImageBufAlgo::colorconvert(linear, file, "sRGB", "linear");
    else
        linear.copy(file);
    Image image(spec.width, spec.height, spec.nchannels);
    linear.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, image.pixels.data());
    return image;
}

} // namespace inkgrid
