#include "renderer/outline.h"

#include <algorithm>
#include <cmath>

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
    rule.screen_cos_crease = std::cos(0.5f * glm::radians(outline.crease_degrees));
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

float probe_radius(float max_width, float footprint) {
    return 0.5f * (max_width + footprint);
}

} // namespace inkgrid
