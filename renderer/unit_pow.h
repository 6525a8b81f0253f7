// x^n for the Phong specular term, written so that a loop over a packet's lanes vectorises:
// std::pow is a call into libm per lane, and a scalar loop between two vector loops also stalls
// the vector loads that read its stores. Internal to renderer/.
#pragma once

#include "renderer/fast_log2.h"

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
    constexpr float kLn2 = 0.693147180559945309f;
    // n log2 x, kept in [-127, 0] so that the exponent below stays in range whatever comes in:
    // above 0 (x a rounding above 1) as 0, below -127 or NaN as -127, a result of 0.
    const float log_power = n * log2_positive(x);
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
