#include "renderer/render.h"

#include "renderer/camera.h"
#include "renderer/cancelled.h"
#include "renderer/cutouts.h"
#include "renderer/embree_scene.h"
#include "renderer/memory_budget.h"
#include "renderer/outline_tracer.h"
#include "renderer/sampling.h"
#include "renderer/spot_light.h"
#include "renderer/stderr_silenced.h"
#include "renderer/surface_hit.h"
#include "renderer/texture_sampler.h"
#include "renderer/unit_pow.h"

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#if defined(__x86_64__)
#include <x86intrin.h>
#endif

namespace inkgrid {

const Image* RenderResult::aov(Aov which) const {
    for (const auto& [kind, image] : aovs)
        if (kind == which) return &image;
    return nullptr;
}

namespace {

constexpr int kBlockSize = 4; ///< pixels; tiles are split into 4x4 blocks, one packet each
static_assert(kBlockSize * kBlockSize == kPacketSize);
static_assert(kTextureLanes == kPacketSize);

constexpr int kLargestTile = 256; ///< pixels, for RenderOptions::tile_size

/// Lifted shadow rays (FrameRenderer::retrace_lifted()) go in a packet from this many, else one
/// at a time.
constexpr int kLiftedPacket = 6;

/// An unbounded ray's tfar; Embree sets a blocked shadow ray's tfar to its negative.
constexpr float kInfinity = std::numeric_limits<float>::infinity();

/// The side of the frame's square tiles: RenderOptions::tile_size, or else the largest of 64, 32
/// and 16 pixels that leaves every thread 16 tiles or more to balance. A tile shares its outline
/// screen among its blocks and traces it again only for the margin it shares with its neighbours,
/// so larger tiles trace fewer probes (the default kitchen at 640x480: 10 % faster at 64 pixels
/// than at 16).
int tile_side(const ImageSettings& image, const RenderOptions& options) {
    if (options.tile_size != 0) {
        // The bound keeps a tile's outline screen, held per thread, to a few megabytes.
        if (options.tile_size < kBlockSize || options.tile_size > kLargestTile ||
            options.tile_size % kBlockSize != 0)
            throw std::invalid_argument("RenderOptions::tile_size " +
                                        std::to_string(options.tile_size) +
                                        " is not a multiple of 4 from 4 to 256");
        return options.tile_size;
    }
    const int threads = frame_thread_count(options.threads);
    const auto tiles = [&](int side) {
        return std::int64_t((image.width + side - 1) / side) * ((image.height + side - 1) / side);
    };
    int side = 64;
    while (side > 16 && tiles(side) < 16 * std::int64_t(threads)) side /= 2;
    return side;
}

/// What one sample gives each AOV (the beauty colour stays in ShadingLanes::beauty); all are
/// box-filtered alike.
struct SampleValues {
    glm::vec3 phong{0.0f}, surface{0.0f}, normal{0.0f}, id_color{0.0f};
    float ink = 0.0f, energy = 0.0f, depth = 0.0f, outline = 0.0f;
    float alpha = 0.0f; ///< 1 where the sample hit the scene, else the ink over the background
};

/// Whether a frame times each of its Embree calls, for RenderStats::trace_seconds.
bool times_trace(const RenderOptions& options) {
    return !options.shade && options.time_trace;
}

/// A cheap monotonic tick count for timing Embree calls inside the loop (the TSC on x86).
std::uint64_t trace_ticks() {
#if defined(__x86_64__)
    return __rdtsc();
#else
    return std::uint64_t(std::chrono::steady_clock::now().time_since_epoch().count());
#endif
}

/// Lanes of a packet, one float each: the structure-of-arrays form the shading loops run over.
using LaneFloats = float[kPacketSize];

/// Sets every lane to `value`.
/// Tricky: a vector type (a GCC and Clang extension) rather than std::fill: GCC unrolls a fill
/// this short into sixteen scalar stores, and the vector loads that then read them stall until
/// every one of those has reached the cache.
inline void fill_lanes(LaneFloats& lanes, float value) {
    using Float8 = float __attribute__((vector_size(32)));
    static_assert(kPacketSize % 8 == 0);
    const Float8 v = Float8{} + value;
    for (int i = 0; i < kPacketSize; i += 8) std::memcpy(&lanes[i], &v, sizeof v);
}

/// What a block's lanes know about their hits, for the loops that treat all lanes at once.
struct alignas(64) LaneHits {
    LaneMask valid{};       ///< -1 for a traced lane that hit something
    LaneFloats position[3]; ///< the recomputed surface point
    LaneFloats normal[3];   ///< unit shading normal, facing the viewer
    LaneFloats ng[3];       ///< unit geometric normal, facing the viewer
    LaneFloats lift_scale;  ///< 1 / the object's terminator_offset; 0 for none
};

/// What prepare_hit() gathers for each lane from its object, for the arithmetic that
/// prepare_hits() then runs over all lanes at once. (The geometric normal stays in the packet,
/// where Embree put it; prepare_hit() overwrites it only for spheres.)
struct alignas(64) VertexLanes {
    LaneFloats n[3];   ///< the vertex normals interpolated, unnormalised
    LaneFloats smooth; ///< 1 where the vertex normals are interpolated, else 0
};

/// What prepare_hit() gathers for textured mesh lanes, for the texture footprints shade()
/// computes over all lanes at once. Texture coordinates and their changes along the triangle's
/// edges come scaled by the material's uv_scale.
struct alignas(64) TexcoordLanes {
    LaneFloats uv[2];
    LaneFloats edge1[3], edge2[3];
    LaneFloats duv1[2], duv2[2];
};

/// What prepare_hit() reads of one object, in one place: the pointers it would otherwise
/// follow from the object through its mesh's vectors, for every lane.
struct GeometryView {
    const ObjectShading* shading = nullptr;
    const Material* material = nullptr;            ///< the object's own
    const std::uint32_t* face_materials = nullptr; ///< per triangle, or null: `material`
    const glm::uvec3* triangles = nullptr;
    const glm::vec3* positions = nullptr;
    const glm::vec3* normals = nullptr; ///< null: flat shading
    const glm::vec2* uvs = nullptr;     ///< null: no texture coordinates
    bool sphere = false;
    float lift_scale = 0.0f; ///< 1 / Object::terminator_offset; 0 when off or flat shaded

