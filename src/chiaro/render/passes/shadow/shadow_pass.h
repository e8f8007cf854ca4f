#pragma once
// The sun's shadow map.
#include "chiaro/gpu/program.h"
#include "chiaro/render/draw_item.h"
#include "chiaro/render/graph.h"

#include <glm/mat4x4.hpp>
#include <span>

namespace chiaro::render {

/// A shadow map for one directional light: depth from an orthographic view that covers
/// the scene's bounds, sampled with 3×3 PCF by the lighting pass ("deferred shadowing").
/// In a frame graph it publishes `shadow.map` (its own texture: depth compare sampling) and
/// renders it on the first frame only, and again when the sun or the geometry moves
/// (setDirection, invalidate).
class ShadowPass final : public RenderPass {
  public:
    explicit ShadowPass(int size = 2048);
    /// The pass of a frame graph, for the light shining along `direction` over `items` (which
    /// must outlive the pass) bounded by the sphere (centre, radius).
    ShadowPass(int size, std::span<const DrawItem> items, glm::vec3 direction, glm::vec3 centre,
               float radius);
    /// Renders the map for `direction` (world, into the scene) over the sphere
    /// (centre, radius) that bounds the scene.
    void run(std::span<const DrawItem> items, glm::vec3 direction, glm::vec3 centre, float radius);
    /// A new direction for the graph's light (the sun moved): re-rendered on the next frame.
    void setDirection(glm::vec3 direction) {
        m_direction = direction;
        m_ready = false;
    }
    /// The geometry moved (a deforming mesh): re-rendered on the next frame.
    void invalidate() { m_ready = false; }
    const gpu::Texture2D& map() const { return m_map; }
    const glm::mat4& lightViewProjection() const { return m_viewProjection; }
    int size() const { return m_size; }
    float texelWorld() const { return m_texelWorld; } ///< world size of one texel

    std::string name() const override { return "shadow"; }
    void declare(PassBuilder& builder) override;
    void execute(const PassContext& context) override;

  private:
    std::span<const DrawItem> m_items;
    glm::vec3 m_direction{0, -1, 0}, m_centre{0.0f};
    float m_radius = 1;
    bool m_ready = false;
    int m_size;
    gpu::Texture2D m_map;
    gpu::Framebuffer m_fbo;
    gpu::Program m_program;
    glm::mat4 m_viewProjection{1.0f};
    float m_texelWorld = 0;
};

} // namespace chiaro::render
