// The camera's rays, perspective or orthographic, with their differentials.
#pragma once

#include "renderer/scene.h"

#include <cmath>

#include <glm/vec3.hpp>

namespace inkgrid {

/// Generates primary rays for continuous pixel coordinates (x right, y down, pixel (0,0) covering
/// [0,1)^2). Directions are unit length, so hit distance is depth along the ray. A perspective
/// camera's rays all leave one point, its eye; an orthographic camera's all run one way, from
/// points on the plane through its position. Both are one formula: the origin and the
/// direction each change linearly across the image, with the steps of the one that does not
/// change zero, so that neither costs a branch per ray.
class CameraRays {
  public:
    CameraRays(const Camera& camera, int width, int height);

    bool orthographic() const { return orthographic_; }
    /// Where every ray of a perspective camera starts; an orthographic one's ray through the
    /// image's top left corner.
    glm::vec3 origin() const { return origin_; }
    /// Where the ray through image point (x, y) starts: origin() for a perspective camera, to
    /// the bit.
    glm::vec3 origin(float x, float y) const {
        return origin_ + origin_step_x_ * x + origin_step_y_ * y;
    }
    /// Unit direction through image point (x, y).
    glm::vec3 direction(float x, float y) const {
        const glm::vec3 q = top_left_ + step_x_ * x + step_y_ * y;
        return q * (1.0f / std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z));
    }
    /// Derivatives of the origin with respect to x and y (per pixel): zero for a perspective
    /// camera.
    glm::vec3 origin_step_x() const { return origin_step_x_; }
    glm::vec3 origin_step_y() const { return origin_step_y_; }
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
    bool orthographic_ = false;
    glm::vec3 origin_;
    glm::vec3 origin_step_x_{0.0f}; ///< change of the origin per pixel to the right
    glm::vec3 origin_step_y_{0.0f}; ///< ... per pixel down
    glm::vec3 forward_;             ///< unit view axis
    glm::vec3 top_left_;            ///< unnormalised direction to image point (0, 0)
    glm::vec3 step_x_{0.0f};        ///< change of the unnormalised direction per pixel to the right
    glm::vec3 step_y_{0.0f};        ///< ... per pixel down
};

} // namespace inkgrid
