#include "chiaro/render/deferred.h"

#include "chiaro/core/color.h"
#include "chiaro/core/error.h"

#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>
#include <glm/trigonometric.hpp>
#include <vector>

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
    : m_program(gpu::Program::graphics(gpu::loadShader("render/gbuffer.vert"),
                                       gpu::loadShader("render/gbuffer.frag"))) {}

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

namespace {
struct GpuLight {
    glm::vec4 positionRange, directionType, colorIntensity, spot;
};
} // namespace

namespace {
const char* imageFormatName(GLenum f) {
    switch (f) {
    case GL_RGBA16F:
        return "rgba16f";
    case GL_RGBA32F:
        return "rgba32f";
    case GL_R11F_G11F_B10F:
        return "r11f_g11f_b10f";
    default:
        throw Error("deferred lighting: the HDR target must be RGBA16F, RGBA32F or R11F_G11F_B10F");
    }
}
} // namespace

DeferredLightingPass::DeferredLightingPass(GLenum outFormat)
    : m_format(outFormat),
      m_program(gpu::Program::compute(
          gpu::loadShader("render/deferred_lighting.comp",
                          {std::string("CHIARO_HDR_FORMAT ") + imageFormatName(outFormat)}))) {}

void DeferredLightingPass::run(const GBuffer& g, const gpu::Texture2D& ao,
                               std::span<const Light> lights, const glm::mat4& view,
                               const glm::mat4& projection, const gpu::Texture2D& out,
                               const Params& params) {
    const int guard = params.guardBand;
    if (out.width() != g.width() - 2 * guard || out.height() != g.height() - 2 * guard ||
        out.format() != m_format)
        throw Error("deferred lighting: the output must have the G-buffer's size less the guard "
                    "band, and the pass's format");
    if (ao.width() != 1 && (ao.width() != g.width() || ao.height() != g.height()))
        throw Error("deferred lighting: the AO texture must have the G-buffer's size (or be 1×1)");
    std::vector<GpuLight> packed;
    packed.reserve(lights.size());
    const glm::mat3 rot(view);
    for (std::size_t i = 0; i < lights.size(); ++i) {
        const Light& l = lights[i];
        l.validate(fmt::format("light {}", i));
        const float lum = luminance(l.colour);
        const glm::vec3 colour = lum > 0 ? l.colour / lum : glm::vec3(0.0f);
        const float type = l.type == Light::Type::Point  ? 0.0f
                           : l.type == Light::Type::Spot ? 1.0f
                                                         : 2.0f;
        const glm::vec3 dir =
            l.type == Light::Type::Point ? glm::vec3(0, 0, -1) : glm::normalize(rot * l.direction);
        packed.push_back({glm::vec4(glm::vec3(view * glm::vec4(l.position, 1.0f)), l.range),
                          glm::vec4(dir, type), glm::vec4(colour, l.intensity),
                          glm::vec4(std::cos(glm::radians(l.innerConeDegrees)),
                                    std::cos(glm::radians(l.outerConeDegrees)), 0, 0)});
    }
    if (packed.size() > m_capacity || !m_lights) { // grows, never shrinks: no per-frame allocation
        m_capacity = std::max<std::size_t>(packed.size(), 16);
        m_lights = gpu::Buffer(m_capacity * sizeof(GpuLight));
    }
    if (!packed.empty()) m_lights.upload(packed.data(), packed.size() * sizeof(GpuLight));
    const gpu::Program& p = m_program;
    p.set("uLightCount", int(packed.size()));
    p.set("uCulling", params.tiledCulling ? 1 : 0);
    p.set("uInvProjection", glm::inverse(projection));
    p.set("uAmbient", params.ambient);
    p.set("uAmbientGround", params.groundAmbient.value_or(params.ambient));
    p.set("uUpView", glm::normalize(rot * params.up));
    p.set("uBentScale", params.bentNormals ? std::max(params.bentScale, 1) : 0);
    p.set("uAmbientSpecular", params.ambientSpecular ? 1 : 0);
    if (params.bentNormals) glBindTextureUnit(7, params.bentNormals->id());
    p.set("uBackground", params.background);
    p.set("uGuard", glm::ivec2(guard));
    p.set("uMultiBounce", params.multiBounce ? 1 : 0);
    if (params.shadow && params.shadowLight >= 0 &&
        std::size_t(params.shadowLight) < lights.size()) {
        const ShadowPass& sh = *params.shadow;
        p.set("uShadowLight", params.shadowLight);
        p.set("uViewToShadow", sh.lightViewProjection() * glm::inverse(view));
        p.set("uShadowNormalOffset", 1.5f * sh.texelWorld());
        p.set("uShadowTexel", 1.0f / float(sh.size()));
        glBindTextureUnit(6, sh.map().id());
    } else {
        p.set("uShadowLight", -1);
    }
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, m_lights.id());
    const GLuint textures[6] = {g.depth.id(),    g.normal.id(),   g.baseColor.id(),
                                g.material.id(), g.emissive.id(), ao.id()};
    glBindTextures(0, 6, textures);
    glBindImageTexture(0, out.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, m_format);
    gpu::dispatch2D(p, out.width(), out.height());
    glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT |
                    GL_TEXTURE_UPDATE_BARRIER_BIT);
}

ShadowPass::ShadowPass(int size)
    : m_size(size), m_map(GL_DEPTH_COMPONENT32F, size, size),
      m_program(gpu::Program::graphics(gpu::loadShader("render/shadow.vert"),
                                       gpu::loadShader("render/empty.frag"))) {
    glTextureParameteri(m_map.id(), GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTextureParameteri(m_map.id(), GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    glNamedFramebufferTexture(m_fbo.id(), GL_DEPTH_ATTACHMENT, m_map.id(), 0);
    glNamedFramebufferDrawBuffer(m_fbo.id(), GL_NONE);
    if (glCheckNamedFramebufferStatus(m_fbo.id(), GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw Error("shadow map: framebuffer incomplete");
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
    glUseProgram(m_program.id());
    m_program.set("uLightViewProjection", m_viewProjection);
    for (const DrawItem& item : items) {
        if (!item.mesh) continue;
        m_program.set("uModel", item.model);
        item.mesh->draw();
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

gpu::Texture2D whiteAoTexture() {
    gpu::Texture2D t(GL_R8, 1, 1);
    const std::uint8_t one = 255;
    glTextureSubImage2D(t.id(), 0, 0, 0, 1, 1, GL_RED, GL_UNSIGNED_BYTE, &one);
    return t;
}

} // namespace chiaro::render