    /// The material of triangle `prim`, `materials` being the scene's.
    const Material* material_of(std::uint32_t prim, const Material* materials) const {
        return face_materials ? &materials[face_materials[prim]] : material;
    }
};

/// One light as seen from each lane.
struct alignas(64) LightLanes {
    LaneFloats cosine;      ///< N.L, 0 when unlit or in shadow
    LaneFloats to_light[3]; ///< unit direction towards the light
    LaneFloats spot;        ///< spot lights: the fraction of the light its cone lets through
};

/// The shading of one sample per lane, computed a packet at a time.
struct alignas(64) ShadingLanes {
    LaneFloats pixel; ///< one pixel at the hit's depth, world units
    LaneFloats kd[3], ks[3], shininess;
    LaneFloats lit[3];   ///< Phong colour
    LaneFloats specular; ///< (R.V)^n of the light being added
    LaneFloats ink;
    LaneFloats beauty[3]; ///< the sample's colour, hatched, before outlines
    /// The hatch's input; its dpdx and dpdy are also the footprint the textures filter over.
    hatch::SampleLanes hatch;
};

/// One worker's packets and per-lane state for a 4x4 block; reused across the blocks of a tile.
struct Scratch {
    /// `eye`: where every camera ray of a perspective camera starts (an orthographic camera's
    /// are set ray by ray).
    Scratch(std::size_t lights, glm::vec3 eye) : light(lights) {
        reset_lanes(rays);
        reset_lanes(shadow);
        for (int lane = 0; lane < kPacketSize; ++lane) aim(rays, lane, eye, {0.0f, 0.0f, 1.0f});
    }
    RayHitPacket rays{}; ///< the camera rays, which only camera_rays() aims
    RayPacket shadow{};
    std::array<Hit, kPacketSize> hits{};
    std::uint32_t hit_lanes = 0;        ///< bit i set: lane i was traced and hit something
    std::uint32_t textured = 0;         ///< bit i set: lane i's hit has a textured material
    std::uint32_t textured_spheres = 0; ///< the same for the lanes that hit spheres
    bool specular = false;              ///< whether any lane's material has a specular colour
    TexcoordLanes texcoords{};
    std::uint32_t material_id[kPacketSize]{}; ///< index into the scene's materials, lanes that hit
    LaneHits lanes{};
    VertexLanes vertices{};
    std::vector<LightLanes> light; ///< per light
    ShadingLanes shading{};
    std::int64_t primary_rays = 0;
    std::int64_t shared_triangle_packets = 0;
    std::int64_t shadow_rays = 0;
    TextureSampler::ThreadStatePtr texture_state{nullptr, nullptr};
    TextureLanes uv{};                 ///< the textured lanes' footprints in texture coordinates
    std::uint64_t trace_ticks = 0;     ///< time inside Embree calls, counted when not shading
    LaneFloats jitter_x{}, jitter_y{}; ///< sample offset from its stratum's centre, in strata
    /// The centre of the samples' stratum, from their pixel's centre: outline coverage is that of
    /// the stratum's box, so that the boxes of a pixel tile it.
    glm::vec2 centre{0.0f};
    ProbeRings rings;                               ///< the block's outline probes
    std::array<ProbeSurface, kPacketSize> surfaces; ///< each lane's hit, as outlines compare it
    LaneFloats beauty[3]{};                         ///< the block's sum over its samples so far
    LaneFloats lift_amount{};                  ///< this light's shadow rays: how far to lift them
    std::array<glm::vec3, kPacketSize> lift{}; ///< retrace_lifted()'s lifts, of this sample
    std::uint32_t lifted = 0;                  ///< bit i set: lift[i] holds lane i's
};

class FrameRenderer {
  public:
    /// `reuse`: an earlier frame's result, whose images this frame draws into where they fit.
    FrameRenderer(const Scene& scene, const EmbreeScene& embree, const TextureSampler& textures,
                  const RenderOptions& options, RenderResult&& reuse)
        : scene_(scene), embree_(embree), textures_(textures), options_(options),
          camera_(scene.camera, scene.image.width, scene.image.height),
          tile_(tile_side(scene.image, options)), strata_(stratum_grid(scene.image.spp)),
          sample_weight_(1.0f / float(scene.image.spp)),
          outlines_(scene, camera_, options.outline_screen) {
        for (const Light& light : scene.lights)
            spots_.push_back(light.type == LightType::spot ? SpotCone::of(light) : SpotCone{});
        partial_ = std::any_of(scene.materials.begin(), scene.materials.end(),
                               [](const Material& m) { return m.partly_transparent(); });
        for (std::size_t i = 0; i < scene.objects.size(); ++i) {
            const Object& object = scene.objects[i];
            const Style& style = scene.styles[object.style];
            hatch::GridFrame grid = style.grid;
            if (style.anchor_to_object)
                grid = hatch::attach_grid_frame(grid, object.rotation, object.translation);
            objects_.push_back({&object, &style, grid, object_id_color(i)});
        }
        // After objects_ is complete, so that the pointers into it stay put.
        for (std::size_t i = 0; i < scene.objects.size(); ++i) {
            const Object& object = scene.objects[i];
            const Mesh& mesh = object.mesh;
            const auto data_or_null = [](const auto& v) { return v.empty() ? nullptr : v.data(); };
            geometry_.push_back({&objects_[i], &scene.materials[object.material],
                                 data_or_null(mesh.materials), data_or_null(mesh.triangles),
                                 data_or_null(mesh.positions), data_or_null(mesh.normals),
                                 data_or_null(mesh.uvs), object.kind == ShapeKind::sphere,
                                 mesh.normals.empty() || !(object.terminator_offset > 0.0f)
                                     ? 0.0f
                                     : 1.0f / object.terminator_offset});
        }
        const int w = scene.image.width, h = scene.image.height;
        frame_memory_ = MemoryReservation(options.memory, frame_bytes(scene, options.aovs),
                                          "the " + std::to_string(w) + "x" + std::to_string(h) +
                                              " image buffers");
        // Every pixel is written by its tile (render_tile(), which zeroes what it sums, or
        // zero_tile() when cancelled). The earlier frame's images that fit are drawn into; the
        // others are freed before this frame's own are made.
        std::vector<Image> reused(options.aovs.size());
        for (std::size_t i = 0; i < options.aovs.size(); ++i)
            for (auto& [aov, image] : reuse.aovs)
                if (aov == options.aovs[i] && image.has_shape(w, h, aov_info(aov).channels))
                    reused[i] = std::move(image);
        reuse.aovs.clear();
        beauty_ = Image::reuse_or_uninitialised(std::move(reuse.beauty), w, h, 3);
        for (std::size_t i = 0; i < options.aovs.size(); ++i)
            aovs_.emplace_back(options.aovs[i],
                               Image::reuse_or_uninitialised(std::move(reused[i]), w, h,
                                                             aov_info(options.aovs[i]).channels));
    }

    /// How the outline tracer traces a packet of probes: as the primary rays are, timed alike.
    auto probe_tracer(Scratch& scratch) const {
        return [this, &scratch](RayHitPacket& probes, const LaneMask& mask) {
            traced(scratch, [&] { intersect(mask, probes); });
        };
    }

    /// Renders one tile; safe to call concurrently for different tiles. False when cancelled
    /// before the tile was done: then it is left black.
    bool render_tile(int tile_x, int tile_y, Scratch& scratch) {
        const int x0 = tile_x * tile_, y0 = tile_y * tile_;
        const int x1 = std::min(x0 + tile_, scene_.image.width);
        const int y1 = std::min(y0 + tile_, scene_.image.height);
        // The AOVs sum their samples; the beauty is written pixel by pixel, unless unshaded.
        zero_tile(x0, y0, x1, y1, !options_.shade);
        if (outlines_.active())
            outlines_.begin_tile(x0, y0, x1, y1, scratch.rings, probe_tracer(scratch));
        // The cancel flag is read per block, not per tile: at high spp one tile takes seconds.
        for (int by = y0; by < y1; by += kBlockSize)
            for (int bx = x0; bx < x1; bx += kBlockSize) {
                if (cancelled()) {
                    zero_tile(x0, y0, x1, y1, true);
                    return false;
                }
                render_block(bx, by, x1, y1, scratch);
            }
        // The beauty image gets each block's mean; the AOVs gather their sums in the image.
        for (auto& [aov, image] : aovs_)
            for (int y = y0; y < y1; ++y)
                for (float* p = image.at(x0, y); p != image.at(x1, y); ++p) *p *= sample_weight_;
        return true;
    }

    bool cancelled() const { return options_.cancel && options_.cancel->load(); }

    ProbeRings outline_rings() const { return outlines_.make_rings(); }
    glm::vec3 eye() const { return camera_.origin(); }
    int tiles_x() const { return (scene_.image.width + tile_ - 1) / tile_; }
    int tiles_y() const { return (scene_.image.height + tile_ - 1) / tile_; }
    RenderResult take_result() { return {std::move(beauty_), std::move(aovs_), {}}; }

  private:
    /// Zeroes the tile's pixels in every AOV, and in the beauty image if `beauty`.
    void zero_tile(int x0, int y0, int x1, int y1, bool beauty) {
        for (int y = y0; y < y1; ++y) {
            if (beauty) std::fill(beauty_.at(x0, y), beauty_.at(x1, y), 0.0f);
            for (auto& [aov, image] : aovs_) std::fill(image.at(x0, y), image.at(x1, y), 0.0f);
        }
    }

