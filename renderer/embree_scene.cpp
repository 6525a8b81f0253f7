#include "renderer/embree_scene.h"

#include "renderer/cancelled.h"
#include "renderer/cutouts.h"
#include "renderer/memory_budget.h"

#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <embree3/rtcore.h>
#include <glm/geometric.hpp>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace inkgrid {

// The packets are handed to Embree as they are: their layouts must be Embree's.
static_assert(sizeof(RayPacket) == sizeof(RTCRay16));
static_assert(offsetof(RayPacket, tfar) == offsetof(RTCRay16, tfar));
static_assert(offsetof(RayPacket, flags) == offsetof(RTCRay16, flags));
static_assert(sizeof(RayHitPacket) == sizeof(RTCRayHit16));
static_assert(offsetof(RayHitPacket, ng_x) == offsetof(RTCRayHit16, hit.Ng_x));
static_assert(offsetof(RayHitPacket, geom_id) == offsetof(RTCRayHit16, hit.geomID));
static_assert(offsetof(RayHitPacket, inst_id) == offsetof(RTCRayHit16, hit.instID));
static_assert(RTC_MAX_INSTANCE_LEVEL_COUNT == 1);
static_assert(kNoHit == RTC_INVALID_GEOMETRY_ID);

namespace {

/// Every context this file hands Embree: Embree's own, and what the filters report back.
struct TraceContext {
    RTCIntersectContext embree; ///< first, so that the filters' context pointer is this
    bool met_partial = false;   ///< a ray met a partly transparent surface
};

TraceContext make_context(bool coherent) {
    TraceContext context;
    rtcInitIntersectContext(&context.embree);
    context.embree.flags =
        coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    return context;
}

} // namespace

