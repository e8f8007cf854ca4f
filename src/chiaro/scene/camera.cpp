#include "chiaro/scene/camera.h"

#include "chiaro/core/error.h"

#include <algorithm>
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

glm::vec2 Camera::project(glm::vec3 p) const {
    const glm::vec3 v(view() * glm::vec4(p, 1.0f));
    const float tanHalf = std::tan(glm::radians(fovYDegrees) * 0.5f);
    const float w = -v.z;
    const glm::vec2 ndc(v.x / (w * tanHalf * aspect()), v.y / (w * tanHalf));
    return {(ndc.x * 0.5f + 0.5f) * float(width), (0.5f - 0.5f * ndc.y) * float(height)};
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

Camera frameBounds(const Bounds& bounds, int width, int height, float fovYDegrees,
                   glm::vec3 direction) {
    Camera c;
    c.width = width;
    c.height = height;
    c.fovYDegrees = fovYDegrees;
    c.target = bounds.empty() ? glm::vec3(0.0f) : bounds.centre();
    const glm::vec3 back = glm::normalize(direction); // from the target towards the eye
    const glm::vec3 f = -back;
    const glm::vec3 s = glm::normalize(glm::cross(f, c.up)), u = glm::cross(s, f);
    const float tanV = std::tan(glm::radians(fovYDegrees) * 0.5f), tanH = tanV * c.aspect();
    // A corner at (x, y, z) in the camera basis around the target is in view from
    // distance d when |x| <= tanH (d + z) and |y| <= tanV (d + z).
    float d = 1e-3f;
    if (!bounds.empty())
        for (int k = 0; k < 8; ++k) {
            const glm::vec3 p =
                glm::vec3(k & 1 ? bounds.hi.x : bounds.lo.x, k & 2 ? bounds.hi.y : bounds.lo.y,
                          k & 4 ? bounds.hi.z : bounds.lo.z) -
                c.target;
            const float x = glm::dot(p, s), y = glm::dot(p, u), z = glm::dot(p, f);
            d = std::max({d, 1.05f * std::fabs(x) / tanH - z, 1.05f * std::fabs(y) / tanV - z});
        }
    c.eye = c.target + d * back;
    return c;
}

} // namespace chiaro
