#pragma once
// The geometry pass of deferred shading: every draw's surface attributes into the G-buffer
// (layout in shaders/passes/gbuffer/gbuffer.frag).
#include "chiaro/gpu/program.h"
#include "chiaro/render/draw_item.h"

#include <glm/mat4x4.hpp>
#include <span>

namespace chiaro::render {

/// Render targets of the geometry pass. See shaders/passes/gbuffer/gbuffer.frag for the layout.
/// Texture row 0 is the bottom of the image (OpenGL); read-backs flip.
class GBuffer {
  public:
    GBuffer(int width, int height);
    int width() const { return m_width; }
    int height() const { return m_height; }
    gpu::Texture2D depth, normal, baseColor, material, emissive;
    /// Linear view depth (−z_view, R32F; 0 where empty), interpolated from the vertices:
    /// exact where the hyperbolic depth buffer loses precision (screen-space AO reads it).
    gpu::Texture2D viewDepth;
    const gpu::Framebuffer& framebuffer() const { return m_fbo; }

  private:
    int m_width, m_height;
    gpu::Framebuffer m_fbo;
};

class GBufferPass {
  public:
    GBufferPass();
    void run(const GBuffer& target, std::span<const DrawItem> items, const glm::mat4& view,
             const glm::mat4& projection) const;

  private:
    gpu::Program m_program;
};

} // namespace chiaro::render
