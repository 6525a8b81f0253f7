#include "renderer/outline_tracer.h"

#include "renderer/sampling.h"
#include "renderer/surface_hit.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

namespace inkgrid {

OutlineTracer::OutlineTracer(const Scene& scene, const CameraRays& camera, bool screen)
    : scene_(scene), camera_(camera), settings_(scene.outline), screen_(screen) {
    // The loader keeps probes x rings within the 64 bits of a sample's mask; so does this, for
    // scenes built in code.
    settings_.probes = std::clamp(settings_.probes, 3, 64);
    settings_.rings = std::clamp(settings_.rings, 1, 64 / settings_.probes);
    depth_.threshold = settings_.depth_threshold;
    if (scene.camera.projection == Projection::orthographic)
        depth_.per_distance = 0.0f, depth_.fixed = scene.camera.view_height;
    float max_width = 0.0f;
    for (const Object& object : scene.objects) {
        rules_.push_back(make_outline_rule(scene.styles[object.style].outline, scene.image.height,
                                           settings_.reference_height));
        if (rules_.back().draws_any()) max_width = std::max(max_width, rules_.back().max_width());
    }
    active_ = max_width > 0.0f;
    const ImageSettings& image = scene.image;
    footprint_ = 1.0f / std::sqrt(float(image.spp));
    // The ring is centred on the pixel, so it must also reach the lines of samples in the pixel's
    // corners: half a diagonal further out.
    const bool centred = image.spp == 1 && !image.jitter;
    radius_ = probe_radius(max_width, footprint_) + (centred ? 0.0f : 0.70710678f);
    count_ = settings_.rings * settings_.probes;
    for (int k = 0; k < settings_.probes; ++k) {
        const float angle = 6.28318530718f * float(k) / float(settings_.probes);
        probe_steps_.emplace_back(std::cos(angle), std::sin(angle));
    }
}

ProbeRings OutlineTracer::make_rings() const {
    ProbeRings rings;
    reset_lanes(rings.packet);
    rings.hits.resize(std::size_t(count_ * kPacketSize));
    rings.offsets.resize(std::size_t(count_ * kPacketSize));
    return rings;
}

void OutlineTracer::start_ring(int ring, std::uint32_t lanes, ProbeRings& rings) const {
    constexpr float kTwoPi = 6.28318530718f;
    for (; lanes; lanes &= lanes - 1) {
        const int lane = std::countr_zero(lanes);
        const auto i = std::size_t(lane);
        const int x = rings.bx + lane % 4, y = rings.by + lane / 4;
        rings.pixel_centre[i] = glm::vec2(float(x) + 0.5f, float(y) + 0.5f);
        // Each pixel turns its rings by a hash of its own, so that the probes' directions do not
        // alias with the lines they look for; rings are staggered by half a probe.
        const std::uint32_t h = hash_u32(std::uint32_t(x) * 0x9e3779b1u ^
                                         std::uint32_t(y) * 0x85ebca77u ^ scene_.image.seed);
        rings.turn[i] = float(h >> 8) * 0x1p-24f + 0.5f * float(ring);
        const float first = kTwoPi * rings.turn[i] / float(settings_.probes);
        rings.first_probe[i] = glm::vec2(std::cos(first), std::sin(first));
    }
}

void OutlineTracer::fill_packet(int ring, int k, std::uint32_t lanes, ProbeRings& rings) const {
    const float radius = radius_ * float(ring + 1) / float(settings_.rings);
    const glm::vec2 step = probe_steps_[std::size_t(k)];
    for (; lanes; lanes &= lanes - 1) {
        const int lane = std::countr_zero(lanes);
        const auto i = std::size_t(lane);
        // The ring's first probe turned by k probes' angle: a rotation in place of sincos.
        const glm::vec2 first = rings.first_probe[i];
        const glm::vec2 offset = radius * glm::vec2(first.x * step.x - first.y * step.y,
                                                    first.y * step.x + first.x * step.y);
        const std::size_t probe = std::size_t(lane * count_ + ring * settings_.probes + k);
        rings.offsets[probe] = offset;
        const glm::vec2 at = rings.pixel_centre[i] + offset;
        aim(rings.packet, lane, camera_.origin(at.x, at.y), camera_.direction(at.x, at.y));
    }
}

namespace {

/// The last lattice index at or before the centre of pixel column (or row) `x` less `radius`,
/// and the first at or after it plus `radius`: the reach of that pixel's rings along one axis.
int first_point(int x, float radius) {
    return int(std::floor((float(x) + 0.5f - radius) / OutlineTracer::kScreenSpacing));
}
int last_point(int x, float radius) {
    return int(std::ceil((float(x) + 0.5f + radius) / OutlineTracer::kScreenSpacing));
}

/// plane_depth_error(a, b, depth) <= depth.threshold, without its two divisions, on whose
/// latency the screen's loop would wait for every pair of neighbours.
bool predicts_depth(const ProbeSurface& a, const ProbeSurface& b, const DepthTolerance& depth) {
    const float facing = glm::dot(b.dir, a.ng);
    const float along = glm::dot(a.position - b.origin, a.ng);
    // |b.t - along / facing| / scale <= threshold, both sides times scale |facing| (facing < 0).
    return (facing < -1e-6f) &
           (std::abs(b.t * facing - along) <= -depth.threshold * depth.scale(b.t) * facing);
}

/// Whether any of bits `from` to `to` (inclusive) of a row of 64-bit words is set.
bool any_bit(const std::uint64_t* row, int from, int to) {
    while (from <= to) {
        const int word = from / 64, low = from % 64;
        const int count = std::min(to - from + 1, 64 - low);
        const std::uint64_t bits =
            (count == 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << count) - 1) << low;
        if (row[word] & bits) return true;
        from += count;
    }
    return false;
}

} // namespace

