#include "chiaro/render/passes/lighting/lighting_pass.h"

#include "chiaro/core/color.h"
#include "chiaro/core/error.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>
#include <glm/trigonometric.hpp>

namespace chiaro::render {

DeferredLightingPass::DeferredLightingPass(const HdrTarget& target)
    : m_target(target), m_program(gpu::Program::compute(gpu::loadShader(
                            "passes/lighting/deferred_lighting.comp", target.defines()))),
      m_hdrBlock(target.block(1.0f).size() * sizeof(std::uint32_t)),
      m_preExpose(gpu::Program::compute(gpu::loadShader("passes/lighting/pre_expose.comp"))),
      m_block(sizeof(LightingBlock)) {
    const std::vector<std::uint32_t> block = target.block(1.0f);
    m_hdrBlock.upload(block.data(), block.size() * sizeof(std::uint32_t)); // 1 until set
}

DeferredLightingPass::DeferredLightingPass(const HdrTarget& target, std::span<const Light> lights,
                                           const Params& params, const Inputs& inputs)
    : DeferredLightingPass(target) {
    m_sceneLights = lights;
    m_params = params;
    m_inputs = inputs;
    m_white = whiteAoTexture();
}

void DeferredLightingPass::declare(PassBuilder& b) {
    // Every target but the linear view depth (screen-space AO's).
    for (int i = kGBufferDepth; i <= kGBufferEmissive; ++i)
        m_gbuffer[std::size_t(i)] = b.read(kGBufferNames[i]);
    m_ao = m_inputs.ao ? b.read("ao") : ResourceId{};
    m_bent = m_inputs.bentNormals ? b.read("ao.bentNormals") : ResourceId{};
    const bool shadows = m_inputs.shadows && !m_inputs.shadows->plan().lights.empty();
    m_shadowMask[0] = shadows ? b.read("shadow.mask") : ResourceId{};
    m_shadowMask[1] = shadows && m_inputs.shadows->plan().lights.size() > 4 ? b.read("shadow.mask1")
                                                                            : ResourceId{};
    m_dfg = m_inputs.environment ? b.read("env.dfg") : ResourceId{};
    m_fog = m_inputs.fog ? b.read("fog.params") : ResourceId{};
    m_clouds = m_inputs.clouds ? b.read("clouds.params") : ResourceId{};
    m_volume = m_inputs.volume ? b.read("volume.params") : ResourceId{};
    m_out =
        b.createTexture("hdr", {m_target.textureFormat(), Extent::Output}, Lifetime::Persistent);
    m_blockResource =
        m_target.needsBlock() ? b.publishBuffer("hdr.block", m_hdrBlock) : ResourceId{};
}

void DeferredLightingPass::setPreExposure(std::optional<float> value) {
    if (value && !(std::isfinite(*value) && *value > 0))
        throw Error("deferred lighting: the pre-exposure must be finite and positive");
    m_fixedPreExposure = value;
}

void DeferredLightingPass::setPreExposureSources(const gpu::Buffer* adaptationState,
                                                 const gpu::Buffer* luminanceResult) {
    m_adaptationSource = adaptationState;
    m_luminanceSource = luminanceResult;
}

float DeferredLightingPass::preExposure() const {
    if (!m_target.preExposed) return 1.0f;
    float p = 1.0f;
    m_hdrBlock.download(&p, sizeof(p));
    return p;
}

void DeferredLightingPass::execute(const PassContext& ctx) {
    if (m_target.preExposed) {
        if (m_fixedPreExposure)
            m_hdrBlock.upload(&*m_fixedPreExposure, sizeof(float));
        else if (m_adaptationSource && m_luminanceSource) {
            // From the previous frame's results, on the GPU: no frame waits for a read-back.
            glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, m_luminanceSource->id());
            glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, m_adaptationSource->id());
            glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kHdrTargetBlockBinding, m_hdrBlock.id());
            glUseProgram(m_preExpose.id());
            m_preExpose.set("uTop", m_target.preExposureTop());
            m_preExpose.set("uFloor", m_target.preExposureFloor());
            glDispatchCompute(1, 1, 1);
            // For the shaders that read it and for read-backs and uploads of the buffer.
            glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
        }
    }
    const GBufferView g = GBufferPass::view(ctx, m_gbuffer);
    Params p = m_params;
    p.bentNormals = m_bent.valid() ? &ctx.texture(m_bent) : nullptr;
    for (int i = 0; i < 2; ++i)
        p.shadowMask[i] = m_shadowMask[i].valid() ? &ctx.texture(m_shadowMask[i]) : nullptr;
    p.shadowPlan = m_inputs.shadows ? &m_inputs.shadows->plan() : nullptr;
    p.fog = m_inputs.fog;
    p.clouds = m_inputs.clouds;
    p.volume = m_inputs.volume;
    p.environment = m_inputs.environment;
    p.guardBand = ctx.frameSize().guardBand;
    run(g, m_ao.valid() ? ctx.texture(m_ao) : m_white, m_sceneLights, ctx.frame().view,
        ctx.frame().projection, ctx.texture(m_out), p);
}

