#pragma once
// The viewer's camera: an orbit around a centre (the scene's bounds, or a picked point) and
// a fly mode, both over the same state, turned into the renderer's Camera. Dragging turns
// kDegreesPerPixel per pixel of mouse motion, so a scripted drag of N pixels turns the
// camera by N × kDegreesPerPixel (the viewer's test holds it to `render --camera`).
#include "chiaro/scene/camera.h"
#include "chiaro/scene/mesh.h"

namespace chiaro::viewer {

class OrbitCamera {
  public:
    static constexpr float kDegreesPerPixel = 0.25f;
    static constexpr float kMaxPitchDegrees = 89.0f;

    OrbitCamera() = default;
    /// Takes a camera's eye, target and field of view (orbiting its target); the pitch is
    /// clamped to ±kMaxPitchDegrees (a camera looking straight down has no up vector).
    explicit OrbitCamera(const Camera& camera);
    /// The same, keeping the mode (orbit or fly) and the speed.
    void reset(const Camera& camera);
    /// Orbits the bounds' centre from the front, at a distance that frames them.
    void frame(const Bounds& bounds, float fovYDegrees);
    /// A left-drag of (dx, dy) pixels: yaw about +Y and pitch, around the centre; in fly mode
    /// the eye stays and the view turns.
    void drag(float dx, float dy);
    /// A middle-drag: moves centre and eye in the view plane (`pixelsHigh`: the window).
    void pan(float dx, float dy, int pixelsHigh);
    /// Scroll: the distance to the centre × 0.9^clicks.
    void dolly(float clicks);
    /// Fly: moves eye and centre along the view (forward), right and world up, in metres
    /// (scene units) × speed.
    void fly(float forward, float right, float up);
    void setFly(bool fly) { m_fly = fly; }
    bool flying() const { return m_fly; }
    /// Scene units per second in fly mode (from the scene's size).
    float speed = 1.0f;

    Camera camera(int width, int height) const;
    float yawDegrees() const { return m_yaw; }
    float pitchDegrees() const { return m_pitch; }
    float distance() const { return m_distance; }
    glm::vec3 centre() const { return m_centre; }
    void setCentre(glm::vec3 c);

  private:
    glm::vec3 forward() const; ///< from the eye towards the centre
    void setCentre(glm::vec3 centre, glm::vec3 eye);
    glm::vec3 m_centre{0.0f};
    float m_distance = 5.0f, m_yaw = 0.0f, m_pitch = 0.0f, m_fovY = 45.0f;
    bool m_fly = false;
};

} // namespace chiaro::viewer
