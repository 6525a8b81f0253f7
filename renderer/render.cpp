#include "renderer/render.h"

#include "renderer/camera.h"
#include "renderer/cancelled.h"
#include "renderer/embree_scene.h"
#include "renderer/memory_budget.h"
#include "renderer/outline_tracer.h"
#include "renderer/sampling.h"
#include "renderer/surface_hit.h"
#include "renderer/texture_sampler.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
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

constexpr int kTileSize = 16; ///< pixels; tiles are split into 4x4 blocks, one packet each
constexpr int kBlockSize = 4;
static_assert(kBlockSize * kBlockSize == kPacketSize);

/// Everything one sample produces; the beauty colour and each AOV are box-filtered alike.
struct SampleValues {
    glm::vec3 beauty{0.0f}, phong{0.0f}, surface{0.0f}, normal{0.0f}, id_color{0.0f};
    float ink = 0.0f, energy = 0.0f, depth = 0.0f, outline = 0.0f;
};

/// A cheap monotonic tick count for timing Embree calls inside the loop (the TSC on x86).
std::uint64_t trace_ticks() {
#if defined(__x86_64__)
    return __rdtsc();
#else
    return std::uint64_t(std::chrono::steady_clock::now().time_since_epoch().count());
#endif
}

/// One worker's packets and per-lane state for a 4x4 block; reused across the blocks of a tile.
struct Scratch {
    explicit Scratch(std::size_t lights) : cosine(lights), to_light(lights) {}
    RayHitPacket rays{};
    RayPacket shadow{};
    std::array<Hit, kPacketSize> hits{};
    std::vector<std::array<float, kPacketSize>> cosine;       ///< N.L per light, 0 if unlit
    std::vector<std::array<glm::vec3, kPacketSize>> to_light; ///< unit direction per light
    std::int64_t primary_rays = 0;
    std::int64_t shadow_rays = 0;
    TextureSampler::ThreadStatePtr texture_state{nullptr, nullptr};
    std::uint64_t trace_ticks = 0; ///< time inside Embree calls, counted when not shading
    std::array<glm::vec2, kPacketSize> jitter{}; ///< sample offset from its stratum's centre
    /// The centre of each sample's stratum, from its pixel's centre: outline coverage is that of
    /// the stratum's box, so that the boxes of a pixel tile it.
    std::array<glm::vec2, kPacketSize> stratum_centre{};
    ProbeRings rings; ///< the block's outline probes
};

class FrameRenderer {
  public:
    FrameRenderer(const Scene& scene, const EmbreeScene& embree, const TextureSampler& textures,
                  const RenderOptions& options)
        : scene_(scene), embree_(embree), textures_(textures), options_(options),
          camera_(scene.camera, scene.image.width, scene.image.height),
          strata_(stratum_grid(scene.image.spp)), outlines_(scene, camera_) {
        for (std::size_t i = 0; i < scene.objects.size(); ++i) {
            const Object& object = scene.objects[i];
            const Style& style = scene.styles[object.style];
            hatch::GridFrame grid = style.grid;
            if (style.anchor_to_object)
                grid = hatch::attach_grid_frame(grid, object.rotation, object.translation);
            objects_.push_back({&object, &style, grid, object_id_color(i)});
        }
        const int w = scene.image.width, h = scene.image.height;
        frame_memory_ = MemoryReservation(options.memory, frame_bytes(scene, options.aovs),
                                          "the " + std::to_string(w) + "x" + std::to_string(h) +
                                              " image buffers");
        beauty_ = Image(w, h, 3);
        for (Aov aov : options.aovs) aovs_.emplace_back(aov, Image(w, h, aov_info(aov).channels));
    }

    /// Renders one tile; safe to call concurrently for different tiles. False when cancelled
    /// before the tile was done: then it is left black.
    bool render_tile(int tile_x, int tile_y, Scratch& scratch) {
        const int x0 = tile_x * kTileSize, y0 = tile_y * kTileSize;
        const int x1 = std::min(x0 + kTileSize, scene_.image.width);
        const int y1 = std::min(y0 + kTileSize, scene_.image.height);
        // The cancel flag is read per block, not per tile: at high spp one tile takes seconds.
        for (int by = y0; by < y1; by += kBlockSize)
            for (int bx = x0; bx < x1; bx += kBlockSize) {
                if (cancelled()) {
                    scale_tile(x0, y0, x1, y1, 0.0f);
                    return false;
                }
                render_block(bx, by, x1, y1, scratch);
            }
        scale_tile(x0, y0, x1, y1, 1.0f / float(scene_.image.spp));
        return true;
    }