    void render_block(int bx, int by, int x1, int y1, Scratch& scratch) {
        LaneMask active{};
        std::uint32_t inside_lanes = 0; // the same, a bit per lane
        for (int lane = 0; lane < kPacketSize; ++lane) {
            const bool inside = bx + lane % kBlockSize < x1 && by + lane / kBlockSize < y1;
            active.lane[lane] = inside ? -1 : 0;
            inside_lanes |= std::uint32_t(inside) << lane;
        }
        const int count = std::popcount(inside_lanes);
        // 0. Outline probes around the block, then around each pixel where the block needs them;
        //    all the pixel's samples share them.
        if (outlines_.active())
            outlines_.trace_block(bx, by, active, scratch.rings, probe_tracer(scratch));
        for (auto& channel : scratch.beauty) fill_lanes(channel, 0.0f);
        for (int s = 0; s < scene_.image.spp; ++s) {
            // 1. One primary ray per pixel of the 4x4 block, all for sample s.
            camera_rays(scratch, bx, by, s);
            if (partial_) set_thresholds(scratch, bx, by, s);
            scratch.primary_rays += count;
            bool met_partial = false;
            traced(scratch,
                   [&] { intersect(active, scratch.rays, partial_ ? &met_partial : nullptr); });

            // 2. Surface points of the hits, and shadow rays towards every light.
            scratch.textured = scratch.textured_spheres = 0;
            scratch.hit_lanes = scratch.lifted = 0;
            for (int lane = 0; lane < kPacketSize; ++lane) {
                const bool hit = active.lane[lane] && scratch.rays.geom_id[lane] != kNoHit;
                scratch.lanes.valid.lane[lane] = hit ? -1 : 0;
                scratch.hit_lanes |= std::uint32_t(hit) << lane;
            }
            // A packet that saw only the background (the sky above a floor, often a third of
            // the image) has nothing to light or hatch: its lanes are the background colour.
            const bool any_hit = scratch.hit_lanes != 0;
            if (any_hit) {
                if (options_.shared_triangles && one_triangle(scratch)) {
                    prepare_triangle_hits(scratch);
                    ++scratch.shared_triangle_packets;
                } else {
                    for (int lane = 0; lane < kPacketSize; ++lane)
                        if (scratch.hit_lanes >> lane & 1u) prepare_hit(scratch, lane);
                }
                prepare_hits(scratch.vertices, scratch.rays, scratch.lanes);
                if (options_.shade) gather_materials(scratch);
                for (std::size_t l = 0; l < scene_.lights.size(); ++l) trace_shadows(scratch, l);
            }

            // 3. The samples' outlines, with the rays that place their edges. The unshaded frame
            //    finds them too, so that it traces every ray a shaded frame traces. Where a
            //    sample met a partly transparent surface, what it saw may not be what the probes
            //    see: the outlines then compare what a probe would see along its ray.
            const bool viewed = met_partial && outlines_.active();
            if (viewed) view_as_probes(scratch, active);
            const bool outlined = outlines_.active() && rings_needed(scratch, inside_lanes, viewed);
            if (outlined) {
                if (!viewed)
                    for (std::uint32_t l = inside_lanes & scratch.rings.ringed; l; l &= l - 1)
                        scratch.surfaces[std::size_t(std::countr_zero(l))] =
                            probe_surface(scratch, std::countr_zero(l));
                outlines_.sample_packet(scratch.rings, inside_lanes, scratch.surfaces.data(),
                                        scratch.centre, probe_tracer(scratch));
            }

            // 4. Shade all lanes, ink the outlines over the hatching, and accumulate.
            if (!options_.shade) continue;
            ShadingLanes& shaded = scratch.shading;
            for (int c = 0; c < 3; ++c) fill_lanes(shaded.beauty[c], scene_.background[c]);
            if (any_hit) shade(scratch);
            if (outlined || !aovs_.empty())
                for (int lane = 0; lane < kPacketSize; ++lane) {
                    if (!active.lane[lane]) continue;
                    OutlineSample line;
                    if (outlined) {
                        line = scratch.rings.lines[std::size_t(lane)];
                        for (int c = 0; c < 3; ++c) {
                            float& b = shaded.beauty[c][lane];
                            b += line.coverage * (line.color[c] - b);
                        }
                    }
                    if (aovs_.empty()) continue;
                    SampleValues v = sample_values(scratch, lane);
                    v.outline = line.coverage;
                    v.alpha += (1.0f - v.alpha) * line.coverage;
                    accumulate_aovs(bx + lane % kBlockSize, by + lane / kBlockSize, v);
                }
            for (int c = 0; c < 3; ++c)
                for (int i = 0; i < kPacketSize; ++i) scratch.beauty[c][i] += shaded.beauty[c][i];
        }
        // The beauty image once per block, not once per sample: its pixels are seldom in cache.
        if (!options_.shade) return;
        for (int lane = 0; lane < kPacketSize; ++lane) {
            if (!active.lane[lane]) continue;
            float* b = beauty_.at(bx + lane % kBlockSize, by + lane / kBlockSize);
            for (int c = 0; c < 3; ++c) b[c] = scratch.beauty[c][lane] * sample_weight_;
        }
    }

    /// Whether any lane of this sample of the block has its outline rings, once they are traced
    /// where needed: the lanes near a line have them from the block's start, and when a sample
    /// sees something other than what the screen saw around its pixel, every lane of the block
    /// gets them. If none has, no sample of the packet is near a line.
    /// `viewed`: scratch.surfaces holds what each lane's probe would see (view_as_probes()).
    bool rings_needed(Scratch& scratch, std::uint32_t inside_lanes, bool viewed) const {
        ProbeRings& rings = scratch.rings;
        const std::uint32_t without = inside_lanes & ~rings.ringed;
        if (!without) return rings.ringed != 0;
        std::uint32_t candidates = without;
        if (rings.plain_block && !viewed) {
            // One surface around the whole block: one vector test finds the lanes that see
            // something else.
            const RayPacket& r = scratch.rays.ray;
            const LaneHits& h = scratch.lanes;
            const OutlineLanes lanes{scratch.rays.geom_id,
                                     scratch.material_id,
                                     {h.position[0], h.position[1], h.position[2]},
                                     {h.ng[0], h.ng[1], h.ng[2]},
                                     {r.org_x, r.org_y, r.org_z},
                                     {r.dir_x, r.dir_y, r.dir_z},
                                     r.tfar};
            candidates = outlines_.off_plain(rings, lanes, without);
        }
        for (std::uint32_t off = candidates; off; off &= off - 1) {
            const int lane = std::countr_zero(off);
            const ProbeSurface centre =
                viewed ? scratch.surfaces[std::size_t(lane)] : probe_surface(scratch, lane);
            if (outlines_.needs_rings(rings, lane, centre)) {
                // What the screen passed over is thin, and its line reaches the pixels beside
                // it, whose samples see the surface around it.
                outlines_.trace_rings(rings, without, probe_tracer(scratch));
                break;
            }
        }
        return rings.ringed != 0;
    }

    /// Fills the primary packet with sample s of each pixel of the block at (bx, by).
    void camera_rays(Scratch& scratch, int bx, int by, int s) const {
        const ImageSettings& settings = scene_.image;
        const glm::ivec2 strata = strata_;
        const std::uint32_t seed = settings.seed;
        const bool jitter = settings.jitter;
        float at_x[kPacketSize], at_y[kPacketSize];
        for (int lane = 0; lane < kPacketSize; ++lane) {
            const int x = bx + lane % kBlockSize, y = by + lane / kBlockSize;
            const PixelSample sample = sample_offset(strata, s, x, y, seed, jitter);
            at_x[lane] = float(x) + sample.offset.x, at_y[lane] = float(y) + sample.offset.y;
            const glm::vec3 d = camera_.direction(at_x[lane], at_y[lane]);
            // The footprint box is centred on the stratum, not on the jittered sample, so
            // that the boxes of a pixel tile it exactly.
            scratch.jitter_x[lane] = sample.jitter.x;
            scratch.jitter_y[lane] = sample.jitter.y;
            aim_from_origin(scratch.rays, lane, d);
        }
        // A perspective camera's rays keep the eye Scratch gave them; an orthographic camera's
        // start from points of its plane. Tricky: in a loop of its own, since a choice between
        // the two in the loop above slowed the bunny's frame at 1 spp by a third (its ratio read
        // 0.43 to 0.47 against 0.52 to 0.62 before, three runs alternating).
        if (camera_.orthographic()) {
            RayPacket& r = scratch.rays.ray;
            for (int lane = 0; lane < kPacketSize; ++lane) {
                const glm::vec3 o = camera_.origin(at_x[lane], at_y[lane]);
                r.org_x[lane] = o.x, r.org_y[lane] = o.y, r.org_z[lane] = o.z;
            }
        }
        scratch.centre = stratum_centre(strata, s);
    }

    /// Gives the camera rays of sample s of the block at (bx, by) their opacity thresholds
    /// (renderer/opacity.h), for a scene with partly transparent surfaces.
    /// Tricky: not inlined, and called only for such scenes: in camera_rays(), it made that too
    /// large for GCC to inline.
    [[gnu::noinline]] void set_thresholds(Scratch& scratch, int bx, int by, int s) const {
        const float u = sample_threshold(s, scene_.image.spp);
        for (int lane = 0; lane < kPacketSize; ++lane)
            scratch.rays.ray.id[lane] =
                threshold_id(u, camera_stream(bx + lane % kBlockSize, by + lane / kBlockSize));
    }

    /// Traces the camera rays of the packet again, as outline probes see the scene (a partly
    /// transparent surface there when at least half opaque), into scratch.surfaces: the
    /// surface the outlines compare with the probes, which would otherwise see a line wherever
    /// a sample passed a surface that they stop at, or stopped where they pass.
    void view_as_probes(Scratch& scratch, const LaneMask& active) const {
        ProbeRings& rings = scratch.rings;
        RayHitPacket& view = rings.packet; // free between the outline tracer's own rays
        const RayPacket& r = scratch.rays.ray;
        for (int lane = 0; lane < kPacketSize; ++lane)
            set_ray(view, lane, {r.org_x[lane], r.org_y[lane], r.org_z[lane]},
                    {r.dir_x[lane], r.dir_y[lane], r.dir_z[lane]});
        traced(scratch, [&] { intersect(active, view); });
        for (int lane = 0; lane < kPacketSize; ++lane) {
            rings.rays += active.lane[lane] != 0;
            outlines_.surface(view, lane, scratch.surfaces[std::size_t(lane)]);
        }
    }

