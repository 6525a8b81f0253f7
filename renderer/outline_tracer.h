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

    // The block being rendered. Its rings are traced only once something in or around it
    // differs from what the screen saw; screen[0] stands for a block the screen found plain.
    int bx = 0, by = 0;
    LaneMask active{};
    bool traced = false;              ///< `hits` holds this block's rings
    std::vector<ProbeSurface> screen; ///< what the screen rays saw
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

    /// Starts the block at (bx, by): screens it and its surroundings out to the rings' radius on
    /// a grid of rays at most 1.25 pixels apart, and traces the rings of its pixels only if two
    /// neighbours of the grid might see a line between them. Most blocks show one surface and
    /// need no rings. `trace(packet,
    /// mask)` runs Embree on one packet.
    template <class Trace>
    void trace_block(int bx, int by, const LaneMask& active, ProbeRings& rings,
                     Trace&& trace) const {
        rings.bx = bx, rings.by = by, rings.active = active, rings.traced = false;
        bool plain = true;
        for (int first = 0; plain && first < screen_count_; first += kPacketSize) {
            const LaneMask mask = fill_screen_packet(bx, by, first, rings);
            trace(rings.packet, mask);
            plain = screen_is_plain(first, mask, rings);
        }
        if (!plain) trace_rings(rings, trace);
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

    /// The outline of one sample of a lane's pixel: `centre` is what the sample hit, `offset` its
    /// position relative to the pixel centre, in pixels. Near a line's border the edge found by
    /// the ring is refined by bisection with single rays traced through `embree`.
    OutlineSample sample(ProbeRings& rings, int lane, const ProbeSurface& centre, glm::vec2 offset,
                         const EmbreeScene& embree) const;


  private:
    /// What a lane of a traced packet found.
    ProbeSurface surface(const RayHitPacket& rays, int lane) const;
    void fill_packet(int bx, int by, int ring, int k, ProbeRings& rings) const;
    /// Screen rays `first` to `first + 15` of the block; returns the lanes that hold one.
    LaneMask fill_screen_packet(int bx, int by, int first, ProbeRings& rings) const;
    /// Whether the traced screen rays show no line between grid neighbours.
    bool screen_is_plain(int first, const LaneMask& mask, ProbeRings& rings) const;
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
    std::vector<glm::vec2> screen_;  ///< screen points, from the block's top-left corner, by rows
    int screen_side_ = 0;            ///< points per row and per column
    int screen_count_ = 0;
    bool active_ = false;
};

} // namespace inkgrid