void OutlineTracer::lay_screen(int x0, int y0, int x1, int y1, ProbeRings& rings) const {
    rings.screen_i0 = first_point(x0, radius_);
    rings.screen_j0 = first_point(y0, radius_);
    rings.screen_width = last_point(x1 - 1, radius_) - rings.screen_i0 + 1;
    rings.screen_height = last_point(y1 - 1, radius_) - rings.screen_j0 + 1;
    rings.screen.resize(std::size_t(rings.screen_width) * std::size_t(rings.screen_height));
    const std::size_t words = std::size_t(rings.screen_words()) * std::size_t(rings.screen_height);
    rings.apart_left.assign(words, 0);
    rings.apart_up.assign(words, 0);
}

OutlineTracer::ScreenRange OutlineTracer::screen_range(int x0, int y0, int x1, int y1,
                                                       const ProbeRings& rings) const {
    return {std::clamp(first_point(x0, radius_) - rings.screen_i0, 0, rings.screen_width - 1),
            std::clamp(first_point(y0, radius_) - rings.screen_j0, 0, rings.screen_height - 1),
            std::clamp(last_point(x1, radius_) - rings.screen_i0, 0, rings.screen_width - 1),
            std::clamp(last_point(y1, radius_) - rings.screen_j0, 0, rings.screen_height - 1)};
}

std::uint32_t OutlineTracer::near_lanes(ProbeRings& rings) const {
    const ScreenRange block = screen_range(rings.bx, rings.by, rings.bx + 3, rings.by + 3, rings);
    rings.plain = rings.screen[std::size_t(block.j0 * rings.screen_width + block.i0)];
    rings.plain_block = screen_is_plain(block, rings);
    if (rings.plain_block) return 0;
    std::uint32_t near = 0;
    for (int lane = 0; lane < kPacketSize; ++lane) {
        const int x = rings.bx + lane % 4, y = rings.by + lane / 4;
        const ScreenRange own = screen_range(x, y, x, y, rings);
        if (!screen_is_plain(own, rings))
            near |= 1u << lane;
        else
            rings.plain_point[std::size_t(lane)] = own.j0 * rings.screen_width + own.i0;
    }
    return near;
}

LaneMask OutlineTracer::fill_screen_packet(int first, ProbeRings& rings) const {
    const int width = rings.screen_width, points = width * rings.screen_height;
    LaneMask mask{};
    // Lane 0's lattice point, then each next lane's one step on, wrapping at the row's end, with
    // no division per lane; lanes past the last point repeat it, masked off. The directions are
    // then one loop over all lanes, which vectorises.
    float x[kPacketSize], y[kPacketSize];
    int i = first % width, j = first / width;
    for (int lane = 0; lane < kPacketSize; ++lane) {
        mask.lane[lane] = first + lane < points ? -1 : 0;
        x[lane] = float(rings.screen_i0 + i) * kScreenSpacing;
        y[lane] = float(rings.screen_j0 + j) * kScreenSpacing;
        if (first + lane + 1 < points && ++i == width) i = 0, ++j;
    }
    for (int lane = 0; lane < kPacketSize; ++lane)
        aim(rings.packet, lane, camera_.origin(x[lane], y[lane]),
            camera_.direction(x[lane], y[lane]));
    return mask;
}

