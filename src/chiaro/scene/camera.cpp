#include "chiaro/scene/camera.h"

#include "chiaro/core/error.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace chiaro {

glm::mat4 Camera::view() const {
    return glm::lookAt(eye, target, up);
}

glm::mat4 Camera::projection(float zNear, float zFar) const {
    return glm::perspective(glm::radians(fovYDegrees), aspect(), zNear, zFar);
}

Ray Camera::primaryRay(float px, float py) const {
    const float tanHalf = std::tan(glm::radians(fovYDegrees) * 0.5f);
    const float ndcX = 2.0f * px / float(width) - 1.0f;
    const float ndcY = 1.0f - 2.0f * py / float(height);
    // Camera basis as in glm::lookAt: forward f, right s, true up u.
    const glm::vec3 f = glm::normalize(target - eye);
    const glm::vec3 s = glm::normalize(glm::cross(f, up));
    const glm::vec3 u = glm::cross(s, f);
    const glm::vec3 d = f + s * (ndcX * tanHalf * aspect()) + u * (ndcY * tanHalf);
    return {eye, glm::normalize(d)};
}

void Camera::validate() const {
    const glm::vec3 f = target - eye;
    if (!(glm::length(f) > 0.0f)) throw UsageError("camera: eye and target are the same point");
    if (!(glm::length(glm::cross(glm::normalize(f), up)) > 1e-6f))
        throw UsageError("camera: the up vector is parallel to the view direction (or zero)");
    if (!(fovYDegrees > 0.0f && fovYDegrees < 180.0f))
        throw UsageError("camera: the field of view must be in (0, 180) degrees");
    if (width < 1 || height < 1 || width > 16384 || height > 16384)
        throw UsageError("camera: the image size must be within 1..16384 pixels per side");
}

Camera frameSphere(glm::vec3 centre, float radius, int width, int height, float fovYDegrees) {
    Camera c;
    c.width = width;
    c.height = height;
    c.fovYDegrees = fovYDegrees;
    c.target = centre;
    const float r = radius > 0.0f ? radius : 1.0f;
    const float fovMin = glm::radians(fovYDegrees) * std::min(1.0f, float(width) / float(height));
    const float distance = 1.05f * r / std::sin(0.5f * fovMin);
    c.eye = centre + distance * glm::normalize(glm::vec3(0.55f, 0.45f, 1.0f));
    return c;
}

} // namespace chiaro
