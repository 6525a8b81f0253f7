#include "renderer/mip_pyramid.h"

#include "renderer/fast_log2.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace inkgrid {

namespace {

/// The side of a level's tiles (MipPyramid::Level), in texels: a tile's row is a cache line.
/// Tricky: unsigned, so that the divisions below are shifts (x and y are never negative).
constexpr unsigned kTile = 8;
static_assert(kTile * sizeof(HalfTexel) == 64);

/// Where texel (x, y) of a level `width` texels wide is stored: the sum of a part from its
/// column and one from its row, so that a bilinear lookup's four corners come from two columns
/// and two rows, as in plain rows.
inline int tiled_column(int x) {
    return int(unsigned(x) / kTile * kTile * kTile + unsigned(x) % kTile);
}
inline int tiled_row(int y, int width) {
    const unsigned tiles_across = (unsigned(width) + kTile - 1) / kTile;
    return int(unsigned(y) / kTile * tiles_across * kTile * kTile + unsigned(y) % kTile * kTile);
}
/// Texels of a level, padding included.
inline std::size_t tiled_size(int width, int height) {
    return std::size_t((width + kTile - 1) / kTile) * std::size_t((height + kTile - 1) / kTile) *
           kTile * kTile;
}

/// A side of the level below one whose side is n: halved, rounding down, to one at least.
inline int next_side(int n) {
    return std::max(1, n / 2);
}

/// Wraps a texel index into [0, n).
int wrap(int i, int n) {
    const int r = i % n;
    return r < 0 ? r + n : r;
}

/// Output texel k of an axis shrunk from n to m texels (m <= n) is the exact mean over the
/// interval [k n / m, (k + 1) n / m) of input texels: calls `add(i, overlap)` for each input
/// texel i it covers (wrapping), in order, and returns the interval's length, to divide by.
template <class Add>
double shrink_span(int n, int m, int k, Add&& add) {
    const double ratio = double(n) / double(m);
    const double begin = k * ratio, end = (k + 1) * ratio;
    for (int i = int(std::floor(begin)); double(i) < end; ++i) {
        const double overlap = std::min(end, i + 1.0) - std::max(begin, double(i));
        if (overlap > 0.0) add(wrap(i, n), overlap);
    }
    return ratio;
}

/// The level below one of above_w x above_h texels (next_side() of each), in float: each texel
/// the exact mean of the area it covers, rows first, then columns, as the box filter is
/// separable. `row_of(j)` gives row j of the level above; it is called once for each row, top to
/// bottom, so that the level above need not be held whole, and what it returns need only last
/// until the next call.
/// Tricky: both passes go row by row, keeping the last few rows shrunk along x, so that the
/// columns' pass reads whole rows rather than walking down each column, which misses the cache at
/// every texel of a large level (a 4096x4096 texture's levels took 0.68 s that way). A span of
/// the columns' pass covers at most four rows (the ratio of two sides is below 3), and the one
/// after it starts at most one row back, so four are kept, and the top row for the wrap at the
/// bottom edge.
template <class RowOf>
std::vector<glm::vec3> shrink_level(int above_w, int above_h, RowOf&& row_of) {
    const int w = next_side(above_w), h = next_side(above_h);
    constexpr int kKept = 4;
    std::vector<glm::vec3> kept(std::size_t(kKept) * std::size_t(w));
    std::vector<glm::vec3> top(static_cast<std::size_t>(w));
    int fetched = 0;
    const auto shrunk_row = [&](int j) -> const glm::vec3* {
        for (; fetched <= j; ++fetched) {
            const glm::vec3* row = row_of(fetched);
            glm::vec3* out = kept.data() + std::size_t(fetched % kKept) * std::size_t(w);
            for (int x = 0; x < w; ++x) {
                glm::dvec3 sum(0.0);
                const double length = shrink_span(above_w, w, x, [&](int i, double overlap) {
                    sum += overlap * glm::dvec3(row[i]);
                });
                out[x] = glm::vec3(sum / length);
            }
            if (fetched == 0) std::copy(out, out + w, top.begin());
        }
        if (j == 0) return top.data();
        if (fetched - j > kKept) throw std::logic_error("MipPyramid: a row no longer kept");
        return kept.data() + std::size_t(j % kKept) * std::size_t(w);
    };
    std::vector<glm::vec3> next(std::size_t(w) * std::size_t(h));
    std::vector<glm::dvec3> sums(static_cast<std::size_t>(w));
    for (int y = 0; y < h; ++y) {
        std::fill(sums.begin(), sums.end(), glm::dvec3(0.0));
        const double length = shrink_span(above_h, h, y, [&](int j, double overlap) {
            const glm::vec3* row = shrunk_row(j);
            for (int x = 0; x < w; ++x) sums[std::size_t(x)] += overlap * glm::dvec3(row[x]);
        });
        for (int x = 0; x < w; ++x)
            next[std::size_t(y) * w + x] = glm::vec3(sums[std::size_t(x)] / length);
    }
    if (fetched < above_h) shrunk_row(above_h - 1); // every row is read, as the caller expects
    return next;
}

/// `texels`, once they are known to be a width x height image.
const std::vector<glm::vec3>& checked(const std::vector<glm::vec3>& texels, int width, int height) {
    if (width <= 0 || height <= 0 || texels.size() != std::size_t(width) * std::size_t(height))
        throw std::invalid_argument("MipPyramid: texel count does not match the size");
    return texels;
}

} // namespace

