// The scene's geometry in Embree: the only part of inkgrid that talks to Embree.
#pragma once

#include "renderer/packet.h"
#include "renderer/scene.h"

#include <atomic>
#include <cstddef>
#include <memory>

namespace inkgrid {

class Cutouts;
class MemoryBudget;

/// Above this many triangles the BVH is built in medium quality with compact leaves: spatial
/// splits cost more build time and memory than they save in tracing, and compact leaves halve
/// the memory per triangle.
inline constexpr std::size_t kCompactBvhTriangles = 1000000;

/// Owns an Embree device and a committed scene built from a Scene's objects. Geometry id g is
/// object g. Thread-safe for tracing once constructed.
class EmbreeScene {
  public:
    /// Builds the BVH. `threads` limits Embree's build threads (0: all cores). Throws
    /// std::runtime_error with Embree's message when Embree refuses the scene. With a `budget`,
    /// Embree's allocations are counted against it and refused beyond it (MemoryLimitError);
    /// setting `*cancel` stops the build (RenderCancelled). With `cutouts` (which must outlive
    /// this), every ray passes the holes in the objects that have them, and passes or stops at
    /// their partly transparent surfaces as the ray's id says (renderer/opacity.h).
    explicit EmbreeScene(const Scene& scene, int threads = 0, MemoryBudget* budget = nullptr,
                         const std::atomic<bool>* cancel = nullptr,
                         const Cutouts* cutouts = nullptr);
    ~EmbreeScene();
    EmbreeScene(const EmbreeScene&) = delete;
    EmbreeScene& operator=(const EmbreeScene&) = delete;

    /// Triangles Embree ignores without a word (bad index, vertex not finite or beyond 1.8e18,
    /// zero area in float precision): the caller reports them.
    std::size_t dropped_triangles() const;

    /// Closest hits for the active lanes; `coherent` hints that the rays are neighbours. With
    /// `met_partial`, sets it to whether any ray met a partly transparent surface (stopping
    /// there or passing it).
    void intersect(const LaneMask& active, RayHitPacket& rays, bool coherent = true,
                   PacketCall call = PacketCall::native, bool* met_partial = nullptr) const;
    /// Occlusion for the active lanes: occluded lanes get tfar = -infinity.
    void occluded(const LaneMask& active, RayPacket& rays, bool coherent = true,
                  PacketCall call = PacketCall::native) const;
    /// What PacketCall::native means on this CPU: sixteen or eight.
    PacketCall native_call() const;

    /// The same, one ray at a time (rtcIntersect1 / rtcOccluded1), for comparison.
    void intersect_each(const LaneMask& active, RayHitPacket& rays,
                        bool* met_partial = nullptr) const;
    void occluded_each(const LaneMask& active, RayPacket& rays) const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace inkgrid
