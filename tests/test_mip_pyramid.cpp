// The default texture filter: MIP levels that keep the image's mean, trilinear probes along the
// footprint's long axis, periodic wrapping.
#include "renderer/mip_pyramid.h"

#include <bit>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <catch2/catch.hpp>
#include <glm/geometric.hpp>

using namespace inkgrid;

namespace {

/// Vertical stripes `period` texels wide, alternately 0 and 1 (columns x / period even are 0).
MipPyramid stripes(int size, int period) {
    std::vector<glm::vec3> texels(std::size_t(size) * size);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x)
            texels[std::size_t(y) * size + x] = glm::vec3(float((x / period) % 2));
    return MipPyramid(size, size, std::move(texels));
}

/// A deterministic texture with no structure a filter could line up with.
std::vector<glm::vec3> noise(int w, int h) {
    std::vector<glm::vec3> texels(std::size_t(w) * h);
    std::uint32_t state = 12345;
    for (glm::vec3& t : texels)
        for (int c = 0; c < 3; ++c) {
            state = state * 1664525u + 1013904223u;
            t[c] = float(state >> 8) * 0x1p-24f;
        }
    return texels;
}

glm::dvec3 mean(const MipPyramid& p, int level) {
    glm::dvec3 sum(0.0);
    for (int y = 0; y < p.height(level); ++y)
        for (int x = 0; x < p.width(level); ++x) sum += glm::dvec3(p.texel(level, x, y));
    return sum / double(p.width(level) * p.height(level));
}

} // namespace

TEST_CASE("MIP levels halve down to one texel and keep the image's mean, odd sizes too",
          "[texture]") {
    for (const auto& [w, h] : {std::pair{64, 64}, std::pair{5, 3}, std::pair{37, 100}}) {
        const MipPyramid p(w, h, noise(w, h));
        const glm::dvec3 top = mean(p, 0);
        int expected_w = w, expected_h = h;
        for (int level = 0; level < p.levels(); ++level) {
            CHECK(p.width(level) == expected_w);
            CHECK(p.height(level) == expected_h);
            const glm::dvec3 m = mean(p, level);
            // Each level's texels are rounded to halves apart, by at most 2^-11 of a value.
            for (int c = 0; c < 3; ++c) CHECK(m[c] == Approx(top[c]).margin(4e-4));
            expected_w = std::max(1, expected_w / 2), expected_h = std::max(1, expected_h / 2);
        }
        CHECK(p.width(p.levels() - 1) == 1);
        CHECK(p.height(p.levels() - 1) == 1);
    }
}

TEST_CASE("a level that halves both sides is its rows' means, then their columns' means",
          "[texture]") {
    // The exact arithmetic on the texels given, rounded to float after each pass, which the
    // passes row by row must reproduce bit for bit before the level is rounded to halves.
    const auto halve = [](glm::vec3 a, glm::vec3 b) {
        return glm::vec3((glm::dvec3(a) + glm::dvec3(b)) / 2.0);
    };
    const auto stored = [](glm::vec3 c) { return to_vec3(to_half_texel(c)); };
    for (const auto& [w, h] : {std::pair{10, 6}, std::pair{64, 32}, std::pair{2, 8}}) {
        const std::vector<glm::vec3> texels = noise(w, h);
        const MipPyramid p(w, h, texels);
        REQUIRE(p.width(1) == w / 2);
        REQUIRE(p.height(1) == h / 2);
        // Tricky: the width copied, since Clang 14 cannot capture a structured binding.
        const auto at = [&, width = w](int x, int y) { return texels[std::size_t(y) * width + x]; };
        int differ = 0;
        for (int y = 0; y < h / 2; ++y)
            for (int x = 0; x < w / 2; ++x) {
                const glm::vec3 top = halve(at(2 * x, 2 * y), at(2 * x + 1, 2 * y));
                const glm::vec3 bottom = halve(at(2 * x, 2 * y + 1), at(2 * x + 1, 2 * y + 1));
                differ += p.texel(1, x, y) != stored(halve(top, bottom));
            }
        INFO(w << "x" << h);
        CHECK(differ == 0);
    }
}