    /// Runs an Embree call; when the frame times them (times_trace()), its time counts towards
    /// the raw trace time.
    template <class Trace>
    void traced(Scratch& scratch, Trace&& trace) const {
        if (!times_trace(options_)) return trace();
        const std::uint64_t start = trace_ticks();
        trace();
        scratch.trace_ticks += trace_ticks() - start;
    }

    /// A prepared hit as outline detection compares it.
    ProbeSurface probe_surface(const Scratch& scratch, int lane) const {
        ProbeSurface s;
        if (!(scratch.hit_lanes >> lane & 1u)) return s;
        const Hit& hit = scratch.hits[lane];
        const LaneHits& h = scratch.lanes;
        s.object = scratch.rays.geom_id[lane];
        s.material = scratch.material_id[lane];
        s.curved = hit.object->object->kind == ShapeKind::sphere;
        s.position = glm::vec3(h.position[0][lane], h.position[1][lane], h.position[2][lane]);
        s.ng = glm::vec3(h.ng[0][lane], h.ng[1][lane], h.ng[2][lane]);
        const RayPacket& r = scratch.rays.ray;
        s.origin = glm::vec3(r.org_x[lane], r.org_y[lane], r.org_z[lane]);
        s.dir = glm::vec3(r.dir_x[lane], r.dir_y[lane], r.dir_z[lane]);
        s.t = r.tfar[lane];
        return s;
    }

    /// Gathers what lane `lane`'s hit needs from its object; prepare_hits() finishes it. Only for
    /// lanes that hit something: the others keep what they held, which stays finite, and
    /// prepare_hits() masks them.
    /// Tricky: a core retires one store a cycle, and this runs once per lane, so it stores only
    /// what the lane loops need: the point and the normal are interpolated here rather than
    /// their vertices copied out, and texture coordinates only for textured materials. Always
    /// inlined: as a call per lane it cost the frames of large meshes about 5 %.
    [[gnu::always_inline]] void prepare_hit(Scratch& scratch, int lane) const {
        RayHitPacket& rays = scratch.rays;
        Hit& hit = scratch.hits[lane];
        VertexLanes& g = scratch.vertices;
        LaneHits& out = scratch.lanes;
        const auto set = [lane](LaneFloats(&to)[3], glm::vec3 value) {
            to[0][lane] = value.x, to[1][lane] = value.y, to[2][lane] = value.z;
        };
        const GeometryView& geometry = geometry_[rays.geom_id[lane]];
        hit.object = geometry.shading;
        out.lift_scale[lane] = geometry.lift_scale;
        const std::uint32_t prim = rays.prim_id[lane];
        hit.material = geometry.material_of(prim, scene_.materials.data());
        scratch.material_id[lane] = std::uint32_t(hit.material - scene_.materials.data());
        const bool textured = hit.material->diffuse_texture != kNoTexture;
        scratch.textured |= std::uint32_t(textured) << lane;
        if (geometry.sphere) {
            const Object& object = *geometry.shading->object;
            const RayPacket& r = rays.ray;
            const glm::vec3 p = surface_point(
                object, prim, {},
                glm::vec3(r.org_x[lane], r.org_y[lane], r.org_z[lane]) +
                    r.tfar[lane] * glm::vec3(r.dir_x[lane], r.dir_y[lane], r.dir_z[lane]));
            const glm::vec3 ng = glm::normalize(p - object.sphere.center);
            if (textured) hit.uv = sphere_uv(glm::transpose(object.rotation) * ng);
            scratch.textured_spheres |= std::uint32_t(textured) << lane;
            set(out.position, p);
            rays.ng_x[lane] = ng.x, rays.ng_y[lane] = ng.y, rays.ng_z[lane] = ng.z;
            g.smooth[lane] = 0.0f;
            return;
        }
        const glm::uvec3 tri = geometry.triangles[prim];
        const glm::vec3 v0 = geometry.positions[tri.x];
        const glm::vec3 e1 = geometry.positions[tri.y] - v0, e2 = geometry.positions[tri.z] - v0;
        const float u = rays.u[lane], v = rays.v[lane];
        for (int c = 0; c < 3; ++c)
            out.position[c][lane] = triangle_point(v0[c], e1[c], e2[c], u, v);
        const glm::vec3* normals = geometry.normals;
        g.smooth[lane] = normals ? 1.0f : 0.0f;
        if (normals)
            for (int c = 0; c < 3; ++c)
                g.n[c][lane] = triangle_attribute(normals[tri.x][c], normals[tri.y][c],
                                                  normals[tri.z][c], u, v);
        if (!textured) return;
        // Without texture coordinates a texture shows its corner texel: uv and its changes 0.
        glm::vec2 uv(0.0f), duv1(0.0f), duv2(0.0f);
        if (const glm::vec2* uvs = geometry.uvs) {
            const glm::vec2 scale = hit.material->uv_scale, offset = hit.material->uv_offset;
            for (int c = 0; c < 2; ++c)
                uv[c] = triangle_attribute(uvs[tri.x][c], uvs[tri.y][c], uvs[tri.z][c], u, v) *
                            scale[c] +
                        offset[c];
            duv1 = (uvs[tri.y] - uvs[tri.x]) * scale;
            duv2 = (uvs[tri.z] - uvs[tri.x]) * scale;
        }
        TexcoordLanes& t = scratch.texcoords;
        set(t.edge1, e1), set(t.edge2, e2);
        for (int c = 0; c < 2; ++c) {
            t.uv[c][lane] = uv[c];
            t.duv1[c][lane] = duv1[c], t.duv2[c][lane] = duv2[c];
        }
    }

    /// Whether every lane that hit saw the same triangle of one mesh, as most packets do: 74 % of
    /// the bunny's packets that hit something, 97 % of the kitchen's.
    bool one_triangle(const Scratch& scratch) const {
        const RayHitPacket& rays = scratch.rays;
        const int first = std::countr_zero(scratch.hit_lanes);
        const std::uint32_t geom = rays.geom_id[first], prim = rays.prim_id[first];
        if (geometry_[geom].sphere) return false;
        bool same = true;
        for (int i = 0; i < kPacketSize; ++i)
            same &= (scratch.lanes.valid.lane[i] == 0) |
                    ((rays.geom_id[i] == geom) & (rays.prim_id[i] == prim));
        return same;
    }

    /// prepare_hit() for a packet whose hits are all on one triangle (one_triangle()): the
    /// triangle, its vertices and its material are read once rather than once a lane, and the
    /// lanes interpolated in loops that vectorise. The arithmetic is prepare_hit()'s, so that
    /// the results are the same to the bit. Lanes that hit nothing keep their point, normal and
    /// texture coordinates; their material, lift scale and triangle edges are set with the
    /// others', which is harmless, since nothing reads those for a lane that hit nothing.
    void prepare_triangle_hits(Scratch& scratch) const {
        const RayHitPacket& rays = scratch.rays;
        const LaneMask& valid = scratch.lanes.valid;
        const int first = std::countr_zero(scratch.hit_lanes);
        const std::uint32_t prim = rays.prim_id[first];
        const GeometryView& geometry = geometry_[rays.geom_id[first]];
        const Material* material = geometry.material_of(prim, scene_.materials.data());
        const auto material_id = std::uint32_t(material - scene_.materials.data());
        for (std::uint32_t l = scratch.hit_lanes; l; l &= l - 1) {
            Hit& hit = scratch.hits[std::size_t(std::countr_zero(l))];
            hit.object = geometry.shading;
            hit.material = material;
        }
        LaneHits& out = scratch.lanes;
        VertexLanes& g = scratch.vertices;
        fill_lanes(out.lift_scale, geometry.lift_scale);
        for (int i = 0; i < kPacketSize; ++i) scratch.material_id[i] = material_id;
        const bool textured = material->diffuse_texture != kNoTexture;
        scratch.textured = textured ? scratch.hit_lanes : 0u;

        const glm::uvec3 tri = geometry.triangles[prim];
        const glm::vec3 v0 = geometry.positions[tri.x];
        const glm::vec3 e1 = geometry.positions[tri.y] - v0, e2 = geometry.positions[tri.z] - v0;
        const glm::vec3* normals = geometry.normals;
        fill_lanes(g.smooth, normals ? 1.0f : 0.0f);
        const glm::vec3 n0 = normals ? normals[tri.x] : glm::vec3(0.0f);
        const glm::vec3 n1 = normals ? normals[tri.y] : glm::vec3(0.0f);
        const glm::vec3 n2 = normals ? normals[tri.z] : glm::vec3(0.0f);
        // Tricky: the coordinates are taken out of the vectors before the lane loop, and & is
        // used rather than &&: GCC vectorises neither a loop that indexes a glm vector (its
        // index operator is a switch) nor a short-circuit (it left this loop scalar until
        // 2026-12-15).
        const bool smooth = normals != nullptr;
        for (int c = 0; c < 3; ++c) {
            const float v0c = v0[c], e1c = e1[c], e2c = e2[c];
            const float n0c = n0[c], n1c = n1[c], n2c = n2[c];
            for (int i = 0; i < kPacketSize; ++i) {
                const float u = rays.u[i], v = rays.v[i];
                const bool hit = valid.lane[i] != 0;
                const float p = triangle_point(v0c, e1c, e2c, u, v);
                const float n = triangle_attribute(n0c, n1c, n2c, u, v);
                out.position[c][i] = hit ? p : out.position[c][i];
                g.n[c][i] = (hit & smooth) ? n : g.n[c][i];
            }
        }
        if (!textured) return;
        glm::vec2 uv0(0.0f), uv1(0.0f), uv2(0.0f), duv1(0.0f), duv2(0.0f);
        const glm::vec2 scale = material->uv_scale, offset = material->uv_offset;
        if (const glm::vec2* uvs = geometry.uvs) {
            uv0 = uvs[tri.x], uv1 = uvs[tri.y], uv2 = uvs[tri.z];
            duv1 = (uv1 - uv0) * scale;
            duv2 = (uv2 - uv0) * scale;
        }
        TexcoordLanes& t = scratch.texcoords;
        for (int c = 0; c < 3; ++c) {
            fill_lanes(t.edge1[c], e1[c]);
            fill_lanes(t.edge2[c], e2[c]);
        }
        for (int c = 0; c < 2; ++c) {
            fill_lanes(t.duv1[c], duv1[c]);
            fill_lanes(t.duv2[c], duv2[c]);
            for (int i = 0; i < kPacketSize; ++i) {
                const float u = rays.u[i], v = rays.v[i];
                // Without texture coordinates a texture shows its corner texel, as in
                // prepare_hit().
                const float value =
                    geometry.uvs
                        ? triangle_attribute(uv0[c], uv1[c], uv2[c], u, v) * scale[c] + offset[c]
                        : 0.0f;
                t.uv[c][i] = valid.lane[i] != 0 ? value : t.uv[c][i];
            }
        }
    }

