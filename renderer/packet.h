// Sixteen-wide ray packets in structure-of-arrays form. The layouts match Embree's RTCRay16 and
// RTCRayHit16 (checked in embree_scene.cpp), so a 16-wide call takes them as they are; two 8-wide
// calls copy each half.
#pragma once

#include "renderer/opacity.h"

#include <cstdint>
#include <limits>

#include <glm/vec3.hpp>

namespace inkgrid {

inline constexpr int kPacketSize = 16;
inline constexpr std::uint32_t kNoHit = 0xffffffffu; ///< geom_id of a lane that hit nothing

/// How a 16-ray packet goes to Embree.
enum class PacketCall {
    native,  ///< the widest packet the CPU traces natively: sixteen with AVX-512, else eight
    sixteen, ///< one rtcIntersect16 / rtcOccluded16, which Embree emulates without AVX-512
    eight,   ///< two rtcIntersect8 / rtcOccluded8 calls, on lanes 0-7 and 8-15
    single,  ///< one rtcIntersect1 / rtcOccluded1 per ray, for comparison
};

/// Rays to trace for occlusion only. After tracing, tfar of an occluded lane is -infinity.
struct alignas(64) RayPacket {
    float org_x[kPacketSize], org_y[kPacketSize], org_z[kPacketSize];
    float tnear[kPacketSize];
    float dir_x[kPacketSize], dir_y[kPacketSize], dir_z[kPacketSize];
    float time[kPacketSize];
    float tfar[kPacketSize];
    std::uint32_t mask[kPacketSize];
    std::uint32_t id[kPacketSize];
    std::uint32_t flags[kPacketSize];
};

/// Rays to trace for the closest hit.
struct alignas(64) RayHitPacket {
    RayPacket ray;
    float ng_x[kPacketSize], ng_y[kPacketSize], ng_z[kPacketSize]; ///< unnormalised
    float u[kPacketSize], v[kPacketSize];                          ///< barycentrics
    std::uint32_t prim_id[kPacketSize];
    std::uint32_t geom_id[kPacketSize];
    std::uint32_t inst_id[kPacketSize];
};

/// Lane mask in Embree's convention: -1 traces the lane, 0 skips it.
struct alignas(64) LaneMask {
    int lane[kPacketSize];
};

/// Sets the fields of lane `lane` that tracing reads but never writes: tnear and time 0, every
/// mask bit, no opacity threshold (kNoThreshold), no flags.
inline void reset_lane(RayPacket& rays, int lane) {
    rays.tnear[lane] = 0.0f;
    rays.time[lane] = 0.0f;
    rays.mask[lane] = 0xffffffffu;
    rays.id[lane] = kNoThreshold;
    rays.flags[lane] = 0;
}

/// reset_lane() for every lane (and no instance for a closest-hit packet). Once per packet, so
/// that aim() can refill it many times with only what changes from ray to ray.
inline void reset_lanes(RayPacket& rays) {
    for (int lane = 0; lane < kPacketSize; ++lane) reset_lane(rays, lane);
}
inline void reset_lanes(RayHitPacket& rays) {
    reset_lanes(rays.ray);
    for (int lane = 0; lane < kPacketSize; ++lane) rays.inst_id[lane] = kNoHit;
}

/// Sets lane `lane` of a packet that reset_lanes() has prepared to a ray from `origin` along
/// `dir` over [0, tfar].
inline void aim(RayPacket& rays, int lane, glm::vec3 origin, glm::vec3 dir,
                float tfar = std::numeric_limits<float>::infinity()) {
    rays.org_x[lane] = origin.x, rays.org_y[lane] = origin.y, rays.org_z[lane] = origin.z;
    rays.dir_x[lane] = dir.x, rays.dir_y[lane] = dir.y, rays.dir_z[lane] = dir.z;
    rays.tfar[lane] = tfar;
}

/// The same for a closest-hit packet, whose lane then holds no hit.
inline void aim(RayHitPacket& rays, int lane, glm::vec3 origin, glm::vec3 dir) {
    aim(rays.ray, lane, origin, dir);
    rays.geom_id[lane] = kNoHit;
}

/// Sets lane `lane` of a closest-hit packet to a ray along `dir` over [0, infinity) from the
/// origin it already holds, and no hit: for packets whose rays all leave one point, set once.
inline void aim_from_origin(RayHitPacket& rays, int lane, glm::vec3 dir) {
    rays.ray.dir_x[lane] = dir.x, rays.ray.dir_y[lane] = dir.y, rays.ray.dir_z[lane] = dir.z;
    rays.ray.tfar[lane] = std::numeric_limits<float>::infinity();
    rays.geom_id[lane] = kNoHit;
}

/// Sets every field of lane `lane`: a ray from `origin` along `dir` over [0, tfar].
inline void set_ray(RayPacket& rays, int lane, glm::vec3 origin, glm::vec3 dir,
                    float tfar = std::numeric_limits<float>::infinity()) {
    aim(rays, lane, origin, dir, tfar);
    reset_lane(rays, lane);
}

/// The same for a closest-hit packet, whose lane then holds no hit.
inline void set_ray(RayHitPacket& rays, int lane, glm::vec3 origin, glm::vec3 dir) {
    set_ray(rays.ray, lane, origin, dir);
    rays.geom_id[lane] = kNoHit;
    rays.inst_id[lane] = kNoHit;
}

} // namespace inkgrid
