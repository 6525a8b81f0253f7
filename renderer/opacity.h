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
/// threshold), always the same way. Outline probes are such
/// rays, so that outlines do not flicker with the samples; so is any ray no threshold was given.
inline constexpr std::uint32_t kNoThreshold = 0xffffffffu;

/// A ray's threshold u in [0, 1) as its id: 24 bits of fraction.
inline std::uint32_t threshold_id(float u) {
    return std::uint32_t(std::int32_t(u * 0x1p24f)) & 0xffffffu;
}

/// The threshold of camera sample s of `spp` in pixel (x, y): the pixel's samples are spread
/// evenly over [0, 1) from an offset set by a 4x4 ordered dither (Bayer's), so that a pixel whose
/// samples all see one surface of opacity a stops about a x spp of them there (exactly, where
/// a x spp is a whole number), and at 1 spp the pixels a surface keeps form a regular screen,
/// like a half-tone, rather than noise.
inline float sample_threshold(int x, int y, int s, int spp) {
    // Bayer's 4x4 matrix: every 2x2 block holds four well spread ranks, at every scale.
    constexpr std::uint8_t kBayer[4][4] = {
        {0, 8, 2, 10}, {12, 4, 14, 6}, {3, 11, 1, 9}, {15, 7, 13, 5}};
    const float dither = (float(kBayer[y & 3][x & 3]) + 0.5f) * (1.0f / 16.0f);
    return (float(s) + dither) / float(spp);
}

/// The threshold of a sample's shadow rays towards light `light`: its camera ray's, turned by
/// the golden ratio once per light, so that whether a sample sees a surface and whether its
/// shadow ray passes it are not the same decision.
inline float shadow_threshold(float sample, std::size_t light) {
    const float turned = sample + 0.618034f * float(light + 1);
    return turned - float(std::int32_t(turned));
}

/// Whether a ray with id `id` stops at a surface of opacity `opacity` (below 1) of object
/// `object`, seen from its front (`front`) or back. The threshold is turned by a hash of the
/// object and the side, so that two surfaces along one ray (a pane before a pane, a glass's
/// front and back) decide apart, while the samples of a pixel stay evenly spread on each.
inline bool stops_at(std::uint32_t id, float opacity, std::uint32_t object, bool front) {
    if (id == kNoThreshold) return opacity >= 0.5f;
    const std::uint32_t turn = hash_u32(object * 2u + (front ? 1u : 0u)) >> 8;
    const float u = float(std::int32_t((id + turn) & 0xffffffu)) * 0x1p-24f;
    return u < opacity;
}

} // namespace inkgrid