    bool cancelled() const { return options_.cancel && options_.cancel->load(); }

    ProbeRings outline_rings() const { return outlines_.make_rings(); }
    int tiles_x() const { return (scene_.image.width + kTileSize - 1) / kTileSize; }
    int tiles_y() const { return (scene_.image.height + kTileSize - 1) / kTileSize; }
    RenderResult take_result() { return {std::move(beauty_), std::move(aovs_), {}}; }

  private:
    void scale_tile(int x0, int y0, int x1, int y1, float weight) {
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) {
                for (int c = 0; c < 3; ++c) beauty_.at(x, y)[c] *= weight;
                for (auto& [aov, image] : aovs_)
                    for (int c = 0; c < image.channels; ++c) image.at(x, y)[c] *= weight;
            }
    }

    void render_block(int bx, int by, int x1, int y1, Scratch& scratch) {
        const ImageSettings& settings = scene_.image;
        LaneMask active{};
        int count = 0;
        for (int lane = 0; lane < kPacketSize; ++lane) {
            const bool inside = bx + lane % kBlockSize < x1 && by + lane / kBlockSize < y1;
            active.lane[lane] = inside ? -1 : 0;
            count += inside;
        }
        // 0. Outline probes around the block, then around each pixel where the block needs them;
        //    all the pixel's samples share them.
        if (outlines_.active())
            outlines_.trace_block(bx, by, active, scratch.rings,
                                  [&](RayHitPacket& probes, const LaneMask& mask) {
                                      traced(scratch, [&] { intersect(mask, probes); });
                                  });
        for (int s = 0; s < settings.spp; ++s) {
            // 1. One primary ray per pixel of the 4x4 block, all for sample s.
            for (int lane = 0; lane < kPacketSize; ++lane) {
                const int x = bx + lane % kBlockSize, y = by + lane / kBlockSize;
                const PixelSample sample =
                    sample_offset(strata_, s, x, y, settings.seed, settings.jitter);
                const glm::vec3 d =
                    camera_.direction(float(x) + sample.offset.x, float(y) + sample.offset.y);
                // The footprint box is centred on the stratum, not on the jittered sample, so
                // that the boxes of a pixel tile it exactly.
                scratch.jitter[lane] = sample.jitter;
                scratch.stratum_centre[lane] =
                    sample.offset - glm::vec2(0.5f) - sample.jitter / glm::vec2(strata_);
                set_ray(scratch.rays, lane, camera_.origin(), d);
            }
            scratch.primary_rays += count;
            traced(scratch, [&] { intersect(active, scratch.rays); });

            // 2. Surface points of the hits, and shadow rays towards every light.
            for (int lane = 0; lane < kPacketSize; ++lane)
                prepare_hit(scratch, lane, active.lane[lane] != 0);
            for (std::size_t l = 0; l < scene_.lights.size(); ++l) trace_shadows(scratch, l);

            // 3. Shade, ink the outlines over the hatching, and accumulate.
            if (!options_.shade) continue;
            for (int lane = 0; lane < kPacketSize; ++lane) {
                if (!active.lane[lane]) continue;
                SampleValues v = shade(scratch, lane);
                if (outlines_.active()) {
                    const OutlineSample line =
                        outlines_.sample(scratch.rings, lane, probe_surface(scratch.hits[lane]),
                                         scratch.stratum_centre[lane], embree_);
                    v.beauty += line.coverage * (line.color - v.beauty);
                    v.outline = line.coverage;
                }
                accumulate(bx + lane % kBlockSize, by + lane / kBlockSize, v);
            }
        }
    }

    /// Runs an Embree call; when not shading, its time counts towards the raw trace time.
    template <class Trace>
    void traced(Scratch& scratch, Trace&& trace) const {
        if (options_.shade) return trace();
        const std::uint64_t start = trace_ticks();
        trace();
        scratch.trace_ticks += trace_ticks() - start;
    }

    /// A prepared hit as outline detection compares it.
    ProbeSurface probe_surface(const Hit& hit) const {
        ProbeSurface s;
        if (!hit.valid) return s;
        s.object = std::uint32_t(hit.object - objects_.data());
        s.material = std::uint32_t(hit.material - scene_.materials.data());
        s.curved = hit.object->object->kind == ShapeKind::sphere;
        s.position = hit.position;
        s.ng = hit.ng;
        s.dir = hit.dir;
        s.t = hit.t;
        return s;
    }

    void prepare_hit(Scratch& scratch, int lane, bool was_traced) const {
        const RayHitPacket& rays = scratch.rays;
        Hit& hit = scratch.hits[lane];
        const std::uint32_t geom = rays.geom_id[lane];
        hit.valid = was_traced && geom != kNoHit;
        if (!hit.valid) return;
        const RayPacket& r = scratch.rays.ray;
        hit.dir = glm::vec3(r.dir_x[lane], r.dir_y[lane], r.dir_z[lane]);
        hit.t = r.tfar[lane];
        hit.object = &objects_[geom];
        const Object& object = *hit.object->object;
        const std::uint32_t prim = rays.prim_id[lane];
        hit.position = surface_point(
            object, prim, glm::vec3(r.org_x[lane], r.org_y[lane], r.org_z[lane]) + hit.t * hit.dir);
        // Lanes are reused: clear what only some surfaces set.
        hit.uv = glm::vec2(0.0f);
        hit.duv1 = hit.duv2 = glm::vec2(0.0f);
        glm::vec3 ng;
        if (object.kind == ShapeKind::sphere) {
            ng = glm::normalize(hit.position - object.sphere.center);
            hit.n = ng;
            hit.uv = sphere_uv(glm::transpose(object.rotation) * ng);
        } else {
            ng = glm::normalize(glm::vec3(rays.ng_x[lane], rays.ng_y[lane], rays.ng_z[lane]));
            const Mesh& mesh = object.mesh;
            if (!mesh.normals.empty()) {
                const glm::uvec3 tri = mesh.triangles[prim];
                const float u = rays.u[lane], v = rays.v[lane];
                const glm::vec3 n = (1.0f - u - v) * mesh.normals[tri.x] + u * mesh.normals[tri.y] +
                                    v * mesh.normals[tri.z];
                // Opposing vertex normals can cancel: fall back to the facet's normal.
                const float length = glm::length(n);
                hit.n = length > 1e-6f ? n / length : ng;
            } else {
                hit.n = ng;
            }
            if (!mesh.uvs.empty()) {
                const glm::uvec3 tri = mesh.triangles[prim];
                const float u = rays.u[lane], v = rays.v[lane];
                hit.uv =
                    (1.0f - u - v) * mesh.uvs[tri.x] + u * mesh.uvs[tri.y] + v * mesh.uvs[tri.z];
                hit.edge1 = mesh.positions[tri.y] - mesh.positions[tri.x];
                hit.edge2 = mesh.positions[tri.z] - mesh.positions[tri.x];
                hit.duv1 = mesh.uvs[tri.y] - mesh.uvs[tri.x];
                hit.duv2 = mesh.uvs[tri.z] - mesh.uvs[tri.x];
            }
        }
        // Two-sided surfaces: both normals face the viewer.
        if (glm::dot(ng, hit.dir) > 0.0f) ng = -ng;
        if (glm::dot(hit.n, ng) < 0.0f) hit.n = -hit.n;
        hit.ng = ng;
        hit.material = &scene_.materials[material_index(object, prim)];
    }

    void intersect(const LaneMask& active, RayHitPacket& rays) const {
        if (options_.packets)
            embree_.intersect(active, rays);
        else
            embree_.intersect_each(active, rays);
    }

    /// Fills the shadow packet for light `l`, traces it and records each lane's lighting.
    void trace_shadows(Scratch& scratch, std::size_t l) const {
        RayPacket& shadow = scratch.shadow;
        const Light& light = scene_.lights[l];
        LaneMask active{};
        std::int64_t count = 0;
        for (int lane = 0; lane < kPacketSize; ++lane) {
            const Hit& hit = scratch.hits[lane];
            float& cosine = scratch.cosine[l][lane];
            cosine = 0.0f;
            active.lane[lane] = 0;
            if (!hit.valid) continue;
            glm::vec3 to_light;
            float distance;
            if (light.type == LightType::point) {
                to_light = light.position - hit.position;
                distance = glm::length(to_light);
                to_light /= distance;
            } else {
                to_light = -glm::normalize(light.direction);
                distance = std::numeric_limits<float>::infinity();
            }
            scratch.to_light[l][lane] = to_light;
            // A light below the geometric surface cannot reach the visible side.
            if (glm::dot(hit.ng, to_light) <= 0.0f || glm::dot(hit.n, to_light) <= 0.0f) continue;
            cosine = glm::dot(hit.n, to_light);
            const glm::vec3 origin = offset_point(hit.position, hit.ng);
            set_ray(shadow, lane, origin, to_light,
                    std::isinf(distance) ? distance : distance * (1.0f - 1e-4f));
            active.lane[lane] = -1;
            ++count;
        }
        scratch.shadow_rays += count;
        if (count == 0) return;
        traced(scratch, [&] {
            if (options_.packets)
                embree_.occluded(active, shadow, true);
            else
                embree_.occluded_each(active, shadow);
        });
        for (int lane = 0; lane < kPacketSize; ++lane)
            if (active.lane[lane] && shadow.tfar[lane] == -std::numeric_limits<float>::infinity())
                scratch.cosine[l][lane] = 0.0f;
    }

    SampleValues shade(const Scratch& scratch, int lane) const {
        SampleValues out;
        const Hit& hit = scratch.hits[lane];
        if (!hit.valid) {
            out.beauty = out.phong = out.surface = scene_.background;
            return out;
        }
        const Material& m = *hit.material;
        const Style& style = *hit.object->style;
        const glm::vec3 view = -hit.dir;

        // The sample's footprint on the surface: the camera's ray differentials, one stratum
        // wide, carried to the tangent plane (Igehy 1999).
        glm::vec3 ddx, ddy;
        camera_.direction_differentials(hit.dir, ddx, ddy);
        const float cos_incidence = std::min(glm::dot(hit.dir, hit.ng), -1e-4f);
        const auto to_surface = [&](glm::vec3 dd) {
            const glm::vec3 dp = hit.t * dd;
            return dp - (glm::dot(dp, hit.ng) / cos_incidence) * hit.dir;
        };
        const glm::vec3 dpdx = to_surface(ddx / float(strata_.x));
        const glm::vec3 dpdy = to_surface(ddy / float(strata_.y));

        glm::vec3 kd = m.diffuse;
        if (m.diffuse_texture != kNoTexture) {
            const glm::vec2 duvdx = uv_differential(hit, dpdx) * m.uv_scale;
            const glm::vec2 duvdy = uv_differential(hit, dpdy) * m.uv_scale;
            const glm::vec2 centre = hit.uv * m.uv_scale - scratch.jitter[lane].x * duvdx -
                                     scratch.jitter[lane].y * duvdy;
            kd *= textures_.lookup(*scratch.texture_state, m.diffuse_texture, centre, duvdx, duvdy);
        }

        // Phong: ambient + per visible light (kd N.L + ks (R.V)^n) x light colour.
        glm::vec3 lit = scene_.ambient * kd;
        for (std::size_t l = 0; l < scene_.lights.size(); ++l) {
            const float cosine = scratch.cosine[l][lane];
            if (cosine <= 0.0f) continue;
            const glm::vec3 to_light = scratch.to_light[l][lane];
            const glm::vec3 reflected = 2.0f * cosine * hit.n - to_light;
            const float rv = std::max(0.0f, glm::dot(reflected, view));
            const glm::vec3 specular =
                rv > 0.0f ? m.specular * std::pow(rv, m.shininess) : glm::vec3(0.0f);
            lit += (kd * cosine + specular) * scene_.lights[l].color;
        }
        const glm::vec3 shadow_color = style.shadow_color.value_or(lit);
        const glm::vec3 surface_color = style.surface_color.value_or(kd);

        const float e = hatch::energy(lit);
        float ink = style.hatch.pattern.on(true, true, true) ? 1.0f : 0.0f;
        if (!style.hatch.pattern.constant()) { // a constant table needs no grid
            hatch::SlabSample slab = hatch::make_slab_sample(
                hit.object->grid,
                hit.position - scratch.jitter[lane].x * dpdx - scratch.jitter[lane].y * dpdy, hit.n,
                dpdx, dpdy);
            if (style.width_in_pixels) {
                // One pixel at this depth, in grid units: widths given in pixels keep their size
                // on screen while the gaps (and so the nesting of planes) stay in grid units.
                slab.width_factor *= hit.t * glm::length(ddx) / hit.object->grid.scale;
            }
            ink = hatch::ink(style.hatch, e, slab);
        }
        // Tricky: this form keeps ink = 1 exactly the shadow colour and ink = 0 the surface colour.
        out.beauty = ink * shadow_color + (1.0f - ink) * surface_color;
        out.phong = lit;
        out.surface = surface_color;
        out.ink = ink;
        out.energy = e;
        out.depth = hit.t;
        out.normal = hit.n;
        out.id_color = hit.object->id_color;
        return out;
    }

    void accumulate(int x, int y, const SampleValues& v) {
        float* b = beauty_.at(x, y);
        b[0] += v.beauty.r, b[1] += v.beauty.g, b[2] += v.beauty.b;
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
            }
        }
    }

    const Scene& scene_;
    const EmbreeScene& embree_;
    const TextureSampler& textures_;
    const RenderOptions& options_;
    PinholeCamera camera_;
    glm::ivec2 strata_;
    std::vector<ObjectShading> objects_;
    OutlineTracer outlines_;
    MemoryReservation frame_memory_; ///< held while the frame renders
    Image beauty_;
    std::vector<std::pair<Aov, Image>> aovs_;
};

} // namespace

