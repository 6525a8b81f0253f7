// Hall's adaptive slab grid: energy, gap and width adaptation, the per-axis slab test and its
// anti-aliased form, combined through a pattern into the fraction of a sample drawn in shadow
// colour ("ink"). Pure math on GLM types; see METHOD.md for the specification.
#pragma once

#include "hatch/pattern.h"

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

namespace inkgrid::hatch {

/// How the slab decisions become ink.
enum class Antialias {
    coverage, ///< fraction of the sample footprint inside each slab set, combined through the table
    paper,    ///< Hall's cheap blend: linear in the distance to the nearest plane, per slab set
    none,     ///< hard 0/1 decisions at the sample point (Hall's b_a)
};

/// How energy maps to the grid.
enum class Tone {
    stepped, ///< Hall's floor(k E): the grid changes in octaves at E = n / k
    smooth,  ///< cross-fades between octaves: the planes that the next lighter octave drops thin
             ///< out gradually, so tone follows E without bands
};

/// One style's grid parameters (Hall's g0, w0, k), lengths in grid units.
struct HatchParams {
    Pattern pattern{0xfe}; ///< crosshatch, 01111111
    float gap = 0.05f;     ///< g0: inter-plane gap in the darkest region
    float width = 0.01f;   ///< w0: slab half-width in the darkest region (E = 0)
    float k = 3.0f;        ///< rate of adaptation: one octave of gap per 1/k of energy
    Antialias antialias = Antialias::coverage;
    Tone tone = Tone::stepped;
};

/// A grid placed in world space: three orthonormal slab normals, an origin and a uniform scale.
/// Grid coordinate a of a world point p is dot(axis_a, p - origin) / scale.
struct GridFrame {
    glm::mat3 axes{1.0f}; ///< column a is the unit normal of slab set a, in world space
    glm::vec3 origin{0.0f};
    float scale = 1.0f;
};

/// A grid rotated about x, then y, then z (degrees), scaled, with its origin at `offset`.
GridFrame make_grid_frame(glm::vec3 rotate_degrees, float scale, glm::vec3 offset);

/// `frame` carried along by a rigid motion (rotation then translation) of the object it is
/// anchored to.
GridFrame attach_grid_frame(const GridFrame& frame, const glm::mat3& rotation,
                            glm::vec3 translation);

/// What the slab test needs to know about one shading sample, all in grid units.
struct SlabSample {
    glm::vec3 grid{0.0f};         ///< (u, v, w)
    glm::vec3 width_factor{1.0f}; ///< |n_a x m| per slab set, m the shading normal
    glm::vec3 half_extent{0.0f};  ///< half-width of the footprint's box filter along each axis
};

/// Builds the SlabSample of a world-space point with unit shading normal `normal` and sample
/// footprint spanned by the world-space differentials `dpdx`, `dpdy` (zero for a point sample).
SlabSample make_slab_sample(const GridFrame& frame, glm::vec3 point, glm::vec3 normal,
                            glm::vec3 dpdx, glm::vec3 dpdy);

/// E = max(r, g, b) of the lit colour, clamped to [0, 1]. Inline, so that loops over many
/// samples vectorise.
inline float energy(glm::vec3 lit_color) {
    const float e = lit_color.r > lit_color.g ? lit_color.r : lit_color.g;
    const float m = e > lit_color.b ? e : lit_color.b;
    return m < 0.0f ? 0.0f : (m > 1.0f ? 1.0f : m);
}

/// g(E) = g0 2^floor(k E).
float adapted_gap(float g0, float k, float energy);

/// w(E) = w0 2^floor(-k E), before the orientation factor.
float adapted_width(float w0, float k, float energy);

/// |n x m| for unit vectors: the sine of the angle between slab normal and surface normal.
float width_factor(glm::vec3 slab_normal, glm::vec3 surface_normal);

/// Distance from coordinate u to the nearest plane of a set with gap `gap` (planes at gap * Z).
float nearest_plane_distance(float u, float gap);

/// Fraction of the interval [u - half_extent, u + half_extent] inside the slabs of one set
/// (half-width `half_width`, gap `gap`): the box-filtered pulse train. With half_extent 0 it is
/// Hall's b: 1 when the nearest plane is within half_width, and 0 whenever half_width is 0.
float slab_coverage(float u, float gap, float half_width, float half_extent);

/// Hall's blend for one set, made symmetric: 1 on a plane, falling linearly to 0 at the slab's
/// edge (the distance d normalised by the half-width), 0 outside and wherever half_width is 0.
float paper_blend(float u, float gap, float half_width);

/// The pattern's table interpolated at per-set coverages c (multilinear, so 0/1 inputs give the
/// table entry and a constant table gives its constant exactly).
float pattern_coverage(Pattern pattern, glm::vec3 c);

/// Fraction of the sample drawn in shadow colour, in [0, 1].
float ink(const HatchParams& params, float energy, const SlabSample& sample);

/// How many samples ink_lanes() takes at once: one 16-wide ray packet.
inline constexpr int kLanes = 16;

/// kLanes samples of one grid and style in structure-of-arrays form: what make_slab_sample()
/// and ink() take one at a time, in world space.
struct alignas(64) SampleLanes {
    float point[3][kLanes];  ///< x, y, z of each sample's point
    float normal[3][kLanes]; ///< unit shading normal
    float dpdx[3][kLanes];   ///< footprint differentials (zero for point samples)
    float dpdy[3][kLanes];
    float width_scale[kLanes]; ///< multiplies the width factor (for widths in pixels), else 1
    float energy[kLanes];
};

/// ink(params, energy, make_slab_sample(frame, point, normal, dpdx, dpdy)) of every lane, with
/// each width factor multiplied by its width_scale. The same formulas in a loop the compiler
/// vectorises: equal to the one-sample path up to floating-point contraction.
void ink_lanes(const HatchParams& params, const GridFrame& frame, const SampleLanes& samples,
               float ink[kLanes]);

} // namespace inkgrid::hatch
