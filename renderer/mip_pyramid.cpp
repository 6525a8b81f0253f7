#include "renderer/mip_pyramid.h"

#include <algorithm>
#include <cmath>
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
}

glm::vec3 MipPyramid::texel(int level, int x, int y) const {
    const Level& l = levels_[std::size_t(level)];
    return l.texels[std::size_t(wrap(y, l.height)) * l.width + wrap(x, l.width)];
}

glm::vec3 MipPyramid::bilinear(const Level& level, glm::vec2 st) const {
    // st is in [0, 1) (lookup() wraps it); texel centres sit at half-integers.
    const float x = st.x * float(level.width) - 0.5f, y = st.y * float(level.height) - 0.5f;
    const float fx0 = std::floor(x), fy0 = std::floor(y);
    const float fx = x - fx0, fy = y - fy0;
    // In [-1, size - 1]; the clamp guards the rounding of st * size just below size.
    int x0 = std::min(int(fx0), level.width - 1), y0 = std::min(int(fy0), level.height - 1);
    x0 = x0 < 0 ? level.width - 1 : x0, y0 = y0 < 0 ? level.height - 1 : y0;
    const int x1 = x0 + 1 == level.width ? 0 : x0 + 1;
    const int y1 = y0 + 1 == level.height ? 0 : y0 + 1;
    const auto at = [&](int ix, int iy) {
        return level.texels[std::size_t(iy) * level.width + ix];
    };
    const glm::vec3 top = at(x0, y0) + fx * (at(x1, y0) - at(x0, y0));
    const glm::vec3 bottom = at(x0, y1) + fx * (at(x1, y1) - at(x0, y1));
    return top + fy * (bottom - top);
}

glm::vec3 MipPyramid::lookup(glm::vec2 st, glm::vec2 dx, glm::vec2 dy) const {
    const Level& base = levels_.front();
    const glm::vec2 size(float(base.width), float(base.height));
    // Footprint axes in texels of level 0.
    const glm::vec2 a = dx * size, b = dy * size;
    const float la = glm::length(a), lb = glm::length(b);
    const bool a_major = la >= lb;
    const float major = a_major ? la : lb, minor = a_major ? lb : la;
    const glm::vec2 axis = a_major ? dx : dy; // in texture coordinates
    if (!std::isfinite(major) || !std::isfinite(st.x) || !std::isfinite(st.y))
        return bilinear(levels_.back(), glm::vec2(0.0f));
    const int probes = std::clamp(int(std::ceil(major / std::max(minor, 1e-6f * major + 1e-30f))),
                                  1, kMaxAnisotropy);
    // Each probe filters over its share of the long axis, and at least the short one.
    const float width = std::max(major / float(probes), minor);
    const float lod = std::clamp(std::log2(std::max(width, 1e-30f)), 0.0f, float(levels() - 1));
    const int level = std::min(int(lod), levels() - 1);
    const float blend = lod - float(level);
    const Level& fine = levels_[std::size_t(level)];
    const Level& coarse = levels_[std::size_t(std::min(level + 1, levels() - 1))];
    glm::vec3 sum(0.0f);
    for (int i = 0; i < probes; ++i) {
        glm::vec2 p = st + axis * ((float(i) + 0.5f) / float(probes) - 0.5f);
        p -= glm::floor(p); // the texture repeats
        // Tricky: for tiny negative p, p - floor(p) rounds to exactly 1.
        p = glm::min(p, glm::vec2(0x1.fffffep-1f));
        const glm::vec3 f = bilinear(fine, p);
        sum += blend > 0.0f ? f + blend * (bilinear(coarse, p) - f) : f;
    }
    return sum / float(probes);
}

} // namespace inkgrid
