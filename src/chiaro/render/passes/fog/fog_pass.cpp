#include "chiaro/render/passes/fog/fog_pass.h"

#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/render/passes/environment/environment_pass.h"
#include "chiaro/render/passes/gbuffer/gbuffer_pass.h"

#include <algorithm>
#include <cmath>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <glm/trigonometric.hpp>

namespace chiaro::render {

namespace {
// This frame's weight in the history: about the last 8 frames' samples averaged.
constexpr float kTemporalWeight = 0.125f;
} // namespace

void FogSettings::validate() const {
    if (!(std::isfinite(density) && density >= 0 && density <= 100))
        throw ParameterError("fog density", "must be finite, within 0..100 per metre");
    if (!(albedo >= 0 && albedo <= 1)) throw ParameterError("fog albedo", "must be within 0..1");
    if (!(std::abs(anisotropy) <= 0.95f))
        throw ParameterError("fog anisotropy", "must be within -0.95..0.95");
    if (!std::isfinite(heightY0)) throw ParameterError("fog height", "must be finite");
    if (!(std::isfinite(heightFalloff) && heightFalloff >= 0 && heightFalloff <= 100))
        throw ParameterError("fog height falloff", "must be within 0..100 per metre");
    if (gridX < 0 || gridY < 0 || gridX > 512 || gridY > 512 || gridZ < 2 || gridZ > 256 ||
        double(std::max(gridX, 1)) * std::max(gridY, 1) * gridZ > double(1 << 24))
        throw ParameterError("fog grid",
                             "must be within 512x512x256 (0: auto across) and 2^24 froxels");
    if (!(std::isfinite(near) && near > 0 && std::isfinite(far) && far >= 0 &&
          (far == 0 || far > near)))
        throw ParameterError("fog range", "needs 0 < near < far (far 0: the scene's)");
}

FogPass::FogPass(const FogSettings& settings, std::span<const Light> lights,
                 const ShadowMapsPass* maps, const EnvironmentPass* environment, glm::vec3 ambient,
                 glm::vec3 sceneCentre, float sceneRadius)
    : m_settings((settings.validate(), settings)), m_lights(lights), m_maps(maps),
      m_environment(environment), m_ambient(ambient), m_sceneCentre(sceneCentre),
      m_sceneRadius(sceneRadius),
      m_inject(gpu::Program::compute(gpu::loadShader("passes/fog/fog_inject.comp"))),
      m_temporal(gpu::Program::compute(gpu::loadShader("passes/fog/fog_temporal.comp"))),
      m_integrate(gpu::Program::compute(gpu::loadShader("passes/fog/fog_integrate.comp"))),
      m_block(sizeof(FogBlock)),
      m_lightsBuffer(std::max<std::size_t>(lights.size(), 1) * sizeof(glsl::FogLightGpu)),
      m_dummy(sizeof(glm::vec4) * 16) {}

void FogPass::setLights(std::span<const Light> lights) {
    if (lights.size() != m_lights.size()) throw Error("fog: the light count changed");
    m_lights = lights;
}

void FogPass::allocate(int width, int height) {
    const glm::ivec3 grid(m_settings.gridX > 0 ? m_settings.gridX : (width + 7) / 8,
                          m_settings.gridY > 0 ? m_settings.gridY : (height + 7) / 8,
                          m_settings.gridZ);
    if (grid == m_grid) return;
    m_grid = grid;
    m_medium = gpu::Texture3D(GL_RGBA32F, grid.x, grid.y, grid.z);
    for (gpu::Texture3D& h : m_history) h = gpu::Texture3D(GL_RGBA32F, grid.x, grid.y, grid.z);
    m_hasHistory = false;
    m_integrated = gpu::Texture3D(GL_RGBA32F, grid.x, grid.y, grid.z);
}

void FogPass::declare(PassBuilder& b) {
    m_viewDepth = b.read(kGBufferNames[kGBufferViewDepth]);
    if (m_maps) {
        b.read("shadow.atlas");
        b.read("shadow.views");
        b.read("shadow.lights");
    }
    b.publishBuffer("fog.params", m_block);
    allocate(b.frameSize().paddedWidth(), b.frameSize().paddedHeight());
}

void FogPass::execute(const PassContext& ctx) {
    run(ctx.frame(), ctx.frameSize().paddedWidth(), ctx.frameSize().paddedHeight(),
        ctx.texture(m_viewDepth));
}

void FogPass::run(const FrameContext& frame, int width, int height,
                  const gpu::Texture2D& viewDepth) {
    allocate(width, height); // a no-op in a graph (sized when it was compiled)
    // Slicing: out to the scene's far side (or the setting), within the frame's far plane.
    const float sceneFar = glm::length(frame.camera.eye - m_sceneCentre) + m_sceneRadius;
    m_far = std::min(m_settings.far > 0 ? m_settings.far : sceneFar, frame.zFar);
    m_near = std::min(m_settings.near, 0.5f * m_far);
    FogBlock block{};
    glsl::FogParams& p = block.params;
    p.viewToWorld = glm::inverse(frame.view);
    p.medium = glm::vec4(m_settings.density, m_settings.albedo, m_settings.anisotropy,
                         m_settings.heightY0);
    p.slicing = glm::vec4(m_near, m_far, m_settings.heightFalloff,
                          m_settings.shadows && m_maps ? 1.0f : 0.0f);
    p.ndcToView = glm::vec4(1.0f / frame.projection[0][0], 1.0f / frame.projection[1][1], 0, 0);
    glm::vec3 ambient = m_ambient;
    if (m_environment) {
        // The environment's mean radiance: its irradiance's band 0 (a uniform radiance L
        // gives E = π L everywhere), Y00 = 1 / (2 √π).
        const glm::vec4 e0 = m_environment->sh9().irradianceCoefficients()[0];
        ambient = glm::vec3(e0) * (0.28209479f / 3.14159265f);
    }
    p.ambient = glm::vec4(ambient, 0);
    // Temporal: with a history, this frame's sample points shift through the froxels along
    // the R3 sequence (Roberts 2018: 3-D low discrepancy); without one, the middles.
    const bool history = m_settings.temporal && m_hasHistory && !frame.cut;
    const glm::mat4 worldToClip = frame.projection * frame.view;
    if (history) {
        const glm::dvec3 r3(0.8191725133961645, 0.6710436067037893, 0.5497004779019703);
        p.jitter = glm::vec4(glm::vec3(glm::fract(r3 * double(frame.index))), 0);
    }
    p.previousWorldToClip = history ? m_previousWorldToClip : worldToClip;
    p.temporal = glm::vec4(history ? 1.0f : 0.0f, kTemporalWeight, m_previousNear, m_previousFar);
    m_previousWorldToClip = worldToClip;
    m_previousNear = m_near;
    m_previousFar = m_far;
    m_packed.clear();
    for (std::size_t i = 0; i < m_lights.size(); ++i) {
        const Light& l = m_lights[i];
        glsl::FogLightGpu g;
        const float type = l.type == Light::Type::Point  ? 0.0f
                           : l.type == Light::Type::Spot ? 1.0f
                                                         : 2.0f;
        g.positionRange = glm::vec4(l.position, l.range);
        g.directionType = glm::vec4(
            l.type == Light::Type::Point ? glm::vec3(0, -1, 0) : glm::normalize(l.direction), type);
        g.colorIntensity = glm::vec4(l.unitColour(), l.intensity);
        int shadow = -1;
        if (m_maps)
            for (std::size_t k = 0; k < m_maps->plan().lights.size(); ++k)
                if (m_maps->plan().lights[k].light == int(i)) shadow = int(k);
        g.spot = glm::vec4(std::cos(glm::radians(l.innerConeDegrees)),
                           std::cos(glm::radians(l.outerConeDegrees)), float(shadow), 0);
        m_packed.push_back(g);
    }
    p.grid = glm::ivec4(m_grid, int(m_packed.size()));
    m_block.upload(&block, sizeof(block));
    if (!m_packed.empty())
        m_lightsBuffer.upload(m_packed.data(), m_packed.size() * sizeof(glsl::FogLightGpu));

    glBindBufferBase(GL_UNIFORM_BUFFER, 0, m_block.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0,
                     m_maps ? m_maps->viewsBuffer().id() : m_dummy.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1,
                     m_maps ? m_maps->lightsBuffer().id() : m_dummy.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, m_lightsBuffer.id());
    if (m_maps) glBindTextureUnit(2, m_maps->atlas().id());
    glBindTextureUnit(3, viewDepth.id());
    glBindImageTexture(0, m_medium.id(), 0, GL_TRUE, 0, GL_WRITE_ONLY, GL_RGBA32F);
    glUseProgram(m_inject.id());
    glDispatchCompute(GLuint((m_grid.x + 3) / 4), GLuint((m_grid.y + 3) / 4),
                      GLuint((m_grid.z + 3) / 4));
    glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT);
    const int next = 1 - m_latest;
    glBindTextureUnit(0, m_medium.id());
    glBindTextureUnit(1, m_history[m_latest].id());
    glBindImageTexture(0, m_history[next].id(), 0, GL_TRUE, 0, GL_WRITE_ONLY, GL_RGBA32F);
    glUseProgram(m_temporal.id());
    glDispatchCompute(GLuint((m_grid.x + 3) / 4), GLuint((m_grid.y + 3) / 4),
                      GLuint((m_grid.z + 3) / 4));
    glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT);
    m_latest = next;
    m_hasHistory = true;
    glBindTextureUnit(0, m_history[m_latest].id());
    glBindImageTexture(0, m_integrated.id(), 0, GL_TRUE, 0, GL_WRITE_ONLY, GL_RGBA32F);
    glUseProgram(m_integrate.id());
    glDispatchCompute(GLuint((m_grid.x + 7) / 8), GLuint((m_grid.y + 7) / 8), 1);
    glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
}

} // namespace chiaro::render
