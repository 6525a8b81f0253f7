// Filtered texture lookups over a sample's footprint: MIP levels in memory (the default),
// OpenImageIO's TextureSystem, or a summed-area table box filter.
#pragma once

#include "renderer/scene.h"

#include <cstdint>
#include <memory>
#include <string>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace inkgrid {

/// Lanes of a lookup over a packet: TextureSampler::lookup_lanes() takes up to this many at once.
inline constexpr int kTextureLanes = 16;

/// Footprints of up to kTextureLanes lookups, one lane each, in the terms of
/// TextureSampler::lookup(): the centre (u, v) and the differentials (du/dx, dv/dx), (du/dy,
/// dv/dy).
struct TextureLanes {
    float u[kTextureLanes], v[kTextureLanes];
    float dudx[kTextureLanes], dvdx[kTextureLanes], dudy[kTextureLanes], dvdy[kTextureLanes];
};

/// The name worker slot `slot` opens OpenImageIO's textures under: `path` with `slot` times "./"
/// before its file name, the same file under a name of the slot's own (slot 0: `path` itself).
std::string texture_name_for_slot(const std::string& path, int slot);

class TextureSampler {
  public:
    /// Opens every texture of the scene, reading those it keeps in memory on up to `threads`
    /// threads at once (0: all cores). Throws TextureFileError for a file that cannot be read or
    /// holds a texel no texture may (the first in the scene's order).
    explicit TextureSampler(const Scene& scene, int threads = 0);
    ~TextureSampler();
    TextureSampler(const TextureSampler&) = delete;
    TextureSampler& operator=(const TextureSampler&) = delete;

    /// Per-thread state for lookups; one per worker, created by that worker. `slot` numbers the
    /// workers that run at the same time from 0 (TBB's thread index in its arena): workers in
    /// different slots read OpenImageIO's textures through records of their own, which keeps
    /// them from slowing each other down. Any slot gives the same results.
    class ThreadState;
    using ThreadStatePtr = std::unique_ptr<ThreadState, void (*)(ThreadState*)>;
    ThreadStatePtr make_thread_state(int slot = 0) const;

    /// Linear RGB of texture `index` averaged over the footprint centred on `uv` and spanned by
    /// the differentials `duvdx`, `duvdy` (texture coordinates: (0,0) bottom left, repeating).
    glm::vec3 lookup(ThreadState& state, int index, glm::vec2 uv, glm::vec2 duvdx,
                     glm::vec2 duvdy) const;

    /// lookup() of texture `index` for every lane whose bit is set in `lanes` (bit i for lane
    /// i): rgb[c][i] gets channel c of lane i's colour; the other lanes are left as they are.
    /// The MIP filter treats the lanes together, the others one at a time.
    void lookup_lanes(ThreadState& state, int index, const TextureLanes& in, std::uint32_t lanes,
                      float (&rgb)[3][kTextureLanes]) const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace inkgrid
