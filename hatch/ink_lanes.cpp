#include "hatch/hatch.h"

#include "hatch/slab_math.h"

#include <algorithm>
#include <cmath>

namespace inkgrid::hatch {

namespace {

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
            const float u = (axis.x * rx + axis.y * ry + axis.z * rz) * inv_scale;
            const float cosine =
                axis.x * in.normal[0][i] + axis.y * in.normal[1][i] + axis.z * in.normal[2][i];
            const float half_width =
                width * (detail::width_factor_from_cosine(cosine) * in.width_scale[i]);
            if constexpr (mode == Antialias::coverage) {
                const float ax =
                    axis.x * in.dpdx[0][i] + axis.y * in.dpdx[1][i] + axis.z * in.dpdx[2][i];
                const float ay =
                    axis.x * in.dpdy[0][i] + axis.y * in.dpdy[1][i] + axis.z * in.dpdy[2][i];
                const float half_extent = 0.5f * std::sqrt(ax * ax + ay * ay) * inv_scale;
                return detail::slab_coverage(u, gap, inv_gap, half_width, half_extent);
            } else if constexpr (mode == Antialias::paper) {
                return detail::paper_blend(u, gap, half_width);
            } else {
                return detail::slab_coverage(u, gap, inv_gap, half_width, 0.0f);
            }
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
    if (params.tone == Tone::smooth) { // exp2 per sample: left to the one-sample path
        for (int i = 0; i < kLanes; ++i) {
            const auto lane = [&](const float(&v)[3][kLanes]) {
                return glm::vec3(v[0][i], v[1][i], v[2][i]);
            };
            SlabSample s = make_slab_sample(frame, lane(in.point), lane(in.normal), lane(in.dpdx),
                                            lane(in.dpdy));
            s.width_factor *= in.width_scale[i];
            out[i] = ink(params, in.energy[i], s);
        }
        return;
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