    /// Each lane's material colours into the shading lanes, for the loops that read them a
    /// vector at a time: broadcast when the packet sees one material (the usual case), so that
    /// those loads never wait on sixteen scalar stores.
    void gather_materials(Scratch& scratch) const {
        ShadingLanes& out = scratch.shading;
        const Material* first = nullptr;
        bool uniform = true;
        for (std::uint32_t lanes = scratch.hit_lanes; lanes; lanes &= lanes - 1) {
            const Material* material = scratch.hits[std::countr_zero(lanes)].material;
            if (!first) first = material;
            uniform &= material == first;
        }
        const auto has_specular = [](const Material& m) { return m.specular != glm::vec3(0.0f); };
        scratch.specular = first && has_specular(*first);
        if (!first) return;
        if (uniform) {
            for (int c = 0; c < 3; ++c) {
                fill_lanes(out.kd[c], first->diffuse[c]);
                fill_lanes(out.ks[c], first->specular[c]);
            }
            fill_lanes(out.shininess, first->shininess);
            return;
        }
        for (int lane = 0; lane < kPacketSize; ++lane) {
            const Material& m =
                scratch.hit_lanes >> lane & 1u ? *scratch.hits[lane].material : *first;
            for (int c = 0; c < 3; ++c) {
                out.kd[c][lane] = m.diffuse[c];
                out.ks[c][lane] = m.specular[c];
            }
            out.shininess[lane] = m.shininess;
            scratch.specular |= has_specular(m);
        }
    }

    /// The unit normals of all lanes, from what prepare_hit() gathered and the packet's geometric
    /// normals; lanes that hit nothing get (0, 0, 1), whatever they held.
    static void prepare_hits(const VertexLanes& g, const RayHitPacket& rays, LaneHits& out) {
        const RayPacket& r = rays.ray;
        for (int i = 0; i < kPacketSize; ++i) {
            const bool valid = out.valid.lane[i] != 0;
            float n[3], ng[3] = {valid ? rays.ng_x[i] : 0.0f, valid ? rays.ng_y[i] : 0.0f,
                                 valid ? rays.ng_z[i] : 1.0f};
            const float ng_length = std::sqrt(ng[0] * ng[0] + ng[1] * ng[1] + ng[2] * ng[2]);
            for (int c = 0; c < 3; ++c) ng[c] /= ng_length;
            // Opposing vertex normals can cancel: the facet's normal then, as for flat meshes.
            const float n_length =
                std::sqrt(g.n[0][i] * g.n[0][i] + g.n[1][i] * g.n[1][i] + g.n[2][i] * g.n[2][i]);
            const bool smooth = valid & (g.smooth[i] > 0.0f) & (n_length > 1e-6f);
            for (int c = 0; c < 3; ++c) n[c] = smooth ? g.n[c][i] / n_length : ng[c];
            // Two-sided surfaces: both normals face the viewer.
            const bool back = ng[0] * r.dir_x[i] + ng[1] * r.dir_y[i] + ng[2] * r.dir_z[i] > 0.0f;
            for (int c = 0; c < 3; ++c) ng[c] = back ? -ng[c] : ng[c];
            const bool flip = n[0] * ng[0] + n[1] * ng[1] + n[2] * ng[2] < 0.0f;
            for (int c = 0; c < 3; ++c) {
                out.normal[c][i] = flip ? -n[c] : n[c];
                out.ng[c][i] = ng[c];
            }
        }
    }

    /// `met_partial`: as EmbreeScene::intersect() sets it.
    void intersect(const LaneMask& active, RayHitPacket& rays, bool* met_partial = nullptr) const {
        embree_.intersect(active, rays, true, options_.packet_call, met_partial);
    }

    /// Shadow rays of every lane towards a point or spot light at `light`, or along the unit
    /// direction `light` (kType directional), and each lane's unshadowed lighting; a spot light
    /// lights only the lanes in its `cone`. Every lane is computed and the unlit ones masked, so
    /// that the loop vectorises.
    template <LightType kType>
    static void shadow_rays(const LaneHits& h, glm::vec3 light, const SpotCone& cone,
                            RayPacket& shadow, LightLanes& out, LaneMask& active,
                            LaneFloats& lift) {
        constexpr bool kPoint = kType != LightType::directional;
        for (int i = 0; i < kPacketSize; ++i) {
            float tx = light.x, ty = light.y, tz = light.z, tfar = kInfinity;
            if constexpr (kPoint) {
                const float x = light.x - h.position[0][i], y = light.y - h.position[1][i],
                            z = light.z - h.position[2][i];
                const float distance = std::sqrt(x * x + y * y + z * z);
                const float inv = 1.0f / distance;
                tx = x * inv, ty = y * inv, tz = z * inv;
                tfar = distance * (1.0f - 1e-4f);
            }
            out.to_light[0][i] = tx, out.to_light[1][i] = ty, out.to_light[2][i] = tz;
            const float facing = h.ng[0][i] * tx + h.ng[1][i] * ty + h.ng[2][i] * tz;
            const float cosine = h.normal[0][i] * tx + h.normal[1][i] * ty + h.normal[2][i] * tz;
            // A light below a flat facet cannot reach its visible side; where a smooth mesh's
            // ray may start again on the curved surface (retrace_lifted()), the ray decides.
            const float k = h.lift_scale[i];
            // Tricky: & rather than &&, and the offsets computed before they are selected: GCC
            // vectorises neither a short-circuit nor a select with a computation in one arm.
            bool lit = (h.valid.lane[i] != 0) & ((facing > 0.0f) | (k > 0.0f)) & (cosine > 0.0f);
            if constexpr (kType == LightType::spot) {
                const float along = -(tx * cone.axis.x + ty * cone.axis.y + tz * cone.axis.z);
                const float spot = spot_factor(cone, along);
                lit &= spot > 0.0f; // outside the cone: no shadow ray
                out.spot[i] = lit ? spot : 0.0f;
            }
            out.cosine[i] = lit ? cosine : 0.0f;
            active.lane[i] = lit ? -1 : 0;
            // How far towards the curved surface: fully where Ng.L + N.L is at most the
            // cut-off 1 / k, not at all where Ng.L reaches it and the sum twice it, as Cycles
            // blends it (shadow_ray_offset()), so that contact shadows away from the terminator
            // stay.
            const float amount = std::clamp(
                cosine * k < 1.0f ? 2.0f - (facing + cosine) * k : 1.0f - facing * k, 0.0f, 1.0f);
            lift[i] = (lit & (k > 0.0f)) ? amount : 0.0f;
            const float ox = offset_coordinate(h.position[0][i], h.ng[0][i]);
            const float oy = offset_coordinate(h.position[1][i], h.ng[1][i]);
            const float oz = offset_coordinate(h.position[2][i], h.ng[2][i]);
            // Embree's packet traversal asserts that even masked-off lanes hold valid rays, so
            // those get an empty segment instead of whatever their lane computed.
            aim(shadow, i, {lit ? ox : 0.0f, lit ? oy : 0.0f, lit ? oz : 0.0f},
                {lit ? tx : 0.0f, lit ? ty : 0.0f, lit ? tz : 1.0f}, lit ? tfar : 0.0f);
        }
    }

