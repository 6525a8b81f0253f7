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
    void direction_differentials(glm::vec3 d, glm::vec3& ddx, glm::vec3& ddy) const;

    /// The pieces of direction() and direction_differentials(), for loops over many rays.
    glm::vec3 forward() const { return forward_; }
    glm::vec3 top_left() const { return top_left_; }
    glm::vec3 step_x() const { return step_x_; }
    glm::vec3 step_y() const { return step_y_; }

  private:
    glm::vec3 origin_;
    glm::vec3 forward_;  ///< unit view axis
    glm::vec3 top_left_; ///< unnormalised direction to image point (0, 0)
    glm::vec3 step_x_;   ///< change of the unnormalised direction per pixel to the right
    glm::vec3 step_y_;   ///< ... per pixel down
};

} // namespace inkgrid