void OutlineTracer::store_screen(int first, const LaneMask& mask, ProbeRings& rings) const {
    for (int lane = 0; lane < kPacketSize; ++lane) {
        if (!mask.lane[lane]) continue;
        ++rings.rays;
        surface(rings.packet, lane, rings.screen[std::size_t(first + lane)]);
    }
}

void OutlineTracer::mark_apart(ProbeRings& rings) const {
    DepthTolerance half = depth_;
    half.threshold *= 0.5f;
    // Whether two screen rays might see a line between them, whoever would draw it.
    const auto apart = [&](const ProbeSurface& a, const ProbeSurface& b) {
        if (a.object != b.object || a.material != b.material) return true;
        if (a.object == kNoHit) return false;
        if (!(predicts_depth(a, b, half) || predicts_depth(b, a, half))) return true;
        return !a.curved && glm::dot(a.ng, b.ng) < rules_[a.object].screen_cos_crease;
    };
    const int width = rings.screen_width;
    for (int j = 0; j < rings.screen_height; ++j)
        for (int i = 0; i < width; ++i) {
            const ProbeSurface& point = rings.screen[std::size_t(j * width + i)];
            const auto word = std::size_t(j * rings.screen_words() + i / 64);
            const std::uint64_t bit = std::uint64_t(1) << (i % 64);
            if (i > 0 && apart(point, rings.screen[std::size_t(j * width + i - 1)]))
                rings.apart_left[word] |= bit;
            if (j > 0 && apart(point, rings.screen[std::size_t((j - 1) * width + i)]))
                rings.apart_up[word] |= bit;
        }
}

bool OutlineTracer::screen_is_plain(const ScreenRange& range, const ProbeRings& rings) const {
    // Neighbours both inside the range: left edges from its second column, upper edges from
    // its second row.
    for (int j = range.j0; j <= range.j1; ++j) {
        const std::size_t row = std::size_t(j * rings.screen_words());
        if (any_bit(&rings.apart_left[row], range.i0 + 1, range.i1)) return false;
        if (j > range.j0 && any_bit(&rings.apart_up[row], range.i0, range.i1)) return false;
    }
    return true;
}

void OutlineTracer::store_hits(int ring, int k, std::uint32_t lanes, ProbeRings& rings) const {
    const int i = ring * settings_.probes + k;
    for (; lanes; lanes &= lanes - 1) {
        const int lane = std::countr_zero(lanes);
        surface(rings.packet, lane, rings.hits[std::size_t(lane * count_ + i)]);
    }
}

void OutlineTracer::surface(const RayHitPacket& rays, int lane, ProbeSurface& s) const {
    const RayPacket& r = rays.ray;
    s.origin = glm::vec3(r.org_x[lane], r.org_y[lane], r.org_z[lane]);
    s.dir = glm::vec3(r.dir_x[lane], r.dir_y[lane], r.dir_z[lane]);
    s.object = rays.geom_id[lane];
    if (s.object == kNoHit) {
        s.material = 0, s.curved = false, s.position = s.ng = glm::vec3(0.0f), s.t = 0.0f;
        return;
    }
    s.t = r.tfar[lane];
    s.position = s.origin + s.t * s.dir;
    const Object& object = scene_.objects[s.object];
    s.material = material_index(object, rays.prim_id[lane]);
    s.curved = object.kind == ShapeKind::sphere;
    s.ng = s.curved ? glm::normalize(s.position - object.sphere.center)
                    : glm::normalize(glm::vec3(rays.ng_x[lane], rays.ng_y[lane], rays.ng_z[lane]));
    if (glm::dot(s.ng, s.dir) > 0.0f) s.ng = -s.ng;
}

std::uint32_t OutlineTracer::off_plain(const ProbeRings& rings, const OutlineLanes& lanes,
                                       std::uint32_t candidates) const {
    const ProbeSurface& plain = rings.plain;
    const float cos_crease = plain.object == kNoHit ? 1.0f : rules_[plain.object].cos_crease;
    std::int32_t shares[kPacketSize];
    for (int i = 0; i < kPacketSize; ++i)
        shares[i] = shares_surface(plain, lanes, i, depth_, cos_crease) ? -1 : 0;
    std::uint32_t off = 0;
    for (int i = 0; i < kPacketSize; ++i) off |= std::uint32_t(shares[i] == 0) << i;
    return off & candidates;
}