struct EmbreeScene::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    std::mutex error_mutex;
    std::string first_error; ///< Embree reports through a C callback, which must not throw
    std::size_t dropped_triangles = 0;
    RTCError first_code = RTC_ERROR_NONE;
    MemoryBudget* budget = nullptr;
    const std::atomic<bool>* cancel = nullptr;
    std::atomic<std::uint64_t> refused{0}; ///< size of the allocation the budget refused
    PacketCall native = PacketCall::sixteen;
    const Cutouts* cutouts = nullptr; ///< the filters' user data, when the scene has cut-outs

    /// Records the first error only: a C++ exception must never unwind through Embree's C frames.
    static void on_error(void* user, RTCError code, const char* message) noexcept {
        auto* self = static_cast<Impl*>(user);
        try {
            std::lock_guard lock(self->error_mutex);
            if (self->first_error.empty()) {
                self->first_error = std::string(message ? message : "unknown error") + " (" +
                                    error_name(code) + ")";
                self->first_code = code;
            }
        } catch (...) { // out of memory for the message: keep the first one, if any
        }
    }

    static const char* error_name(RTCError code) {
        switch (code) {
        case RTC_ERROR_INVALID_ARGUMENT:
            return "invalid argument";
        case RTC_ERROR_INVALID_OPERATION:
            return "invalid operation";
        case RTC_ERROR_OUT_OF_MEMORY:
            return "out of memory";
        case RTC_ERROR_UNSUPPORTED_CPU:
            return "unsupported CPU";
        case RTC_ERROR_CANCELLED:
            return "cancelled";
        default:
            return "unknown error";
        }
    }

    /// Embree skips, without a word, triangles with an index past the vertices or a vertex that
    /// is not finite or beyond about 1.8e18 (its FLT_LARGE), and a triangle of zero area is
    /// never hit. The loader rejects or drops all of these; this counts what still gets through
    /// (a transform can flatten a triangle in float precision) so that it can be reported.
    static bool embree_ignores(const Mesh& mesh, const glm::uvec3& t) {
        constexpr float kEmbreeLarge = 1.844e18f;
        const std::size_t n = mesh.positions.size();
        if (t.x >= n || t.y >= n || t.z >= n) return true;
        const glm::vec3 a = mesh.positions[t.x], b = mesh.positions[t.y], c = mesh.positions[t.z];
        for (const glm::vec3& p : {a, b, c})
            for (int i = 0; i < 3; ++i)
                if (!(std::abs(p[i]) < kEmbreeLarge)) return true;
        const glm::vec3 normal = glm::cross(b - a, c - a);
        return !(glm::dot(normal, normal) > 0.0f);
    }

    /// Embree's allocations against the budget. Tricky: a refusal before the allocation
    /// (post false) must not be counted, as the memory is never taken.
    static bool on_memory(void* user, ssize_t bytes, bool post) {
        auto* self = static_cast<Impl*>(user);
        if (bytes <= 0) {
            self->budget->release(std::uint64_t(-bytes));
            return true;
        }
        if (post) {
            self->budget->add(std::uint64_t(bytes));
            return true;
        }
        if (self->budget->try_reserve(std::uint64_t(bytes))) return true;
        self->refused = std::uint64_t(bytes);
        return false;
    }

    static bool on_progress(void* user, double) {
        return !static_cast<const std::atomic<bool>*>(user)->load();
    }

    void throw_if_failed(const char* what) {
        std::lock_guard lock(error_mutex);
        if (first_error.empty()) return;
        if (first_code == RTC_ERROR_CANCELLED && cancel && cancel->load()) throw RenderCancelled();
        if (first_code == RTC_ERROR_OUT_OF_MEMORY) {
            if (refused > 0)
                throw MemoryLimitError("building the BVH", refused, budget->used(),
                                       budget->limit());
            throw MemoryLimitError("building the BVH");
        }
        throw std::runtime_error(std::string("Embree: ") + what + ": " + first_error);
    }

    void add_mesh(const Mesh& mesh, unsigned geom_id) {
        for (const glm::uvec3& t : mesh.triangles) dropped_triangles += embree_ignores(mesh, t);
        RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* vertices = static_cast<float*>(
            rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                    3 * sizeof(float), mesh.positions.size()));
        auto* indices = static_cast<unsigned*>(
            rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                    3 * sizeof(unsigned), mesh.triangles.size()));
        if (vertices && indices) {
            std::memcpy(vertices, mesh.positions.data(), mesh.positions.size() * 3 * sizeof(float));
            std::memcpy(indices, mesh.triangles.data(),
                        mesh.triangles.size() * 3 * sizeof(unsigned));
        }
        attach(geom, geom_id);
    }

    void add_sphere(const Sphere& sphere, unsigned geom_id) {
        RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
        auto* point = static_cast<float*>(rtcSetNewGeometryBuffer(
            geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), 1));
        if (point) {
            point[0] = sphere.center.x;
            point[1] = sphere.center.y;
            point[2] = sphere.center.z;
            point[3] = sphere.radius;
        }
        attach(geom, geom_id);
    }

    // Tricky: released here, not in ~EmbreeScene, so that a constructor that throws (Embree
    // refused the scene, the budget ran out) does not leak the device.
    ~Impl() {
        if (scene) rtcReleaseScene(scene);
        if (device) rtcReleaseDevice(device);
    }

    /// Rejects the hits that fall in a cut-out's holes, for camera rays, shadow rays and probes
    /// alike, and those that a ray passes on a partly transparent surface. Embree calls it for
    /// every candidate hit on the geometry, with packets of up to 16.
    static void cutout_filter(const RTCFilterFunctionNArguments* args) noexcept {
        const auto* cutouts = static_cast<const Cutouts*>(args->geometryUserPtr);
        auto* context = reinterpret_cast<TraceContext*>(args->context);
        const unsigned n = args->N;
        RTCHitN* hit = args->hit;
        RTCRayN* ray = args->ray;
        for (unsigned i = 0; i < n; ++i) {
            if (args->valid[i] != -1) continue;
            const glm::vec3 ng(RTCHitN_Ng_x(hit, n, i), RTCHitN_Ng_y(hit, n, i),
                               RTCHitN_Ng_z(hit, n, i));
            const glm::vec3 dir(RTCRayN_dir_x(ray, n, i), RTCRayN_dir_y(ray, n, i),
                                RTCRayN_dir_z(ray, n, i));
            // Geometry id g is object g.
            if (!cutouts->covers(RTCHitN_geomID(hit, n, i), RTCHitN_primID(hit, n, i),
                                 RTCHitN_u(hit, n, i), RTCHitN_v(hit, n, i), ng, dir,
                                 RTCRayN_id(ray, n, i), context->met_partial))
                args->valid[i] = 0;
        }
    }

    void attach(RTCGeometry geom, unsigned geom_id) {
        if (cutouts && cutouts->on_object(geom_id)) {
            rtcSetGeometryUserData(geom, const_cast<Cutouts*>(cutouts));
            rtcSetGeometryIntersectFilterFunction(geom, &cutout_filter);
            rtcSetGeometryOccludedFilterFunction(geom, &cutout_filter);
        }
        rtcCommitGeometry(geom);
        rtcAttachGeometryByID(scene, geom, geom_id);
        rtcReleaseGeometry(geom);
    }
};

