// Ink outlines from probe rays (Choudhury and Parker, "Ray tracing NPR-style feature lines",
// 2009): around each camera sample, rays on rings in the image plane are compared with the
// sample's own surface; where they differ, a line runs between them. This file holds the pure
// part: comparing two surfaces, deciding whose line it is, and turning the fraction of differing
// probes into anti-aliased coverage. Internal to renderer/.
#pragma once

#include "renderer/packet.h"
#include "renderer/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace inkgrid {

/// What a camera sample or a probe ray found, as outline detection compares it.
struct ProbeSurface {
    std::uint32_t object = kNoHit; ///< kNoHit: the background
    std::uint32_t material = 0;
    bool curved = false;      ///< an analytic surface, whose normal never creases
    glm::vec3 position{0.0f}; ///< world space
    glm::vec3 ng{0.0f};       ///< unit geometric normal, facing the camera
    glm::vec3 origin{0.0f};   ///< where the ray started: the eye, or a point of an
                              ///< orthographic camera's plane
    glm::vec3 dir{0.0f};      ///< unit ray direction
    float t = 0.0f;           ///< distance along the ray
};

/// One object's outline, ready for the inner loop: the kinds it draws and its width in pixels
/// of this render.
struct OutlineRule {
    bool silhouette = false, boundary = false, crease = false, intersection = false;
    float cos_crease = 0.5f;
    /// Screen neighbours are closer than a ring's probes to its samples: they are held to half
    /// the crease angle, whether or not this object draws lines, so the screen errs towards
    /// tracing rings.
    float screen_cos_crease = 0.5f;
    float width = 0.0f; ///< pixels, before the taper
    glm::vec3 color{0.0f};
    float taper_near = 0.0f, taper_far = 0.0f, taper_scale = 1.0f;

    bool draws_any() const { return silhouette || boundary || crease || intersection; }
    /// Line width in pixels at distance `depth` along the camera's ray.
    float width_at(float depth) const;
    /// The widest this line gets at any depth.
    float max_width() const;
};

/// The rule for `outline` in an image `image_height` pixels high, relative widths scaled from
/// `reference_height` (0: no scaling).
OutlineRule make_outline_rule(const Outline& outline, int image_height, int reference_height);

/// Whose line lies between a sample's surface and a probe's: the object whose style draws it.
struct LineOwner {
    std::uint32_t object = kNoHit; ///< kNoHit: no line
    float depth = 0.0f;            ///< where the owner was seen, for its width taper
};

/// What depths are compared against: two surfaces are one where either's tangent plane
/// predicts the other's depth to within `threshold` times scale(t) of the ray's distance t.
/// That is t itself for a perspective camera, whose pixels widen with distance, and a fixed
/// length for an orthographic one, whose pixels do not: its view's height.
struct DepthTolerance {
    float threshold = 0.02f;
    float per_distance = 1.0f; ///< 1: perspective; 0: orthographic
    float fixed = 0.0f;        ///< 0: perspective; the view's height: orthographic
    /// t * 1 + 0 is t to the bit, so that a perspective camera's comparisons are the plain ones.
    float scale(float t) const { return t * per_distance + fixed; }
};

/// Error, relative to tolerance.scale(), with which the tangent plane of `a` predicts the depth
/// along `b`'s ray (infinite when the plane does not face that ray).
inline float plane_depth_error(const ProbeSurface& a, const ProbeSurface& b,
                               const DepthTolerance& tolerance) {
    const float facing = glm::dot(b.dir, a.ng);
    if (!(facing < -1e-6f)) return std::numeric_limits<float>::infinity();
    const float predicted = glm::dot(a.position - b.origin, a.ng) / facing;
    return std::abs(b.t - predicted) / tolerance.scale(b.t);
}

/// Compares a probe with its sample's centre. Lines, in order of precedence:
/// - silhouette: one side is background, or the depths are not continuous; the nearer surface's
///   object owns it;
/// - intersection: two objects meet with continuous depth; owned by the centre's object if its
///   style draws intersections, else by the probe's;
/// - boundary: one object, two materials;
/// - crease: one object, facet normals further apart than its crease angle (meshes only).
/// `rules` holds one rule per object.
inline LineOwner line_owner(const ProbeSurface& centre, const ProbeSurface& probe,
                            std::span<const OutlineRule> rules, const DepthTolerance& depth) {
    const auto owned_if = [](bool draws, const ProbeSurface& s) {
        return draws ? LineOwner{s.object, s.t} : LineOwner{};
    };
    if (centre.object == kNoHit) {
        if (probe.object == kNoHit) return {};
        return owned_if(rules[probe.object].silhouette, probe);
    }
    if (probe.object == kNoHit) return owned_if(rules[centre.object].silhouette, centre);

    // Continuous when either tangent plane predicts the other's depth: a crease or a contact
    // bends the surface but does not break it, while an edge in front of a distant wall does.
    const bool continuous = plane_depth_error(centre, probe, depth) <= depth.threshold ||
                            plane_depth_error(probe, centre, depth) <= depth.threshold;
    if (!continuous) {
        const ProbeSurface& nearer = centre.t <= probe.t ? centre : probe;
        return owned_if(rules[nearer.object].silhouette, nearer);
    }
    if (centre.object != probe.object) {
        if (rules[centre.object].intersection) return {centre.object, centre.t};
        return owned_if(rules[probe.object].intersection, probe);
    }
    const OutlineRule& rule = rules[centre.object];
    if (centre.material != probe.material) return owned_if(rule.boundary, centre);
    const bool creased = !centre.curved && glm::dot(centre.ng, probe.ng) < rule.cos_crease;
    return owned_if(rule.crease && creased, centre);
}