bool OutlineTracer::needs_rings(const ProbeRings& rings, int lane,
                                const ProbeSurface& centre) const {
    // The screen saw one surface around the pixel: a sample that sees it too is no nearer a line
    // than the screen's spacing.
    const ProbeSurface& plain =
        rings.plain_block ? rings.plain
                          : rings.screen[std::size_t(rings.plain_point[std::size_t(lane)])];
    return line_owner(plain, centre, rules_, depth_).object != kNoHit;
}

namespace {

/// The point halfway along the shorter arc between points `a` and `b` of a ring of `radius`
/// around the origin (the arcs here span a probe's step, never half the ring).
glm::vec2 arc_middle(glm::vec2 a, glm::vec2 b, float radius) {
    return radius * glm::normalize(a + b);
}

} // namespace

std::uint32_t OutlineTracer::start_edges(ProbeRings& rings, std::uint32_t lanes,
                                         const ProbeSurface* centres, glm::vec2 offset) const {
    std::uint32_t searching = 0;
    for (; lanes; lanes &= lanes - 1) {
        const int lane = std::countr_zero(lanes);
        rings.lines[std::size_t(lane)] = {};
        if (!(rings.ringed >> lane & 1u)) continue; // see needs_rings()
        const std::size_t first = std::size_t(lane * count_);
        LineOwner owner;
        std::uint64_t differing = 0;
        for (int i = 0; i < count_; ++i) {
            const LineOwner found =
                line_owner(centres[lane], rings.hits[first + std::size_t(i)], rules_, depth_);
            if (found.object == kNoHit) continue;
            differing |= std::uint64_t(1) << i;
            // Where lines of several objects meet, the nearest object's line wins.
            if (owner.object == kNoHit || found.depth < owner.depth) owner = found;
        }
        if (differing == 0) continue;
        searching |= 1u << lane;
        EdgeSearch& e = rings.edges[std::size_t(lane)];
        const OutlineRule& rule = rules_[owner.object];
        e.differing = differing, e.width = rule.width_at(owner.depth), e.color = rule.color;
        e.step = 0, e.asked = 0;

        // A straight edge crosses the outer ring twice. Bisecting the two arcs where the probes
        // change side places both crossings exactly; the chord between them is the edge.
        const int probes = settings_.probes;
        const int outer = (settings_.rings - 1) * probes;
        const auto differs_at = [&](int k) { return (differing >> (outer + k) & 1u) != 0; };
        int transitions = 0, starts[2] = {0, 0};
        e.differing_side = glm::vec2(0.0f);
        for (int k = 0; k < probes; ++k) {
            if (differs_at(k)) e.differing_side += rings.offsets[first + std::size_t(outer + k)];
            if (differs_at(k) != differs_at((k + 1) % probes)) {
                if (transitions < 2) starts[transitions] = k;
                ++transitions;
            }
        }
        if (transitions != 2) {
            start_corner(rings, lane, offset);
            continue;
        }
        e.stage = EdgeSearch::Stage::arcs;
        for (int a = 0; a < 2; ++a) {
            const int k = starts[a];
            const glm::vec2 here = rings.offsets[first + std::size_t(outer + k)];
            const glm::vec2 next = rings.offsets[first + std::size_t(outer + (k + 1) % probes)];
            const bool here_differs = differs_at(k);
            e.same[a] = here_differs ? next : here;
            e.other[a] = here_differs ? here : next;
        }
    }
    return searching;
}

void OutlineTracer::start_corner(ProbeRings& rings, int lane, glm::vec2 offset) const {
    // Corners, slivers and junctions are no straight edge. Bisecting the segment from the sample
    // to its nearest differing probe finds a point of the boundary, whose distance bounds the
    // sample's distance to it.
    EdgeSearch& e = rings.edges[std::size_t(lane)];
    const std::size_t first = std::size_t(lane * count_);
    float nearest = std::numeric_limits<float>::infinity();
    for (int i = 0; i < count_; ++i) {
        const glm::vec2 q = rings.offsets[first + std::size_t(i)];
        const float d = glm::length(q - offset);
        if ((e.differing >> i & 1u) && d < nearest) nearest = d, e.across = q;
    }
    e.near = offset;
    e.stage = EdgeSearch::Stage::corner, e.step = 0;
}