TEST_CASE("a constant texture looks up as that constant at any footprint", "[texture]") {
    const MipPyramid p(16, 8, std::vector<glm::vec3>(16 * 8, glm::vec3(0.3f, 0.55f, 0.8f)));
    const glm::vec3 colour = p.texel(0, 0, 0); // as a half holds it
    for (const glm::vec2 dx : {glm::vec2(0.0f), glm::vec2(0.01f, 0.0f), glm::vec2(3.0f, 1.0f)})
        for (const glm::vec2 dy : {glm::vec2(0.0f), glm::vec2(0.0f, 0.002f), glm::vec2(-0.7f)}) {
            const glm::vec3 c = p.lookup({0.37f, -4.2f}, dx, dy);
            for (int i = 0; i < 3; ++i) CHECK(c[i] == Approx(colour[i]).margin(1e-6));
        }
}

TEST_CASE("a point footprint at a texel centre returns that texel; lookups repeat", "[texture]") {
    // Levels are stored in tiles of 8 x 8 texels: sizes within one tile, and across several
    // with part-filled tiles at the right and bottom.
    for (const auto& [w, h] : {std::pair{8, 4}, std::pair{13, 11}, std::pair{20, 17}}) {
        INFO(w << "x" << h);
        const std::vector<glm::vec3> texels = noise(w, h);
        const MipPyramid p(w, h, texels);
        int wrong = 0;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const glm::vec2 st((x + 0.5f) / w, (y + 0.5f) / h);
                const glm::vec3 c = p.lookup(st, glm::vec2(0.0f), glm::vec2(0.0f));
                wrong += glm::length(c - p.texel(0, x, y)) >= 1e-6f;
                wrong += glm::length(c - texels[std::size_t(y) * w + x]) >= 1e-3f;
            }
        CHECK(wrong == 0);
        // Bilinear across the wrap-around seam, and one period away.
        const glm::vec2 seam(0.01f, 0.99f), d(0.02f, 0.0f);
        const glm::vec3 here = p.lookup(seam, d, glm::vec2(0.0f, 0.03f));
        const glm::vec3 there = p.lookup(seam + glm::vec2(3.0f, -2.0f), d, glm::vec2(0.0f, 0.03f));
        CHECK(glm::length(here - there) < 1e-4f);
    }
}

TEST_CASE("a pyramid's memory is its levels in whole 8 x 8 tiles of 8-byte texels", "[texture]") {
    // 4x2, 2x1, 1x1: a tile each.
    CHECK(MipPyramid::stored_bytes(4, 2) == 3 * 64 * 8);
    // 16x16 (4 tiles), 8x8, 4x4, 2x2, 1x1.
    CHECK(MipPyramid::stored_bytes(16, 16) == (4 + 1 + 1 + 1 + 1) * 64 * 8);
    // 17x9 is 3 x 2 tiles, then 8x4, 4x2, 2x1, 1x1.
    CHECK(MipPyramid::stored_bytes(17, 9) == (6 + 1 + 1 + 1 + 1) * 64 * 8);
    // A large texture's padding is a small part: 4/3 of its texels, near enough.
    const double texels = 200000.0 * 200000.0;
    CHECK(MipPyramid::stored_bytes(200000, 200000) / (texels * 8 * 4 / 3) ==
          Approx(1.0).margin(1e-4));
}

TEST_CASE("a pyramid read a row at a time is the same, and holds two levels in float at most",
          "[texture]") {
    // The rows come once each, top to bottom, and the levels are the same to the bit as from the
    // whole image (odd sizes wrap a level's last row around to its first).
    for (const auto& [w, h] :
         {std::pair{37, 100}, std::pair{5, 3}, std::pair{1, 7}, std::pair{9, 1}}) {
        const std::vector<glm::vec3> texels = noise(w, h);
        const MipPyramid whole(w, h, texels);
        int next = 0;
        bool in_order = true;
        // Tricky: the width copied, since Clang 14 cannot capture a structured binding.
        const MipPyramid rows(w, h, [&, width = w](int y, glm::vec3* row) {
            in_order &= y == next++;
            for (int x = 0; x < width; ++x) row[x] = texels[std::size_t(y) * width + x];
        });
        INFO(w << "x" << h);
        CHECK(in_order);
        CHECK(next == h);
        REQUIRE(rows.levels() == whole.levels());
        int differ = 0;
        for (int level = 0; level < whole.levels(); ++level)
            for (int y = 0; y < whole.height(level); ++y)
                for (int x = 0; x < whole.width(level); ++x)
                    differ += rows.texel(level, x, y) != whole.texel(level, x, y);
        CHECK(differ == 0);
    }
    // A reader that fails stops the build with its error.
    CHECK_THROWS_WITH(MipPyramid(8, 8,
                                 [](int y, glm::vec3*) {
                                     if (y == 5) throw std::runtime_error("row 5 is corrupt");
                                 }),
                      "row 5 is corrupt");

    // 8192 x 8192: at most levels 1 and 2 in float (while level 2 is made from level 1), and a
    // few of their rows: 3.75 bytes a texel of level 0, where a float copy of it took 12.
    const double most = (4096.0 * 4096.0 + 2048.0 * 2048.0) * 12 + 5 * 2048 * 12 + 2048 * 24;
    CHECK(MipPyramid::build_bytes(8192, 8192) == most);
    CHECK(MipPyramid::build_bytes(1, 1) == 0);
}

