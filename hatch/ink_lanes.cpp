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

/// The stepped tone under one anti-aliasing mode; `mode` is a template argument so that the loop
/// body has no branch left.
template <Antialias mode>
void stepped_lanes(const HatchParams& params, const GridFrame& frame, const SampleLanes& in,
                   float out[kLanes]) {
    const float inv_scale = 1.0f / frame.scale;
    const std::uint8_t table = params.pattern.table;
    const glm::vec3 origin = frame.origin;
    // Tricky: the axes are copied out of the matrix into plain scalars; a loop that reads them
    // through the matrix's index operator is not vectorised.
    // The same for the parameters, which `out` could otherwise alias.
    const glm::vec3 a0 = frame.axes[0], a1 = frame.axes[1], a2 = frame.axes[2];
    const float g0 = params.gap, w0 = params.width, k = params.k;
    float result[kLanes];
    for (int i = 0; i < kLanes; ++i) {
        const float e = in.energy[i];
        const float gap = detail::adapted_gap(g0, k, e), inv_gap = 1.0f / gap;
        const float width = detail::adapted_width(w0, k, e);
        const float rx = in.point[0][i] - origin.x, ry = in.point[1][i] - origin.y,
                    rz = in.point[2][i] - origin.z;
        const auto slab = [&](glm::vec3 axis) {
            const SlabLane s = slab_lane<mode>(in, i, axis, rx, ry, rz, inv_scale);
            const float half_width = width * s.width_factor;
            if constexpr (mode == Antialias::paper)
                return detail::paper_blend(s.u, gap, half_width);
            return detail::slab_coverage(s.u, gap, inv_gap, half_width, s.half_extent);
        };
        result[i] = detail::pattern_coverage(table, slab(a0), slab(a1), slab(a2));
    }
    std::copy(result, result + kLanes, out);
}

/// The smooth tone under one anti-aliasing mode, as ink() has it: the planes of the octave above
/// keep a width that shrinks as w0 2^-kE, and the planes between them fade out with the octave's
/// fraction.
template <Antialias mode>
void smooth_lanes(const HatchParams& params, const GridFrame& frame, const SampleLanes& in,
                  float out[kLanes]) {
    const float inv_scale = 1.0f / frame.scale;
    const std::uint8_t table = params.pattern.table;
    const glm::vec3 origin = frame.origin;
    const glm::vec3 a0 = frame.axes[0], a1 = frame.axes[1], a2 = frame.axes[2];
    const float g0 = params.gap, w0 = params.width, k = params.k;
    // Tricky: std::exp2 is a call into libm, which keeps a loop scalar; in a loop of its own it
    // leaves the one below free to vectorise, with the same widths as ink().
    float width[kLanes];
    for (int i = 0; i < kLanes; ++i) width[i] = w0 * std::exp2(-(k * in.energy[i]));
    float result[kLanes];
    for (int i = 0; i < kLanes; ++i) {
        const float x = k * in.energy[i];
        const float octave = std::floor(x);
        const float f = x - octave;
        const float fine_gap = g0 * detail::pow2i(int(octave));
        const float coarse_gap = 2.0f * fine_gap, inv_coarse_gap = 1.0f / coarse_gap;
        const float rx = in.point[0][i] - origin.x, ry = in.point[1][i] - origin.y,
                    rz = in.point[2][i] - origin.z;
        const auto slab = [&](glm::vec3 axis) {
            const SlabLane s = slab_lane<mode>(in, i, axis, rx, ry, rz, inv_scale);
            const float w = width[i] * s.width_factor;
            float kept = 0.0f, fading = 0.0f;
            if constexpr (mode == Antialias::paper) {
                kept = detail::paper_blend(s.u, coarse_gap, w);
                fading = detail::paper_blend(s.u - fine_gap, coarse_gap, w * (1.0f - f));
            } else {
                kept = detail::slab_coverage(s.u, coarse_gap, inv_coarse_gap, w, s.half_extent);
                fading = detail::slab_coverage(s.u - fine_gap, coarse_gap, inv_coarse_gap,
                                               w * (1.0f - f), s.half_extent);
            }
            return std::min(1.0f, kept + fading);
        };
        result[i] = detail::pattern_coverage(table, slab(a0), slab(a1), slab(a2));
    }
    std::copy(result, result + kLanes, out);
}

} // namespace

void ink_lanes(const HatchParams& params, const GridFrame& frame, const SampleLanes& in,
               float out[kLanes]) {
    if (params.pattern.constant()) {
        for (int i = 0; i < kLanes; ++i) out[i] = params.pattern.table ? 1.0f : 0.0f;
        return;
    }
    if (params.tone == Tone::smooth) {
        switch (params.antialias) {
        case Antialias::coverage:
            return smooth_lanes<Antialias::coverage>(params, frame, in, out);
        case Antialias::paper:
            return smooth_lanes<Antialias::paper>(params, frame, in, out);
        case Antialias::none:
            return smooth_lanes<Antialias::none>(params, frame, in, out);
        }
    }
    switch (params.antialias) {
    case Antialias::coverage:
        return stepped_lanes<Antialias::coverage>(params, frame, in, out);
    case Antialias::paper:
        return stepped_lanes<Antialias::paper>(params, frame, in, out);
    case Antialias::none:
        return stepped_lanes<Antialias::none>(params, frame, in, out);
    }
}

} // namespace inkgrid::hatch
