#include "chiaro/render/passes/clouds/cloud_pass.h"

#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/render/passes/environment/environment_pass.h"
#include "chiaro/render/passes/gbuffer/gbuffer_pass.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace chiaro::render {

namespace {

constexpr int kBaseSize = 64, kDetailSize = 32, kWeatherSize = 256, kShadowSize = 256;
// This frame's weight in the history: about the last 5 frames' jitter averaged.
constexpr float kTemporalBlend = 0.2f;

bool finitePositive(float x) {
    return std::isfinite(x) && x > 0;
}

// Linear filtering that wraps: the noise tiles.
void wrapLinear(GLuint texture) {
    glTextureParameteri(texture, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTextureParameteri(texture, GL_TEXTURE_WRAP_T, GL_REPEAT);
    glTextureParameteri(texture, GL_TEXTURE_WRAP_R, GL_REPEAT);
    glTextureParameteri(texture, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(texture, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
}

// One cloud_noise.comp variant into `texture` (bound as a layered image for a 3-D one).
void generate(const std::vector<std::string>& defines, GLuint texture, bool layered, int cells,
              glm::ivec3 size) {
    const gpu::Program program =
        gpu::Program::compute(gpu::loadShader("passes/clouds/cloud_noise.comp", defines));
    glUseProgram(program.id());
    program.set("uBaseCells", cells);
    program.set("uSeed", 0x9e3779b9u);
    glBindImageTexture(0, texture, 0, layered ? GL_TRUE : GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA8);
    glDispatchCompute(GLuint((size.x + 7) / 8), GLuint((size.y + 7) / 8), GLuint(size.z));
    // Sampled next, and the weather map also read back (equaliseCoverage).
    glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_TEXTURE_UPDATE_BARRIER_BIT);
}

// The weather map's coverage field (R) replaced by its rank, so that it is uniform on 0..1:
// the coverage setting then says about what share of the sky is cloudy (clouds.glsl).
void equaliseCoverage(const gpu::Texture2D& weather) {
    const std::size_t n = std::size_t(weather.width()) * std::size_t(weather.height());
    std::vector<std::uint8_t> rgba(n * 4);
    glGetTextureImage(weather.id(), 0, GL_RGBA, GL_UNSIGNED_BYTE, GLsizei(rgba.size()),
                      rgba.data());
    std::vector<std::uint32_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = std::uint32_t(i);
    // Ties (256 values, 65536 texels) broken by a hash of the texel's index: a deterministic
    // order on any standard library, and no gradient in raster order across a plateau.
    const auto hash = [](std::uint32_t i) {
        i ^= i >> 16;
        i *= 0x7feb352du;
        i ^= i >> 15;
        i *= 0x846ca68bu;
        return i ^ (i >> 16);
    };
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
        return rgba[a * 4] != rgba[b * 4] ? rgba[a * 4] < rgba[b * 4] : hash(a) < hash(b);
    });
    for (std::size_t k = 0; k < n; ++k)
        rgba[std::size_t(order[k]) * 4] = std::uint8_t((k * 256) / n);
    glTextureSubImage2D(weather.id(), 0, 0, 0, weather.width(), weather.height(), GL_RGBA,
                        GL_UNSIGNED_BYTE, rgba.data());
}

} // namespace

void CloudSettings::validate() const {
    if (!(coverage >= 0 && coverage <= 1))
        throw ParameterError("clouds", "the coverage must be within 0..1");
    if (!(std::isfinite(density) && density >= 0 && density <= 10))
        throw ParameterError("cloud density", "must be finite, within 0..10 per metre");
    if (!(albedo >= 0 && albedo <= 1)) throw ParameterError("cloud albedo", "must be within 0..1");
    if (!(std::isfinite(bottom) && std::isfinite(top) && bottom >= 0 && bottom < top &&
          top <= 20000))
        throw ParameterError("cloud layer", "needs 0 <= bottom < top <= 20000 m");
    if (!std::isfinite(groundHeight)) throw ParameterError("cloud ground height", "must be finite");
    if (!(powder >= 0 && powder <= 1)) throw ParameterError("cloud powder", "must be within 0..1");
    if (!(detail >= 0 && detail <= 1)) throw ParameterError("cloud detail", "must be within 0..1");
    if (!(std::isfinite(wind.x) && std::isfinite(wind.y)))
        throw ParameterError("cloud wind", "must be finite");
    if (!(std::isfinite(offset.x) && std::isfinite(offset.y)))
        throw ParameterError("cloud offset", "must be finite");
    if (!(finitePositive(baseTile) && finitePositive(detailTile) && finitePositive(weatherTile)))
        throw ParameterError("cloud noise tiles", "must be finite and positive");
    if (steps < 8 || steps > 512 || lightSteps < 0 || lightSteps > 32 || octaves < 1 ||
        octaves > 8 || firstFrameMarches < 1 || firstFrameMarches > 16)
        throw ParameterError("cloud steps", "view steps 8..512, light steps 0..32, octaves 1..8, "
                                            "first-frame marches 1..16");
    if (downsample != 1 && downsample != 2 && downsample != 4)
        throw ParameterError("cloud downsample",
                             "must be 1, 2 or 4 (frame pixels per cloud texel)");
    if (!(finitePositive(maxDistance) && finitePositive(fadeDistance)))
        throw ParameterError("cloud distances", "must be finite and positive");
}

