#include "renderer/coverage_mask.h"

#include "renderer/image_rows.h"
#include "renderer/texture_error.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <type_traits>

#include <OpenImageIO/imageio.h>

namespace inkgrid {

namespace OIIO = OIIO_NAMESPACE;

namespace {

/// A texel coordinate `x` (texel centres at whole numbers) wrapped into [0, size): the texel at
/// or before it, the one after it (wrapping), and how far past the first it lies. In float, and
/// without a division or fmod(): it runs for every candidate hit on a cut-out, inside Embree's
/// traversal (fmod() in double had made the lookup 13 % of a frame of leaf cards).
struct Span {
    int first, second;
    float fraction;
};

Span wrapped_span(float x, int size, float inverse_size) {
    // Beyond 2^24 a float holds no fraction, and the cast below would overflow: any texel will
    // do. Checked coordinates (at most 1e15 times a scale) can get there only this way.
    if (!(std::abs(x) < 16777216.0f)) x = 0.0f;
    const float cell = std::floor(x);
    // The cell's whole repeats taken off; the product may round a multiple of size just under
    // its quotient, hence the corrections.
    int first = int(cell - std::floor(cell * inverse_size) * float(size));
    if (first >= size) first -= size;
    if (first < 0) first += size;
    return {first, first + 1 == size ? 0 : first + 1, x - cell};
}

/// The code of one pixel's coverage from its channels `values` (codes or floats).
template <class T>
std::uint8_t coverage_code(const T* values, int channels, int alpha) {
    if constexpr (std::is_same_v<T, std::uint8_t>) {
        if (alpha >= 0) return values[alpha];
        unsigned sum = 0;
        for (int c = 0; c < channels; ++c) sum += values[c];
        return std::uint8_t((sum + unsigned(channels) / 2) / unsigned(channels));
    } else {
        float value = 0.0f;
        if (alpha >= 0) {
            value = values[alpha];
        } else {
            for (int c = 0; c < channels; ++c) value += values[c];
            value /= float(channels);
        }
        // The check before a scene file's render lets through only finite values of at least
        // 0; a scene built in code may hold others, and NaN is no coverage.
        value = value > 0.0f ? std::min(value, 1.0f) : 0.0f;
        return std::uint8_t(std::lround(value * 255.0f));
    }
}

} // namespace

CoverageMask::CoverageMask(int width, int height, std::vector<std::uint8_t> codes)
    : width_(width), height_(height), codes_(std::move(codes)) {
    if (width <= 0 || height <= 0 || codes_.size() != std::size_t(width) * std::size_t(height))
        throw std::invalid_argument("CoverageMask: expected width x height codes, both > 0");
    inverse_width_ = 1.0f / float(width), inverse_height_ = 1.0f / float(height);
}

CoverageMask CoverageMask::read(const Texture& texture) {
    const auto input = ImageRows::open(texture);
    const OIIO::ImageSpec& spec = input->spec();
    const OIIO::TypeDesc type = ImageRows::texture_type(spec);
    ImageRows rows(*input, type);
    const int channels = spec.nchannels;
    const int alpha = spec.alpha_channel < channels ? spec.alpha_channel : -1;
    const std::size_t width = std::size_t(spec.width);
    std::vector<std::uint8_t> codes(width * std::size_t(spec.height));
    for (int y = 0; y < spec.height; ++y) {
        const void* row = rows.row(y);
        if (!row) throw TextureFileError(texture, rows.problem());
        std::uint8_t* out = codes.data() + std::size_t(y) * width;
        for (std::size_t x = 0; x < width; ++x) {
            const std::size_t first = x * std::size_t(channels);
            out[x] =
                type == OIIO::TypeDesc::UINT8
                    ? coverage_code(static_cast<const std::uint8_t*>(row) + first, channels, alpha)
                    : coverage_code(static_cast<const float*>(row) + first, channels, alpha);
        }
    }
    return CoverageMask(spec.width, spec.height, std::move(codes));
}

float CoverageMask::at(glm::vec2 uv) const {
    // Texel centres at whole numbers; rows from the top, as v runs up.
    const Span x = wrapped_span(uv.x * float(width_) - 0.5f, width_, inverse_width_);
    const Span y = wrapped_span((1.0f - uv.y) * float(height_) - 0.5f, height_, inverse_height_);
    const auto code = [&](int column, int row) {
        return float(codes_[std::size_t(row) * std::size_t(width_) + std::size_t(column)]);
    };
    const float top =
        code(x.first, y.first) + (code(x.second, y.first) - code(x.first, y.first)) * x.fraction;
    const float bottom =
        code(x.first, y.second) + (code(x.second, y.second) - code(x.first, y.second)) * x.fraction;
    return (top + (bottom - top) * y.fraction) * (1.0f / 255.0f);
}

} // namespace inkgrid