/// A packet's samples as outline detection compares them, in structure-of-arrays form: lane i
/// of each array is sample i (see ProbeSurface; `object` is kNoHit for the background).
struct OutlineLanes {
    const std::uint32_t* object;
    const std::uint32_t* material;
    const float* position[3];
    const float* ng[3];
    const float* origin[3];
    const float* dir[3];
    const float* t;
};

/// Whether lane i of `lanes` certainly sees the surface `plain` with no line between them: both
/// the background, or one object and material, continuous in depth, without a crease beyond
/// `cos_crease` (plain's object's). line_owner() finds no line wherever this holds; where it
/// does not, it may still find none. Branch-free, so that a loop over a packet vectorises.
inline bool shares_surface(const ProbeSurface& plain, const OutlineLanes& lanes, int i,
                           const DepthTolerance& depth, float cos_crease) {
    const float px = lanes.position[0][i], py = lanes.position[1][i], pz = lanes.position[2][i];
    const float nx = lanes.ng[0][i], ny = lanes.ng[1][i], nz = lanes.ng[2][i];
    const float ox = lanes.origin[0][i], oy = lanes.origin[1][i], oz = lanes.origin[2][i];
    const float dx = lanes.dir[0][i], dy = lanes.dir[1][i], dz = lanes.dir[2][i];
    const float t = lanes.t[i];
    // plane_depth_error() both ways, each valid only where its plane faces the other's ray.
    const float facing = dx * plain.ng.x + dy * plain.ng.y + dz * plain.ng.z;
    const glm::vec3 from_origin = plain.position - glm::vec3(ox, oy, oz);
    const float predicted = glm::dot(from_origin, plain.ng) / facing;
    const float facing_back = plain.dir.x * nx + plain.dir.y * ny + plain.dir.z * nz;
    const glm::vec3 o = plain.origin;
    const float predicted_back =
        ((px - o.x) * nx + (py - o.y) * ny + (pz - o.z) * nz) / facing_back;
    const float error = std::abs(t - predicted) / depth.scale(t);
    const float error_back = std::abs(plain.t - predicted_back) / depth.scale(plain.t);
    const bool continuous = ((facing < -1e-6f) & (error <= depth.threshold)) |
                            ((facing_back < -1e-6f) & (error_back <= depth.threshold));
    const bool smooth =
        plain.curved | (plain.ng.x * nx + plain.ng.y * ny + plain.ng.z * nz >= cos_crease);
    const bool same_object = lanes.object[i] == plain.object;
    const bool background = plain.object == kNoHit;
    return same_object &
           (background | ((lanes.material[i] == plain.material) & continuous & smooth));
}

/// Distance from `p` to the line through `a` and `b` (to `a` when they coincide).
inline float distance_to_line(glm::vec2 p, glm::vec2 a, glm::vec2 b) {
    const glm::vec2 along = b - a;
    const float length = glm::length(along);
    if (!(length > 1e-9f)) return glm::length(p - a);
    const glm::vec2 q = p - a;
    return std::abs(q.x * along.y - q.y * along.x) / length;
}

/// Fraction of a sample's footprint (a box `footprint` pixels wide, across the line) that a line
/// of `width` pixels covers when its centre line lies `distance` pixels away. Summed across a
/// line, it gives the line's width exactly.
inline float line_coverage(float distance, float width, float footprint) {
    const float d = std::abs(distance), half = 0.5f * footprint;
    const float overlap = std::min(d + half, 0.5f * width) - std::max(d - half, -0.5f * width);
    return std::clamp(overlap / footprint, 0.0f, 1.0f);
}

/// The ring radius, in pixels, that finds every line up to `max_width` for samples of the given
/// footprint: half the width plus half the footprint, so that a ring with no differing probe
/// means zero coverage.
float probe_radius(float max_width, float footprint);

} // namespace inkgrid
