// Linear values to 8-bit sRGB codes, exactly, with two table lookups a value instead of a pow().
#pragma once

#include "renderer/srgb_curve.h"

#include <array>
#include <cstdint>
#include <span>

namespace inkgrid {

/// The 8-bit sRGB code of a linear value: floor(255 linear_to_srgb(v) + 0.5) with v clamped to
/// [0, 1] (NaN gives 0), the rounding OpenImageIO applies when it stores a float as 8 bits.
/// Exact for every float: the code is found by comparing v with the smallest float of each code,
/// worked out once from linear_to_srgb() in double precision.
class Srgb8Encoder {
  public:
    Srgb8Encoder();

    std::uint8_t operator()(float linear) const;

    /// Encodes `linear` into `codes`, which must be as long.
    void encode(std::span<const float> linear, std::span<std::uint8_t> codes) const;

    /// The smallest float whose code is `code` or more, for code 1..255.
    float threshold(int code) const { return threshold_[std::size_t(code)]; }

  private:
    // Floats in [2^-13, 1] are cut into buckets by their exponent and top kMantissaBits mantissa
    // bits; below 2^-13 every code is 0. With 7 bits no bucket holds more than one threshold
    // (the widest, just above 0.5, spans 0.66 codes), so a bucket's first code and one
    // comparison give the code. The constructor checks this.
    static constexpr int kMantissaBits = 7;
    static constexpr int kShift = 23 - kMantissaBits;
    static constexpr std::uint32_t kFirstBucket = 0x39000000u >> kShift; // 2^-13
    static constexpr std::uint32_t kLastBucket = 0x3f800000u >> kShift;  // 1.0
    static constexpr std::size_t kBuckets = kLastBucket - kFirstBucket + 1;

    std::array<float, 257> threshold_{}; ///< [0] -inf and [256] +inf, so that every code has both
    std::array<std::uint8_t, kBuckets> first_code_{};
};

/// One encoder, built on first use (a few thousand pow() calls).
const Srgb8Encoder& srgb8_encoder();

} // namespace inkgrid
