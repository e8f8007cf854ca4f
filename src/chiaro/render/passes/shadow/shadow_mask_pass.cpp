#include "chiaro/render/passes/shadow/shadow_mask_pass.h"

#include "chiaro/core/error.h"

#include <glm/matrix.hpp>

namespace chiaro::render {

ShadowMaskPass::ShadowMaskPass(const ShadowMapsPass& maps)
    : m_maps(maps),
      m_program(gpu::Program::compute(gpu::loadShader("passes/shadow/shadow_mask.comp"))),
      m_block(sizeof(ShadowMaskBlock)), m_raw(GL_NEAREST, GL_CLAMP_TO_EDGE) {}

void ShadowMaskPass::declare(PassBuilder& b) {
    m_depth = b.read(kGBufferNames[kGBufferDepth]);
    m_normal = b.read(kGBufferNames[kGBufferNormal]);
    m_atlas = b.read("shadow.atlas");
    m_views = b.read("shadow.views");
    m_lights = b.read("shadow.lights");
    m_mask0 = b.createTexture("shadow.mask", {GL_RGBA8, Extent::Padded});
    m_mask1 = m_maps.plan().lights.size() > 4
                  ? b.createTexture("shadow.mask1", {GL_RGBA8, Extent::Padded})
                  : ResourceId{};
}

void ShadowMaskPass::execute(const PassContext& ctx) {
    run(ctx.texture(m_depth), ctx.texture(m_normal), ctx.frame().view, ctx.frame().projection,
        ctx.texture(m_mask0), m_mask1.valid() ? &ctx.texture(m_mask1) : nullptr,
        ctx.frameSize().guardBand);
}

void ShadowMaskPass::run(const gpu::Texture2D& depth, const gpu::Texture2D& normal,
                         const glm::mat4& view, const glm::mat4& projection,
                         const gpu::Texture2D& mask0, const gpu::Texture2D* mask1, int guardBand) {
    const ShadowSettings& s = m_maps.settings();
    const int lights = int(m_maps.plan().lights.size());
    if (lights > 4 && !mask1) throw Error("shadow mask: more than 4 lights need a second mask");
    ShadowMaskBlock block{};
    glsl::ShadowMaskParams& p = block.params;
    p.invProjection = glm::inverse(projection);
    p.viewToWorld = glm::inverse(view);
    p.projection = projection;
    p.counts = glm::ivec4(lights, int(s.filter), guardBand, lights > 4 ? 1 : 0);
    p.filtering = glm::vec4(s.pcfRadius, s.cascadeBlend, 1.0f / float(s.atlasSize), 0.0f);
    // Thickness: an occluder seen in the depth buffer is taken as deep as the march is long.
    p.contact = glm::vec4(s.contactLength, s.contactLength, 12.0f, 0.0f);
    m_block.upload(&block, sizeof(block));
    glBindBufferBase(GL_UNIFORM_BUFFER, 0, m_block.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, m_maps.viewsBuffer().id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, m_maps.lightsBuffer().id());
    const GLuint textures[4] = {depth.id(), normal.id(), m_maps.atlas().id(), m_maps.atlas().id()};
    glBindTextures(0, 4, textures);
    glBindSampler(3, m_raw.id());
    glBindImageTexture(0, mask0.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA8);
    glBindImageTexture(1, (mask1 ? *mask1 : mask0).id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA8);
    gpu::dispatch2D(m_program, depth.width(), depth.height());
    glBindSampler(3, 0);
    glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
}

} // namespace chiaro::render
