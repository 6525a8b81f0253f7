#include "io/srgb8.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace inkgrid {

namespace {

/// The code that linear_to_srgb() in double precision rounds `v` (in [0, 1]) to.
int reference_code(float v) {
    return int(std::floor(255.0 * linear_to_srgb(v) + 0.5));
}

} // namespace

Srgb8Encoder::Srgb8Encoder() {
    threshold_.front() = -std::numeric_limits<float>::infinity();
    threshold_.back() = std::numeric_limits<float>::infinity();
    // The curve only rises, so each code's smallest float is found by bisecting the bit
    // patterns of [0, 1], which order as the floats do.
    for (int code = 1; code <= 255; ++code) {
        std::uint32_t below = 0, at = std::bit_cast<std::uint32_t>(1.0f); // code(at) >= code
        while (at - below > 1) {
            const std::uint32_t middle = below + (at - below) / 2;
            (reference_code(std::bit_cast<float>(middle)) >= code ? at : below) = middle;
        }
        threshold_[std::size_t(code)] = std::bit_cast<float>(at);
    }
    for (std::size_t b = 0; b < kBuckets; ++b) {
        const float start = std::bit_cast<float>(std::uint32_t(kFirstBucket + b) << kShift);
        int code = 0;
        while (start >= threshold_[std::size_t(code) + 1]) ++code;
        first_code_[b] = std::uint8_t(code);
        // One comparison must finish the code of every float in the bucket.
        const float end = std::bit_cast<float>(std::uint32_t(kFirstBucket + b + 1) << kShift);
        if (code < 254 && end > threshold_[std::size_t(code) + 2])
            throw std::logic_error("Srgb8Encoder: a bucket holds two code thresholds");
    }
}

std::uint8_t Srgb8Encoder::operator()(float linear) const {
    if (!(linear > 0.0f)) return 0; // and NaN
    const std::uint32_t bucket = std::bit_cast<std::uint32_t>(linear) >> kShift;
    const std::uint32_t index =
        bucket < kFirstBucket ? 0 : std::min(bucket, kLastBucket) - kFirstBucket;
    const int code = first_code_[index];
    // Capped: +infinity reaches threshold_[256] too.
    return std::uint8_t(std::min(code + int(linear >= threshold_[std::size_t(code) + 1]), 255));
}

void Srgb8Encoder::encode(std::span<const float> linear, std::span<std::uint8_t> codes) const {
    if (codes.size() != linear.size())
        throw std::invalid_argument("Srgb8Encoder::encode: spans of different lengths");
    for (std::size_t i = 0; i < linear.size(); ++i) codes[i] = (*this)(linear[i]);
}

const Srgb8Encoder& srgb8_encoder() {
    static const Srgb8Encoder encoder;
    return encoder;
}

} // namespace inkgrid
