// A spot light's cone: how much of its light reaches a point, by the point's angle off its axis.
#pragma once

#include "renderer/scene.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace inkgrid {

/// Light::spot_angle and Light::spot_blend as the shading's lane loops test them.
struct SpotCone {
    glm::vec3 axis{0.0f, -1.0f, 0.0f}; ///< unit, where the light travels
    float cos_edge = -1.0f;            ///< the cosine of half the cone: no light beyond it
    /// 1 / the soft edge's width in cosine: the light is full from cos_edge + 1 / inverse_soft.
    /// The largest float for a hard edge, which turns any cosine past the edge into full light.
    float inverse_soft = std::numeric_limits<float>::max();

    static SpotCone of(const Light& light) {
        SpotCone cone;
        cone.axis = glm::normalize(light.direction);
        cone.cos_edge = std::cos(0.5f * glm::radians(light.spot_angle));
        const float soft = (1.0f - cone.cos_edge) * light.spot_blend;
        if (soft > 0.0f) cone.inverse_soft = 1.0f / soft;
        return cone;
    }
};

/// The fraction of a spot light's colour that reaches a point whose direction from the light
/// has cosine `along` with the cone's axis: 0 on and beyond the edge, 1 inside the soft edge,
/// a smoothstep across it (as Blender and Cycles fade a spot light). Branch-free, for the lane
/// loops.
inline float spot_factor(const SpotCone& cone, float along) {
    const float t = std::clamp((along - cone.cos_edge) * cone.inverse_soft, 0.0f, 1.0f);
    return t * t * (3.0f - 2.0f * t);
}

} // namespace inkgrid
