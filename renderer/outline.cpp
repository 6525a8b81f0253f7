#include "renderer/outline.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace inkgrid {

float OutlineRule::width_at(float depth) const {
    if (!(taper_far > taper_near)) return width;
    const float s = std::clamp((depth - taper_near) / (taper_far - taper_near), 0.0f, 1.0f);
    return width * (1.0f + s * (taper_scale - 1.0f));
}

float OutlineRule::max_width() const {
    return taper_far > taper_near ? width * std::max(1.0f, taper_scale) : width;
}

OutlineRule make_outline_rule(const Outline& outline, int image_height, int reference_height) {
    OutlineRule rule;
    if (!outline.enabled || !(outline.width > 0.0f)) return rule;
    rule.silhouette = outline.silhouette;
    rule.boundary = outline.boundary;
    rule.crease = outline.crease;
    rule.intersection = outline.intersection;
    rule.cos_crease = std::cos(glm::radians(outline.crease_degrees));
    rule.width = outline.width;
    if (outline.width_relative && reference_height > 0)
        rule.width *= float(image_height) / float(reference_height);
    rule.color = outline.color;
    rule.taper_near = outline.taper_near;
    rule.taper_far = outline.taper_far;
    rule.taper_scale = outline.taper_scale;
    return rule;
}

Edge fit_edge(std::span<const glm::vec2> offsets, std::uint64_t differing) {
    glm::vec2 across(0.0f);
    for (std::size_t i = 0; i < offsets.size(); ++i)
        across += (differing >> i & 1u) ? offsets[i] : -offsets[i];
    const float length = glm::length(across);
    if (!(length > 1e-6f)) return {};
    Edge edge;
    edge.normal = across / length;
    edge.near = -std::numeric_limits<float>::infinity();
    edge.across = std::numeric_limits<float>::infinity();
    for (std::size_t i = 0; i < offsets.size(); ++i) {
        const float along = glm::dot(offsets[i], edge.normal);
        if (differing >> i & 1u)
            edge.across = std::min(edge.across, along);
        else
            edge.near = std::max(edge.near, along);
    }
    return edge;
}

float distance_to_line(glm::vec2 p, glm::vec2 a, glm::vec2 b) {
    const glm::vec2 along = b - a;
    const float length = glm::length(along);
    if (!(length > 1e-9f)) return glm::length(p - a);
    const glm::vec2 q = p - a;
    return std::abs(q.x * along.y - q.y * along.x) / length;
}

float line_coverage(float distance, float width, float footprint) {
    const float d = std::abs(distance), half = 0.5f * footprint;
    const float overlap = std::min(d + half, 0.5f * width) - std::max(d - half, -0.5f * width);
    return std::clamp(overlap / footprint, 0.0f, 1.0f);
}

float probe_radius(float max_width, float footprint) {
    return 0.5f * (max_width + footprint);
}

} // namespace inkgrid
