// Pinhole camera with ray differentials.
#pragma once

#include "renderer/scene.h"

#include <cmath>

#include <glm/vec3.hpp>

namespace inkgrid {

/// Generates primary rays for continuous pixel coordinates (x right, y down, pixel (0,0) covering
/// [0,1)^2). Directions are unit length, so hit distance is depth along the ray.
class PinholeCamera {
  public:
    PinholeCamera(const Camera& camera, int width, int height);

    glm::vec3 origin() const { return origin_; }
    /// Unit direction through image point (x, y).
    glm::vec3 direction(float x, float y) const {
        const glm::vec3 q = top_left_ + step_x_ * x + step_y_ * y;
        return q * (1.0f / std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z));
    }
    /// Derivatives of the unit direction with respect to x and y (per pixel) at direction `d`.
    /// Inline, so that loops over a packet's rays vectorise.
    void direction_differentials(glm::vec3 d, glm::vec3& ddx, glm::vec3& ddy) const {
        // d = q / |q| with q linear in (x, y), so dd = (dq - d (d . dq)) / |q|. The steps are
        // perpendicular to the forward axis f and q . f = 1, hence 1 / |q| = d . f.
        const float inv_len = d.x * forward_.x + d.y * forward_.y + d.z * forward_.z;
        const float along_x = d.x * step_x_.x + d.y * step_x_.y + d.z * step_x_.z;
        const float along_y = d.x * step_y_.x + d.y * step_y_.y + d.z * step_y_.z;
        ddx = (step_x_ - d * along_x) * inv_len;
        ddy = (step_y_ - d * along_y) * inv_len;
    }

  private:
    glm::vec3 origin_;
    glm::vec3 forward_;  ///< unit view axis
    glm::vec3 top_left_; ///< unnormalised direction to image point (0, 0)
    glm::vec3 step_x_;   ///< change of the unnormalised direction per pixel to the right
    glm::vec3 step_y_;   ///< ... per pixel down
};

} // namespace inkgrid