TEST_CASE("a long footprint blurs across stripes and stays sharp along them", "[texture]") {
    // 4-texel stripes on 256 texels; the centre is inside a white stripe (x = 4.5 .. 8).
    const MipPyramid p = stripes(256, 4);
    const glm::vec2 centre(6.0f / 256.0f, 0.5f);
    const glm::vec2 long_x(64.0f / 256.0f, 0.0f), short_y(0.0f, 1.0f / 256.0f);
    // 16:1 along the stripes: 8 probes, each 2 texels wide, narrower than a stripe.
    const glm::vec2 long_y(0.0f, 16.0f / 256.0f), short_x(1.0f / 256.0f, 0.0f);
    // Across: 64 texels hold 8 stripes of each colour, so the mean is one half.
    CHECK(p.lookup(centre, long_x, short_y).x == Approx(0.5f).margin(0.05f));
    // Along: every probe stays in the white stripe.
    CHECK(p.lookup(centre, short_x, long_y).x == Approx(1.0f).margin(0.02f));
    // Isotropic and as large: blurred both ways.
    CHECK(p.lookup(centre, long_x, glm::vec2(0.0f, long_x.x)).x == Approx(0.5f).margin(0.05f));
}

TEST_CASE("non-finite coordinates give a colour, not a crash", "[texture]") {
    const MipPyramid p(4, 4, noise(4, 4));
    const float nan = std::nanf("");
    const glm::vec3 c = p.lookup({nan, 0.5f}, {0.1f, 0.0f}, {0.0f, 0.1f});
    CHECK(std::isfinite(c.x));
    const glm::vec3 d = p.lookup({0.5f, 0.5f}, {INFINITY, 0.0f}, {0.0f, 0.1f});
    CHECK(std::isfinite(d.x));
    // A NaN in the shorter derivative: the footprint's axes cannot be ordered.
    const glm::vec3 e = p.lookup({0.5f, 0.5f}, {0.1f, 0.0f}, {0.0f, nan});
    CHECK(std::isfinite(e.x));
    // All of them give the texture's mean, the one texel of the last level.
    const glm::vec3 mean = p.texel(p.levels() - 1, 0, 0);
    for (const glm::vec3& colour : {c, d, e}) CHECK(glm::length(colour - mean) == 0.0f);
    CHECK_THROWS(MipPyramid(4, 4, noise(3, 4)));
}

TEST_CASE("a packet's lookups give each lane what it gets alone, and leave other lanes alone",
          "[texture]") {
    const MipPyramid p(37, 100, noise(37, 100));
    std::uint32_t state = 99;
    const auto uniform = [&](float lo, float hi) {
        state = state * 1664525u + 1013904223u;
        return lo + (hi - lo) * float(state >> 8) * 0x1p-24f;
    };
    int compared = 0;
    for (int round = 0; round < 200; ++round) {
        MipFootprints in;
        for (int i = 0; i < kMipLanes; ++i) {
            // Point, isotropic and long footprints, from sub-texel to larger than the texture,
            // with now and then a non-finite one.
            const float size = std::exp2(uniform(-12.0f, 2.0f));
            const float stretch = i % 3 == 0 ? 1.0f : std::exp2(uniform(0.0f, 5.0f));
            const float angle = uniform(0.0f, 6.2832f);
            in.s[i] = uniform(-3.0f, 3.0f), in.t[i] = uniform(-3.0f, 3.0f);
            in.dsdx[i] = size * stretch * std::cos(angle),
            in.dtdx[i] = size * stretch * std::sin(angle);
            in.dsdy[i] = -size * std::sin(angle), in.dtdy[i] = size * std::cos(angle);
            if (i % 7 == 6) in.dsdx[i] = in.dtdx[i] = in.dsdy[i] = in.dtdy[i] = 0.0f;
            if (round % 5 == 0 && i == 3) in.t[i] = std::nanf("");
            if (round % 5 == 1 && i == 9) in.dsdy[i] = INFINITY;
        }
        const std::uint32_t lanes = round == 0 ? 0xffffu : (state >> 7) & 0xffffu;
        float rgb[3][kMipLanes];
        for (auto& channel : rgb)
            for (float& v : channel) v = -1.0f;
        p.lookup_lanes(in, lanes, rgb);
        for (int i = 0; i < kMipLanes; ++i) {
            INFO("round " << round << ", lane " << i);
            if (!(lanes >> i & 1u)) {
                for (auto& channel : rgb) CHECK(channel[i] == -1.0f);
                continue;
            }
            const glm::vec3 alone =
                p.lookup({in.s[i], in.t[i]}, {in.dsdx[i], in.dtdx[i]}, {in.dsdy[i], in.dtdy[i]});
            for (int c = 0; c < 3; ++c) CHECK(rgb[c][i] == alone[c]);
            ++compared;
        }
    }
    CHECK(compared > 1500);
}

