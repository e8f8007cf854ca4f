#include "orbit_camera.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace chiaro::viewer {

// Yaw 0 looks along -Z; yaw turns about +Y (counter-clockwise seen from above); pitch > 0
// looks down on the centre.
OrbitCamera::OrbitCamera(const Camera& c) {
    reset(c);
    speed = std::max(m_distance, 1e-3f) * 0.5f;
}

void OrbitCamera::reset(const Camera& c) {
    m_centre = c.target;
    m_fovY = c.fovYDegrees;
    setCentre(c.target, c.eye);
}

void OrbitCamera::frame(const Bounds& b, float fovYDegrees) {
    m_fovY = fovYDegrees;
    if (b.empty()) return;
    m_centre = b.centre();
    const float r = std::max(b.radius(), 1e-4f);
    m_distance = r / std::sin(glm::radians(0.5f * m_fovY)) * 1.05f;
    m_yaw = 0.0f;
    m_pitch = 15.0f;
    speed = r * 0.5f;
}

glm::vec3 OrbitCamera::forward() const {
    const float y = glm::radians(m_yaw), p = glm::radians(m_pitch);
    return {-std::sin(y) * std::cos(p), -std::sin(p), -std::cos(y) * std::cos(p)};
}

void OrbitCamera::drag(float dx, float dy) {
    // Orbit: dragging right swings the eye to the left around the centre, so the scene turns
    // with the mouse; fly: the view turns towards the drag, the eye stays.
    const glm::vec3 eye = m_centre - forward() * m_distance;
    const float sign = m_fly ? -1.0f : 1.0f;
    m_yaw -= sign * dx * kDegreesPerPixel;
    m_pitch =
        std::clamp(m_pitch + sign * dy * kDegreesPerPixel, -kMaxPitchDegrees, kMaxPitchDegrees);
    if (m_fly) m_centre = eye + forward() * m_distance;
}

void OrbitCamera::pan(float dx, float dy, int pixelsHigh) {
    const glm::vec3 f = forward();
    const glm::vec3 right = glm::normalize(glm::cross(f, glm::vec3(0, 1, 0)));
    const glm::vec3 up = glm::cross(right, f);
    const float perPixel =
        2.0f * m_distance * std::tan(glm::radians(0.5f * m_fovY)) / float(std::max(pixelsHigh, 1));
    m_centre += (-dx * right + dy * up) * perPixel;
}

void OrbitCamera::dolly(float clicks) {
    m_distance = std::clamp(m_distance * std::pow(0.9f, clicks), 1e-4f, 1e7f);
}

void OrbitCamera::fly(float forwardUnits, float rightUnits, float upUnits) {
    const glm::vec3 f = forward();
    const glm::vec3 right = glm::normalize(glm::cross(f, glm::vec3(0, 1, 0)));
    m_centre += f * forwardUnits + right * rightUnits + glm::vec3(0, 1, 0) * upUnits;
}

void OrbitCamera::setCentre(glm::vec3 c) {
    setCentre(c, m_centre - forward() * m_distance);
}

void OrbitCamera::setCentre(glm::vec3 c, glm::vec3 eye) {
    m_centre = c;
    const glm::vec3 d = c - eye;
    m_distance = std::max(glm::length(d), 1e-4f);
    const glm::vec3 f = d / m_distance;
    m_yaw = glm::degrees(std::atan2(-f.x, -f.z));
    m_pitch = std::clamp(glm::degrees(std::asin(std::clamp(-f.y, -1.0f, 1.0f))), -kMaxPitchDegrees,
                         kMaxPitchDegrees);
}

Camera OrbitCamera::camera(int width, int height) const {
    Camera c;
    c.target = m_centre;
    c.eye = m_centre - forward() * m_distance;
    c.up = {0.0f, 1.0f, 0.0f};
    c.fovYDegrees = m_fovY;
    c.width = width;
    c.height = height;
    return c;
}

} // namespace chiaro::viewer