EmbreeScene::EmbreeScene(const Scene& scene, int threads, MemoryBudget* budget,
                         const std::atomic<bool>* cancel, const Cutouts* cutouts)
    : impl_(std::make_unique<Impl>()) {
    // Tricky: the build's threads are limited by the arena it runs in (below), not by Embree's
    // "threads=N", which sets a process-wide TBB limit and lifts it when the device is released:
    // TBB then starts its workers inside rtcReleaseDevice(), and a system that refuses them
    // (a tight ulimit -v) ended the process there, in a destructor, after the render.
    impl_->device = rtcNewDevice(nullptr);
    if (!impl_->device) {
        // Under an address-space limit (ulimit -v) this is where memory first runs out.
        if (rtcGetDeviceError(nullptr) == RTC_ERROR_OUT_OF_MEMORY)
            throw MemoryLimitError("creating the Embree device");
        throw std::runtime_error("Embree: cannot create a device");
    }
    rtcSetDeviceErrorFunction(impl_->device, &Impl::on_error, impl_.get());
    // Without AVX-512 Embree traces 16-ray packets by repacking them into 8-ray ones, which
    // costs more than the two halves' copies into 8-ray packets here (measured: 11 % of the
    // bunny's tracing time on an AVX2 machine).
    if (!rtcGetDeviceProperty(impl_->device, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED) &&
        rtcGetDeviceProperty(impl_->device, RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED))
        impl_->native = PacketCall::eight;
    impl_->budget = budget;
    impl_->cancel = cancel;
    if (budget) rtcSetDeviceMemoryMonitorFunction(impl_->device, &Impl::on_memory, impl_.get());
    impl_->scene = rtcNewScene(impl_->device);
    if (cancel)
        rtcSetSceneProgressMonitorFunction(impl_->scene, &Impl::on_progress,
                                           const_cast<std::atomic<bool>*>(cancel));
    // High quality (spatial splits) pays off on small scenes, not on large ones.
    std::size_t triangles = 0;
    for (const Object& object : scene.objects) triangles += object.mesh.triangles.size();
    const bool large = triangles > kCompactBvhTriangles;
    rtcSetSceneBuildQuality(impl_->scene,
                            large ? RTC_BUILD_QUALITY_MEDIUM : RTC_BUILD_QUALITY_HIGH);
    // Large meshes also get compact leaves (indices instead of vertex copies): less memory per
    // triangle for a few percent of tracing speed.
    if (large) rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_COMPACT);
    impl_->cutouts = cutouts;
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const Object& object = scene.objects[i];
        if (object.kind == ShapeKind::sphere)
            impl_->add_sphere(object.sphere, unsigned(i));
        else
            impl_->add_mesh(object.mesh, unsigned(i));
    }
    tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
    arena.execute([&] {
        // Tricky: TBB's workers are started by a loop of ours first. A worker the system refuses
        // (a tight ulimit -v) then fails here, and the error unwinds; inside Embree's build the
        // same failure left its clean-up waiting for the worker for ever.
        tbb::parallel_for(
            0, arena.max_concurrency(), [](int) {}, tbb::simple_partitioner());
        rtcCommitScene(impl_->scene);
    });
    impl_->throw_if_failed("building the scene");
}

std::size_t EmbreeScene::dropped_triangles() const {
    return impl_->dropped_triangles;
}

EmbreeScene::~EmbreeScene() = default;

PacketCall EmbreeScene::native_call() const {
    return impl_->native;
}