TEST_CASE("texels are stored as halves: nearest, ties to even, clamped to the half's range",
          "[texture]") {
    const auto stored = [](float v) { return to_vec3(to_half_texel(glm::vec3(v))).x; };
    // Exactly representable values come back exactly, subnormal halves too.
    for (float v : {0.0f, 1.0f, -2.5f, 0.75f, 0x1p-24f, 0x1p-14f, 65504.0f}) CHECK(stored(v) == v);
    // 1 + 2^-11 lies halfway between 1 and the next half, 1 + 2^-10: the tie goes to the even, 1.
    CHECK(stored(1.0f + 0x1p-11f) == 1.0f);
    CHECK(stored(1.0f + 0x1.8p-11f) == 1.0f + 0x1p-10f);
    // Relative error at most 2^-11 on normal values.
    std::uint32_t state = 7;
    for (int i = 0; i < 10000; ++i) {
        state = state * 1664525u + 1013904223u;
        const float v = std::ldexp(1.0f + float(state >> 9) * 0x1p-23f, int(state % 29) - 14);
        CHECK(std::abs(stored(v) - v) <= v * 0x1p-11f);
    }
    // Beyond the range: the largest finite half, not an infinity; infinities and NaN stay.
    CHECK(stored(1e6f) == 65504.0f);
    CHECK(stored(-3e38f) == -65504.0f);
    CHECK(stored(INFINITY) == INFINITY);
    CHECK(std::isnan(stored(std::nanf(""))));
    // The fourth half is zero.
    CHECK(widen(to_half_texel(glm::vec3(1.0f, 2.0f, 3.0f)))[3] == 0.0f);
}

TEST_CASE("widening a half is exact for all 65536 of them, with and without F16C, and rounding "
          "to a half is nearest, ties to even",
          "[texture]") {
    const auto bits_of = [](float f) { return std::bit_cast<std::uint32_t>(f); };
    const auto same = [&](float a, float b) {
        return std::isnan(a) ? std::isnan(b) : bits_of(a) == bits_of(b);
    };
    int wrong = 0, wrong_sse2 = 0, wrong_round_trip = 0, wrong_ties = 0;
    for (std::uint32_t h = 0; h < 65536; ++h) {
        const auto half = std::uint16_t(h);
        const float expected = half_value(half); // from the bit fields, with ldexp
        const HalfTexel t{{half, half, half, 0}};
        const auto all_same = [&](Float4 v) {
            return same(expected, v[0]) && same(expected, v[1]) && same(expected, v[2]) &&
                   v[3] == 0.0f;
        };
        wrong += !all_same(widen(t));
#if defined(__x86_64__)
        wrong_sse2 += !all_same(widen_sse2(t));
#endif
        if (std::isnan(expected)) {
            wrong_round_trip += !std::isnan(half_value(half_bits(expected)));
            continue;
        }
        wrong_round_trip += half_bits(expected) != half;
        // Halfway to the next half away from zero (below the largest finite one): the tie goes
        // to the one whose last bit is 0.
        if ((h & 0x7fffu) < 0x7bffu) {
            const float next = half_value(std::uint16_t(h + 1));
            const float middle = float((double(expected) + double(next)) / 2.0);
            const std::uint16_t even = (h & 1u) ? std::uint16_t(h + 1) : half;
            wrong_ties += half_bits(middle) != even;
        }
    }
    CHECK(wrong == 0);
    CHECK(wrong_sse2 == 0);
    CHECK(wrong_round_trip == 0);
    CHECK(wrong_ties == 0);
    // Just beyond the largest finite half rounds up to infinity; to_half_texel() clamps first.
    CHECK(half_bits(65520.0f) == 0x7c00u);
    CHECK(half_bits(65519.0f) == 0x7bffu);
}
