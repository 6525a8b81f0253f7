// Stratified pixel samples seeded per (pixel, sample), so images do not depend on scheduling.
#pragma once

#include <cmath>
#include <cstdint>

#include <glm/vec2.hpp>

namespace inkgrid {

/// A 32-bit integer hash with good avalanche (the "lowbias32" finaliser).
constexpr std::uint32_t hash_u32(std::uint32_t x) {
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

/// The most square grid nx x ny with nx * ny = spp and nx >= ny (4 -> 2x2, 8 -> 4x2).
inline glm::ivec2 stratum_grid(int spp) {
    int ny = int(std::sqrt(double(spp)));
    while (spp % ny != 0) --ny;
    return {spp / ny, ny};
}

/// Where sample s of pixel (x, y) falls.
struct PixelSample {
    glm::vec2 offset; ///< inside the pixel, [0, 1)^2
    glm::vec2 jitter; ///< from the centre of its stratum, in stratum units, [-0.5, 0.5)^2
};

/// Sample s inside pixel (x, y): stratum s of the grid, jittered within it by a hash of
/// (x, y, s, seed) unless `jitter` is false (then the stratum centre).
inline PixelSample sample_offset(glm::ivec2 strata, int s, int x, int y, std::uint32_t seed,
                                 bool jitter) {
    // Branch-free (the hash is computed either way), so that loops over a packet vectorise.
    std::uint32_t h = hash_u32(std::uint32_t(x) * 0x8da6b343u ^ std::uint32_t(y) * 0xd8163841u ^
                               std::uint32_t(s) * 0xcb1ab31fu ^ hash_u32(seed));
    // Tricky: through int32 (exact below 2^24), since SSE converts only signed integers to float.
    const float hx = float(std::int32_t(h >> 8)) * 0x1p-24f;
    h = hash_u32(h);
    const float hy = float(std::int32_t(h >> 8)) * 0x1p-24f;
    // Tricky: GCC does not vectorise a select on a bool, so the choice is arithmetic; it is exact
    // (h - 0.5 and 0.5 + (h - 0.5) are representable for h on the 2^-24 grid in [0, 1)).
    const float jittered = jitter ? 1.0f : 0.0f;
    const glm::vec2 within(0.5f + jittered * (hx - 0.5f), 0.5f + jittered * (hy - 0.5f));
    // Times the reciprocal, which a loop over a packet's lanes computes once, rather than divided
    // in every lane: exact for grids of a power of two a side (1, 2, 4, 8, 16 strata), within a
    // unit in the last place for the others.
    const glm::vec2 offset((float(s % strata.x) + within.x) * (1.0f / float(strata.x)),
                           (float(s / strata.x) + within.y) * (1.0f / float(strata.y)));
    return {offset, within - glm::vec2(0.5f)};
}

/// The centre of sample s's stratum, from the centre of its pixel, in pixels: the same for every
/// pixel.
inline glm::vec2 stratum_centre(glm::ivec2 strata, int s) {
    return {(float(s % strata.x) + 0.5f) / float(strata.x) - 0.5f,
            (float(s / strata.x) + 0.5f) / float(strata.y) - 0.5f};
}

} // namespace inkgrid
