#include "renderer/image_rows.h"

#include <algorithm>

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
        if (y < band_end_ || y >= spec_.height) {
            error_ = "rows asked for out of order";
            return nullptr;
        }
        if (!band_) band_.reset(new unsigned char[row_bytes_ * std::size_t(band_rows_)]);
        // Bands start at multiples of their height, which is whole tile rows.
        band_begin_ = y / band_rows_ * band_rows_;
        band_end_ = std::min(band_begin_ + band_rows_, spec_.height);
        const int top = spec_.y + band_begin_, bottom = spec_.y + band_end_;
        const bool read =
            spec_.tile_width > 0
                ? input_.read_tiles(0, 0, spec_.x, spec_.x + spec_.width, top, bottom, spec_.z,
                                    spec_.z + 1, 0, spec_.nchannels, type_, band_.get())
                : input_.read_scanlines(0, 0, top, bottom, spec_.z, 0, spec_.nchannels, type_,
                                        band_.get());
        if (!read) {
            error_ = input_.geterror();
            if (error_.empty()) error_ = "the file could not be decoded";
            band_end_ = band_begin_; // nothing valid held
            return nullptr;
        }
    }
    return band_.get() + std::size_t(y - band_begin_) * row_bytes_;
}

} // namespace inkgrid
