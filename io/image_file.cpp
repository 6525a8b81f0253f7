#include "io/image_file.h"

#include "io/input_error.h"
#include "io/input_file.h"
#include "io/output_file.h"
#include "io/srgb8.h"
#include "io/texture_file.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include <unistd.h>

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
    bool alpha;   ///< can store an alpha channel
};

/// The format of extension `ext` (lower case, with its dot); `name` is the file, for messages.
Format format_of_extension(const std::string& ext, const std::string& name) {
    if (ext == ".png") return {"png", OIIO::TypeDesc::UINT8, OIIO::TypeDesc::UINT8, true, true};
    if (ext == ".jpg" || ext == ".jpeg")
        return {"jpeg", OIIO::TypeDesc::UINT8, OIIO::TypeDesc::UINT8, true, false};
    if (ext == ".tif" || ext == ".tiff")
        return {"tiff", OIIO::TypeDesc::UINT16, OIIO::TypeDesc::UINT16, true, true};
    if (ext == ".exr") return {"openexr", OIIO::TypeDesc::HALF, OIIO::TypeDesc::FLOAT, false, true};
    throw InputError(name, "",
                     "unsupported image format \"" + ext + "\" (use .png, .jpg, .tif or .exr)");
}

Format format_of(const std::filesystem::path& path) {
    return format_of_extension(lower_extension(path), path.string());
}

/// What `format` stores an image of `kind` as: its colour type for colours, else its data type.
OIIO::TypeDesc stored_type(const Format& format, ImageKind kind) {
    const bool color = kind == ImageKind::color || kind == ImageKind::color_alpha;
    return color ? format.color_type : format.data_type;
}

/// Throws InputError naming `name` unless `format` can store an alpha channel; `instead` lists
/// the formats that can, where `name` goes.
void require_alpha(const std::string& name, const Format& format,
                   const char* instead = ".png, .tif or .exr") {
    if (!format.alpha)
        throw InputError(name, "",
                         std::string("JPEG has no alpha channel: write a transparent image as ") +
                             instead);
}

} // namespace

void check_output_path(const std::filesystem::path& path, bool with_alpha) {
    check_writable_file(path);
    const Format format = format_of(path);
    if (with_alpha) require_alpha(path.string(), format);
}