int default_thread_count() {
    return tbb::this_task_arena::max_concurrency();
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
    const auto start = std::chrono::steady_clock::now();
    embree_ = std::make_unique<EmbreeScene>(scene, threads, memory, cancel);
    build_seconds_ =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    textures_ = std::make_unique<TextureSampler>(scene);
}

PreparedScene::~PreparedScene() = default;

RenderResult render(const Scene& scene, const RenderOptions& options) {
    const PreparedScene prepared(scene, options.threads, options.memory, options.cancel);
    RenderResult result = render(scene, prepared, options);
    result.stats.build_seconds = prepared.build_seconds();
    return result;
}

RenderResult render(const Scene& scene, const PreparedScene& prepared,
                    const RenderOptions& options) {
    using clock = std::chrono::steady_clock;
    const auto seconds = [](clock::duration d) { return std::chrono::duration<double>(d).count(); };
    const auto built = clock::now();

    const TextureSampler& textures = prepared.textures();
    FrameRenderer frame(scene, prepared.embree(), textures, options);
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
        auto scratch = std::make_unique<Scratch>(scene.lights.size());
        scratch->rings = frame.outline_rings();
        scratch->texture_state = textures.make_thread_state();
        return scratch;
    });
    const int threads = options.threads > 0 ? options.threads : tbb::task_arena::automatic;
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
    result.stats.render_seconds = seconds(clock::now() - built);
    result.stats.dropped_triangles = prepared.embree().dropped_triangles();
    std::uint64_t traced = 0;
    for (const auto& scratch : scratches) {
        result.stats.primary_rays += scratch->primary_rays;
        result.stats.shadow_rays += scratch->shadow_rays;
        result.stats.probe_rays += scratch->rings.rays;
        traced += scratch->trace_ticks;
    }
    if (!options.shade && ticks_total > 0) {
        // Ticks convert to seconds through the frame's own wall time; dividing by the threads
        // that shared the work gives the frame time tracing alone would take.
        const int used = std::max(1, std::min(arena.max_concurrency(), int(scratches.size())));
        result.stats.trace_seconds =
            result.stats.render_seconds * double(traced) / double(ticks_total) / double(used);
    }
    return result;
}

} // namespace inkgrid
