#include "renderer/camera.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace inkgrid {

CameraRays::CameraRays(const Camera& camera, int width, int height) {
    const glm::vec3 forward = glm::normalize(camera.look_at - camera.position);
    const glm::vec3 right = glm::normalize(glm::cross(forward, camera.up));
    const glm::vec3 up = glm::cross(right, forward);
    forward_ = forward;
    if (camera.projection == Projection::orthographic) {
        orthographic_ = true;
        const float pixel = camera.view_height / float(height);
        origin_step_x_ = right * pixel;
        origin_step_y_ = -up * pixel;
        origin_ = camera.position - origin_step_x_ * (0.5f * float(width)) -
                  origin_step_y_ * (0.5f * float(height));
        top_left_ = forward;
        return;
    }
    const float half_height = std::tan(0.5f * glm::radians(camera.fov_degrees));
    const float pixel = 2.0f * half_height / float(height);
    origin_ = camera.position;
    step_x_ = right * pixel;
    step_y_ = -up * pixel;
    top_left_ = forward - step_x_ * (0.5f * float(width)) - step_y_ * (0.5f * float(height));
}

} // namespace inkgrid
