// x^n for the Phong specular term, written so that a loop over a packet's lanes vectorises:
// std::pow is a call into libm per lane, and a scalar loop between two vector loops also stalls
// the vector loads that read its stores. Internal to renderer/.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace inkgrid {

/// x^n for x in [0, 1] and n >= 0, as 2^(n log2 x), inline and branch-free. Its relative error
/// is about |n log2 x| times 2e-7 (tested: below 4e-6 wherever x^n > 1e-6, to n = 1e6), results
/// below 2^-126 are 0, and 0^n is 0 for n > 0 and 1 for n = 0, as std::pow has them. Outside
/// its domain it stays defined and in [0, 1]: x above 1 gives 1, a NaN gives 0 or 1.
inline float unit_pow(float x, float n) {
    constexpr float kLog2E = 1.44269504088896341f;
    constexpr float kLn2 = 0.693147180559945309f;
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
    // n log2 x, kept in [-127, 0] so that the exponent below stays in range whatever comes in:
    // above 0 (x a rounding above 1) as 0, below -127 or NaN as -127, a result of 0.
    const float log_power = n * (e + log_m * kLog2E);
    const float y = log_power > -127.0f ? std::min(log_power, 0.0f) : -127.0f;
    // 2^y = 2^k e^(f ln 2) with k the nearest integer, |f| <= 1/2: Taylor to degree 7 is within
    // 1e-8 there.
    const float k = std::floor(y + 0.5f);
    const float z = (y - k) * kLn2;
    const float exp_z =
        1.0f +
        z * (1.0f +
             z * (1.0f / 2.0f +
                  z * (1.0f / 6.0f +
                       z * (1.0f / 24.0f +
                            z * (1.0f / 120.0f + z * (1.0f / 720.0f + z * (1.0f / 5040.0f)))))));
    const float scale = std::bit_cast<float>(std::int32_t(std::max(k, -126.0f) + 127.0f) << 23);
    const float power = k < -126.0f ? 0.0f : exp_z * scale;
    return x > 0.0f ? power : (n > 0.0f ? 0.0f : 1.0f);
}

} // namespace inkgrid
