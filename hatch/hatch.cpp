#include "hatch/hatch.h"

#include "hatch/slab_math.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace inkgrid::hatch {

namespace {
glm::mat3 rotation_xyz(glm::vec3 degrees) {
    const glm::vec3 r = glm::radians(degrees);
    const float cx = std::cos(r.x), sx = std::sin(r.x);
    const float cy = std::cos(r.y), sy = std::sin(r.y);
    const float cz = std::cos(r.z), sz = std::sin(r.z);
    // Column-major: each glm::mat3 constructor argument group is a column.
    const glm::mat3 rx(1, 0, 0, 0, cx, sx, 0, -sx, cx);
    const glm::mat3 ry(cy, 0, -sy, 0, 1, 0, sy, 0, cy);
    const glm::mat3 rz(cz, sz, 0, -sz, cz, 0, 0, 0, 1);
    return rz * ry * rx;
}
} // namespace

GridFrame make_grid_frame(glm::vec3 rotate_degrees, float scale, glm::vec3 offset) {
    return GridFrame{rotation_xyz(rotate_degrees), offset, scale};
}

GridFrame attach_grid_frame(const GridFrame& frame, const glm::mat3& rotation,
                            glm::vec3 translation) {
    return GridFrame{rotation * frame.axes, rotation * frame.origin + translation, frame.scale};
}

SlabSample make_slab_sample(const GridFrame& frame, glm::vec3 point, glm::vec3 normal,
                            glm::vec3 dpdx, glm::vec3 dpdy) {
    const float inv_scale = 1.0f / frame.scale;
    const glm::vec3 rel = point - frame.origin;
    SlabSample s;
    for (int a = 0; a < 3; ++a) {
        const glm::vec3 axis = frame.axes[a];
        s.grid[a] = glm::dot(axis, rel) * inv_scale;
        s.width_factor[a] = width_factor(axis, normal);
        // The footprint parallelogram projected on the axis, replaced by the box of the same
        // variance: tighter than the projection's full extent, which over-blurs.
        const float ax = glm::dot(axis, dpdx), ay = glm::dot(axis, dpdy);
        s.half_extent[a] = 0.5f * std::sqrt(ax * ax + ay * ay) * inv_scale;
    }
    return s;
}

float adapted_gap(float g0, float k, float energy) {
    return detail::adapted_gap(g0, k, energy);
}

float adapted_width(float w0, float k, float energy) {
    return detail::adapted_width(w0, k, energy);
}

float width_factor(glm::vec3 slab_normal, glm::vec3 surface_normal) {
    return detail::width_factor_from_cosine(glm::dot(slab_normal, surface_normal));
}

float nearest_plane_distance(float u, float gap) {
    return detail::nearest_plane_distance(u, gap);
}

float slab_coverage(float u, float gap, float half_width, float half_extent) {
    return detail::slab_coverage(u, gap, half_width, half_extent);
}

float pattern_coverage(Pattern pattern, glm::vec3 c) {
    return detail::pattern_coverage(pattern.table, c.x, c.y, c.z);
}

float paper_blend(float u, float gap, float half_width) {
    return detail::paper_blend(u, gap, half_width);
}

namespace {
/// One slab set's value in [0, 1] under the chosen anti-aliasing.
float slab_value(Antialias mode, float u, float gap, float half_width, float half_extent) {
    switch (mode) {
    case Antialias::coverage:
        return detail::slab_coverage(u, gap, half_width, half_extent);
    case Antialias::paper:
        return detail::paper_blend(u, gap, half_width);
    case Antialias::none:
        break;
    }
    return detail::slab_coverage(u, gap, half_width, 0.0f);
}
} // namespace

float ink(const HatchParams& params, float energy, const SlabSample& sample) {
    // Constant patterns need no grid (and give exactly what the table would).
    if (params.pattern.constant()) return params.pattern.table ? 1.0f : 0.0f;
    const float x = params.k * energy;
    glm::vec3 c;
    if (params.tone == Tone::stepped) {
        const float gap = adapted_gap(params.gap, params.k, energy);
        const float width = adapted_width(params.width, params.k, energy);
        for (int a = 0; a < 3; ++a)
            c[a] = slab_value(params.antialias, sample.grid[a], gap, width * sample.width_factor[a],
                              sample.half_extent[a]);
    } else {
        // Octave n = floor(x) with fraction f: the planes of octave n + 1 (every other plane,
        // gap 2 g) keep a width that shrinks continuously as w0 2^-x; the planes in between fade
        // from that width to nothing as f goes to 1. At f = 0 this is the stepped grid of octave
        // n, at f -> 1 that of octave n + 1, and lighter lines always continue into darker areas.
        const float octave = std::floor(x);
        const float f = x - octave;
        const float fine_gap = params.gap * detail::pow2i(int(octave));
        const float coarse_gap = 2.0f * fine_gap;
        const float width = params.width * std::exp2(-x);
        for (int a = 0; a < 3; ++a) {
            const float w = width * sample.width_factor[a];
            const float kept =
                slab_value(params.antialias, sample.grid[a], coarse_gap, w, sample.half_extent[a]);
            const float fading = slab_value(params.antialias, sample.grid[a] - fine_gap, coarse_gap,
                                            w * (1.0f - f), sample.half_extent[a]);
            c[a] = std::min(1.0f, kept + fading);
        }
    }
    return pattern_coverage(params.pattern, c);
}

} // namespace inkgrid::hatch
