#include "chiaro/render/passes/gbuffer/surfel_splatting.h"

#include "chiaro/core/error.h"
#include "chiaro/gpu/shader_source.h"

namespace chiaro::render {

SurfelSplatting::SurfelSplatting(std::span<const Surfel> surfels, float roughness)
    : m_count(surfels.size()), m_roughness(roughness),
      m_visibility(gpu::Program::graphics(
          gpu::loadShader("passes/gbuffer/surfel.vert"),
          gpu::loadShader("passes/gbuffer/surfel.frag", {"CHIARO_SURFEL_VISIBILITY"}))),
      m_accumulate(gpu::Program::graphics(gpu::loadShader("passes/gbuffer/surfel.vert"),
                                          gpu::loadShader("passes/gbuffer/surfel.frag"))),
      m_normalize(gpu::Program::compute(gpu::loadShader("passes/gbuffer/surfel_normalize.comp"))) {
    if (surfels.empty()) throw Error("surfel splatting: no surfels");
    for (const Surfel& s : surfels)
        if (!(s.radius > 0) || !std::isfinite(s.radius))
            throw Error("surfel splatting: a surfel's radius is not positive");
    m_surfels = gpu::Buffer(surfels.size_bytes(), surfels.data());
}

void SurfelSplatting::draw(GLuint fbo, GLuint depth, const GLuint (&targets)[5], int width,
                           int height, const glm::mat4& view, const glm::mat4& projection) {
    if (m_normalWeight.width() != width || m_normalWeight.height() != height) {
        m_normalWeight = gpu::Texture2D(GL_RGBA32F, width, height);
        m_albedoDepth = gpu::Texture2D(GL_RGBA32F, width, height);
        glNamedFramebufferTexture(m_fbo.id(), GL_COLOR_ATTACHMENT0, m_normalWeight.id(), 0);
        glNamedFramebufferTexture(m_fbo.id(), GL_COLOR_ATTACHMENT1, m_albedoDepth.id(), 0);
        const GLenum buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
        glNamedFramebufferDrawBuffers(m_fbo.id(), 2, buffers);
        m_attachedDepth = 0;
    }
    if (m_attachedDepth != depth) {
        glNamedFramebufferTexture(m_fbo.id(), GL_DEPTH_ATTACHMENT, depth, 0);
        m_attachedDepth = depth;
    }
    glBindVertexArray(m_vao.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, m_surfels.id());
    glEnable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    // 1. Visibility: the nearest splat's depth, pushed back, into the meshes' depth.
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glViewport(0, 0, width, height);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
    glUseProgram(m_visibility.id());
    m_visibility.set("uView", view);
    m_visibility.set("uProjection", projection);
    m_visibility.set("uViewport", glm::vec2(width, height));
    glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(m_count));
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    // 2. Accumulation: every splat in front of that depth, weighted, added up.
    glBindFramebuffer(GL_FRAMEBUFFER, m_fbo.id());
    const float zero[4] = {0, 0, 0, 0};
    glClearNamedFramebufferfv(m_fbo.id(), GL_COLOR, 0, zero);
    glClearNamedFramebufferfv(m_fbo.id(), GL_COLOR, 1, zero);
    glDepthMask(GL_FALSE);
    glDepthFunc(GL_LEQUAL);
    glEnable(GL_BLEND);
    glBlendFunc(GL_ONE, GL_ONE);
    glUseProgram(m_accumulate.id());
    m_accumulate.set("uView", view);
    m_accumulate.set("uProjection", projection);
    m_accumulate.set("uViewport", glm::vec2(width, height));
    glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(m_count));
    glDisable(GL_BLEND);
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glBindVertexArray(0);
    glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_FRAMEBUFFER_BARRIER_BIT);
    // 3. Normalisation into the G-buffer.
    glUseProgram(m_normalize.id());
    m_normalize.set("uMaterialParams", glm::vec4(0.0f, m_roughness, 0.5f, 0.0f));
    glBindTextureUnit(0, m_normalWeight.id());
    glBindTextureUnit(1, m_albedoDepth.id());
    const GLenum formats[5] = {GL_RG16_SNORM, GL_RGBA16F, GL_RGBA8, GL_RGBA16F, GL_R32F};
    for (GLuint i = 0; i < 5; ++i)
        glBindImageTexture(i, targets[i], 0, GL_FALSE, 0, GL_WRITE_ONLY, formats[i]);
    gpu::dispatch2D(m_normalize, width, height);
    glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
}

} // namespace chiaro::render