MipPyramid::MipPyramid(int width, int height, const std::vector<glm::vec3>& texels)
    : MipPyramid(width, height,
                 [&all = checked(texels, width, height), width](int y, glm::vec3* row) {
                     const glm::vec3* from = all.data() + std::size_t(y) * std::size_t(width);
                     std::copy(from, from + width, row);
                 }) {}

MipPyramid::MipPyramid(int width, int height, const RowReader& read_row) {
    if (width <= 0 || height <= 0) throw std::invalid_argument("MipPyramid: no texels");
    const auto store_row = [](Level& level, int y, const glm::vec3* row) {
        HalfTexel* to = level.texels.data() + tiled_row(y, level.width);
        for (int x = 0; x < level.width; ++x) to[tiled_column(x)] = to_half_texel(row[x]);
    };
    const auto store = [&](int w, int h, const std::vector<glm::vec3>& level) {
        levels_.push_back({w, h, std::vector<HalfTexel>(tiled_size(w, h))});
        for (int y = 0; y < h; ++y) store_row(levels_.back(), y, level.data() + std::size_t(y) * w);
    };
    // Level 0 is stored as its rows come, and level 1 computed from them.
    levels_.push_back({width, height, std::vector<HalfTexel>(tiled_size(width, height))});
    std::vector<glm::vec3> row(static_cast<std::size_t>(width));
    const auto level_zero_row = [&](int y) {
        read_row(y, row.data());
        store_row(levels_.front(), y, row.data());
        return row.data();
    };
    if (width == 1 && height == 1) {
        level_zero_row(0);
        return;
    }
    std::vector<glm::vec3> above = shrink_level(width, height, level_zero_row);
    int above_w = next_side(width), above_h = next_side(height); // the last level, in float
    for (;;) {
        store(above_w, above_h, above);
        if (above_w == 1 && above_h == 1) break;
        std::vector<glm::vec3> next = shrink_level(above_w, above_h, [&](int y) {
            return above.data() + std::size_t(y) * std::size_t(above_w);
        });
        above = std::move(next);
        above_w = next_side(above_w), above_h = next_side(above_h);
    }
}

glm::vec3 MipPyramid::texel(int level, int x, int y) const {
    const Level& l = levels_[std::size_t(level)];
    return to_vec3(l.texels[std::size_t(tiled_row(wrap(y, l.height), l.width)) +
                            std::size_t(tiled_column(wrap(x, l.width)))]);
}

double MipPyramid::build_bytes(int width, int height) {
    // Building level k + 1 holds level k in float (not level 0, which comes a row at a time),
    // level k + 1 in float, a row of level 0 and the kept rows, and the sums in double.
    double most = 0.0;
    for (int w = std::max(1, width), h = std::max(1, height), k = 0; w > 1 || h > 1;
         w = next_side(w), h = next_side(h), ++k) {
        const double next = double(next_side(w)) * double(next_side(h));
        const double above = k == 0 ? double(w) : double(w) * double(h);
        const double rows = 5.0 * next_side(w) * 12.0 + next_side(w) * 24.0;
        most = std::max(most, (above + next) * 12.0 + rows);
    }
    return most;
}

