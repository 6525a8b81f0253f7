// The slab formulas of one sample as branch-free inline functions. hatch.cpp's one-sample API and
// ink_lanes()'s batch both call them, so there is one implementation; inlined into a loop over
// many samples, they let the compiler turn every `?:` into a blend and vectorise the loop.
// Internal to hatch/.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

namespace inkgrid::hatch::detail {

/// 2^n as a float, exactly, without a call into libm (n clamped to the normal range).
inline float pow2i(int n) {
    n = std::clamp(n, -126, 127);
    return std::bit_cast<float>(std::uint32_t(n + 127) << 23);
}

/// g(E) = g0 2^floor(k E) and w(E) = w0 2^floor(-k E).
inline float adapted_gap(float g0, float k, float energy) {
    return g0 * pow2i(int(std::floor(k * energy)));
}
inline float adapted_width(float w0, float k, float energy) {
    return w0 * pow2i(int(std::floor(-k * energy)));
}

/// |n x m| from c = n . m of unit vectors.
inline float width_factor_from_cosine(float c) {
    return std::sqrt(std::max(0.0f, 1.0f - c * c));
}

/// Position of u within its period, in [0, gap]; `inv_gap` is 1 / gap. (The product can round
/// to just below a whole period where the quotient would not; every use below is continuous
/// across period boundaries, so that changes nothing but the last bit.)
inline float in_period(float u, float gap, float inv_gap) {
    return u - gap * std::floor(u * inv_gap);
}
inline float in_period(float u, float gap) {
    return in_period(u, gap, 1.0f / gap);
}

inline float nearest_plane_distance(float u, float gap) {
    const float r = in_period(u, gap);
    return std::clamp(std::min(r, gap - r), 0.0f, 0.5f * gap);
}

/// See hatch::slab_coverage; `inv_gap` is 1 / gap, which a caller with several slab sets of one
/// gap divides once. Every case is computed and the right one selected at the end.
inline float slab_coverage(float u, float gap, float inv_gap, float half_width, float half_extent) {
    const float r = in_period(u, gap, inv_gap);
    const float point = std::min(r, gap - r) <= half_width ? 1.0f : 0.0f;
    // Ink accumulated from 0 to x: 2w per whole period, plus the partial slabs of the last one
    // (a period [0, gap) is inked on [0, w] and [gap - w, gap)).
    const auto cumulative = [gap, inv_gap, half_width](float x) {
        const float periods = std::floor(x * inv_gap);
        const float s = x - periods * gap;
        return periods * 2.0f * half_width + std::min(s, half_width) +
               std::max(0.0f, s - (gap - half_width));
    };
    const float covered = cumulative(r + half_extent) - cumulative(r - half_extent);
    // Tricky: with half_extent 0 this divides by zero; the result is not selected then.
    const float box = std::clamp(covered / (2.0f * half_extent), 0.0f, 1.0f);
    // Below a thousandth of a gap, float cancellation in the box filter costs more than point
    // sampling loses; both give the same answer at that scale.
    float c = half_extent < 1e-3f * gap ? point : box;
    c = half_width >= 0.5f * gap ? 1.0f : c;
    return half_width > 0.0f ? c : 0.0f; // parallel to the set: no lines, even on a plane
}
inline float slab_coverage(float u, float gap, float half_width, float half_extent) {
    return slab_coverage(u, gap, 1.0f / gap, half_width, half_extent);
}

inline float paper_blend(float u, float gap, float half_width) {
    const float b = std::max(0.0f, 1.0f - nearest_plane_distance(u, gap) / half_width);
    return half_width > 0.0f ? b : 0.0f;
}

/// The table's entry i as 0 or 1.
inline float table_entry(std::uint8_t table, int i) {
    return float((table >> i) & 1u);
}

/// See hatch::pattern_coverage.
inline float pattern_coverage(std::uint8_t table, float cu, float cv, float cw) {
    // Tricky: a + t (b - a) (not (1 - t) a + t b) keeps constant tables exact.
    const auto lerp = [](float a, float b, float t) { return a + t * (b - a); };
    const float uv00 = lerp(table_entry(table, 0), table_entry(table, 1), cw);
    const float uv01 = lerp(table_entry(table, 2), table_entry(table, 3), cw);
    const float uv10 = lerp(table_entry(table, 4), table_entry(table, 5), cw);
    const float uv11 = lerp(table_entry(table, 6), table_entry(table, 7), cw);
    return lerp(lerp(uv00, uv01, cv), lerp(uv10, uv11, cv), cu);
}

} // namespace inkgrid::hatch::detail
