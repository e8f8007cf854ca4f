#include "chiaro/render/passes/shadow/shadow_pass.h"

#include "chiaro/core/error.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace chiaro::render {

ShadowPass::ShadowPass(int size)
    : m_size(size), m_map(GL_DEPTH_COMPONENT32F, size, size),
      m_program(gpu::Program::graphics(gpu::loadShader("passes/shadow/shadow.vert"),
                                       gpu::loadShader("passes/shadow/empty.frag"))) {
    glTextureParameteri(m_map.id(), GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTextureParameteri(m_map.id(), GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    glNamedFramebufferTexture(m_fbo.id(), GL_DEPTH_ATTACHMENT, m_map.id(), 0);
    glNamedFramebufferDrawBuffer(m_fbo.id(), GL_NONE);
    if (glCheckNamedFramebufferStatus(m_fbo.id(), GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw Error("shadow map: framebuffer incomplete");
}

ShadowPass::ShadowPass(int size, std::span<const DrawItem> items, glm::vec3 direction,
                       glm::vec3 centre, float radius)
    : ShadowPass(size) {
    m_items = items;
    m_direction = direction;
    m_centre = centre;
    m_radius = radius;
}

void ShadowPass::declare(PassBuilder& b) {
    b.publishTexture("shadow.map", m_map);
}

void ShadowPass::execute(const PassContext&) {
    if (m_ready) return;
    run(m_items, m_direction, m_centre, m_radius);
    m_ready = true;
}

void ShadowPass::run(std::span<const DrawItem> items, glm::vec3 direction, glm::vec3 centre,
                     float radius) {
    const glm::vec3 d = glm::normalize(direction);
    const glm::vec3 up = std::abs(d.y) > 0.99f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    const glm::mat4 view = glm::lookAt(centre - d * (2.0f * radius), centre, up);
    const glm::mat4 proj =
        glm::ortho(-radius, radius, -radius, radius, radius * 0.5f, radius * 3.5f);
    m_viewProjection = proj * view;
    m_texelWorld = 2.0f * radius / float(m_size);
    glBindFramebuffer(GL_FRAMEBUFFER, m_fbo.id());
    glViewport(0, 0, m_size, m_size);
    const float one = 1.0f;
    glClearNamedFramebufferfv(m_fbo.id(), GL_DEPTH, 0, &one);
    glEnable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    // Slope-scaled depth bias: a surface the sun grazes changes depth by several texels
    // across one texel, more than the lighting pass's normal offset covers with its 3×3
    // PCF footprint (acne in bands across a large floor under a low sun).
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(2.0f, 2.0f);
    glUseProgram(m_program.id());
    m_program.set("uLightViewProjection", m_viewProjection);
    for (const DrawItem& item : items) {
        if (!item.mesh) continue;
        m_program.set("uModel", item.model);
        item.mesh->draw();
    }
    glDisable(GL_POLYGON_OFFSET_FILL);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

} // namespace chiaro::render