    /// Fills the shadow packet for light `l`, traces it and records each lane's lighting.
    void trace_shadows(Scratch& scratch, std::size_t l) const {
        RayPacket& shadow = scratch.shadow;
        LightLanes& out = scratch.light[l];
        const Light& light = scene_.lights[l];
        LaneMask active{};
        // The light's kind is a template argument, so that the lane loop has no branch left.
        const auto fill_rays = [&]<LightType kType>(glm::vec3 at) {
            shadow_rays<kType>(scratch.lanes, at, spots_[l], shadow, out, active,
                               scratch.lift_amount);
        };
        switch (light.type) {
        case LightType::point:
            fill_rays.template operator()<LightType::point>(light.position);
            break;
        case LightType::spot:
            fill_rays.template operator()<LightType::spot>(light.position);
            break;
        case LightType::directional:
            fill_rays.template operator()<LightType::directional>(-glm::normalize(light.direction));
            break;
        }
        std::int64_t count = 0;
        for (int i = 0; i < kPacketSize; ++i) count += active.lane[i] != 0;
        scratch.shadow_rays += count;
        if (count == 0) return;
        if (partial_)
            for (int i = 0; i < kPacketSize; ++i)
                shadow.id[i] = shadow_threshold_id(scratch.rays.ray.id[i], l);
        LaneFloats segment;
        std::memcpy(segment, shadow.tfar, sizeof segment);
        traced(scratch, [&] { embree_.occluded(active, shadow, true, options_.packet_call); });
        std::uint32_t blocked = 0;
        for (int i = 0; i < kPacketSize; ++i)
            blocked |= std::uint32_t(active.lane[i] && shadow.tfar[i] == -kInfinity) << i;
        // Near a smooth mesh's terminator, a ray that its own triangles block may reach the
        // light from its smooth surface (shadow_rays() gave the others no lift).
        std::uint32_t again = 0;
        for (std::uint32_t b = blocked; b; b &= b - 1) {
            const int i = std::countr_zero(b);
            again |= std::uint32_t(scratch.lift_amount[i] > 0.0f) << i;
        }
        if (again) blocked &= ~retrace_lifted(scratch, again, segment);
        for (; blocked; blocked &= blocked - 1) out.cosine[std::countr_zero(blocked)] = 0.0f;
    }

    /// Traces again, from the curved surface that a smooth mesh's vertex normals describe, the
    /// shadow rays `lanes` that its flat facets blocked near its terminator (shadow_rays()
    /// found how far to lift each), and returns those that now reach the light. Only for these
    /// lanes: the lift needs the triangle's vertices and normals again, which would cost every
    /// lane of every packet, and most lifted rays would reach the light from the facet too.
    /// `segment`: each ray's length before Embree marked it blocked.
    /// Tricky: not inlined. Inlined, it made render_block() so large that GCC turned
    /// prepare_hit() into a call per lane, which cost the bunny's frame about 6 % (+8 % against
    /// +1.6 %, docs/benchmarks-history.md).
    [[gnu::noinline]] std::uint32_t retrace_lifted(Scratch& scratch, std::uint32_t lanes,
                                                   const LaneFloats& segment) const {
        const LaneHits& h = scratch.lanes;
        RayPacket& shadow = scratch.shadow;
        LaneMask active{};
        for (std::uint32_t l = lanes; l; l &= l - 1) {
            const int i = std::countr_zero(l);
            if (!(scratch.lifted >> i & 1u)) {
                scratch.lift[i] = lift_of(scratch, i);
                scratch.lifted |= 1u << i;
            }
            // Where the surface is flat or concave the ray would be the same.
            if (scratch.lift[i] == glm::vec3(0.0f)) continue;
            const glm::vec3 p(h.position[0][i], h.position[1][i], h.position[2][i]);
            const glm::vec3 origin = offset_point(p + scratch.lift_amount[i] * scratch.lift[i],
                                                  {h.ng[0][i], h.ng[1][i], h.ng[2][i]});
            shadow.org_x[i] = origin.x, shadow.org_y[i] = origin.y, shadow.org_z[i] = origin.z;
            active.lane[i] = -1;
        }
        std::int64_t count = 0;
        for (int i = 0; i < kPacketSize; ++i) {
            count += active.lane[i] != 0;
            // The other lanes get an empty segment, as shadow_rays() gives its unlit ones.
            shadow.tfar[i] = active.lane[i] ? segment[i] : 0.0f;
        }
        if (count == 0) return 0;
        scratch.shadow_rays += count;
        // Embree traverses a packet's lanes together, however few are active: a few rays go
        // one at a time.
        const PacketCall call = count >= kLiftedPacket ? options_.packet_call : PacketCall::single;
        traced(scratch, [&] { embree_.occluded(active, shadow, true, call); });
        std::uint32_t reached = 0;
        for (int i = 0; i < kPacketSize; ++i)
            reached |= std::uint32_t(active.lane[i] && shadow.tfar[i] != -kInfinity) << i;
        return reached;
    }

    /// terminator_lift() of lane i's hit, a smooth mesh's triangle; 0 where its vertex normals
    /// are broken (NaN), which prepare_hits() shades flat.
    glm::vec3 lift_of(const Scratch& scratch, int i) const {
        const RayHitPacket& rays = scratch.rays;
        const GeometryView& geometry = geometry_[rays.geom_id[i]];
        const glm::uvec3 tri = geometry.triangles[rays.prim_id[i]];
        const glm::vec3* p = geometry.positions;
        const glm::vec3* n = geometry.normals;
        // The side prepare_hits() turned the interpolated normal to: the viewer's.
        const VertexLanes& g = scratch.vertices;
        const LaneHits& h = scratch.lanes;
        float along = 0.0f;
        for (int c = 0; c < 3; ++c) along += g.n[c][i] * h.normal[c][i];
        const glm::vec3 lift =
            terminator_lift(p[tri.y] - p[tri.x], p[tri.z] - p[tri.x], n[tri.x], n[tri.y], n[tri.z],
                            rays.u[i], rays.v[i], along < 0.0f ? -1.0f : 1.0f);
        return std::isfinite(lift.x + lift.y + lift.z) ? lift : glm::vec3(0.0f);
    }

    /// Lane i's texture footprint: centred, like the hatch's, on the sample's stratum rather than
    /// on its jittered point, and spanned by the texture coordinates' differentials.
    static void set_footprint(TextureLanes& out, int i, glm::vec2 uv, const UvDifferentials& d,
                              float jitter_x, float jitter_y) {
        const glm::vec2 centre = uv - jitter_x * d.dx - jitter_y * d.dy;
        out.u[i] = centre.x, out.v[i] = centre.y;
        out.dudx[i] = d.dx.x, out.dvdx[i] = d.dx.y, out.dudy[i] = d.dy.x, out.dvdy[i] = d.dy.y;
    }

