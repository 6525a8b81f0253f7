#include "hatch/hatch.h"

#include "hatch/slab_math.h"

#include <algorithm>
#include <cmath>

namespace inkgrid::hatch {

namespace {

/// What one slab set needs of lane i, in grid units: its coordinate u, its width factor times the
/// lane's width scale, and the footprint's half-extent along it (0 unless `mode` filters).
struct SlabLane {
    float u, width_factor, half_extent;
};

/// The SlabLane of lane i for the set with unit normal `axis`, the lane's point at (rx, ry, rz)
/// from the grid's origin. Inline, so that the lane loops vectorise.
template <Antialias mode>
inline SlabLane slab_lane(const SampleLanes& in, int i, glm::vec3 axis, float rx, float ry,
                          float rz, float inv_scale) {
    SlabLane s;
    s.u = (axis.x * rx + axis.y * ry + axis.z * rz) * inv_scale;
    const float cosine =
        axis.x * in.normal[0][i] + axis.y * in.normal[1][i] + axis.z * in.normal[2][i];
    s.width_factor = detail::width_factor_from_cosine(cosine) * in.width_scale[i];
    s.half_extent = 0.0f;
    if constexpr (mode == Antialias::coverage) {
        const float ax = axis.x * in.dpdx[0][i] + axis.y * in.dpdx[1][i] + axis.z * in.dpdx[2][i];
        const float ay = axis.x * in.dpdy[0][i] + axis.y * in.dpdy[1][i] + axis.z * in.dpdy[2][i];
        s.half_extent = 0.5f * std::sqrt(ax * ax + ay * ay) * inv_scale;
    }
    return s;
}

/// One slab set's value in [0, 1] under `mode`: the box-filtered coverage, Hall's blend, or the
/// point test (coverage with no footprint, which slab_lane() leaves at 0).
template <Antialias mode>
inline float slab_value(float u, float gap, float inv_gap, float half_width, float half_extent) {
    if constexpr (mode == Antialias::paper) return detail::paper_blend(u, gap, half_width);
    return detail::slab_coverage(u, gap, inv_gap, half_width, half_extent);
}

/// ink() of every lane in one tone and anti-aliasing mode, both template arguments so that the
/// loop body has no branch left. The smooth tone, as ink() has it: the planes of the octave above
/// keep a width that shrinks as w0 2^-kE, and the planes between them fade out with the octave's
/// fraction.
template <Tone tone, Antialias mode>
void tone_lanes(const HatchParams& params, const GridFrame& frame, const SampleLanes& in,
                float out[kLanes]) {
    const float inv_scale = 1.0f / frame.scale;
    const std::uint8_t table = params.pattern.table;
    const glm::vec3 origin = frame.origin;
    // Tricky: the axes are copied out of the matrix into plain scalars; a loop that reads them
    // through the matrix's index operator is not vectorised.
    // The same for the parameters, which `out` could otherwise alias.
    const glm::vec3 a0 = frame.axes[0], a1 = frame.axes[1], a2 = frame.axes[2];
    const float g0 = params.gap, w0 = params.width, k = params.k;
    // Tricky: std::exp2 is a call into libm, which keeps a loop scalar; in a loop of its own it
    // leaves the one below free to vectorise, with the same widths as ink().
    [[maybe_unused]] float smooth_width[kLanes];
    if constexpr (tone == Tone::smooth)
        for (int i = 0; i < kLanes; ++i) smooth_width[i] = w0 * std::exp2(-(k * in.energy[i]));
    float result[kLanes];
    for (int i = 0; i < kLanes; ++i) {
        const float e = in.energy[i];
        // The gap of the planes drawn at full width, and that width; the smooth tone also fades
        // the planes halfway between them (fine_gap off), thinned by the octave's fraction f.
        float gap = 0.0f, width = 0.0f;
        [[maybe_unused]] float fine_gap = 0.0f, f = 0.0f;
        if constexpr (tone == Tone::stepped) {
            gap = detail::adapted_gap(g0, k, e);
            width = detail::adapted_width(w0, k, e);
        } else {
            const float x = k * e;
            const float octave = std::floor(x);
            f = x - octave;
            fine_gap = g0 * detail::pow2i(int(octave));
            gap = 2.0f * fine_gap;
            width = smooth_width[i];
        }
        const float inv_gap = 1.0f / gap;
        const float rx = in.point[0][i] - origin.x, ry = in.point[1][i] - origin.y,
                    rz = in.point[2][i] - origin.z;
        const auto slab = [&](glm::vec3 axis) {
            const SlabLane s = slab_lane<mode>(in, i, axis, rx, ry, rz, inv_scale);
            const float w = width * s.width_factor;
            const float kept = slab_value<mode>(s.u, gap, inv_gap, w, s.half_extent);
            if constexpr (tone == Tone::stepped) return kept;
            const float fading =
                slab_value<mode>(s.u - fine_gap, gap, inv_gap, w * (1.0f - f), s.half_extent);
            return std::min(1.0f, kept + fading);
        };
        result[i] = detail::pattern_coverage(table, slab(a0), slab(a1), slab(a2));
    }
    std::copy(result, result + kLanes, out);
}

/// tone_lanes() for the anti-aliasing mode of `params`.
template <Tone tone>
void mode_lanes(const HatchParams& params, const GridFrame& frame, const SampleLanes& in,
                float out[kLanes]) {
    switch (params.antialias) {
    case Antialias::coverage:
        return tone_lanes<tone, Antialias::coverage>(params, frame, in, out);
    case Antialias::paper:
        return tone_lanes<tone, Antialias::paper>(params, frame, in, out);
    case Antialias::none:
        return tone_lanes<tone, Antialias::none>(params, frame, in, out);
    }
}

} // namespace

void ink_lanes(const HatchParams& params, const GridFrame& frame, const SampleLanes& in,
               float out[kLanes]) {
    if (params.pattern.constant()) {
        for (int i = 0; i < kLanes; ++i) out[i] = params.pattern.table ? 1.0f : 0.0f;
        return;
    }
    if (params.tone == Tone::smooth) return mode_lanes<Tone::smooth>(params, frame, in, out);
    return mode_lanes<Tone::stepped>(params, frame, in, out);
}

} // namespace inkgrid::hatch