double MipPyramid::stored_bytes(int width, int height) {
    double texels = 0.0;
    for (int w = std::max(1, width), h = std::max(1, height);; w = next_side(w), h = next_side(h)) {
        texels += double(tiled_size(w, h));
        if (w == 1 && h == 1) break;
    }
    return texels * double(sizeof(HalfTexel));
}

namespace {

/// The two texels either side of coordinate s in [0, 1) along an axis of n texels (wrapping),
/// and the weight of the second.
struct Taps {
    int first, second;
    float weight;
};

inline Taps taps(float s, int n) {
    // Texel centres sit at half-integers.
    const float x = s * float(n) - 0.5f;
    const float floor_x = std::floor(x);
    // In [-1, n - 1]; the min guards the rounding of s * n just below n.
    int first = std::min(int(floor_x), n - 1);
    first = first < 0 ? n - 1 : first;
    return {first, first + 1 == n ? 0 : first + 1, x - floor_x};
}

/// Where a bilinear lookup reads one level: its four texels' indices (the second row below the
/// first, the second column right of the first) and the weights of the second column and row.
struct Corners {
    int top_left, top_right, bottom_left, bottom_right;
    float weight_x, weight_y;
};

/// The corners of a bilinear lookup at (s, t) in [0, 1) of a level of width x height texels,
/// wrapping at the edges.
inline Corners corners(float s, float t, int width, int height) {
    const Taps x = taps(s, width), y = taps(t, height);
    const int row0 = tiled_row(y.first, width), row1 = tiled_row(y.second, width);
    const int column0 = tiled_column(x.first), column1 = tiled_column(x.second);
    return {row0 + column0, row0 + column1, row1 + column0, row1 + column1, x.weight, y.weight};
}

/// The corners of one probe of each lane at one level, in structure-of-arrays form: computed for
/// all lanes in one loop, read lane by lane where the texels are loaded.
struct CornerLanes {
    int top_left[kMipLanes], top_right[kMipLanes], bottom_left[kMipLanes], bottom_right[kMipLanes];
    float weight_x[kMipLanes], weight_y[kMipLanes];

    void set(int i, const Corners& c) {
        top_left[i] = c.top_left, top_right[i] = c.top_right;
        bottom_left[i] = c.bottom_left, bottom_right[i] = c.bottom_right;
        weight_x[i] = c.weight_x, weight_y[i] = c.weight_y;
    }
};

/// Bilinear between lane i's four corner texels of a level.
inline Float4 bilinear(const HalfTexel* texels, const CornerLanes& at, int i) {
    const Float4 a = widen(texels[at.top_left[i]]), b = widen(texels[at.top_right[i]]);
    const Float4 c = widen(texels[at.bottom_left[i]]), d = widen(texels[at.bottom_right[i]]);
    const float wx = at.weight_x[i];
    const Float4 top = a + wx * (b - a), bottom = c + wx * (d - c);
    return top + at.weight_y[i] * (bottom - top);
}

} // namespace

glm::vec3 MipPyramid::lookup(glm::vec2 st, glm::vec2 dx, glm::vec2 dy) const {
    MipFootprints in{}; // the unused lanes hold point footprints at (0, 0)
    in.s[0] = st.x, in.t[0] = st.y;
    in.dsdx[0] = dx.x, in.dtdx[0] = dx.y, in.dsdy[0] = dy.x, in.dtdy[0] = dy.y;
    float rgb[3][kMipLanes];
    lookup_lanes(in, 1u, rgb);
    return {rgb[0][0], rgb[1][0], rgb[2][0]};
}