CloudPass::CloudPass(const CloudSettings& settings, std::span<const Light> lights,
                     const EnvironmentPass* environment, glm::vec3 ambientTop,
                     glm::vec3 ambientBottom, glm::vec3 sceneCentre, float sceneRadius)
    : m_settings((settings.validate(), settings)), m_lights(lights), m_environment(environment),
      m_ambientTop(ambientTop), m_ambientBottom(ambientBottom),
      m_march(gpu::Program::compute(gpu::loadShader("passes/clouds/cloud_march.comp"))),
      m_resolve(gpu::Program::compute(gpu::loadShader("passes/clouds/cloud_resolve.comp"))),
      m_shadowProgram(gpu::Program::compute(gpu::loadShader("passes/clouds/cloud_shadow.comp"))),
      m_base(GL_RGBA8, kBaseSize, kBaseSize, kBaseSize),
      m_detail(GL_RGBA8, kDetailSize, kDetailSize, kDetailSize),
      m_weather(GL_RGBA8, kWeatherSize, kWeatherSize), m_shadow(GL_R32F, kShadowSize, kShadowSize),
      m_block(sizeof(CloudBlock)), m_drift(0.0f) {
    for (std::size_t i = 0; i < lights.size() && m_sun < 0; ++i)
        if (lights[i].type == Light::Type::Directional) m_sun = int(i);
    // The noise: 4 cells across the base tile (Perlin octaves to 32, Worley to 16), 2 across
    // the detail tile, 8 across the weather map.
    generate({}, m_base.id(), true, 4, {kBaseSize, kBaseSize, kBaseSize});
    generate({"CLOUD_DETAIL 1"}, m_detail.id(), true, 2, {kDetailSize, kDetailSize, kDetailSize});
    generate({"CLOUD_WEATHER 1"}, m_weather.id(), false, 8, {kWeatherSize, kWeatherSize, 1});
    equaliseCoverage(m_weather);
    wrapLinear(m_base.id());
    wrapLinear(m_detail.id());
    wrapLinear(m_weather.id());
    m_shadowSide = std::max(2.5f * sceneRadius, 64.0f);
    m_shadowCorner = glm::vec2(sceneCentre.x, sceneCentre.z) - 0.5f * m_shadowSide;
    m_shadowHeight = sceneCentre.y;
    const float one = 1.0f;
    glClearTexImage(m_shadow.id(), 0, GL_RED, GL_FLOAT, &one);
}

glm::mat4 CloudPass::worldToShadowMap() const {
    // The map holds the transmittance down to the height m_shadowHeight; a receiver Δy above
    // it lies on the ray towards the sun of the map's point Δy · toSun.xz / toSun.y behind.
    glm::vec2 run(0.0f);
    if (m_sun >= 0) {
        const glm::vec3 toSun = -glm::normalize(m_lights[std::size_t(m_sun)].direction);
        if (toSun.y > 1e-3f) run = glm::vec2(toSun.x, toSun.z) / toSun.y;
    }
    const float s = 1.0f / m_shadowSide;
    glm::mat4 m(0.0f); // columns: x, y, z, 1; rows: u, v
    m[0][0] = s;
    m[1] = glm::vec4(-run * s, 0.0f, 0.0f); // back down the ray to the map's height
    m[2][1] = s;
    m[3] = glm::vec4((-m_shadowCorner + run * m_shadowHeight) * s, 0.0f, 1.0f);
    return m;
}

void CloudPass::allocate(int width, int height) {
    const glm::ivec2 size((width + m_settings.downsample - 1) / m_settings.downsample,
                          (height + m_settings.downsample - 1) / m_settings.downsample);
    if (size == m_size) return;
    m_size = size;
    m_current = gpu::Texture2D(GL_RGBA32F, size.x, size.y);
    for (gpu::Texture2D& h : m_history) h = gpu::Texture2D(GL_RGBA32F, size.x, size.y);
    m_hasHistory = false;
}

void CloudPass::declare(PassBuilder& b) {
    m_viewDepth = b.read(kGBufferNames[kGBufferViewDepth]);
    b.publishBuffer("clouds.params", m_block);
    allocate(b.frameSize().paddedWidth(), b.frameSize().paddedHeight());
}

