// Hall's formulas as METHOD.md settles them: gap and width adaptation, nearest-plane distance,
// the |n x m| factor, the degenerate parallel case, coverage, and nesting.
#include "hatch/hatch.h"

#include <cmath>
#include <limits>
#include <random>

#include <catch2/catch.hpp>
#include <glm/geometric.hpp>

using namespace inkgrid::hatch;

TEST_CASE("energy is the largest channel, clamped to [0, 1]", "[formula]") {
    CHECK(energy({0.2f, 0.7f, 0.1f}) == 0.7f);
    CHECK(energy({1.5f, 0.0f, 0.0f}) == 1.0f);
    CHECK(energy({-1.0f, -2.0f, -0.5f}) == 0.0f);
}

TEST_CASE("gap g0 2^floor(kE) and width w0 2^floor(-kE)", "[formula]") {
    // k E = 1.5: the gap doubles once; floor(-1.5) = -2, so the width quarters (not halves).
    CHECK(adapted_gap(0.04f, 3.0f, 0.5f) == 0.08f);
    CHECK(adapted_width(0.008f, 3.0f, 0.5f) == 0.002f);
    // E = 0: the darkest grid is g0 and w0 themselves.
    CHECK(adapted_gap(0.04f, 3.0f, 0.0f) == 0.04f);
    CHECK(adapted_width(0.008f, 3.0f, 0.0f) == 0.008f);
    // E = 1, k = 3: three octaves.
    CHECK(adapted_gap(0.04f, 3.0f, 1.0f) == 0.32f);
    CHECK(adapted_width(0.008f, 3.0f, 1.0f) == 0.001f);
    // Just below a step nothing changes; at it, it does.
    CHECK(adapted_gap(0.05f, 4.0f, 0.2499f) == 0.05f);
    CHECK(adapted_gap(0.05f, 4.0f, 0.25f) == 0.1f);
    // k = 0 switches adaptation off.
    CHECK(adapted_gap(0.05f, 0.0f, 0.9f) == 0.05f);
    CHECK(adapted_width(0.01f, 0.0f, 0.9f) == 0.01f);
    // Gaps are g0 times powers of two, so every plane of a lighter grid is a plane of a darker one.
    for (float e = 0.0f; e <= 1.0f; e += 0.01f) {
        const float ratio = adapted_gap(0.03f, 5.0f, e) / 0.03f;
        CHECK(std::exp2(std::round(std::log2(ratio))) == Approx(ratio).epsilon(1e-6));
    }
}

TEST_CASE("distance to the nearest plane, also for negative coordinates", "[formula]") {
    CHECK(nearest_plane_distance(0.0f, 0.1f) == 0.0f);
    CHECK(nearest_plane_distance(0.03f, 0.1f) == Approx(0.03f));
    CHECK(nearest_plane_distance(0.07f, 0.1f) == Approx(0.03f)); // nearest, not the one below
    CHECK(nearest_plane_distance(-0.01f, 0.1f) == Approx(0.01f));
    CHECK(nearest_plane_distance(-0.06f, 0.1f) == Approx(0.04f));
    CHECK(nearest_plane_distance(-0.25f, 0.1f) == Approx(0.05f));
    CHECK(nearest_plane_distance(-3.0f, 1.0f) == 0.0f);
    CHECK(nearest_plane_distance(1234.56f, 1.0f) == Approx(0.44f).margin(1e-4));
}

TEST_CASE("the |n x m| width factor", "[formula]") {
    const glm::vec3 x(1, 0, 0), y(0, 1, 0);
    CHECK(width_factor(x, y) == 1.0f);
    CHECK(width_factor(x, x) == 0.0f);
    CHECK(width_factor(x, -x) == 0.0f);
    CHECK(width_factor(x, glm::normalize(glm::vec3(1, 1, 0))) == Approx(std::sqrt(0.5f)));
    CHECK(width_factor(x, glm::normalize(glm::vec3(std::sqrt(3.0f), 1, 0))) == Approx(0.5f));
}

TEST_CASE("a surface parallel to a slab set draws none of it, even lying on one of its planes",
          "[formula]") {
    // A floor at y = 0 with a world-aligned grid: v = 0 is exactly a plane of the v set.
    const GridFrame world;
    const SlabSample s = make_slab_sample(world, glm::vec3(0.37f, 0.0f, 0.11f), glm::vec3(0, 1, 0),
                                          glm::vec3(0.0f), glm::vec3(0.0f));
    CHECK(s.width_factor.y == 0.0f);
    const HatchParams lines_v{*parse_pattern("lines-v"), 0.1f, 0.02f, 3.0f, Antialias::none};
    CHECK(ink(lines_v, 0.0f, s) == 0.0f);
    HatchParams filtered = lines_v;
    filtered.antialias = Antialias::coverage;
    CHECK(ink(filtered, 0.0f, s) == 0.0f);
    CHECK(slab_coverage(0.0f, 0.1f, 0.0f, 0.0f) == 0.0f);
    CHECK(slab_coverage(0.0f, 0.1f, 0.0f, 0.3f) == 0.0f);
}

