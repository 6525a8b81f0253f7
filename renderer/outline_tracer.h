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
#include <bit>
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>

namespace inkgrid {

/// A sample's outline: how much of it is ink, and the ink's colour.
struct OutlineSample {
    float coverage = 0.0f;
    glm::vec3 color{0.0f};
};

/// One lane's search for the edge of the line near its sample, by bisection between probes
/// that agree with the sample and probes that do not. Each round asks for one or two rays; once
/// the search is over, the lane's outline is in ProbeRings::lines.
struct EdgeSearch {
    enum class Stage : std::uint8_t {
        arcs,   ///< placing where a straight edge crosses the outer ring, on two arcs at once
        corner, ///< no straight edge: bisecting towards the nearest differing probe
    };
    Stage stage = Stage::arcs;
    int step = 0;                ///< bisection steps taken in this stage
    std::uint64_t differing = 0; ///< bit i: probe i sees a line from the sample
    float width = 0.0f;          ///< the line's, pixels
    glm::vec3 color{0.0f};
    // Stage::arcs: each arc of the outer ring runs from a point on the sample's side (same) to
    // one across the edge (other).
    glm::vec2 same[2]{}, other[2]{};
    glm::vec2 differing_side{0.0f}; ///< mean of the outer ring's differing probes
    // Stage::corner: from the sample's side (near) to across the boundary.
    glm::vec2 near{0.0f}, across{0.0f};
    // This round's rays: the points asked about (from the pixel centre), and whether the ray
    // found a line there.
    int asked = 0;
    glm::vec2 at[2]{};
    bool differs[2]{};
};

/// One worker's probes for the block it is rendering; reused across blocks.
struct ProbeRings {
    RayHitPacket packet{};
    std::vector<ProbeSurface> hits; ///< [ring][probe][lane]
    std::vector<glm::vec2> offsets; ///< the same probes' offsets from their pixel centre
    std::array<glm::vec2, kPacketSize> pixel_centre{}; ///< each lane's, in pixel coordinates
    /// Each lane's ring being traced: how far it is turned (in probes), and its first probe's
    /// direction (cos, sin).
    std::array<float, kPacketSize> turn{};
    std::array<glm::vec2, kPacketSize> first_probe{};
    std::int64_t rays = 0;

    // The screen of the tile being rendered: lattice points (i, j) at (i, j) x kScreenSpacing
    // in pixel coordinates, from (screen_i0, screen_j0), over every block's surroundings,
    // traced when the tile starts and shared by its blocks, whose screens overlap.
    int screen_i0 = 0, screen_j0 = 0, screen_width = 0, screen_height = 0;
    std::vector<ProbeSurface> screen; ///< what the screen rays saw, by rows
    /// Bit rows, screen_words() words a row: bit i of row j is set where point (i, j) is apart
    /// from its left neighbour (apart_left) or from the one above it (apart_up).
    std::vector<std::uint64_t> apart_left, apart_up;
    int screen_words() const { return (screen_width + 63) / 64; }

    // The block being rendered. Its rings are traced lane by lane: when the block starts for
    // the lanes around whose pixel the screen saw two neighbours apart (near_lanes()), and later
    // for any other lane whose sample sees something other than what the screen saw around it.
    int bx = 0, by = 0;
    std::uint32_t ringed = 0; ///< bit i: `hits` holds lane i's rings
    bool plain_block = true;  ///< the screen is plain around the whole block ...
    ProbeSurface plain;       ///< ... and this is its first point there
    /// Otherwise, for each lane whose own reach is plain: a screen point (index) of it.
    std::array<std::int32_t, kPacketSize> plain_point{};

    // The sample being inked, lane by lane (OutlineTracer::sample_packet()).
    std::array<EdgeSearch, kPacketSize> edges{};
    std::array<OutlineSample, kPacketSize> lines{}; ///< each lane's outline, once found
    /// This round's bisection rays, in the order they fill packets: (lane, which of its two).
    std::array<std::uint8_t, 2 * kPacketSize> ask_lane{}, ask_index{};
    int asks = 0;
};

class OutlineTracer {
  public:
    /// Rules for every object of `scene`, for its image settings. Without `screen`, every block
    /// traces its rings (RenderOptions::outline_screen).
    OutlineTracer(const Scene& scene, const CameraRays& camera, bool screen = true);

