// The sRGB decoding curve (IEC 61966-2-1): an 8-bit texture's codes, and any colour given as it
// looks on screen, become the linear values the renderer computes with.
#pragma once

#include <cmath>

namespace inkgrid {

/// The linear value of sRGB value `c` in [0, 1]. The inverse of io/srgb8.h's linear_to_srgb().
inline float srgb_to_linear(float c) {
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

} // namespace inkgrid
