#pragma once
// Surfels into the G-buffer (common/surfel.glsl): after the meshes, a visibility pass (the
// splats' depth, pushed back by half a radius, into the G-buffer's depth), an accumulation
// pass (kernel-weighted normal, albedo and view depth of every splat within that band, added
// into two RGBA32F targets of its own) and a normalisation (a compute step writing the sums
// over their weight into the G-buffer's targets). The lighting then shades them as any
// surface: splats and meshes share one G-buffer, one depth test and the frame's lights.
#include "chiaro/gpu/program.h"
#include "chiaro/scene/surfel.h"

#include <glm/mat4x4.hpp>
#include <span>

namespace chiaro::render {

class SurfelSplatting {
  public:
    /// Uploads `surfels` (drawn with a diffuse material of `roughness`).
    explicit SurfelSplatting(std::span<const Surfel> surfels, float roughness = 0.7f);
    std::size_t count() const { return m_count; }
    /// Splats into the G-buffer framebuffer `fbo` of `width` × `height`, whose depth
    /// attachment `depth` holds the meshes' depth; `targets`: normal, base colour, material,
    /// emissive, view depth (the G-buffer's colour targets, written where splats show).
    void draw(GLuint fbo, GLuint depth, const GLuint (&targets)[5], int width, int height,
              const glm::mat4& view, const glm::mat4& projection);

  private:
    std::size_t m_count = 0;
    float m_roughness;
    gpu::Program m_visibility, m_accumulate, m_normalize;
    gpu::Buffer m_surfels;
    gpu::Texture2D m_normalWeight, m_albedoDepth;
    gpu::Framebuffer m_fbo;
    GLuint m_attachedDepth = 0;
    gpu::VertexArray m_vao; // empty: the vertices come from gl_VertexID and the buffer
};

} // namespace chiaro::render