    /// Shades every lane of the block's packet: footprints, Phong and the hatch grid, each a loop
    /// over the lanes (the invalid ones computed and ignored). Results stay in scratch.shading.
    void shade(Scratch& scratch) const {
        const RayPacket& r = scratch.rays.ray;
        const LaneHits& h = scratch.lanes;
        ShadingLanes& out = scratch.shading;

        // 1. The sample's footprint on the surface: the camera's ray differentials, one stratum
        //    wide, carried to the tangent plane (Igehy 1999), straight into the hatch's lanes.
        hatch::SampleLanes& in = out.hatch;
        const float strata_x = float(strata_.x), strata_y = float(strata_.y);
        // An orthographic camera's rays move rather than turn from pixel to pixel; a
        // perspective camera's origin steps are zero, and adding them changes no bit.
        // Tricky: as plain arrays, since a loop that indexes a glm vector does not vectorise.
        const glm::vec3 step_x = camera_.origin_step_x(), step_y = camera_.origin_step_y();
        const float ox[3] = {step_x.x / strata_x, step_x.y / strata_x, step_x.z / strata_x};
        const float oy[3] = {step_y.x / strata_y, step_y.y / strata_y, step_y.z / strata_y};
        const float origin_pixel = glm::length(step_x);
        for (int i = 0; i < kPacketSize; ++i) {
            const float dx = r.dir_x[i], dy = r.dir_y[i], dz = r.dir_z[i], t = r.tfar[i];
            glm::vec3 ddx, ddy;
            camera_.direction_differentials({dx, dy, dz}, ddx, ddy);
            out.pixel[i] =
                t * std::sqrt(ddx[0] * ddx[0] + ddx[1] * ddx[1] + ddx[2] * ddx[2]) + origin_pixel;
            const float nx = h.ng[0][i], ny = h.ng[1][i], nz = h.ng[2][i];
            const float cos_incidence = std::min(dx * nx + dy * ny + dz * nz, -1e-4f);
            const float d[3] = {dx, dy, dz};
            float px[3], py[3];
            for (int c = 0; c < 3; ++c) {
                px[c] = t * (ddx[c] / strata_x) + ox[c];
                py[c] = t * (ddy[c] / strata_y) + oy[c];
            }
            const float kx = (px[0] * nx + px[1] * ny + px[2] * nz) / cos_incidence;
            const float ky = (py[0] * nx + py[1] * ny + py[2] * nz) / cos_incidence;
            for (int c = 0; c < 3; ++c) {
                in.dpdx[c][i] = px[c] - kx * d[c];
                in.dpdy[c][i] = py[c] - ky * d[c];
            }
        }

        // 2. Textures: every lane's footprint in texture coordinates (meshes a packet at a time,
        //    spheres lane by lane), then one lookup over the lanes of each texture the packet
        //    sees (usually one).
        TextureLanes& uv = scratch.uv;
        if (scratch.textured & ~scratch.textured_spheres) {
            const TexcoordLanes& t = scratch.texcoords;
            for (int i = 0; i < kPacketSize; ++i) {
                const auto lane = [i](const LaneFloats(&v)[3]) {
                    return glm::vec3(v[0][i], v[1][i], v[2][i]);
                };
                const UvDifferentials d = triangle_uv_differentials(
                    lane(t.edge1), lane(t.edge2), {t.duv1[0][i], t.duv1[1][i]},
                    {t.duv2[0][i], t.duv2[1][i]}, lane(in.dpdx), lane(in.dpdy));
                set_footprint(uv, i, {t.uv[0][i], t.uv[1][i]}, d, scratch.jitter_x[i],
                              scratch.jitter_y[i]);
            }
        }
        for (std::uint32_t lanes = scratch.textured_spheres; lanes; lanes &= lanes - 1) {
            const int i = std::countr_zero(lanes);
            const Hit& hit = scratch.hits[i];
            const glm::vec2 scale = hit.material->uv_scale, offset = hit.material->uv_offset;
            const UvDifferentials d = sphere_uv_differentials(
                *hit.object->object, hit.uv, {h.position[0][i], h.position[1][i], h.position[2][i]},
                {in.dpdx[0][i], in.dpdx[1][i], in.dpdx[2][i]},
                {in.dpdy[0][i], in.dpdy[1][i], in.dpdy[2][i]});
            set_footprint(uv, i, hit.uv * scale + offset, {d.dx * scale, d.dy * scale},
                          scratch.jitter_x[i], scratch.jitter_y[i]);
        }
        for (std::uint32_t pending = scratch.textured; pending;) {
            const int texture = scratch.hits[std::countr_zero(pending)].material->diffuse_texture;
            std::uint32_t mine = 0;
            for (std::uint32_t lanes = pending; lanes; lanes &= lanes - 1) {
                const int i = std::countr_zero(lanes);
                if (scratch.hits[i].material->diffuse_texture == texture) mine |= 1u << i;
            }
            pending &= ~mine;
            float texel[3][kPacketSize];
            textures_.lookup_lanes(*scratch.texture_state, texture, uv, mine, texel);
            for (std::uint32_t lanes = mine; lanes; lanes &= lanes - 1) {
                const int i = std::countr_zero(lanes);
                for (int c = 0; c < 3; ++c) out.kd[c][i] *= texel[c][i];
            }
        }

        // 3. Phong: ambient + per visible light (kd N.L + ks (R.V)^n) x light colour.
        // Tricky: the lane loops run outermost. GCC unrolls a loop this short completely when it
        // is innermost, and then cannot prove the unrolled loads and stores apart, so they stay
        // scalar.
        const glm::vec3 ambient = scene_.ambient;
        const bool specular = scratch.specular;
        for (int i = 0; i < kPacketSize; ++i)
            for (int c = 0; c < 3; ++c) out.lit[c][i] = ambient[c] * out.kd[c][i];
        for (std::size_t l = 0; l < scene_.lights.size(); ++l) {
            const LightLanes& light = scratch.light[l];
            // A packet without specular materials (a matte floor, say) skips the power, about a
            // third of this function on the bunny: its ks are 0, and 0 times any power in [0, 1]
            // is 0, as before.
            if (!specular) {
                fill_lanes(out.specular, 0.0f);
            } else {
                for (int i = 0; i < kPacketSize; ++i) {
                    const float c = light.cosine[i];
                    const float rx = 2.0f * c * h.normal[0][i] - light.to_light[0][i];
                    const float ry = 2.0f * c * h.normal[1][i] - light.to_light[1][i];
                    const float rz = 2.0f * c * h.normal[2][i] - light.to_light[2][i];
                    const float rv = -(rx * r.dir_x[i] + ry * r.dir_y[i] + rz * r.dir_z[i]);
                    const float power = unit_pow(std::max(rv, 0.0f), out.shininess[i]);
                    out.specular[i] = ((c > 0.0f) & (rv > 0.0f)) ? power : 0.0f;
                }
            }
            const glm::vec3 color = scene_.lights[l].color;
            // A spot light's cone scales what it adds; as a template argument, so that the other
            // lights' loop has nothing more to do.
            const auto add_light = [&]<bool kSpot>() {
                for (int i = 0; i < kPacketSize; ++i)
                    for (int c = 0; c < 3; ++c) {
                        float added =
                            (out.kd[c][i] * light.cosine[i] + out.ks[c][i] * out.specular[i]) *
                            color[c];
                        if constexpr (kSpot) added *= light.spot[i];
                        out.lit[c][i] += added; // 0 where unlit: the cosine and specular are 0
                    }
            };
            if (scene_.lights[l].type == LightType::spot)
                add_light.template operator()<true>();
            else
                add_light.template operator()<false>();
        }

        // 4. The hatch grid, once for each object the packet sees (usually one).
        for (int i = 0; i < kPacketSize; ++i) {
            in.energy[i] = hatch::energy({out.lit[0][i], out.lit[1][i], out.lit[2][i]});
            for (int c = 0; c < 3; ++c) {
                in.point[c][i] = h.position[c][i] - scratch.jitter_x[i] * in.dpdx[c][i] -
                                 scratch.jitter_y[i] * in.dpdy[c][i];
                in.normal[c][i] = h.normal[c][i];
            }
        }
        for (std::uint32_t pending = scratch.hit_lanes; pending;) { // lanes not hatched yet
            const ObjectShading& object = *scratch.hits[std::countr_zero(pending)].object;
            const float scale = object.grid.scale;
            // One pixel at this depth, in grid units: widths given in pixels keep their size
            // on screen while the gaps (and so the nesting of planes) stay in grid units.
            if (object.style->width_in_pixels)
                for (int i = 0; i < kPacketSize; ++i) in.width_scale[i] = out.pixel[i] / scale;
            else
                fill_lanes(in.width_scale, 1.0f);
            float ink[kPacketSize];
            hatch::ink_lanes(object.style->hatch, object.grid, in, ink);
            LaneMask mine;
            for (int i = 0; i < kPacketSize; ++i) {
                const bool is_mine = (pending >> i & 1u) && scratch.hits[i].object == &object;
                mine.lane[i] = is_mine ? -1 : 0;
                pending &= is_mine ? ~(1u << i) : ~0u;
            }
            blend(*object.style, ink, mine, out);
        }
    }

    /// The hatched colour of the lanes in `mine`, drawn in `style`: ink 1 is the shadow colour,
    /// ink 0 the surface colour.
    static void blend(const Style& style, const float (&ink)[kPacketSize], const LaneMask& mine,
                      ShadingLanes& out) {
        // Loop-invariant choices, so that the lane loop stays a plain blend; lanes outermost (see
        // shade()).
        const bool fixed_shadow = style.shadow_color.has_value();
        const bool fixed_surface = style.surface_color.has_value();
        const glm::vec3 shadow_color = style.shadow_color.value_or(glm::vec3(0.0f));
        const glm::vec3 surface_color = style.surface_color.value_or(glm::vec3(0.0f));
        for (int i = 0; i < kPacketSize; ++i) {
            const bool is_mine = mine.lane[i] != 0;
            for (int c = 0; c < 3; ++c) {
                const float shadow = fixed_shadow ? shadow_color[c] : out.lit[c][i];
                const float surface = fixed_surface ? surface_color[c] : out.kd[c][i];
                // Tricky: this form keeps ink = 1 exactly the shadow colour and ink = 0 the
                // surface colour.
                const float blended = ink[i] * shadow + (1.0f - ink[i]) * surface;
                out.beauty[c][i] = is_mine ? blended : out.beauty[c][i];
            }
            out.ink[i] = is_mine ? ink[i] : out.ink[i];
        }
    }

