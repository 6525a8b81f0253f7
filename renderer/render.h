// Renders a Scene into a beauty image and any AOVs.
#pragma once

#include "renderer/aov.h"
#include "renderer/image.h"
#include "renderer/scene.h"

#include <atomic>
#include <cstdint>
#include <vector>

namespace inkgrid {

/// Work counter the renderer bumps as tiles finish; another thread may read it to show progress.
struct RenderProgress {
    std::atomic<std::int64_t> tiles_done{0};
    std::atomic<std::int64_t> tiles_total{0};
};

struct RenderOptions {
    int threads = 0;       ///< 0: all cores
    std::vector<Aov> aovs; ///< extra images to produce
    RenderProgress* progress = nullptr;
};

struct RenderStats {
    double build_seconds = 0;  ///< Embree BVH build
    double render_seconds = 0; ///< tracing and shading
    std::int64_t primary_rays = 0;
    std::int64_t shadow_rays = 0;
};

struct RenderResult {
    Image beauty;                            ///< linear RGB
    std::vector<std::pair<Aov, Image>> aovs; ///< in the order requested
    RenderStats stats;

    /// The image of an AOV that was requested, or nullptr.
    const Image* aov(Aov which) const;
};

/// The number of threads render() uses when RenderOptions::threads is 0.
int default_thread_count();

/// Renders `scene` at scene.image's resolution and sampling. The result depends only on the
/// scene (including its seed), never on the thread count or tiling. Throws std::runtime_error
/// when Embree rejects the scene.
RenderResult render(const Scene& scene, const RenderOptions& options = {});

} // namespace inkgrid
