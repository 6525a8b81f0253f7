// The sRGB curves (IEC 61966-2-1): decoding turns an 8-bit texture's codes, and any colour
// given as it looks on screen, into the linear values the renderer computes with; encoding is
// the way back, which io/srgb8.h rounds to 8-bit codes.
#pragma once

#include <cmath>

namespace inkgrid {

/// The linear value of sRGB value `c` in [0, 1].
inline float srgb_to_linear(float c) {
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

/// The sRGB value of linear value `linear` in [0, 1], in double precision: the reference that
/// io/srgb8.h's Srgb8Encoder rounds.
inline double linear_to_srgb(double linear) {
    return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
}

} // namespace inkgrid