    /// False when no object draws any line: then nothing here needs to run.
    bool active() const { return active_; }

    ProbeRings make_rings() const;

    /// Starts the tile of pixels [x0, x1) x [y0, y1): traces its screen, the lattice of rays
    /// kScreenSpacing apart over each of its 4x4 blocks and their surroundings out to the
    /// rings' radius, and marks which neighbours on it might see a line between them.
    /// `trace(packet, mask)` runs Embree on one packet.
    template <class Trace>
    void begin_tile(int x0, int y0, int x1, int y1, ProbeRings& rings, Trace&& trace) const {
        if (!screen_) return;
        lay_screen(x0, y0, x1, y1, rings);
        const int points = rings.screen_width * rings.screen_height;
        for (int first = 0; first < points; first += kPacketSize) {
            const LaneMask mask = fill_screen_packet(first, rings);
            trace(rings.packet, mask);
            store_screen(first, mask, rings);
        }
        mark_apart(rings);
    }

    /// Starts the block at (bx, by) of the tile begin_tile() started: traces the rings of the
    /// pixels around which two neighbours of the screen might see a line between them (all
    /// active pixels without a screen). Most blocks show one surface and need no rings.
    template <class Trace>
    void trace_block(int bx, int by, const LaneMask& active, ProbeRings& rings,
                     Trace&& trace) const {
        rings.bx = bx, rings.by = by, rings.ringed = 0, rings.plain_block = true;
        std::uint32_t lanes = 0;
        for (int lane = 0; lane < kPacketSize; ++lane)
            lanes |= std::uint32_t(active.lane[lane] != 0) << lane;
        const std::uint32_t near = screen_ ? near_lanes(rings) & lanes : lanes;
        if (near) trace_rings(rings, near, trace);
    }

    /// Traces the rings of the pixels of `lanes` (bit i: lane i) that have none yet.
    template <class Trace>
    void trace_rings(ProbeRings& rings, std::uint32_t lanes, Trace&& trace) const {
        lanes &= ~rings.ringed;
        LaneMask mask{};
        for (int lane = 0; lane < kPacketSize; ++lane)
            mask.lane[lane] = lanes >> lane & 1u ? -1 : 0;
        for (int ring = 0; ring < settings_.rings; ++ring) {
            start_ring(ring, lanes, rings);
            for (int k = 0; k < settings_.probes; ++k) {
                fill_packet(ring, k, lanes, rings);
                trace(rings.packet, mask);
                rings.rays += std::popcount(lanes);
                store_hits(ring, k, lanes, rings);
            }
        }
        rings.ringed |= lanes;
    }

    /// For a block the screen found plain: the lanes of `candidates` whose samples might not see
    /// the surface the screen found around the block, and so might need their rings after all (the
    /// screen's lattice can pass over a thin feature). Most packets have none; needs_rings()
    /// decides for the others.
    std::uint32_t off_plain(const ProbeRings& rings, const OutlineLanes& lanes,
                            std::uint32_t candidates) const;
    /// Whether the sample `centre` of a lane without rings needs them: whether a line lies
    /// between it and the surface the screen found around the lane's pixel.
    bool needs_rings(const ProbeRings& rings, int lane, const ProbeSurface& centre) const;

    /// The outline of one sample of each pixel of `lanes` (bit i: lane i), into rings.lines
    /// (none for a lane without rings): `centres[i]` is what lane i's sample hit, `offset` the
    /// sample's position relative to its pixel centre, in pixels. Near a line's border the edge
    /// found by the ring is refined by bisection. The lanes bisect in step, so that each round's
    /// rays, close together around the block, are traced as packets rather than one by one.
    template <class Trace>
    void sample_packet(ProbeRings& rings, std::uint32_t lanes, const ProbeSurface* centres,
                       glm::vec2 offset, Trace&& trace) const {
        std::uint32_t searching = start_edges(rings, lanes, centres, offset);
        while (searching) {
            searching = plan_round(rings, searching, offset);
            for (int first = 0; first < rings.asks; first += kPacketSize) {
                const LaneMask mask = fill_edge_packet(first, rings);
                trace(rings.packet, mask);
                store_edge_hits(first, centres, rings);
            }
        }
    }