void CloudPass::execute(const PassContext& ctx) {
    run(ctx.frame(), ctx.frameSize().paddedWidth(), ctx.frameSize().paddedHeight(),
        ctx.texture(m_viewDepth));
}

void CloudPass::run(const FrameContext& frame, int width, int height,
                    const gpu::Texture2D& viewDepth) {
    allocate(width, height);
    const CloudSettings& s = m_settings;
    m_drift += s.wind * frame.dt;
    const glm::vec2 shift = s.offset + m_drift; // the clouds moved along +shift
    const bool history = s.temporal && m_hasHistory && !frame.cut;
    const glm::mat4 viewProjection = frame.projection * glm::mat4(glm::mat3(frame.view));

    CloudBlock block{};
    glsl::CloudParams& p = block.params;
    p.invViewProjection = glm::inverse(viewProjection);
    p.previousViewProjection = history ? m_previousViewProjection : viewProjection;
    p.eye = glm::vec4(frame.camera.eye, s.groundHeight);
    p.layer = glm::vec4(s.bottom, s.top, s.maxDistance, s.fadeDistance);
    p.medium = glm::vec4(s.density, s.albedo, s.powder, s.coverage);
    p.scales = glm::vec4(s.baseTile, s.detailTile, s.weatherTile, s.detail);
    p.wind = glm::vec4(-shift, -shift);
    glm::vec3 top = m_ambientTop, bottom = m_ambientBottom;
    if (m_environment) { // irradiance over π: a uniform radiance L gives L back
        const float invPi = 1.0f / 3.14159265f;
        top = m_environment->sh9().irradiance(glm::vec3(0, 1, 0)) * invPi;
        bottom = m_environment->sh9().irradiance(glm::vec3(0, -1, 0)) * invPi;
    }
    // The ambient a point in the layer scatters (Hillaire 2016's height gradient): at the top
    // the sky above, unoccluded; at the bottom the mean of the sky and the ground, the sky's
    // half standing for the light the cloud above sends down (the octaves give only the
    // sun's share of it). Uniform surroundings give L at both: the furnace holds.
    p.ambientTop = glm::vec4(top, 0.0f);
    p.ambientBottom = glm::vec4(0.5f * (top + bottom), 0.0f);
    bool sun = false;
    if (m_sun >= 0) {
        const Light& l = m_lights[std::size_t(m_sun)];
        const glm::vec3 d = glm::normalize(l.direction);
        const glm::vec3 E = l.unitColour() * l.intensity;
        sun = d.y < 0 && luminance(E) > 0; // above the horizon, and shining
        p.sunDirection = glm::vec4(d, sun ? 1.0f : 0.0f);
        p.sunIlluminance = glm::vec4(sun ? E : glm::vec3(0.0f), 0.0f);
    }
    p.shadowMap = glm::vec4(m_shadowCorner, m_shadowSide, m_shadowHeight);
    p.steps = glm::ivec4(s.steps, s.lightSteps, s.octaves, history ? 1 : s.firstFrameMarches);
    p.frame = glm::ivec4(frame.index, history ? 1 : 0, m_size);
    // The march's start offset moves along the R1 sequence (golden ratio) frame by frame,
    // formed in double so that it keeps moving after millions of frames.
    p.jitter = glm::vec4(float(std::fmod(double(frame.index) * 0.6180339887498949, 1.0)), 0, 0, 0);
    m_block.upload(&block, sizeof(block));
    m_previousViewProjection = viewProjection;

    glBindBufferBase(GL_UNIFORM_BUFFER, 0, m_block.id());
    const GLuint noise[3] = {m_base.id(), m_detail.id(), m_weather.id()};
    glBindTextures(0, 3, noise);
    if (s.shadows && sun) {
        glBindImageTexture(0, m_shadow.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R32F);
        gpu::dispatch2D(m_shadowProgram, kShadowSize, kShadowSize);
    } else if (s.shadows) { // no sun now: no shadow (last frame's map must not linger)
        const float one = 1.0f;
        glClearTexImage(m_shadow.id(), 0, GL_RED, GL_FLOAT, &one);
    }
    glBindTextureUnit(3, viewDepth.id());
    glBindImageTexture(0, m_current.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32F);
    gpu::dispatch2D(m_march, m_size.x, m_size.y);
    glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT);

    const int next = 1 - m_latest;
    glBindTextureUnit(0, m_current.id());
    glBindTextureUnit(1, m_history[m_latest].id());
    glBindImageTexture(0, m_history[next].id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32F);
    m_resolve.set("uBlend", kTemporalBlend);
    gpu::dispatch2D(m_resolve, m_size.x, m_size.y);
    glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
    m_latest = next;
    m_hasHistory = true;
}

} // namespace chiaro::render