TEST_CASE("slab coverage is the box-filtered pulse train", "[formula][coverage]") {
    const float gap = 0.1f, w = 0.01f;
    // A point sample is Hall's b.
    CHECK(slab_coverage(0.005f, gap, w, 0.0f) == 1.0f);
    CHECK(slab_coverage(0.02f, gap, w, 0.0f) == 0.0f);
    CHECK(slab_coverage(-0.095f, gap, w, 0.0f) == 1.0f);
    // A footprint centred on a plane and narrower than the slab is fully covered.
    CHECK(slab_coverage(0.2f, gap, w, 0.004f) == Approx(1.0f));
    // Half of it on the slab: [0.005, 0.015] around the edge at 0.01.
    CHECK(slab_coverage(0.01f, gap, w, 0.005f) == Approx(0.5f).margin(1e-4));
    // A footprint of many periods converges to the ink density 2w/g, wherever it is centred.
    for (float u : {-3.21f, 0.0f, 0.05f, 7.77f})
        CHECK(slab_coverage(u, gap, w, 2.5f) == Approx(2 * w / gap).margin(2e-3));
    // Slabs as wide as the gap cover everything.
    CHECK(slab_coverage(0.05f, gap, 0.05f, 0.01f) == 1.0f);
}

TEST_CASE("coverage of constant patterns is exact, whatever the footprint", "[formula][coverage]") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> any(-5.0f, 5.0f), unit(0.0f, 1.0f);
    const HatchParams all{*parse_pattern("phong"), 0.05f, 0.01f, 3.0f, Antialias::coverage};
    HatchParams none = all;
    none.pattern = *parse_pattern("flat");
    for (int i = 0; i < 2000; ++i) {
        SlabSample s;
        s.grid = glm::vec3(any(rng), any(rng), any(rng));
        s.width_factor = glm::vec3(unit(rng), unit(rng), unit(rng));
        s.half_extent = glm::vec3(unit(rng), unit(rng), unit(rng)) * 0.1f;
        const float e = unit(rng);
        REQUIRE(ink(all, e, s) == 1.0f);
        REQUIRE(ink(none, e, s) == 0.0f);
    }
}

TEST_CASE("nesting: for monotone patterns a point on the grid stays on it in darker light, in "
          "stepped and smooth tone",
          "[formula][invariant]") {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> any(-3.0f, 3.0f), unit(0.0f, 1.0f);
    int checked = 0;
    for (int table = 0; table < 256; ++table) {
        const Pattern p{std::uint8_t(table)};
        if (!is_monotone(p)) continue;
        for (Tone tone : {Tone::stepped, Tone::smooth}) {
            const HatchParams params{p, 0.05f, 0.012f, 4.0f, Antialias::none, tone};
            for (int i = 0; i < 1000; ++i) {
                SlabSample s;
                s.grid = glm::vec3(any(rng), any(rng), any(rng));
                s.width_factor = glm::vec3(unit(rng), unit(rng), unit(rng));
                const float e1 = unit(rng), e2 = e1 * unit(rng);
                if (ink(params, e1, s) == 1.0f) {
                    ++checked;
                    INFO("tone " << int(tone));
                    REQUIRE(ink(params, e2, s) == 1.0f);
                }
            }
        }
    }
    CHECK(checked > 1000);
}

TEST_CASE("grid frames: rotation, scale, offset and attaching to an object", "[formula]") {
    const GridFrame f = make_grid_frame(glm::vec3(0, 90, 0), 2.0f, glm::vec3(1, 0, 0));
    // Rotating 90 degrees about y takes the u axis (x) to -z.
    CHECK(f.axes[0].z == Approx(-1.0f));
    const SlabSample s = make_slab_sample(f, glm::vec3(1, 0, -4), glm::vec3(0, 1, 0),
                                          glm::vec3(0.2f, 0, 0), glm::vec3(0));
    CHECK(s.grid.x == Approx(2.0f)); // 4 world units along -z, grid scale 2
    CHECK(s.half_extent.z ==
          Approx(0.05f)); // 0.2 along x is along the rotated w axis, halved, scaled
    const GridFrame moved = attach_grid_frame(GridFrame{}, glm::mat3(1.0f), glm::vec3(0, 5, 0));
    const SlabSample m = make_slab_sample(moved, glm::vec3(0, 5.25f, 0), glm::vec3(1, 0, 0),
                                          glm::vec3(0), glm::vec3(0));
    CHECK(m.grid.y == Approx(0.25f));
}

