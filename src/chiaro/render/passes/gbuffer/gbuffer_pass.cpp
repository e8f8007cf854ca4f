#include "chiaro/render/passes/gbuffer/gbuffer_pass.h"

#include "chiaro/core/error.h"

#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

namespace chiaro::render {

GBuffer::GBuffer(int width, int height)
    : depth(GL_DEPTH_COMPONENT32F, width, height), normal(GL_RG16_SNORM, width, height),
      baseColor(GL_RGBA16F, width, height), material(GL_RGBA8, width, height),
      emissive(GL_RGBA16F, width, height), viewDepth(GL_R32F, width, height), m_width(width),
      m_height(height) {
    const GLuint fbo = m_fbo.id();
    glNamedFramebufferTexture(fbo, GL_DEPTH_ATTACHMENT, depth.id(), 0);
    glNamedFramebufferTexture(fbo, GL_COLOR_ATTACHMENT0, normal.id(), 0);
    glNamedFramebufferTexture(fbo, GL_COLOR_ATTACHMENT1, baseColor.id(), 0);
    glNamedFramebufferTexture(fbo, GL_COLOR_ATTACHMENT2, material.id(), 0);
    glNamedFramebufferTexture(fbo, GL_COLOR_ATTACHMENT3, emissive.id(), 0);
    glNamedFramebufferTexture(fbo, GL_COLOR_ATTACHMENT4, viewDepth.id(), 0);
    const GLenum buffers[5] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2,
                               GL_COLOR_ATTACHMENT3, GL_COLOR_ATTACHMENT4};
    glNamedFramebufferDrawBuffers(fbo, 5, buffers);
    if (glCheckNamedFramebufferStatus(fbo, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw Error("G-buffer: framebuffer incomplete");
}

GBufferPass::GBufferPass()
    : m_program(gpu::Program::graphics(gpu::loadShader("passes/gbuffer/gbuffer.vert"),
                                       gpu::loadShader("passes/gbuffer/gbuffer.frag"))) {}

void GBufferPass::run(const GBuffer& target, std::span<const DrawItem> items, const glm::mat4& view,
                      const glm::mat4& projection) const {
    const GLuint fbo = target.framebuffer().id();
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glViewport(0, 0, target.width(), target.height());
    const float zero[4] = {0, 0, 0, 0};
    for (int i = 0; i < 5; ++i) glClearNamedFramebufferfv(fbo, GL_COLOR, i, zero);
    const float one = 1.0f;
    glClearNamedFramebufferfv(fbo, GL_DEPTH, 0, &one);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE); // surfaces are two-sided
    const gpu::Program& p = m_program;
    glUseProgram(p.id());
    p.set("uView", view);
    p.set("uProjection", projection);
    for (const DrawItem& item : items) {
        if (!item.mesh) continue;
        const glm::mat3 normalToView = glm::transpose(glm::inverse(glm::mat3(view * item.model)));
        p.set("uModel", item.model);
        glProgramUniformMatrix3fv(p.id(), p.uniform("uNormalToView"), 1, GL_FALSE,
                                  &normalToView[0][0]);
        const Material& m = item.material;
        p.set("uBaseColor", m.baseColor);
        p.set("uMetallic", m.metallic);
        p.set("uRoughness", m.roughness);
        p.set("uSpecular", m.specular);
        p.set("uShadingModel", m.shadingModel);
        p.set("uEmissive", m.emissive);
        p.set("uNormalScale", m.normalScale);
        p.set("uOcclusionStrength", m.occlusionStrength);
        static const char* kHas[kTextureSlots] = {"uHasBaseColorTex", "uHasMetallicRoughnessTex",
                                                  "uHasNormalTex", "uHasEmissiveTex",
                                                  "uHasOcclusionTex"};
        for (int t = 0; t < kTextureSlots; ++t) {
            p.set(kHas[t], item.textures[t] ? 1 : 0);
            glBindTextureUnit(GLuint(t), item.textures[t] ? item.textures[t]->id() : 0);
        }
        item.mesh->draw();
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

} // namespace chiaro::render
