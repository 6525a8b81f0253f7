// Filtered texture lookups over a sample's footprint: MIP levels in memory (the default),
// OpenImageIO's TextureSystem, or a summed-area table box filter.
#pragma once

#include "renderer/scene.h"

#include <memory>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace inkgrid {

class TextureSampler {
  public:
    /// Opens every texture of the scene. Throws std::runtime_error naming the file if one
    /// cannot be read.
    explicit TextureSampler(const Scene& scene);
    ~TextureSampler();
    TextureSampler(const TextureSampler&) = delete;
    TextureSampler& operator=(const TextureSampler&) = delete;

    /// Per-thread state for lookups; one per worker, created by that worker.
    class ThreadState;
    using ThreadStatePtr = std::unique_ptr<ThreadState, void (*)(ThreadState*)>;
    ThreadStatePtr make_thread_state() const;

    /// Linear RGB of texture `index` averaged over the footprint centred on `uv` and spanned by
    /// the differentials `duvdx`, `duvdy` (texture coordinates: (0,0) bottom left, repeating).
    glm::vec3 lookup(ThreadState& state, int index, glm::vec2 uv, glm::vec2 duvdx,
                     glm::vec2 duvdy) const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace inkgrid