    /// What lane `lane` of the shaded packet contributes to each AOV.
    SampleValues sample_values(const Scratch& scratch, int lane) const {
        SampleValues v;
        if (!(scratch.hit_lanes >> lane & 1u)) {
            v.phong = v.surface = scene_.background;
            return v;
        }
        const Hit& hit = scratch.hits[lane];
        const ShadingLanes& s = scratch.shading;
        const Style& style = *hit.object->style;
        const glm::vec3 lit(s.lit[0][lane], s.lit[1][lane], s.lit[2][lane]);
        const glm::vec3 kd(s.kd[0][lane], s.kd[1][lane], s.kd[2][lane]);
        v.phong = lit;
        v.surface = style.surface_color.value_or(kd);
        v.ink = s.ink[lane];
        v.energy = s.hatch.energy[lane];
        v.depth = scratch.rays.ray.tfar[lane];
        const LaneHits& h = scratch.lanes;
        v.normal = glm::vec3(h.normal[0][lane], h.normal[1][lane], h.normal[2][lane]);
        v.id_color = hit.object->id_color;
        v.alpha = 1.0f;
        return v;
    }

    void accumulate_aovs(int x, int y, const SampleValues& v) {
        for (auto& [aov, image] : aovs_) {
            float* p = image.at(x, y);
            switch (aov) {
            case Aov::phong:
                p[0] += v.phong.r, p[1] += v.phong.g, p[2] += v.phong.b;
                break;
            case Aov::surface:
                p[0] += v.surface.r, p[1] += v.surface.g, p[2] += v.surface.b;
                break;
            case Aov::ink:
                p[0] += v.ink;
                break;
            case Aov::energy:
                p[0] += v.energy;
                break;
            case Aov::depth:
                p[0] += v.depth;
                break;
            case Aov::normal:
                p[0] += v.normal.x, p[1] += v.normal.y, p[2] += v.normal.z;
                break;
            case Aov::object:
                p[0] += v.id_color.r, p[1] += v.id_color.g, p[2] += v.id_color.b;
                break;
            case Aov::outline:
                p[0] += v.outline;
                break;
            case Aov::alpha:
                p[0] += v.alpha;
                break;
            }
        }
    }

    const Scene& scene_;
    const EmbreeScene& embree_;
    const TextureSampler& textures_;
    const RenderOptions& options_;
    CameraRays camera_;
    int tile_; ///< pixels, a multiple of kBlockSize
    glm::ivec2 strata_;
    float sample_weight_; ///< 1 / spp: a pixel is the mean of its samples
    std::vector<ObjectShading> objects_;
    std::vector<GeometryView> geometry_; ///< per object, as Embree numbers its geometries
    std::vector<SpotCone> spots_;        ///< per light: a spot light's cone, else unused
    bool partial_ = false; ///< whether any material is partly transparent (rays carry thresholds)
    OutlineTracer outlines_;
    MemoryReservation frame_memory_; ///< held while the frame renders
    Image beauty_;
    std::vector<std::pair<Aov, Image>> aovs_;
};

} // namespace

namespace {

/// The most threads TBB runs at once: the cores this process may use, unless a
/// tbb::global_control raises or lowers it.
int tbb_thread_limit() {
    const std::size_t limit =
        tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
    return int(std::min<std::size_t>(limit, std::size_t(std::numeric_limits<int>::max())));
}

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

} // namespace

int default_thread_count() {
    return std::min(tbb::this_task_arena::max_concurrency(), tbb_thread_limit());
}

int frame_thread_count(int requested) {
    return requested > 0 ? std::min(requested, tbb_thread_limit()) : default_thread_count();
}

PreparedScene::PreparedScene(const Scene& scene, int threads, MemoryBudget* memory,
                             const std::atomic<bool>* cancel) {
    if (cancel && cancel->load()) throw RenderCancelled();
    if (memory) {
        // Refuse a BVH that cannot fit before spending the time to build most of it; the memory
        // monitor then counts what Embree really takes.
        std::uint64_t triangles = 0;
        for (const Object& object : scene.objects) triangles += object.mesh.triangles.size();
        const std::uint64_t estimate = bvh_bytes_estimate(scene);
        if (!memory->fits(estimate))
            throw MemoryLimitError("the BVH of " + std::to_string(triangles) + " triangles",
                                   estimate, memory->used(), memory->limit());
    }
    // The textures are read before the BVH build, whose time is Embree's alone, and so that a
    // file found wrong as it decodes is reported without waiting for the build.
    const int build_threads = threads > 0 ? frame_thread_count(threads) : 0;
    const auto reading = Clock::now();
    {
        // A file that fails to decode is reported by TextureFileError, in one line.
        const StderrSilenced quiet;
        if (Cutouts::needed(scene)) cutouts_ = std::make_unique<Cutouts>(scene, build_threads);
        textures_ = std::make_unique<TextureSampler>(scene, build_threads);
    }
    texture_seconds_ = seconds_since(reading);
    if (cancel && cancel->load()) throw RenderCancelled();
    const auto building = Clock::now();
    embree_ = std::make_unique<EmbreeScene>(scene, build_threads, memory, cancel, cutouts_.get());
    build_seconds_ = seconds_since(building);
}

PreparedScene::~PreparedScene() = default;

PacketCall PreparedScene::native_packet_call() const {
    return embree_->native_call();
}

RenderResult render(const Scene& scene, const RenderOptions& options) {
    const PreparedScene prepared(scene, options.threads, options.memory, options.cancel);
    RenderResult result = render(scene, prepared, options);
    result.stats.build_seconds = prepared.build_seconds();
    return result;
}

RenderResult render(const Scene& scene, const PreparedScene& prepared, const RenderOptions& options,
                    RenderResult reuse) {
    const auto built = Clock::now();

    const TextureSampler& textures = prepared.textures();
    FrameRenderer frame(scene, prepared.embree(), textures, options, std::move(reuse));
    const int tiles_x = frame.tiles_x();
    const int tile_count = tiles_x * frame.tiles_y();
    if (options.progress) {
        options.progress->tiles_done = 0;
        options.progress->tiles_total = tile_count;
    }
    // One scratch per worker thread, made on its first tile: packets, per-lane state and the
    // texture system's per-thread data are reused across all the tiles it renders.
    // Tricky: held through unique_ptr because the packets need 64-byte alignment, which aligned
    // new guarantees and thread-local storage slots need not.
    tbb::enumerable_thread_specific<std::unique_ptr<Scratch>> scratches([&] {
        auto scratch = std::make_unique<Scratch>(scene.lights.size(), frame.eye());
        scratch->rings = frame.outline_rings();
        scratch->texture_state =
            textures.make_thread_state(tbb::this_task_arena::current_thread_index());
        return scratch;
    });
    // Tricky: an arena larger than TBB allows runs no faster, and TBB prints a warning.
    const int threads = frame_thread_count(options.threads);
    tbb::task_arena arena(threads);
    const std::uint64_t ticks_start = trace_ticks();
    std::atomic<bool> incomplete{false};
    arena.execute([&] {
        tbb::parallel_for(
            tbb::blocked_range<int>(0, tile_count, 1),
            [&](const tbb::blocked_range<int>& range) {
                Scratch& scratch = *scratches.local();
                for (int tile = range.begin(); tile != range.end(); ++tile) {
                    if (!frame.render_tile(tile % tiles_x, tile / tiles_x, scratch)) {
                        incomplete = true;
                        continue;
                    }
                    if (options.progress) options.progress->tiles_done.fetch_add(1);
                }
            },
            tbb::simple_partitioner());
    });
    const std::uint64_t ticks_total = trace_ticks() - ticks_start;

    RenderResult result = frame.take_result();
    result.complete = !incomplete;
    result.stats.render_seconds = seconds_since(built);
    result.stats.dropped_triangles = prepared.embree().dropped_triangles();
    result.stats.threads = threads;
    std::uint64_t traced = 0;
    for (const auto& scratch : scratches) {
        result.stats.primary_rays += scratch->primary_rays;
        result.stats.shared_triangle_packets += scratch->shared_triangle_packets;
        result.stats.shadow_rays += scratch->shadow_rays;
        result.stats.probe_rays += scratch->rings.rays;
        traced += scratch->trace_ticks;
    }
    if (times_trace(options) && ticks_total > 0) {
        // Ticks convert to seconds through the frame's own wall time; dividing by the threads
        // that shared the work gives the frame time tracing alone would take.
        const int used = std::max(1, std::min(arena.max_concurrency(), int(scratches.size())));
        result.stats.trace_seconds =
            result.stats.render_seconds * double(traced) / double(ticks_total) / double(used);
    }
    return result;
}

} // namespace inkgrid
