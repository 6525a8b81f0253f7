// Partly transparent surfaces, drawn stochastically: each camera sample and each shadow ray
// either stops at such a surface or passes it, with the surface's opacity as the chance of
// stopping, so that the samples of a pixel average to the blend (alpha-to-coverage, as GPUs do,
// and as pbrt's and Cycles' stochastic alpha does in a ray tracer).
#pragma once

#include "renderer/sampling.h"

#include <cstddef>
#include <cstdint>

namespace inkgrid {

/// The id of a ray that carries no threshold (RayPacket::id): a partly transparent surface is
/// there for it when it is at least half opaque (as a cut-out's coverage at its default
/// threshold), always the same way. Outline probes are such rays, so that outlines do not
/// flicker with the samples; so is any ray no threshold was given. No threshold_id() is this.
inline constexpr std::uint32_t kNoThreshold = 0xffffffffu;

/// A ray's threshold as its id: the low 16 bits are u in [0, 1), which the samples of a pixel
/// spread evenly (sample_threshold()); the high 16 bits name the ray's stream (its pixel, and
/// for a shadow ray its light), by which each surface turns u.
inline std::uint32_t threshold_id(float u, std::uint32_t stream) {
    return (stream << 16) | (std::uint32_t(std::int32_t(u * 0x1p16f)) & 0xffffu);
}

/// The threshold of camera sample s of `spp`: a pixel's samples spread evenly over [0, 1), so
/// that a pixel whose samples all see one surface of opacity a stops a x spp of them there,
/// rounded up or down (exactly, where a x spp is a whole number).
inline float sample_threshold(int s, int spp) {
    return (float(s) + 0.5f) / float(spp);
}

/// The stream of the camera rays of pixel (x, y); it repeats every 256 pixels.
inline std::uint32_t camera_stream(int x, int y) {
    return (std::uint32_t(x) & 0xffu) | (std::uint32_t(y) & 0xffu) << 8;
}

/// The id of the shadow ray towards light `light` of the sample whose camera ray has id
/// `camera`: its threshold, in a stream of its own, so that whether a sample sees a surface and
/// whether its shadow ray passes it are decided apart.
inline std::uint32_t shadow_threshold_id(std::uint32_t camera, std::size_t light) {
    const std::uint32_t stream = hash_u32((camera >> 16) ^ std::uint32_t(light + 1) * 0x9e3779b9u);
    return (stream << 16) | (camera & 0xffffu);
}

/// Whether a ray with id `id` stops at a surface of opacity `opacity` (below 1) of object
/// `object`, seen from its front (`front`) or back. Each surface turns the ray's threshold by a
/// hash of itself and the ray's stream: the samples of a pixel stay evenly spread on every
/// surface, while two surfaces along one ray (a pane before a pane, a glass's front and back)
/// turn them by amounts that differ from pixel to pixel, so that over the pixels a ray passes
/// both in the proportion of the product.
inline bool stops_at(std::uint32_t id, float opacity, std::uint32_t object, bool front) {
    if (id == kNoThreshold) return opacity >= 0.5f;
    const std::uint32_t surface = hash_u32(object * 2u + (front ? 1u : 0u));
    const std::uint32_t turn = hash_u32((id >> 16) * 0x8da6b343u ^ surface);
    const float u = float(std::int32_t((id + turn) & 0xffffu)) * 0x1p-16f;
    return u < opacity;
}

} // namespace inkgrid
