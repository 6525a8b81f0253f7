// log2 for loops over a packet's lanes: std::log2 is a call into libm per lane, which keeps the
// loop around it scalar. Internal to renderer/.
#pragma once

#include <bit>
#include <cstdint>
#include <limits>

namespace inkgrid {

/// log2 x for x > 0, subnormals included, inline and branch-free. Its absolute error is about
/// 2e-7 (a few units in the last place of the mantissa's logarithm); powers of two are exact.
/// 0 gives -151, a finite stand-in for minus infinity.
inline float log2_positive(float x) {
    constexpr float kLog2E = 1.44269504088896341f;
    // Subnormal x are scaled up by 2^24 first, so that every x > 0 has a normal mantissa.
    const bool subnormal = x < std::numeric_limits<float>::min();
    const std::int32_t bits = std::bit_cast<std::int32_t>(subnormal ? x * 16777216.0f : x);
    // x = 2^e m with m in [sqrt(1/2), sqrt(2)), so that log m is small either side of 0.
    float m = std::bit_cast<float>((bits & 0x007fffff) | 0x3f800000);
    float e = float((bits >> 23) - 127) - (subnormal ? 24.0f : 0.0f);
    const bool high = m > 1.41421356f;
    m = high ? 0.5f * m : m;
    e = high ? e + 1.0f : e;
    // log m = 2 atanh(t) with t = (m - 1) / (m + 1), |t| < 0.172: the series' next term after
    // t^9 / 9 is below float precision.
    const float t = (m - 1.0f) / (m + 1.0f), t2 = t * t;
    const float log_m =
        2.0f * t *
        (1.0f + t2 * (1.0f / 3.0f + t2 * (1.0f / 5.0f + t2 * (1.0f / 7.0f + t2 * (1.0f / 9.0f)))));
    return e + log_m * kLog2E;
}

} // namespace inkgrid