void DeferredLightingPass::run(const GBufferView& g, const gpu::Texture2D& ao,
                               std::span<const Light> lights, const glm::mat4& view,
                               const glm::mat4& projection, const gpu::Texture2D& out,
                               const Params& params) {
    const int guard = params.guardBand;
    if (out.width() != g.width() - 2 * guard || out.height() != g.height() - 2 * guard ||
        out.format() != m_target.textureFormat())
        throw Error("deferred lighting: the output must have the G-buffer's size less the guard "
                    "band, and the pass's format");
    if (ao.width() != 1 && (ao.width() != g.width() || ao.height() != g.height()))
        throw Error("deferred lighting: the AO texture must have the G-buffer's size (or be 1×1)");
    m_packed.clear();
    const glm::mat3 rot(view);
    for (std::size_t i = 0; i < lights.size(); ++i) {
        const Light& l = lights[i];
        l.validate(fmt::format("light {}", i));
        const glm::vec3 colour = l.unitColour();
        const float type = l.type == Light::Type::Point  ? 0.0f
                           : l.type == Light::Type::Spot ? 1.0f
                                                         : 2.0f;
        const glm::vec3 dir =
            l.type == Light::Type::Point ? glm::vec3(0, 0, -1) : glm::normalize(rot * l.direction);
        // The `Light` struct of deferred_lighting.comp: position & range, direction & type,
        // colour & intensity, cosines of the cone.
        m_packed.push_back(glm::vec4(glm::vec3(view * glm::vec4(l.position, 1.0f)), l.range));
        m_packed.push_back(glm::vec4(dir, type));
        m_packed.push_back(glm::vec4(colour, l.intensity));
        const int channel =
            params.shadowMask[0] && params.shadowPlan ? params.shadowPlan->channelOf(int(i)) : -1;
        if (channel >= 4 && !params.shadowMask[1])
            throw Error("deferred lighting: a light in the second shadow mask, which is missing");
        m_packed.push_back(glm::vec4(std::cos(glm::radians(l.innerConeDegrees)),
                                     std::cos(glm::radians(l.outerConeDegrees)), float(channel),
                                     0));
    }
    const std::size_t count = m_packed.size() / 4;
    if (count > m_capacity || !m_lights) { // grows, never shrinks: no per-frame allocation
        m_capacity = std::max<std::size_t>(count, 16);
        m_lights = gpu::Buffer(m_capacity * 4 * sizeof(glm::vec4));
    }
    if (count) m_lights.upload(m_packed.data(), m_packed.size() * sizeof(glm::vec4));
    LightingBlock block{};
    glsl::LightingParams& b = block.params;
    b.lightCount = int(count);
    b.culling = params.tiledCulling ? 1 : 0;
    b.invProjection = glm::inverse(projection);
    b.ambient = glm::vec4(params.ambient, 0.0f);
    b.ambientGround = glm::vec4(params.groundAmbient.value_or(params.ambient), 0.0f);
    b.upView = glm::vec4(glm::normalize(rot * params.up), 0.0f);
    b.bentScale = params.bentNormals ? std::max(params.bentScale, 1) : 0;
    b.ambientSpecular = params.ambientSpecular ? 1 : 0;
    if (params.bentNormals) glBindTextureUnit(7, params.bentNormals->id());
    b.background = glm::vec4(params.background, 0.0f);
    b.guard = glm::ivec2(guard);
    b.multiBounce = params.multiBounce ? 1 : 0;
    b.shadowMasks = 0;
    for (int i = 0; i < 2; ++i)
        if (params.shadowMask[i]) {
            const gpu::Texture2D& mask = *params.shadowMask[i];
            if (mask.width() != g.width() || mask.height() != g.height())
                throw Error("deferred lighting: the shadow mask must have the G-buffer's size");
            glBindTextureUnit(i == 0 ? 6 : 10, mask.id());
            b.shadowMasks = i + 1;
        }
    b.fog = 0;
    if (const FogPass* fog = params.fog) {
        b.fog = 1;
        b.fogSlices = fog->slices();
        b.fogNear = fog->near();
        b.fogFar = fog->far();
        b.fogGrid = glm::ivec2(fog->grid());
        glBindTextureUnit(11, fog->integrated().id());
    }
    b.clouds = 0;
    b.cloudSun = -1;
    if (const CloudPass* clouds = params.clouds) {
        b.clouds = 1;

        glBindTextureUnit(12, clouds->result().id());
        if (clouds->shadows() && clouds->sunLight() < int(lights.size())) {
            b.cloudSun = clouds->sunLight();
            b.cloudShadowFromView = clouds->worldToShadowMap() * glm::inverse(view);
            glBindTextureUnit(13, clouds->shadowMap().id());
        }
    }
    b.volume = 0;
    if (const VolumePass* volume = params.volume) {
        b.volume = 1;
        glBindTextureUnit(14, volume->result().id());
    }
    b.environment = 0;
    b.backgroundMode = 0;
    b.sunLuminance = glm::vec4(0.0f);
    b.sunDisc = glm::vec4(0.0f, 1.0f, 0.0f, 2.0f); // cos > 1: no disc
    if (const EnvironmentPass* env = params.environment) {
        // View space to the environment's: undo the view's rotation, then turn by -rotation
        // (the environment turned by +rotation about +Y is sampled at the direction turned back).
        const glm::mat3 toWorld = glm::transpose(rot);
        const float a = glm::radians(-params.environmentRotationDegrees);
        const glm::mat3 turn(glm::vec3(std::cos(a), 0, -std::sin(a)), glm::vec3(0, 1, 0),
                             glm::vec3(std::sin(a), 0, std::cos(a)));
        b.viewToEnv = glm::mat4(turn * toWorld);
        const auto sh = env->sh9().irradianceCoefficients();
        for (int i = 0; i < 9; ++i) b.sh[i] = sh[std::size_t(i)];
        b.environment = 1;
        b.envLevels = float(env->levels());
        if (params.backgroundRoughness) {
            b.backgroundMode = 1;
            b.backgroundLevel =
                std::clamp(*params.backgroundRoughness, 0.0f, 1.0f) * float(env->levels() - 1);
        }
        // The disc (environment space) at its luminance; the target clamps it to what it
        // holds (hdr_target.glsl: RGBA32F keeps the sun's ~1.6e9 cd/m², half floats 65504).
        b.sunDisc = glm::vec4(
            turn * glm::normalize(params.sunDirection),
            params.sunLuminance > 0 ? std::cos(glm::radians(params.sunRadiusDegrees)) : 2.0f);
        b.sunLuminance = glm::vec4(glm::vec3(params.sunLuminance), 0.0f);
        glBindTextureUnit(8, env->specular().id());
        glBindTextureUnit(9, env->dfg().id());
    }
    m_block.upload(&block, sizeof(block));
    glBindBufferBase(GL_UNIFORM_BUFFER, 0, m_block.id());
    const gpu::Program& p = m_program;
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, m_lights.id());
    const GLuint textures[6] = {g.depth->id(),    g.normal->id(),   g.baseColor->id(),
                                g.material->id(), g.emissive->id(), ao.id()};
    glBindTextures(0, 6, textures);
    if (m_target.needsBlock())
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kHdrTargetBlockBinding, m_hdrBlock.id());
    glBindImageTexture(0, out.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, m_target.textureFormat());
    gpu::dispatch2D(p, out.width(), out.height());
    glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT |
                    GL_TEXTURE_UPDATE_BARRIER_BIT);
}

gpu::Texture2D whiteAoTexture() {
    gpu::Texture2D t(GL_R8, 1, 1);
    const std::uint8_t one = 255;
    glTextureSubImage2D(t.id(), 0, 0, 0, 1, 1, GL_RED, GL_UNSIGNED_BYTE, &one);
    return t;
}

} // namespace chiaro::render
