// Traces the probe rings that find outlines. Each pixel of a 4x4 block gets one ring of probe rays
// (or a few concentric rings) around its centre, traced as 16-wide packets; every camera sample of
// the pixel is then compared with those probes. From the probes that differ from a sample comes a
// straight-edge model (the edge's distance and direction), which gives the sample's coverage by a
// line centred on the edge. Internal to renderer/.
#pragma once

#include "renderer/camera.h"
#include "renderer/outline.h"
#include "renderer/packet.h"
#include "renderer/scene.h"

#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>

namespace inkgrid {

class EmbreeScene;

/// One worker's probes for the block it is rendering; reused across blocks.
struct ProbeRings {
    RayHitPacket packet{};
    std::vector<ProbeSurface> hits; ///< [ring][probe][lane]
    std::vector<glm::vec2> offsets; ///< the same probes' offsets from their pixel centre
    std::vector<float> angles;      ///< ... and their angles, radians
    std::array<glm::vec2, kPacketSize> pixel_centre{}; ///< each lane's, in pixel coordinates
    std::int64_t rays = 0;

    // The screen of the tile being rendered: lattice points (i, j) at (i, j) x kScreenSpacing
    // in pixel coordinates, from (screen_i0, screen_j0), traced when a block first needs them
    // and shared by the tile's blocks, whose screens overlap.
    int screen_i0 = 0, screen_j0 = 0, screen_side = 0;
    std::vector<ProbeSurface> screen; ///< what the screen rays saw, by rows
    /// Per point: traced yet, and whether it is apart from its left and upper neighbours, once
    /// known (ScreenState bits). Blocks' screens overlap, so both are worked out once.
    std::vector<std::uint8_t> screen_state;
    std::vector<int> screen_pending; ///< points to trace for the current block

    // The block being rendered. Its rings are traced only once something in or around it
    // differs from what the screen saw; `plain` stands for a block the screen found plain.
    int bx = 0, by = 0;
    LaneMask active{};
    bool traced = false; ///< `hits` holds this block's rings
    ProbeSurface plain;  ///< the screen's first point around the block
};

/// A sample's outline: how much of it is ink, and the ink's colour.
struct OutlineSample {
    float coverage = 0.0f;
    glm::vec3 color{0.0f};
};

class OutlineTracer {
  public:
    /// Rules for every object of `scene`, for its image settings.
    OutlineTracer(const Scene& scene, const PinholeCamera& camera);

    /// False when no object draws any line: then nothing here needs to run.
    bool active() const { return active_; }

    ProbeRings make_rings() const;

    /// Starts the tile whose top-left pixel is (x0, y0) (`tile` pixels square): forgets the
    /// screen of the tile before.
    void begin_tile(int x0, int y0, int tile, ProbeRings& rings) const;

    /// Starts the block at (bx, by): screens it and its surroundings out to the rings' radius on
    /// the lattice of rays kScreenSpacing apart, and traces the rings of its pixels only if two
    /// neighbours of the lattice might see a line between them. Most blocks show one surface
    /// and need no rings. `trace(packet, mask)` runs Embree on one packet.
    template <class Trace>
    void trace_block(int bx, int by, const LaneMask& active, ProbeRings& rings,
                     Trace&& trace) const {
        rings.bx = bx, rings.by = by, rings.active = active, rings.traced = false;
        const ScreenRange range = screen_range(bx, by, rings);
        // The points no block of this tile has traced yet, 16 at a time.
        rings.screen_pending.clear();
        for (int j = range.j0; j <= range.j1; ++j)
            for (int i = range.i0; i <= range.i1; ++i)
                if (!(rings.screen_state[std::size_t(j * rings.screen_side + i)] & kTraced))
                    rings.screen_pending.push_back(j * rings.screen_side + i);
        for (std::size_t first = 0; first < rings.screen_pending.size(); first += kPacketSize) {
            const LaneMask mask = fill_screen_packet(first, rings);
            trace(rings.packet, mask);
            store_screen(first, mask, rings);
        }
        if (!screen_is_plain(range, rings)) trace_rings(rings, trace);
    }

    /// Traces the rings of the block's pixels.
    template <class Trace>
    void trace_rings(ProbeRings& rings, Trace&& trace) const {
        for (int ring = 0; ring < settings_.rings; ++ring)
            for (int k = 0; k < settings_.probes; ++k) {
                fill_packet(rings.bx, rings.by, ring, k, rings);
                trace(rings.packet, rings.active);
                for (int lane = 0; lane < kPacketSize; ++lane)
                    rings.rays += rings.active.lane[lane] != 0;
                store_hits(ring, k, rings);
            }
        rings.traced = true;
    }

    /// For a block whose rings are not traced: the lanes of `candidates` whose samples might not
    /// see the surface the screen found around the block, and so might need the rings after all
    /// (the screen's lattice can pass over a thin feature). Most packets have none; needs_rings()
    /// decides for the others.
    std::uint32_t off_plain(const ProbeRings& rings, const OutlineLanes& lanes,
                            std::uint32_t candidates) const;
    /// Whether the sample `centre` of a block whose rings are not traced needs them: whether a
    /// line lies between it and the surface the screen found.
    bool needs_rings(const ProbeRings& rings, const ProbeSurface& centre) const;

    /// The outline of one sample of a lane's pixel, once the block's rings are traced: `centre`
    /// is what the sample hit, `offset` its position relative to the pixel centre, in pixels.
    /// Near a line's border the edge found by the ring is refined by bisection with single rays
    /// traced through `embree`.
    OutlineSample sample(ProbeRings& rings, int lane, const ProbeSurface& centre, glm::vec2 offset,
                         const EmbreeScene& embree) const;

    /// The screen lattice's spacing, pixels: every edge within reach of a block's rings passes
    /// between two neighbouring points around it.
    static constexpr float kScreenSpacing = 1.25f;

  private:
    /// ProbeRings::screen_state bits.
    enum ScreenState : std::uint8_t {
        kTraced = 1,
        kLeftKnown = 2,
        kLeftApart = 4,
        kUpKnown = 8,
        kUpApart = 16,
    };
    /// The lattice points around one block, as indices into the tile's screen.
    struct ScreenRange {
        int i0, j0, i1, j1;
    };
    ScreenRange screen_range(int bx, int by, const ProbeRings& rings) const;
    /// What a lane of a traced packet found.
    ProbeSurface surface(const RayHitPacket& rays, int lane) const;
    void fill_packet(int bx, int by, int ring, int k, ProbeRings& rings) const;
    /// Pending screen points `first` to `first + 15`; returns the lanes that hold one.
    LaneMask fill_screen_packet(std::size_t first, ProbeRings& rings) const;
    void store_screen(std::size_t first, const LaneMask& mask, ProbeRings& rings) const;
    /// Whether the screen around the block shows no line between lattice neighbours.
    bool screen_is_plain(const ScreenRange& range, ProbeRings& rings) const;
    void store_hits(int ring, int k, ProbeRings& rings) const;
    /// Traces one ray through image point `at` with lane 0 of the rings' packet.
    ProbeSurface trace_one(glm::vec2 at, ProbeRings& rings, const EmbreeScene& embree) const;

    const Scene& scene_;
    const PinholeCamera& camera_;
    OutlineSettings settings_;
    std::vector<OutlineRule> rules_; ///< one per object
    float footprint_ = 1.0f;         ///< a sample's stratum width, pixels
    float radius_ = 0.0f;            ///< the outermost ring, pixels
    int count_ = 0;                  ///< probes per pixel, rings x probes
    bool active_ = false;
};

} // namespace inkgrid