namespace {

// A 16-lane packet is rows of 16 floats or ints (org_x, org_y, ..., geomID) in Embree's layout;
// its 8-lane halves have the same rows of 8.
static_assert(sizeof(RTCRay16) == 12 * 64 && sizeof(RTCRay8) == 12 * 32);
static_assert(sizeof(RTCRayHit16) == 20 * 64 && sizeof(RTCRayHit8) == 20 * 32);

RTCRay lane_ray(const RayPacket& p, int i) {
    RTCRay r;
    r.org_x = p.org_x[i], r.org_y = p.org_y[i], r.org_z = p.org_z[i], r.tnear = p.tnear[i];
    r.dir_x = p.dir_x[i], r.dir_y = p.dir_y[i], r.dir_z = p.dir_z[i], r.time = p.time[i];
    r.tfar = p.tfar[i], r.mask = p.mask[i], r.id = p.id[i], r.flags = p.flags[i];
    return r;
}

/// Traces a 16-lane packet as its two 8-lane halves (lanes 0-7, then 8-15), skipping a half with
/// no active lane: copies each half's rows into a `Packet8`, runs `trace8(valid, packet8)` on it
/// and copies back only the rows Embree writes: tfar, and the hit of a closest-hit packet (9 of
/// its 20 rows; 1 of an occlusion packet's 12).
template <class Packet8, class Packet16, class Trace8>
void trace_halves(const LaneMask& active, Packet16& rays, Trace8&& trace8) {
    constexpr int kRows = sizeof(Packet8) / 32;
    static_assert(sizeof(Packet16) == 64 * kRows);
    constexpr int kTfarRow = offsetof(RTCRay8, tfar) / 32;
    constexpr int kFirstHitRow =
        std::is_same_v<Packet8, RTCRayHit8> ? int(offsetof(RTCRayHit8, hit) / 32) : kRows;
    auto* rows16 = reinterpret_cast<char*>(&rays);
    for (int half = 0; half < 2; ++half) {
        // Tricky: the half's eight lanes tested as four words; a loop over them compiles to a
        // compare and branch per lane.
        std::uint64_t words[4];
        std::memcpy(words, active.lane + 8 * half, sizeof words);
        if ((words[0] | words[1] | words[2] | words[3]) == 0) continue;
        alignas(64) Packet8 packet;
        auto* rows8 = reinterpret_cast<char*>(&packet);
        for (int r = 0; r < kRows; ++r)
            std::memcpy(rows8 + 32 * r, rows16 + 64 * r + 32 * half, 32);
        trace8(active.lane + 8 * half, packet);
        const auto copy_back = [&](int r) {
            std::memcpy(rows16 + 64 * r + 32 * half, rows8 + 32 * r, 32);
        };
        copy_back(kTfarRow);
        for (int r = kFirstHitRow; r < kRows; ++r) copy_back(r);
    }
}

} // namespace

void EmbreeScene::intersect(const LaneMask& active, RayHitPacket& rays, bool coherent,
                            PacketCall call, bool* met_partial) const {
    if (call == PacketCall::single) return intersect_each(active, rays, met_partial);
    TraceContext context = make_context(coherent);
    if (call == PacketCall::native) call = impl_->native;
    if (call == PacketCall::sixteen) {
        rtcIntersect16(active.lane, impl_->scene, &context.embree,
                       reinterpret_cast<RTCRayHit16*>(&rays));
    } else {
        trace_halves<RTCRayHit8>(active, rays, [&](const int* valid, RTCRayHit8& packet) {
            rtcIntersect8(valid, impl_->scene, &context.embree, &packet);
        });
    }
    if (met_partial) *met_partial = context.met_partial;
}

void EmbreeScene::occluded(const LaneMask& active, RayPacket& rays, bool coherent,
                           PacketCall call) const {
    if (call == PacketCall::single) return occluded_each(active, rays);
    TraceContext context = make_context(coherent);
    if (call == PacketCall::native) call = impl_->native;
    if (call == PacketCall::sixteen)
        return rtcOccluded16(active.lane, impl_->scene, &context.embree,
                             reinterpret_cast<RTCRay16*>(&rays));
    trace_halves<RTCRay8>(active, rays, [&](const int* valid, RTCRay8& packet) {
        rtcOccluded8(valid, impl_->scene, &context.embree, &packet);
    });
}

void EmbreeScene::intersect_each(const LaneMask& active, RayHitPacket& rays,
                                 bool* met_partial) const {
    TraceContext context = make_context(false);
    for (int i = 0; i < kPacketSize; ++i) {
        if (!active.lane[i]) continue;
        RTCRayHit hit;
        hit.ray = lane_ray(rays.ray, i);
        hit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        hit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(impl_->scene, &context.embree, &hit);
        rays.ray.tfar[i] = hit.ray.tfar;
        rays.ng_x[i] = hit.hit.Ng_x, rays.ng_y[i] = hit.hit.Ng_y, rays.ng_z[i] = hit.hit.Ng_z;
        rays.u[i] = hit.hit.u, rays.v[i] = hit.hit.v;
        rays.prim_id[i] = hit.hit.primID, rays.geom_id[i] = hit.hit.geomID;
        rays.inst_id[i] = hit.hit.instID[0];
    }
    if (met_partial) *met_partial = context.met_partial;
}

void EmbreeScene::occluded_each(const LaneMask& active, RayPacket& rays) const {
    TraceContext context = make_context(false);
    for (int i = 0; i < kPacketSize; ++i) {
        if (!active.lane[i]) continue;
        RTCRay ray = lane_ray(rays, i);
        rtcOccluded1(impl_->scene, &context.embree, &ray);
        rays.tfar[i] = ray.tfar;
    }
}

} // namespace inkgrid
