#pragma once
// A pinhole camera with the renderer's conventions, so that ray-traced references and GPU
// passes see the same pixels: right-handed world, the camera looks down its −Z axis,
// OpenGL clip space (NDC z in [−1, 1]). Image row 0 is the *top* row, as in PNG files; an
// OpenGL framebuffer read back with glReadPixels has row 0 at the bottom and must be
// flipped before comparing.
#include "chiaro/scene/mesh.h"

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace chiaro {

struct Ray {
    glm::vec3 origin, direction; ///< direction is unit length
};

struct Camera {
    glm::vec3 eye{0.0f, 0.0f, 5.0f};
    glm::vec3 target{0.0f};
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    float fovYDegrees = 45.0f; ///< vertical field of view
    int width = 1280, height = 720;

    float aspect() const { return float(width) / float(height); }
    /// World → view (glm::lookAt, right-handed).
    glm::mat4 view() const;
    /// View → OpenGL clip space (glm::perspective).
    glm::mat4 projection(float zNear, float zFar) const;
    /// The ray through image position (px, py) in pixels, (0, 0) the top-left corner of the
    /// top-left pixel: its centre is (0.5, 0.5). World space, from the eye.
    Ray primaryRay(float px, float py) const;
    /// The inverse: the image position (same convention) where world point `p` projects;
    /// its pixel is the floor of each coordinate. Points behind the eye have no position.
    glm::vec2 project(glm::vec3 p) const;
    /// Throws UsageError for a zero view direction, an up vector parallel to it, a field of
    /// view outside (0, 180) degrees, or a size outside [1, 16384].
    void validate() const;
};

/// A camera framing a bounding box: looks at its centre from `direction` (default: up,
/// right and in front), just far enough that all eight corners are in view with a 5%
/// margin.
Camera frameBounds(const Bounds& bounds, int width, int height, float fovYDegrees = 40.0f,
                   glm::vec3 direction = glm::vec3(0.55f, 0.45f, 1.0f));

} // namespace chiaro