std::uint32_t OutlineTracer::plan_round(ProbeRings& rings, std::uint32_t searching,
                                        glm::vec2 offset) const {
    rings.asks = 0;
    const auto ask = [&](int lane, EdgeSearch& e, glm::vec2 at) {
        e.at[e.asked] = at;
        rings.ask_lane[std::size_t(rings.asks)] = std::uint8_t(lane);
        rings.ask_index[std::size_t(rings.asks)] = std::uint8_t(e.asked);
        ++e.asked, ++rings.asks;
    };
    std::uint32_t still = 0;
    for (; searching; searching &= searching - 1) {
        const int lane = std::countr_zero(searching);
        EdgeSearch& e = rings.edges[std::size_t(lane)];
        // The last round's answers.
        if (e.asked) {
            if (e.stage == EdgeSearch::Stage::arcs) {
                for (int a = 0; a < 2; ++a) (e.differs[a] ? e.other[a] : e.same[a]) = e.at[a];
            } else {
                (e.differs[0] ? e.across : e.near) = e.at[0];
            }
            ++e.step, e.asked = 0;
        }
        if (e.stage == EdgeSearch::Stage::arcs) {
            // Stop once the crossings are pinned down as far as the coverage can tell.
            float lowest = 1.0f, highest = 0.0f;
            for (glm::vec2 p0 : {e.same[0], e.other[0]})
                for (glm::vec2 p1 : {e.same[1], e.other[1]}) {
                    const float c =
                        line_coverage(distance_to_line(offset, p0, p1), e.width, footprint_);
                    lowest = std::min(lowest, c), highest = std::max(highest, c);
                }
            if (e.step < settings_.refine && highest - lowest >= 0.02f) {
                for (int a = 0; a < 2; ++a)
                    ask(lane, e, arc_middle(e.same[a], e.other[a], radius_));
                still |= 1u << lane;
                continue;
            }
            const glm::vec2 p0 = arc_middle(e.same[0], e.other[0], radius_);
            const glm::vec2 p1 = arc_middle(e.same[1], e.other[1], radius_);
            // A straight edge leaves the sample on the other side of the chord from the
            // differing probes; the sample of a wedge narrower than the ring sits on their side.
            const auto side = [&](glm::vec2 q) {
                const glm::vec2 d = p1 - p0, r = q - p0;
                return d.x * r.y - d.y * r.x;
            };
            if (side(offset) * side(e.differing_side) <= 0.0f) {
                rings.lines[std::size_t(lane)] = {
                    line_coverage(distance_to_line(offset, p0, p1), e.width, footprint_), e.color};
                continue;
            }
            start_corner(rings, lane, offset);
        }
        if (e.step < settings_.refine) {
            ask(lane, e, 0.5f * (e.near + e.across));
            still |= 1u << lane;
            continue;
        }
        rings.lines[std::size_t(lane)] = {
            line_coverage(glm::length(0.5f * (e.near + e.across) - offset), e.width, footprint_),
            e.color};
    }
    return still;
}

LaneMask OutlineTracer::fill_edge_packet(int first, ProbeRings& rings) const {
    LaneMask mask{};
    for (int slot = 0; slot < kPacketSize && first + slot < rings.asks; ++slot) {
        const auto ask = std::size_t(first + slot);
        const int lane = rings.ask_lane[ask];
        const glm::vec2 at = rings.pixel_centre[std::size_t(lane)] +
                             rings.edges[std::size_t(lane)].at[rings.ask_index[ask]];
        aim(rings.packet, slot, camera_.origin(at.x, at.y), camera_.direction(at.x, at.y));
        mask.lane[slot] = -1;
    }
    return mask;
}

void OutlineTracer::store_edge_hits(int first, const ProbeSurface* centres,
                                    ProbeRings& rings) const {
    for (int slot = 0; slot < kPacketSize && first + slot < rings.asks; ++slot) {
        const auto ask = std::size_t(first + slot);
        const int lane = rings.ask_lane[ask];
        ProbeSurface probe;
        surface(rings.packet, slot, probe);
        ++rings.rays;
        rings.edges[std::size_t(lane)].differs[rings.ask_index[ask]] =
            line_owner(centres[lane], probe, rules_, depth_).object != kNoHit;
    }
}

} // namespace inkgrid
