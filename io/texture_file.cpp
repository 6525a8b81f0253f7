#include "io/texture_file.h"

#include "io/input_file.h"
#include "io/input_limits.h"
#include "renderer/coverage_mask.h"
#include "renderer/image_rows.h"
#include "renderer/mip_pyramid.h"
#include "renderer/stderr_silenced.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>
#include <vector>

#include <OpenImageIO/imageio.h>

namespace inkgrid {

namespace OIIO = OIIO_NAMESPACE;

namespace {

struct TextureFormat {
    const char* extension;
    const char* reader; ///< OpenImageIO's format name
};

// Few formats, each common for textures: every reader is code that parses untrusted bytes.
constexpr std::array kTextureFormats = {
    TextureFormat{".png", "png"},     TextureFormat{".jpg", "jpeg"},
    TextureFormat{".jpeg", "jpeg"},   TextureFormat{".tif", "tiff"},
    TextureFormat{".tiff", "tiff"},   TextureFormat{".tx", "tiff"},
    TextureFormat{".exr", "openexr"},
};

/// Decodes every pixel of the open image, a band of rows at a time (so the check needs little
/// memory), and returns what is wrong: a truncated or corrupt file fails here, before the render
/// rather than as black texels during it, and so do texels that are not finite (ImageRows).
std::optional<std::string> pixel_problem(OIIO::ImageInput& input, const OIIO::ImageSpec& spec) {
    ImageRows rows(input, ImageRows::texture_type(spec));
    for (int y = 0; y < spec.height; ++y)
        if (!rows.row(y)) return rows.problem();
    return std::nullopt;
}

/// The bytes a texture of `spec` takes with `filter` at its most, as it loads
/// (renderer/texture_sampler.cpp): its rows are decoded a band at a time, a row of floats at once.
double texture_bytes(const OIIO::ImageSpec& spec, TextureFilter filter) {
    // In double: 200000 x 200000 x 4 x 4 does not fit in 32 bits, and must not wrap.
    const double w = spec.width, h = spec.height;
    const double band = double(ImageRows::band_bytes_of(spec, ImageRows::texture_type(spec)));
    const double rows = band + w * 12.0; // the band, and a row converted to floats
    switch (filter) {
    case TextureFilter::mipmap:
        return MipPyramid::stored_bytes(spec.width, spec.height) +
               MipPyramid::build_bytes(spec.width, spec.height) + rows;
    case TextureFilter::sat:
        return (w + 1) * (h + 1) * 24 + rows;
    case TextureFilter::coverage: // CoverageMask::read(): a band, a code a texel
        return CoverageMask::stored_bytes(spec.width, spec.height) + band;
    case TextureFilter::oiio:
        break;
    }
    // OpenImageIO's TextureSystem holds the texels it reads as floats.
    return w * h * spec.nchannels * sizeof(float);
}

} // namespace

std::string texture_extension_list() {
    std::string list;
    for (const TextureFormat& f : kTextureFormats)
        list += (list.empty() ? "" : ", ") + std::string(f.extension);
    return list;
}

void configure_image_reading() {
    static std::once_flag once;
    std::call_once(once, [] {
        // Else a Targa file named .png is decoded by the Targa reader.
        OIIO::attribute("try_all_readers", 0);
        OIIO::attribute("limits:channels", 16);
        // OpenImageIO 2.4's readers ignore this; texture_file_problem() checks for itself.
        OIIO::attribute("limits:imagesize_MB", int(limits::kDefaultTextureBudgetMB));
    });
}

std::optional<TextureProblem> texture_file_problem(const std::filesystem::path& path,
                                                   TextureFilter filter, TextureBudget& budget) {
    configure_image_reading();
    // Texture files may be large; the budget below bounds what matters, the decoded size.
    if (auto problem = input_file_problem(path, ~std::uintmax_t(0)))
        return TextureProblem{*problem == "no such file", *problem};

    const std::string ext = lower_extension(path);
    const auto format = std::find_if(kTextureFormats.begin(), kTextureFormats.end(),
                                     [&](const TextureFormat& f) { return ext == f.extension; });
    if (format == kTextureFormats.end())
        return TextureProblem{false, "unsupported texture format \"" + ext + "\" (use " +
                                         texture_extension_list() + ")"};

    // The reader of the extension's format, created by name and asked to open the file: nothing
    // else gets to guess at the bytes.
    const StderrSilenced quiet;
    auto input = OIIO::ImageInput::create(format->reader);
    OIIO::ImageSpec spec;
    if (!input || !input->open(path.string(), spec, ImageRows::open_config())) {
        const std::string error = input ? input->geterror() : OIIO::geterror();
        OIIO::geterror(); // leave no pending message for later calls
        return TextureProblem{false, "not a readable " + std::string(format->reader) + " image" +
                                         (error.empty() ? "" : ": " + last_message_line(error))};
    }

    if (spec.width <= 0 || spec.height <= 0 || spec.depth <= 0)
        return TextureProblem{false, "the image has no pixels (" + std::to_string(spec.width) +
                                         " x " + std::to_string(spec.height) + ")"};
    if (spec.depth > 1) return TextureProblem{false, "a volume image, not a 2D one"};
    if (spec.nchannels < 1 || spec.nchannels > limits::kMaxTextureChannels)
        return TextureProblem{false, "the image has " + std::to_string(spec.nchannels) +
                                         " channels (1 to 4 are allowed)"};
    const double bytes = texture_bytes(spec, filter);
    const double megabyte = double(1 << 20);
    const double left = double(budget.megabytes) * megabyte - budget.used_bytes;
    if (bytes > left) {
        // Rounded so that what is needed never reads as fitting in what is left.
        const std::string needs = std::to_string(spec.width) + " x " + std::to_string(spec.height) +
                                  " x " + std::to_string(spec.nchannels) + " channels needs " +
                                  std::to_string(std::llround(std::ceil(bytes / megabyte))) +
                                  " MB, more than ";
        const std::string total =
            "the texture budget of " + std::to_string(budget.megabytes) + " MB";
        // The budget is the command line's to raise: the message says how.
        const std::string advice = " (inkgrid render --texture-memory raises it)";
        return TextureProblem{
            false,
            budget.used_bytes > 0
                ? needs + "the " +
                      std::to_string(std::llround(std::floor(std::max(0.0, left) / megabyte))) +
                      " MB left of " + total + " after the textures before it" + advice
                : needs + total + advice};
    }
    // A tiled file is decoded a tile at a time: a header may claim tiles far larger than the
    // image.
    const double tile_bytes = double(std::max(1, spec.tile_width)) * std::max(1, spec.tile_height) *
                              std::max(1, spec.tile_depth) * spec.nchannels * sizeof(float);
    if (spec.tile_width > 0 && tile_bytes > std::max(bytes, left))
        return TextureProblem{false, "tiles of " + std::to_string(spec.tile_width) + " x " +
                                         std::to_string(spec.tile_height) +
                                         " pixels are larger than the image and the budget"};
    // A file the renderer decodes whole before the render is checked then, so that it is
    // decoded once (TextureFileError); the TextureSystem's tiles are read during the render.
    if (!decoded_before_render(filter))
        if (auto problem = pixel_problem(*input, spec)) return TextureProblem{false, *problem};
    budget.used_bytes += bytes;
    return std::nullopt;
}

} // namespace inkgrid
