#include "renderer/camera.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace inkgrid {

PinholeCamera::PinholeCamera(const Camera& camera, int width, int height) {
    const glm::vec3 forward = glm::normalize(camera.look_at - camera.position);
    const glm::vec3 right = glm::normalize(glm::cross(forward, camera.up));
    const glm::vec3 up = glm::cross(right, forward);
    const float half_height = std::tan(0.5f * glm::radians(camera.fov_degrees));
    const float pixel = 2.0f * half_height / float(height);
    origin_ = camera.position;
    forward_ = forward;
    step_x_ = right * pixel;
    step_y_ = -up * pixel;
    top_left_ = forward - step_x_ * (0.5f * float(width)) - step_y_ * (0.5f * float(height));
}

void PinholeCamera::direction_differentials(glm::vec3 d, glm::vec3& ddx, glm::vec3& ddy) const {
    // d = q / |q| with q linear in (x, y), so dd = (dq - d (d . dq)) / |q|. The steps are
    // perpendicular to the forward axis f and q . f = 1, hence 1 / |q| = d . f.
    const float inv_len = glm::dot(d, forward_);
    ddx = (step_x_ - d * glm::dot(d, step_x_)) * inv_len;
    ddy = (step_y_ - d * glm::dot(d, step_y_)) * inv_len;
}

} // namespace inkgrid