void MipPyramid::lookup_lanes(const MipFootprints& in, std::uint32_t lanes,
                              float (&rgb)[3][kMipLanes]) const {
    constexpr int N = kMipLanes;
    constexpr float kLargest = std::numeric_limits<float>::max();
    const int width0 = levels_.front().width, height0 = levels_.front().height;
    const int last = levels() - 1;

    // 1. Each lane's probes: how many, where along the footprint's long axis, at which level.
    float s[N], t[N], axis_s[N], axis_t[N], step[N], blend[N];
    int probes[N], level[N], finite[N];
    for (int i = 0; i < N; ++i) {
        // Footprint axes in texels of level 0.
        const float ax = in.dsdx[i] * float(width0), ay = in.dtdx[i] * float(height0);
        const float bx = in.dsdy[i] * float(width0), by = in.dtdy[i] * float(height0);
        const float la = std::sqrt(ax * ax + ay * ay), lb = std::sqrt(bx * bx + by * by);
        const bool a_major = la >= lb;
        // Tricky: comparisons in place of std::isfinite, which GCC does not vectorise; a NaN
        // fails them. A lane that fails gets a point footprint at (0, 0), so that everything
        // below stays finite, and the texture's mean at the end.
        const float abs_s = std::abs(in.s[i]), abs_t = std::abs(in.t[i]);
        const bool ok =
            (la <= kLargest) & (lb <= kLargest) & (abs_s <= kLargest) & (abs_t <= kLargest);
        finite[i] = ok ? -1 : 0;
        const float major = ok ? (a_major ? la : lb) : 0.0f;
        const float minor = ok ? (a_major ? lb : la) : 0.0f;
        s[i] = ok ? in.s[i] : 0.0f, t[i] = ok ? in.t[i] : 0.0f;
        axis_s[i] = ok ? (a_major ? in.dsdx[i] : in.dsdy[i]) : 0.0f; // in texture coordinates
        axis_t[i] = ok ? (a_major ? in.dtdx[i] : in.dtdy[i]) : 0.0f;
        const float ratio = major / std::max(minor, 1e-6f * major + 1e-30f); // at most 1e6
        const int n = std::clamp(int(std::ceil(ratio)), 1, kMaxAnisotropy);
        probes[i] = n;
        step[i] = 1.0f / float(n);
        // Each probe filters over its share of the long axis, and at least the short one.
        const float width = std::max(major / float(n), minor);
        const float lod = std::clamp(log2_positive(std::max(width, 1e-30f)), 0.0f, float(last));
        level[i] = std::min(int(lod), last);
        blend[i] = lod - float(level[i]);
    }
    int most = 1;
    for (std::uint32_t m = lanes; m; m &= m - 1) most = std::max(most, probes[std::countr_zero(m)]);

    // 2. Every lane's texel corners at its two levels, a probe at a time over all lanes.
    CornerLanes fine[kMaxAnisotropy], coarse[kMaxAnisotropy];
    for (int k = 0; k < most; ++k)
        for (int i = 0; i < N; ++i) {
            float ps = s[i] + axis_s[i] * ((float(k) + 0.5f) * step[i] - 0.5f);
            float pt = t[i] + axis_t[i] * ((float(k) + 0.5f) * step[i] - 0.5f);
            ps -= std::floor(ps), pt -= std::floor(pt); // the texture repeats
            // Tricky: for tiny negative p, p - floor(p) rounds to exactly 1.
            ps = std::min(ps, 0x1.fffffep-1f), pt = std::min(pt, 0x1.fffffep-1f);
            // Each level halves the one above, rounding down, to one texel at least.
            const int lf = level[i], lc = std::min(lf + 1, last);
            fine[k].set(i, corners(ps, pt, std::max(1, width0 >> lf), std::max(1, height0 >> lf)));
            coarse[k].set(i,
                          corners(ps, pt, std::max(1, width0 >> lc), std::max(1, height0 >> lc)));
        }

    // 3. Then the texels, lane by lane: each lane sums its own probes.
    const glm::vec3 mean = to_vec3(levels_.back().texels.front()); // one texel: the whole mean
    for (std::uint32_t m = lanes; m; m &= m - 1) {
        const int i = std::countr_zero(m);
        const HalfTexel* texels = levels_[std::size_t(level[i])].texels.data();
        const HalfTexel* next = levels_[std::size_t(std::min(level[i] + 1, last))].texels.data();
        Float4 sum = {};
        if (blend[i] > 0.0f) {
            for (int k = 0; k < probes[i]; ++k) {
                const Float4 f = bilinear(texels, fine[k], i);
                sum += f + blend[i] * (bilinear(next, coarse[k], i) - f);
            }
        } else {
            for (int k = 0; k < probes[i]; ++k) sum += bilinear(texels, fine[k], i);
        }
        for (int c = 0; c < 3; ++c) rgb[c][i] = finite[i] ? sum[c] * step[i] : mean[c];
    }
}

} // namespace inkgrid
