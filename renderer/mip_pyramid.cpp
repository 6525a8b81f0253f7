#include "renderer/mip_pyramid.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace inkgrid {

namespace {

/// Wraps a texel index into [0, n).
int wrap(int i, int n) {
    const int r = i % n;
    return r < 0 ? r + n : r;
}

/// Shrinks one axis from n to m texels (m <= n), each output texel the exact mean over the
/// interval [k n / m, (k + 1) n / m) of input texels, read through `at(i)` and written through
/// `put(k, value)`.
template <class At, class Put>
void shrink_axis(int n, int m, At&& at, Put&& put) {
    const double ratio = double(n) / double(m);
    for (int k = 0; k < m; ++k) {
        const double begin = k * ratio, end = (k + 1) * ratio;
        glm::dvec3 sum(0.0);
        for (int i = int(std::floor(begin)); double(i) < end; ++i) {
            const double overlap = std::min(end, i + 1.0) - std::max(begin, double(i));
            if (overlap > 0.0) sum += overlap * glm::dvec3(at(wrap(i, n)));
        }
        put(k, glm::vec3(sum / ratio));
    }
}

} // namespace

MipPyramid::MipPyramid(int width, int height, std::vector<glm::vec3> texels) {
    if (width <= 0 || height <= 0 || texels.size() != std::size_t(width) * std::size_t(height))
        throw std::invalid_argument("MipPyramid: texel count does not match the size");
    levels_.push_back({width, height, std::move(texels)});
    while (levels_.back().width > 1 || levels_.back().height > 1) {
        const Level& above = levels_.back();
        const int w = std::max(1, above.width / 2), h = std::max(1, above.height / 2);
        // Rows first, then columns: the box filter is separable.
        std::vector<glm::vec3> rows(std::size_t(w) * above.height);
        for (int y = 0; y < above.height; ++y)
            shrink_axis(
                above.width, w,
                [&](int x) { return above.texels[std::size_t(y) * above.width + x]; },
                [&](int x, glm::vec3 v) { rows[std::size_t(y) * w + x] = v; });
        Level next{w, h, std::vector<glm::vec3>(std::size_t(w) * h)};
        for (int x = 0; x < w; ++x)
            shrink_axis(
                above.height, h, [&](int y) { return rows[std::size_t(y) * w + x]; },
                [&](int y, glm::vec3 v) { next.texels[std::size_t(y) * w + x] = v; });
        levels_.push_back(std::move(next));
    }
    // The spare texel load_texel() reads past a level's last one.
    for (Level& level : levels_) level.texels.push_back(glm::vec3(0.0f));
}

glm::vec3 MipPyramid::texel(int level, int x, int y) const {
    const Level& l = levels_[std::size_t(level)];
    return l.texels[std::size_t(wrap(y, l.height)) * l.width + wrap(x, l.width)];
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

/// Four floats in one SSE register (a GCC and Clang vector extension): a texel's three channels
/// and one of the next texel's, which is ignored.
using Float4 = float __attribute__((vector_size(16)));

/// The texel at `p` and the first channel of the one after it (every level has one spare texel
/// at its end for this), in one load where three scalar ones would be.
inline Float4 load_texel(const glm::vec3* p) {
    Float4 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

/// Bilinear at (s, t) in [0, 1) of a level of width x height texels, wrapping at the edges.
inline Float4 bilinear(const glm::vec3* texels, int width, int height, glm::vec2 st) {
    const Taps x = taps(st.x, width), y = taps(st.y, height);
    const glm::vec3* row0 = texels + std::size_t(y.first) * width;
    const glm::vec3* row1 = texels + std::size_t(y.second) * width;
    const Float4 a = load_texel(row0 + x.first), b = load_texel(row0 + x.second);
    const Float4 c = load_texel(row1 + x.first), d = load_texel(row1 + x.second);
    const Float4 top = a + x.weight * (b - a), bottom = c + x.weight * (d - c);
    return top + y.weight * (bottom - top);
}

} // namespace

glm::vec3 MipPyramid::lookup(glm::vec2 st, glm::vec2 dx, glm::vec2 dy) const {
    const Level& base = levels_.front();
    const glm::vec2 size(float(base.width), float(base.height));
    // Footprint axes in texels of level 0.
    const glm::vec2 a = dx * size, b = dy * size;
    const float la = glm::length(a), lb = glm::length(b);
    const bool a_major = la >= lb;
    const float major = a_major ? la : lb, minor = a_major ? lb : la;
    const glm::vec2 axis = a_major ? dx : dy; // in texture coordinates
    if (!std::isfinite(major) || !std::isfinite(st.x) || !std::isfinite(st.y)) {
        const Level& mean = levels_.back(); // one texel: the whole texture's mean
        return mean.texels.front();
    }
    const int probes = std::clamp(int(std::ceil(major / std::max(minor, 1e-6f * major + 1e-30f))),
                                  1, kMaxAnisotropy);
    // Each probe filters over its share of the long axis, and at least the short one.
    const float width = std::max(major / float(probes), minor);
    const float lod = std::clamp(std::log2(std::max(width, 1e-30f)), 0.0f, float(levels() - 1));
    const int level = std::min(int(lod), levels() - 1);
    const float blend = lod - float(level);
    const Level& fine = levels_[std::size_t(level)];
    const Level& coarse = levels_[std::size_t(std::min(level + 1, levels() - 1))];
    const float step = 1.0f / float(probes);
    Float4 sum{};
    for (int i = 0; i < probes; ++i) {
        glm::vec2 p = st + axis * ((float(i) + 0.5f) * step - 0.5f);
        p -= glm::floor(p); // the texture repeats
        // Tricky: for tiny negative p, p - floor(p) rounds to exactly 1.
        p = glm::min(p, glm::vec2(0x1.fffffep-1f));
        const Float4 f = bilinear(fine.texels.data(), fine.width, fine.height, p);
        sum +=
            blend > 0.0f
                ? f + blend * (bilinear(coarse.texels.data(), coarse.width, coarse.height, p) - f)
                : f;
    }
    return {sum[0] * step, sum[1] * step, sum[2] * step};
}

} // namespace inkgrid