namespace {

/// A premultiplied RGBA image (ImageKind::color_alpha) with its colours divided by their alpha,
/// as PNG and TIFF files hold them; 0 where the alpha is.
Image unpremultiplied(const Image& image) {
    Image straight = image;
    for (std::size_t i = 0; i < straight.pixels.size(); i += 4) {
        const float a = straight.pixels[i + 3];
        for (int c = 0; c < 3; ++c) {
            float& v = straight.pixels[i + std::size_t(c)];
            v = a > 0.0f ? v / a : 0.0f;
        }
    }
    return straight;
}

/// `image` in `format`, the one `path` names, ready for OpenImageIO to write; 8-bit sRGB codes
/// are kept in `codes`, which must outlive the result. Throws InputError naming `path`.
OIIO::ImageBuf encode_image(const std::filesystem::path& path, const Format& format,
                            const Image& image, ImageKind kind, std::vector<std::uint8_t>& codes) {
    const OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::FLOAT);
    OIIO::ImageBuf linear(spec, const_cast<float*>(image.pixels.data()));
    OIIO::ImageBuf encoded;
    if (kind == ImageKind::color_alpha) {
        require_alpha(path.string(), format);
        if (image.channels != 4)
            throw InputError(path.string(), "",
                             "cannot encode: a transparent image has 4 channels");
    }
    if (format.integer && kind == ImageKind::color_alpha) {
        // PNG and TIFF readers expect unassociated alpha. The colours are divided by it here,
        // in linear light and before rounding: OpenImageIO's writers would divide the encoded
        // integers, which is wrong for sRGB codes and coarse where the alpha is faint.
        const Image straight = unpremultiplied(image);
        OIIO::ImageSpec spec_out(image.width, image.height, 4, format.color_type);
        spec_out.attribute("oiio:UnassociatedAlpha", 1);
        spec_out.attribute("oiio:ColorSpace", "sRGB");
        if (format.color_type == OIIO::TypeDesc::UINT8) {
            codes.resize(straight.pixels.size());
            srgb8_encoder().encode(straight.pixels, codes);
            for (std::size_t i = 3; i < codes.size(); i += 4) // alpha is not a colour
                codes[i] =
                    std::uint8_t(std::lround(std::clamp(straight.pixels[i], 0.0f, 1.0f) * 255));
            encoded.reset(spec_out, codes.data());
        } else {
            const OIIO::ImageBuf straight_buf(spec, const_cast<float*>(straight.pixels.data()));
            OIIO::ImageBuf srgb;
            OIIO::ImageBufAlgo::colorconvert(srgb, straight_buf, "linear", "sRGB", false);
            encoded.reset(spec_out);
            encoded.copy_pixels(srgb);
        }
    } else if (format.integer && kind == ImageKind::color &&
               format.color_type == OIIO::TypeDesc::UINT8) {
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
    } else if (format.color_type == OIIO::TypeDesc::HALF &&
               (kind == ImageKind::color || kind == ImageKind::color_alpha)) {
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

/// Why OpenImageIO could not write `image`, for a message.
std::string write_error_of(const OIIO::ImageBuf& image) {
    const std::string error = image.geterror();
    return error.empty() ? std::string("unknown error") : error;
}

/// `encoded` as the bytes of a `format` file; `name` names it in messages.
std::vector<unsigned char> encode_in_memory(const std::string& name, const Format& format,
                                            OIIO::ImageBuf& encoded, OIIO::TypeDesc type) {
    std::vector<unsigned char> bytes;
    OIIO::Filesystem::IOVecOutput memory(bytes);
    encoded.set_write_ioproxy(&memory);
    // The writer is given the format; the name it is given only labels its messages.
    if (!encoded.write(std::filesystem::path(name).filename().string(), type, format.name))
        throw InputError(name, "", "cannot encode: " + write_error_of(encoded));
    return bytes;
}

/// Adds `image` to `batch` as the file `path`.
void add_image(FileBatch& batch, const std::filesystem::path& path, const Image& image,
               ImageKind kind) {
    const Format format = format_of(path);
    std::vector<std::uint8_t> codes; // the pixels of `encoded` when it holds 8-bit sRGB
    OIIO::ImageBuf encoded = encode_image(path, format, image, kind, codes);
    const OIIO::TypeDesc type = stored_type(format, kind);
    if (std::string_view(format.name) == "tiff") {
        // libtiff reports every failed write, but cannot write its Exif block to memory (the
        // file comes out without its image's size): it writes the temporary file itself.
        batch.add(path, [&](const std::filesystem::path& temporary) {
            errno = 0;
            if (encoded.write(temporary.string(), type, format.name)) return std::string();
            // The system's reason says more than OpenImageIO's "Could not open" with the
            // temporary file's name.
            return errno != 0 ? std::string(std::strerror(errno)) : write_error_of(encoded);
        });
        return;
    }
    // The others are encoded in memory and written by FileBatch, which sees every error of the
    // file system: the PNG writer lets a full disk pass, and the JPEG writer ends the program.
    batch.add(path, encode_in_memory(path.string(), format, encoded, type));
}

/// Standard output as the formats that can go there name it, for messages.
std::string standard_output_name(const std::string& format) {
    return std::string(kStandardOutputName) + " (" + format + ")";
}

/// The format `format` names (png, jpg, jpeg or exr, any case), for standard output. Throws
/// InputError for TIFF, whose library writes only to files, and for what is not a format.
Format standard_output_format(const std::string& format) {
    const std::string ext = lower_extension("image." + format);
    if (ext == ".tif" || ext == ".tiff")
        throw InputError(kStandardOutputName, "",
                         "TIFF cannot be written to standard output (libtiff writes files "
                         "only): use png, jpg or exr, or write a .tif file");
    if (ext != ".png" && ext != ".jpg" && ext != ".jpeg" && ext != ".exr")
        throw InputError(kStandardOutputName, "",
                         "unsupported image format \"" + format + "\" (use png, jpg or exr)");
    return format_of_extension(ext, kStandardOutputName);
}

} // namespace

void write_images(std::span<const ImageToWrite> images,
                  const std::function<void()>& before_commit) {
    FileBatch batch;
    // One encoded image in memory at a time: each goes to its temporary file before the next.
    for (const ImageToWrite& out : images) add_image(batch, out.path, *out.image, out.kind);
    // If it throws, the batch's destructor removes the temporary files: nothing is replaced.
    if (before_commit) before_commit();
    batch.commit();
}

void check_standard_output_format(const std::string& format, bool with_alpha) {
    const Format f = standard_output_format(format);
    if (with_alpha) require_alpha(standard_output_name(format), f, "png or exr");
}

void write_image_to_standard_output(const std::string& format_name, const Image& image,
                                    ImageKind kind) {
    const Format format = standard_output_format(format_name);
    const std::string name = standard_output_name(format_name);
    std::vector<std::uint8_t> codes;
    OIIO::ImageBuf encoded = encode_image(name, format, image, kind, codes);
    const std::vector<unsigned char> bytes =
        encode_in_memory(name, format, encoded, stored_type(format, kind));
    write_all(STDOUT_FILENO, bytes, kStandardOutputName);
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
