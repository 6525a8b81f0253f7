#include "renderer/image_rows.h"

#include "renderer/texture_error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace inkgrid {

namespace OIIO = OIIO_NAMESPACE;

namespace {

/// Rows a band holds: about `band_bytes`, in whole tile rows, one tile row at least, and no more
/// than the image's (so that a band begins at a tile row or holds the whole image).
int rows_per_band(const OIIO::ImageSpec& spec, std::size_t row_bytes, std::size_t band_bytes) {
    const std::size_t tile_rows =
        spec.tile_width > 0 ? std::size_t(std::max(1, spec.tile_height)) : 1;
    const std::size_t rows =
        std::max<std::size_t>(1, band_bytes / std::max<std::size_t>(1, row_bytes));
    const std::size_t whole = std::max<std::size_t>(1, rows / tile_rows) * tile_rows;
    return int(std::min(whole, std::size_t(std::max(1, spec.height))));
}

} // namespace

std::string last_message_line(std::string text) {
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
    const std::size_t newline = text.rfind('\n');
    return newline == std::string::npos ? text : text.substr(newline + 1);
}

std::unique_ptr<OIIO::ImageInput> ImageRows::open(const Texture& texture) {
    const OIIO::ImageSpec config = open_config();
    auto input = OIIO::ImageInput::open(texture.path, &config);
    if (!input) throw TextureFileError(texture, "cannot open it: " + OIIO::geterror());
    return input;
}

ImageRows::ImageRows(OIIO::ImageInput& input, OIIO::TypeDesc type, std::size_t band_bytes)
    : input_(input), spec_(input.spec()), type_(type) {
    row_bytes_ = std::size_t(spec_.width) * std::size_t(spec_.nchannels) * type.size();
    band_rows_ = rows_per_band(spec_, row_bytes_, band_bytes);
}

std::size_t ImageRows::band_bytes_of(const OIIO::ImageSpec& spec, OIIO::TypeDesc type,
                                     std::size_t band_bytes) {
    const std::size_t row_bytes =
        std::size_t(spec.width) * std::size_t(spec.nchannels) * type.size();
    return row_bytes * std::size_t(rows_per_band(spec, row_bytes, band_bytes));
}

const void* ImageRows::row(int y) {
    if (y < band_begin_ || y >= band_end_) {
        if (!problem_.empty()) return nullptr;
        if (y < band_end_ || y >= spec_.height) {
            problem_ = "rows asked for out of order";
            return nullptr;
        }
        // Bands start at multiples of their height, which is whole tile rows.
        band_begin_ = y / band_rows_ * band_rows_;
        band_end_ = std::min(band_begin_ + band_rows_, spec_.height);
        if (read_band()) problem_ = band_problem();
        if (!problem_.empty()) {
            band_end_ = band_begin_; // nothing valid held
            return nullptr;
        }
    }
    return band_.get() + std::size_t(y - band_begin_) * row_bytes_;
}

bool ImageRows::read_band() {
    if (!band_) band_.reset(new unsigned char[row_bytes_ * std::size_t(band_rows_)]);
    const int top = spec_.y + band_begin_, bottom = spec_.y + band_end_;
    const bool read =
        spec_.tile_width > 0
            ? input_.read_tiles(0, 0, spec_.x, spec_.x + spec_.width, top, bottom, spec_.z,
                                spec_.z + 1, 0, spec_.nchannels, type_, band_.get())
            : input_.read_scanlines(0, 0, top, bottom, spec_.z, 0, spec_.nchannels, type_,
                                    band_.get());
    if (!read) {
        const std::string message = input_.geterror();
        problem_ = "cannot decode the pixels: " +
                   (message.empty() ? "the file could not be decoded" : last_message_line(message));
    } else if (band_end_ == spec_.height) {
        // libjpeg takes a file cut short for a warning: it fills the missing rows with grey and
        // reports success, and only OpenImageIO's message tells.
        const std::string message = input_.geterror();
        if (message.find("Premature end") != std::string::npos)
            problem_ = "cannot decode the pixels: the file is cut short (" +
                       last_message_line(message) + ")";
    }
    return problem_.empty();
}

std::string ImageRows::band_problem() const {
    // An 8-bit file's codes are all colours; only floats can hold what no colour is.
    if (type_ != OIIO::TypeDesc::FLOAT) return {};
    const auto* texels = reinterpret_cast<const float*>(band_.get());
    const std::size_t channels = std::size_t(spec_.nchannels);
    const std::size_t row_floats = std::size_t(spec_.width) * channels;
    const std::size_t count = row_floats * std::size_t(band_end_ - band_begin_);
    for (std::size_t i = 0; i < count; ++i) {
        const float t = texels[i];
        if (!std::isfinite(t)) return "texel values must be finite";
        if (t < 0.0f) {
            // A colour below black has no meaning to the shading (a float file can hold one).
            char where[96];
            std::snprintf(where, sizeof where, "%g at pixel (%zu, %zu)", double(t),
                          i % row_floats / channels, std::size_t(band_begin_) + i / row_floats);
            return std::string("texel values must not be negative (the first: ") + where +
                   "); clamp them, for example: oiiotool IN --clamp:min=0 -o OUT";
        }
    }
    return {};
}

} // namespace inkgrid
