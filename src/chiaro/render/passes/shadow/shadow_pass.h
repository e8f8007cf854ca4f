#pragma once
// The sun's shadow map.
#include "chiaro/gpu/program.h"
#include "chiaro/render/draw_item.h"

#include <glm/mat4x4.hpp>
#include <span>

namespace chiaro::render {

/// A shadow map for one directional light: depth from an orthographic view that covers
/// the scene's bounds, sampled with 3×3 PCF by the lighting pass ("deferred shadowing").
class ShadowPass {
  public:
    explicit ShadowPass(int size = 2048);
    /// Renders the map for `direction` (world, into the scene) over the sphere
    /// (centre, radius) that bounds the scene.
    void run(std::span<const DrawItem> items, glm::vec3 direction, glm::vec3 centre, float radius);
    const gpu::Texture2D& map() const { return m_map; }
    const glm::mat4& lightViewProjection() const { return m_viewProjection; }
    int size() const { return m_size; }
    float texelWorld() const { return m_texelWorld; } ///< world size of one texel

  private:
    int m_size;
    gpu::Texture2D m_map;
    gpu::Framebuffer m_fbo;
    gpu::Program m_program;
    glm::mat4 m_viewProjection{1.0f};
    float m_texelWorld = 0;
};

} // namespace chiaro::render
