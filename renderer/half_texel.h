// A texel as the MIP pyramid holds it: linear RGB in three IEEE half floats (and a zero), eight
// bytes where float RGB takes twelve. A minified lookup reads eight texels a probe from levels
// that do not fit in the core's cache, and waits on memory more than it computes: with the
// smaller texel the default kitchen's lookups took about 14 % less time at 0.25 and 1 megapixels
// (5 % at 4, where they read one level). A half keeps 11 significant bits, a relative error of at
// most 2^-11, a twentieth of an 8-bit step of the sRGB output. Internal to renderer/.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#if defined(__x86_64__)
#include <emmintrin.h>
#endif
#if defined(__F16C__)
#include <immintrin.h>
#endif

#include <Imath/half.h>
#include <glm/vec3.hpp>

namespace inkgrid {

/// Four floats in one SSE register (a GCC and Clang vector extension).
using Float4 = float __attribute__((vector_size(16)));

/// Red, green, blue and a zero, each the bits of an IEEE 754 half.
struct alignas(8) HalfTexel {
    std::uint16_t bits[4];
};

/// The largest finite half.
inline constexpr float kLargestHalf = 65504.0f;

/// The half nearest to `f`, ties to even, as bits; NaN gives a NaN. Imath's conversion (the one
/// OpenEXR uses): one instruction with F16C, integer arithmetic on the float's bits without it.
inline std::uint16_t half_bits(float f) {
    return imath_float_to_half(f);
}

/// The value of half bits `h`, exactly, from its fields: the reference the vector conversions
/// are tested against, and widen() where neither is available.
inline float half_value(std::uint16_t h) {
    const int exponent = (h >> 10) & 0x1f, mantissa = h & 0x3ff;
    const float sign = h & 0x8000u ? -1.0f : 1.0f;
    if (exponent == 31) return mantissa ? std::numeric_limits<float>::quiet_NaN() : sign * INFINITY;
    if (exponent == 0) return sign * std::ldexp(float(mantissa), -24);
    return sign * std::ldexp(float(1024 + mantissa), exponent - 25);
}

/// Each channel rounded to the nearest half, ties to even. Finite values beyond the half's range
/// become ±kLargestHalf rather than infinite; infinities and NaN stay infinite and NaN.
inline HalfTexel to_half_texel(glm::vec3 c) {
    HalfTexel t{};
    for (int i = 0; i < 3; ++i) {
        float v = c[i];
        if (std::isfinite(v)) v = std::clamp(v, -kLargestHalf, kLargestHalf);
        t.bits[i] = half_bits(v);
    }
    return t;
}

#if defined(__x86_64__)
/// widen() without the F16C instructions, in SSE2 alone: exact for every half, subnormals,
/// infinities and NaN included. The magnitude's bits, moved into a float's, read as a float 2^112
/// too small; one multiply puts the exponent right and normalises subnormals on the way.
inline Float4 widen_sse2(const HalfTexel& t) {
    __m128i h = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(&t));
    h = _mm_unpacklo_epi16(h, _mm_setzero_si128()); // each half in the low bits of a 32-bit lane
    const __m128i magnitude = _mm_and_si128(h, _mm_set1_epi32(0x7fff));
    const __m128i sign = _mm_slli_epi32(_mm_xor_si128(h, magnitude), 16);
    const __m128 scaled = _mm_mul_ps(_mm_castsi128_ps(_mm_slli_epi32(magnitude, 13)),
                                     _mm_castsi128_ps(_mm_set1_epi32((127 + 112) << 23)));
    // Infinity and NaN (an exponent of all ones) keep an exponent of all ones.
    const __m128i not_finite = _mm_cmpgt_epi32(magnitude, _mm_set1_epi32(0x7bff));
    const __m128i high = _mm_or_si128(sign, _mm_and_si128(not_finite, _mm_set1_epi32(0xff << 23)));
    return Float4(_mm_or_ps(scaled, _mm_castsi128_ps(high)));
}

#endif

/// The texel's four halves as floats, exactly (the fourth is 0): one instruction with F16C.
inline Float4 widen(const HalfTexel& t) {
#if defined(__F16C__)
    return Float4(_mm_cvtph_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(&t))));
#elif defined(__x86_64__)
    return widen_sse2(t);
#else
    return Float4{half_value(t.bits[0]), half_value(t.bits[1]), half_value(t.bits[2]), 0.0f};
#endif
}

inline glm::vec3 to_vec3(const HalfTexel& t) {
    const Float4 v = widen(t);
    return {v[0], v[1], v[2]};
}

} // namespace inkgrid