namespace {

/// The thinnest half-width ink() gives a slab set with this width factor: the stepped tone's,
/// or the smooth tone's planes that fade out with the octave's fraction. Infinite where the set
/// draws no lines (its blend is then 0 in both paths).
float thinnest_half_width(const HatchParams& params, float energy, float width_factor) {
    const float x = params.k * energy;
    const float width = params.tone == Tone::stepped
                            ? adapted_width(params.width, params.k, energy)
                            : params.width * std::exp2(-x) * (1.0f - (x - std::floor(x)));
    const float half_width = width * width_factor;
    return half_width > 0.0f ? half_width : std::numeric_limits<float>::infinity();
}

} // namespace

TEST_CASE("ink_lanes gives what ink gives one sample at a time, in every mode", "[formula]") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    const auto random_unit = [&] {
        glm::vec3 v;
        do v = glm::vec3(unit(rng), unit(rng), unit(rng));
        while (glm::length(v) < 0.1f);
        return glm::normalize(v);
    };
    const GridFrame frame = make_grid_frame(glm::vec3(20, -35, 10), 0.7f, glm::vec3(0.3f, 0, -1));
    int compared = 0;
    for (const auto antialias : {Antialias::coverage, Antialias::paper, Antialias::none})
        for (const auto tone : {Tone::stepped, Tone::smooth})
            // Every slab set used (0xfe, 0x17, 0x81), two of them (0x3f, 0x5f, 0x77, 0x3c,
            // 0x5a, 0x66), one (0x0f, 0x33, 0x55, 0xf0), none (0x00, 0xff).
            for (const std::uint8_t table : {0xfe, 0x17, 0x81, 0x3f, 0x5f, 0x77, 0x3c, 0x5a, 0x66,
                                             0x0f, 0x33, 0x55, 0xf0, 0x00, 0xff}) {
                HatchParams params;
                params.pattern = Pattern{table};
                params.antialias = antialias;
                params.tone = tone;
                for (int round = 0; round < 8; ++round) {
                    SampleLanes lanes;
                    for (int i = 0; i < kLanes; ++i) {
                        const glm::vec3 p = 3.0f * glm::vec3(unit(rng), unit(rng), unit(rng));
                        const glm::vec3 n = random_unit();
                        // Footprints from none to several gaps, and a few exact zeros.
                        const float size = i % 5 == 0 ? 0.0f : 0.2f * std::abs(unit(rng));
                        const glm::vec3 dx = size * random_unit(), dy = size * random_unit();
                        for (int c = 0; c < 3; ++c) {
                            lanes.point[c][i] = p[c], lanes.normal[c][i] = n[c];
                            lanes.dpdx[c][i] = dx[c], lanes.dpdy[c][i] = dy[c];
                        }
                        lanes.width_scale[i] = i % 3 == 0 ? 1.0f : 0.5f + unit(rng) * 0.4f;
                        lanes.energy[i] = 0.5f + 0.5f * unit(rng);
                    }
                    float batch[kLanes];
                    ink_lanes(params, frame, lanes, batch);
                    for (int i = 0; i < kLanes; ++i) {
                        const auto at = [&](const float(&v)[3][kLanes]) {
                            return glm::vec3(v[0][i], v[1][i], v[2][i]);
                        };
                        SlabSample s = make_slab_sample(frame, at(lanes.point), at(lanes.normal),
                                                        at(lanes.dpdx), at(lanes.dpdy));
                        s.width_factor *= lanes.width_scale[i];
                        const float one = ink(params, lanes.energy[i], s);
                        INFO("table " << int(table) << " lane " << i);
                        // Equal up to rounding: where the compiler fuses multiply-adds in one
                        // path and not the other (AVX2 builds), the box filter divides the
                        // difference of two running sums by a footprint of at least a
                        // thousandth of a gap, which turns a few units in their last place into
                        // a few 1e-4 (measured: 3e-4). Hall's blend falls from 1 to 0 across a
                        // slab's half-width, so it turns the same rounding of a grid coordinate
                        // into that over the half-width, which a thin line makes large: allowed
                        // for set by set (other random lanes than these found 1.3e-3 in this
                        // mode). A swapped slab set is off by far more.
                        float margin = 1e-3f;
                        if (antialias == Antialias::paper)
                            for (int a = 0; a < 3; ++a)
                                margin +=
                                    8.0f * std::numeric_limits<float>::epsilon() *
                                    (std::abs(s.grid[a]) + 1.0f) /
                                    thinnest_half_width(params, lanes.energy[i], s.width_factor[a]);
                        CHECK(batch[i] == Approx(one).margin(margin));
                        ++compared;
                    }
                }
            }
    CHECK(compared == 3 * 2 * 15 * 8 * kLanes);
}
