// Renders a Scene into a beauty image and any AOVs.
#pragma once

#include "renderer/aov.h"
#include "renderer/image.h"
#include "renderer/packet.h"
#include "renderer/scene.h"
#include "renderer/texture_error.h"

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

namespace inkgrid {

/// Work counter the renderer bumps as tiles finish; another thread may read it to show progress.
struct RenderProgress {
    std::atomic<std::int64_t> tiles_done{0};
    std::atomic<std::int64_t> tiles_total{0};
};

class MemoryBudget;

struct RenderOptions {
    int threads = 0;       ///< 0: all cores
    std::vector<Aov> aovs; ///< extra images to produce
    RenderProgress* progress = nullptr;
    /// How each 4x4 pixel block's packet of rays goes to Embree.
    PacketCall packet_call = PacketCall::native;
    bool shade = true; ///< false: trace exactly the same rays, but shade nothing (the limit
                       ///< the benchmark measures); the images stay black
    /// With shade false: time every Embree call (RenderStats::trace_seconds). The time-stamp
    /// counter's reads around each call cost about a tenth of an unshaded frame, so a frame
    /// that is only timed as a whole leaves them out.
    bool time_trace = true;
    /// Set (by a signal handler, say) to stop: the BVH build throws RenderCancelled, a frame
    /// stops within one 4x4 block per thread and returns with RenderResult::complete false.
    const std::atomic<bool>* cancel = nullptr;
    /// The BVH and the image buffers are counted against it; beyond it the render throws
    /// MemoryLimitError before allocating. nullptr: no limit.
    MemoryBudget* memory = nullptr;
    /// The side of the square tiles the frame is split into, pixels: a multiple of 4 from 4 to
    /// 256 (else render() throws std::invalid_argument), or 0 to choose from the image size and
    /// the thread count. Only the speed depends on it, and the outline probes traced.
    int tile_size = 0;
    /// false: every 4x4 block traces its outline probe rings, instead of only those near a
    /// line on the screen of rays a tile first traces (slower; tests check the image is the
    /// same).
    bool outline_screen = true;
    /// false: every lane that hit something reads its own triangle, vertices and material,
    /// instead of a packet reading them once when all its hits lie on one triangle (slower;
    /// tests check the images are the same to the bit).
    bool shared_triangles = true;
};

struct RenderStats {
    double build_seconds = 0;  ///< Embree BVH build
    double render_seconds = 0; ///< tracing and shading
    std::int64_t primary_rays = 0;
    std::int64_t shadow_rays = 0;
    std::int64_t probe_rays = 0; ///< outline probes: primary rays that are not shaded
    /// Packets of primary rays whose hits all lay on one triangle of a mesh, and which read it
    /// once (RenderOptions::shared_triangles).
    std::int64_t shared_triangle_packets = 0;
    /// With RenderOptions::shade false and time_trace true: the time spent inside Embree's trace
    /// calls, summed over threads and divided by their number (the frame time of tracing
    /// alone). Otherwise 0.
    double trace_seconds = 0;
    /// Triangles Embree ignores (zero area in world space, or worse): see EmbreeScene.
    std::size_t dropped_triangles = 0;
    int threads = 0; ///< the threads the frame ran on: frame_thread_count(RenderOptions::threads)
};

struct RenderResult {
    Image beauty;                            ///< linear RGB
    std::vector<std::pair<Aov, Image>> aovs; ///< in the order requested
    RenderStats stats;
    /// False when the render was cancelled: the tiles it did not finish are black.
    bool complete = true;

    /// The image of an AOV that was requested, or nullptr.
    const Image* aov(Aov which) const;
};

/// The number of threads render() uses when RenderOptions::threads is 0: the cores this process
/// may use, or fewer under a tbb::global_control limit.
int default_thread_count();

/// The threads a frame runs on for RenderOptions::threads = `requested` (RenderStats::threads):
/// default_thread_count() for 0, else `requested` but never more than TBB runs at once, since it
/// would not start them (the cores, unless a tbb::global_control raises or lowers that).
int frame_thread_count(int requested);

/// Renders `scene` at scene.image's resolution and sampling. The result depends only on the
/// scene (including its seed), never on the thread count or tiling. Throws TextureFileError
/// for a texture that cannot be read, std::runtime_error when Embree rejects the scene,
/// MemoryLimitError beyond options.memory and RenderCancelled
/// when cancelled before the frame starts.
RenderResult render(const Scene& scene, const RenderOptions& options = {});

class Cutouts;
class EmbreeScene;
class TextureSampler;

/// What a scene needs before its first frame and keeps across frames: the BVH, the cut-outs'
/// masks and the opened textures. It refers to the scene, which must outlive it.
class PreparedScene {
  public:
    /// Reads the textures, then builds the BVH, with up to `threads` threads (0: all). Throws
    /// TextureFileError for a texture file that cannot be read or holds a texel no texture may
    /// (bad input, as the loader's errors are), std::runtime_error when Embree or OpenImageIO
    /// fails otherwise. With a `memory` budget, refuses early
    /// (MemoryLimitError) a scene whose BVH cannot fit, then counts Embree's allocations; a set
    /// `*cancel` stops the build (RenderCancelled).
    explicit PreparedScene(const Scene& scene, int threads = 0, MemoryBudget* memory = nullptr,
                           const std::atomic<bool>* cancel = nullptr);
    ~PreparedScene();
    PreparedScene(const PreparedScene&) = delete;
    PreparedScene& operator=(const PreparedScene&) = delete;

    const EmbreeScene& embree() const { return *embree_; }
    const TextureSampler& textures() const { return *textures_; }
    double build_seconds() const { return build_seconds_; } ///< the BVH's
    /// Reading the textures that are kept in memory, and opening the others.
    double texture_seconds() const { return texture_seconds_; }
    /// What PacketCall::native traces with on this CPU.
    PacketCall native_packet_call() const;

  private:
    std::unique_ptr<Cutouts> cutouts_; ///< before embree_, whose filters use it
    std::unique_ptr<EmbreeScene> embree_;
    std::unique_ptr<TextureSampler> textures_;
    double build_seconds_ = 0, texture_seconds_ = 0;
};

/// Renders a frame of `scene` with its prepared state (build_seconds in the result is 0).
/// `reuse`: the result of an earlier frame, handed back so that this frame draws into its images
/// where their shape fits (their pixels do not matter; the others are freed). A loop that
/// renders frame after frame then keeps its image memory instead of having the system map and
/// clear it afresh for every frame: on the project's virtual machine that cost the bunny at
/// 1024x1024 up to a quarter of its frame, more than its shading (docs/benchmarks.md). The
/// result is the same either way.
RenderResult render(const Scene& scene, const PreparedScene& prepared,
                    const RenderOptions& options = {}, RenderResult reuse = {});

} // namespace inkgrid
