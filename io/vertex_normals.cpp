#include "io/vertex_normals.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numeric>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace inkgrid {

std::vector<glm::vec3> smooth_normals(const Mesh& mesh) {
    std::vector<glm::vec3> normals(mesh.positions.size(), glm::vec3(0.0f));
    for (const glm::uvec3& t : mesh.triangles) {
        const glm::vec3 n = glm::cross(mesh.positions[t.y] - mesh.positions[t.x],
                                       mesh.positions[t.z] - mesh.positions[t.x]);
        normals[t.x] += n, normals[t.y] += n, normals[t.z] += n;
    }
    for (glm::vec3& n : normals) {
        const float length = glm::length(n);
        n = length > 0 ? n / length : glm::vec3(0.0f);
    }
    return normals;
}

namespace {

/// Disjoint sets over the triangles around one point: each set one smooth fan.
class Fans {
  public:
    void reset(std::uint32_t size) {
        parent_.resize(size);
        std::iota(parent_.begin(), parent_.end(), 0u);
    }
    std::uint32_t find(std::uint32_t i) {
        while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
        return i;
    }
    void join(std::uint32_t a, std::uint32_t b) { parent_[find(a)] = find(b); }

  private:
    std::vector<std::uint32_t> parent_;
};

/// Per point, the first point at the same position, or the point itself where no earlier one is
/// there; empty when no two points share a position. `point_position(p)` is the position of point
/// `p`, or null where no vertex stands for it. A hash table rather than a sort: on a mesh that
/// shares its points, as most do, this finds nothing to weld at the cost of one pass. A point whose
/// search runs past `kLongestProbe` slots (never, unless a file's coordinates were chosen to
/// collide) is left apart, so that such a file costs seconds, not hours.
template <class PositionOf>
std::vector<std::uint32_t> first_point_at_each_position(std::uint32_t point_count,
                                                        PositionOf point_position) {
    // At a quarter full, a search runs past 64 slots with a chance of about 0.53^64, 1e-18.
    int slot_bits = 4;
    while ((std::size_t(1) << slot_bits) < 4 * std::size_t(point_count)) ++slot_bits;
    const std::size_t capacity = std::size_t(1) << slot_bits;
    constexpr std::uint32_t kEmpty = ~0u;
    constexpr int kLongestProbe = 64;
    std::vector<std::uint32_t> table(capacity, kEmpty);
    std::vector<std::uint32_t> first(point_count);
    bool any_shared = false;
    const auto bits = [](float f) { return std::bit_cast<std::uint32_t>(f + 0.0f); }; // -0 is 0
    for (std::uint32_t p = 0; p < point_count; ++p) {
        first[p] = p;
        const glm::vec3* position = point_position(p);
        if (!position) continue;
        std::uint64_t hash = bits(position->x);
        hash = (hash * 0x9E3779B97F4A7C15ull) ^ bits(position->y);
        hash = (hash * 0x9E3779B97F4A7C15ull) ^ bits(position->z);
        hash *= 0x9E3779B97F4A7C15ull;
        std::size_t slot = hash >> (64 - slot_bits);
        for (int probe = 0; probe < kLongestProbe; ++probe, slot = (slot + 1) & (capacity - 1)) {
            if (table[slot] == kEmpty) {
                table[slot] = p;
                break;
            }
            if (*point_position(table[slot]) == *position) {
                first[p] = table[slot];
                any_shared = true;
                break;
            }
        }
    }
    if (!any_shared) first.clear();
    return first;
}

} // namespace