    /// The screen lattice's spacing, pixels: every edge within reach of a block's rings passes
    /// between two neighbouring points around it.
    static constexpr float kScreenSpacing = 1.25f;

    /// What a lane of a traced packet found, written into `s` field by field: building it
    /// whole and copying it in stalls on the copy's wide loads of the narrow stores (1 to 1.5 %
    /// of the kitchen's frame in the bench).
    void surface(const RayHitPacket& rays, int lane, ProbeSurface& s) const;

  private:
    /// Lattice points, as indices into the tile's screen.
    struct ScreenRange {
        int i0, j0, i1, j1;
    };
    /// The lattice points around pixels x0 to x1 and y0 to y1 (inclusive): from their centres
    /// out to the rings' radius, which every probe of theirs stays within.
    ScreenRange screen_range(int x0, int y0, int x1, int y1, const ProbeRings& rings) const;
    /// The lanes of the block whose reach shows two screen neighbours apart. Sets
    /// rings.plain_block and rings.plain or, for a block that is not plain, rings.plain_point.
    std::uint32_t near_lanes(ProbeRings& rings) const;
    /// Sizes the screen for the tile [x0, x1) x [y0, y1): the union of its blocks' ranges.
    void lay_screen(int x0, int y0, int x1, int y1, ProbeRings& rings) const;
    /// Fills ProbeRings::apart_left and apart_up from the traced screen.
    void mark_apart(ProbeRings& rings) const;
    /// Each lane of `lanes`: its pixel centre, and the turn and first probe of its ring `ring`.
    void start_ring(int ring, std::uint32_t lanes, ProbeRings& rings) const;
    /// Aims the lanes of `lanes` at their probe k of the ring start_ring() started.
    void fill_packet(int ring, int k, std::uint32_t lanes, ProbeRings& rings) const;
    /// Screen points `first` to `first + 15`, by rows; returns the lanes that hold one.
    LaneMask fill_screen_packet(int first, ProbeRings& rings) const;
    void store_screen(int first, const LaneMask& mask, ProbeRings& rings) const;
    /// Whether the screen shows no line between lattice neighbours within `range`.
    bool screen_is_plain(const ScreenRange& range, const ProbeRings& rings) const;
    void store_hits(int ring, int k, std::uint32_t lanes, ProbeRings& rings) const;
    /// Sets each lane of `lanes` to its outline where the rings decide it, and starts the edge
    /// search of the others; returns those.
    std::uint32_t start_edges(ProbeRings& rings, std::uint32_t lanes, const ProbeSurface* centres,
                              glm::vec2 offset) const;
    /// Takes in the last round's rays of each lane of `searching` and asks for its next ones
    /// (rings.asks of them); returns the lanes still searching, which asked for at least one.
    std::uint32_t plan_round(ProbeRings& rings, std::uint32_t searching, glm::vec2 offset) const;
    /// Starts a lane's bisection towards its nearest differing probe.
    void start_corner(ProbeRings& rings, int lane, glm::vec2 offset) const;
    /// Aims the packet at the round's rays `first` to `first + 15`; returns the lanes that hold
    /// one.
    LaneMask fill_edge_packet(int first, ProbeRings& rings) const;
    /// Whether each of those rays found a line from its sample.
    void store_edge_hits(int first, const ProbeSurface* centres, ProbeRings& rings) const;

    const Scene& scene_;
    const CameraRays& camera_;
    OutlineSettings settings_;
    DepthTolerance depth_;           ///< settings_.depth_threshold, and what it is relative to
    std::vector<OutlineRule> rules_; ///< one per object
    float footprint_ = 1.0f;         ///< a sample's stratum width, pixels
    float radius_ = 0.0f;            ///< the outermost ring, pixels
    int count_ = 0;                  ///< probes per pixel, rings x probes
    /// (cos, sin) of each probe's angle from its ring's first.
    std::vector<glm::vec2> probe_steps_;
    bool active_ = false;
    bool screen_ = true; ///< blocks the screen finds plain skip their rings
};

} // namespace inkgrid