void fill_missing_normals(Mesh& mesh, std::span<const std::uint32_t> points,
                          std::span<const std::uint32_t> groups, float smooth_angle) {
    const std::size_t vertex_count = mesh.positions.size();
    // Cleared as each vertex gets its normal.
    std::vector<char> missing(vertex_count);
    bool any_missing = false;
    for (std::size_t v = 0; v < vertex_count; ++v)
        any_missing |= missing[v] = glm::dot(mesh.normals[v], mesh.normals[v]) == 0.0f;
    if (!any_missing) return;

    const std::uint32_t point_count = points.empty()
                                          ? std::uint32_t(vertex_count)
                                          : *std::max_element(points.begin(), points.end()) + 1;
    // Corners at one position meet there even where the file names different points for them:
    // a file that writes each face's corners anew (as STL converters do) means one surface.
    std::vector<std::uint32_t> welded;
    {
        std::vector<std::uint32_t> vertex_of(points.empty() ? 0 : point_count, ~0u); // one each
        if (!points.empty())
            for (std::size_t v = 0; v < vertex_count; ++v) vertex_of[points[v]] = std::uint32_t(v);
        const std::vector<std::uint32_t> first =
            first_point_at_each_position(point_count, [&](std::uint32_t p) -> const glm::vec3* {
                const std::uint32_t v = points.empty() ? p : vertex_of[p];
                return v == ~0u ? nullptr : &mesh.positions[v];
            });
        if (!first.empty()) {
            welded.resize(vertex_count);
            for (std::size_t v = 0; v < vertex_count; ++v)
                welded[v] = first[points.empty() ? std::uint32_t(v) : points[v]];
        }
    }
    const auto point = [&](std::uint32_t vertex) {
        return !welded.empty() ? welded[vertex] : points.empty() ? vertex : points[vertex];
    };
    const std::vector<glm::uvec3>& triangles = mesh.triangles; // renumbered only at the end

    std::vector<glm::vec3> area(triangles.size()); // the facet normal times twice the area
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        const glm::uvec3 c = triangles[t];
        area[t] = glm::cross(mesh.positions[c.y] - mesh.positions[c.x],
                             mesh.positions[c.z] - mesh.positions[c.x]);
    }

    // The corners at each point (triangle * 3 + corner), grouped by point.
    std::vector<std::uint32_t> first(std::size_t(point_count) + 1, 0);
    for (const glm::uvec3& c : triangles)
        for (int j = 0; j < 3; ++j) ++first[point(c[j]) + 1];
    std::partial_sum(first.begin(), first.end(), first.begin());
    std::vector<std::uint32_t> corners(3 * triangles.size());
    {
        std::vector<std::uint32_t> next(first.begin(), first.end() - 1);
        for (std::size_t t = 0; t < triangles.size(); ++t)
            for (int j = 0; j < 3; ++j)
                corners[next[point(triangles[t][j])]++] = std::uint32_t(3 * t + j);
    }

    const bool every_edge = smooth_angle >= 180.0f;
    const double least_cosine = std::cos(glm::radians(double(smooth_angle)));
    const auto smooth_across = [&](std::uint32_t a, std::uint32_t b) {
        if (!groups.empty() && (groups[a] != groups[b] || groups[a] == 0)) return false;
        if (every_edge) return true;
        // In double: the squared areas of a tiny mesh's triangles underflow a float.
        const glm::dvec3 u(area[a]), v(area[b]);
        const double lengths = std::sqrt(glm::dot(u, u) * glm::dot(v, v));
        return lengths > 0 && glm::dot(u, v) >= least_cosine * lengths;
    };

    /// One corner at the point being treated.
    struct Corner {
        std::uint32_t corner, vertex, fan; ///< corner: triangle * 3 + which of its three
        std::uint32_t triangle() const { return corner / 3; }
    };
    std::vector<Corner> around;
    Fans fans;
    std::vector<std::uint64_t> edges; // far point << 32 | index in `around`
    std::vector<glm::vec3> sums;
    // (fan << 32 | vertex, index in `around`) of the corners without a normal
    std::vector<std::pair<std::uint64_t, std::uint32_t>> uses;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> renumbered; // (corner, copy)
    const auto normal_of = [&](std::uint32_t fan) {
        const float length = glm::length(sums[fan]);
        return length > 0 ? sums[fan] / length : glm::vec3(0.0f);
    };
    for (std::uint32_t p = 0; p < point_count; ++p) {
        around.clear();
        bool needed = false;
        for (std::uint32_t k = first[p]; k < first[p + 1]; ++k) {
            const std::uint32_t vertex = triangles[corners[k] / 3][corners[k] % 3];
            around.push_back({corners[k], vertex, 0});
            needed |= missing[vertex] != 0;
        }
        if (!needed) continue;

        // Triangles meet across an edge where both have a corner at its far point. Sorting the
        // far points finds them in O(n log n): a point with a million triangles around it (a
        // fan) must not take a million squared.
        const std::uint32_t count = std::uint32_t(around.size());
        fans.reset(count);
        edges.clear();
        for (std::uint32_t i = 0; i < count; ++i) {
            const glm::uvec3& t = triangles[around[i].triangle()];
            const std::uint32_t j = around[i].corner % 3;
            edges.push_back(std::uint64_t(point(t[(j + 1) % 3])) << 32 | i);
            edges.push_back(std::uint64_t(point(t[(j + 2) % 3])) << 32 | i);
        }
        std::sort(edges.begin(), edges.end());
        for (std::size_t e = 1; e < edges.size(); ++e) {
            const std::uint32_t a = std::uint32_t(edges[e - 1]), b = std::uint32_t(edges[e]);
            if (edges[e] >> 32 == edges[e - 1] >> 32 &&
                smooth_across(around[a].triangle(), around[b].triangle()))
                fans.join(a, b);
        }

        sums.assign(count, glm::vec3(0.0f));
        bool one_vertex_one_fan = true;
        for (std::uint32_t i = 0; i < count; ++i) {
            around[i].fan = fans.find(i);
            sums[around[i].fan] += area[around[i].triangle()];
            one_vertex_one_fan &=
                around[i].fan == around[0].fan && around[i].vertex == around[0].vertex;
        }
        if (one_vertex_one_fan) { // most points of a smooth mesh
            mesh.normals[around[0].vertex] = normal_of(around[0].fan);
            missing[around[0].vertex] = 0;
            continue;
        }
        // One vertex for each (fan, vertex) pair: the vertex itself for its first fan, a copy
        // for each other.
        uses.clear();
        for (std::uint32_t i = 0; i < count; ++i)
            if (missing[around[i].vertex])
                uses.emplace_back(std::uint64_t(around[i].fan) << 32 | around[i].vertex, i);
        std::sort(uses.begin(), uses.end());
        for (std::size_t u = 0; u < uses.size();) {
            const std::uint64_t use = uses[u].first;
            const std::uint32_t fan = std::uint32_t(use >> 32), vertex = std::uint32_t(use);
            std::uint32_t target = vertex;
            if (missing[vertex]) {
                missing[vertex] = 0;
                mesh.normals[vertex] = normal_of(fan);
            } else {
                target = std::uint32_t(mesh.positions.size());
                const glm::vec3 position = mesh.positions[vertex];
                mesh.positions.push_back(position);
                mesh.normals.push_back(normal_of(fan));
                if (!mesh.uvs.empty()) {
                    const glm::vec2 uv = mesh.uvs[vertex];
                    mesh.uvs.push_back(uv);
                }
            }
            for (; u < uses.size() && uses[u].first == use; ++u)
                if (target != vertex)
                    renumbered.emplace_back(around[uses[u].second].corner, target);
        }
    }
    for (const auto& [corner, copy] : renumbered) mesh.triangles[corner / 3][corner % 3] = copy;
}

} // namespace inkgrid
