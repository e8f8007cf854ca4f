#include "chiaro/render/passes/volume/volume_pass.h"

#include "chiaro/core/error.h"
#include "chiaro/gpu/shader_source.h"
#include "chiaro/render/passes/gbuffer/gbuffer_pass.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <limits>
#include <tbb/parallel_for.h>

namespace chiaro::render {

namespace {

std::vector<std::string> transferDefines(const TransferFunction& tf) {
    if (tf.twoDimensional()) return {"CHIARO_TRANSFER_2D"};
    return {};
}

} // namespace

VolumePass::VolumePass(const VolumeScene& scene, std::span<const Light> lights, glm::vec3 ambient)
    : m_settings(scene.settings), m_size(scene.volume.size),
      // A two-dimensional transfer function's gradient lookups are compiled in only where
      // it needs them.
      m_march(gpu::Program::compute(
          gpu::loadShader("passes/volume/volume_march.comp", transferDefines(scene.transfer)))),
      m_lightProgram(gpu::Program::compute(
          gpu::loadShader("passes/volume/volume_light.comp", transferDefines(scene.transfer)))),
      m_block(sizeof(VolumeBlock)) {
    m_settings.validate();
    const Volume& v = scene.volume;
    if (v.size.x < 2 || v.size.y < 2 || v.size.z < 2)
        throw Error(fmt::format("volume: {} × {} × {} samples: the renderer needs 2 or more "
                                "along each axis",
                                v.size.x, v.size.y, v.size.z));
    scene.transfer.validate();
    if (scene.transfer.relative)
        throw Error("volume: the transfer function must be resolved to absolute values first");
    if (!(scene.worldScale > 0 && std::isfinite(scene.worldScale)))
        throw ParameterError("world scale", "must be positive");
    // The sample index to the scene's world: the volume's own map, scaled.
    glm::dmat4 m(1.0);
    for (int a = 0; a < 3; ++a)
        m[a] = glm::dvec4(v.toWorld.axes[a] * double(scene.worldScale), 0.0);
    m[3] = glm::dvec4(v.toWorld.origin * double(scene.worldScale), 1.0);
    m_indexToWorld = glm::mat4(m);
    m_worldToIndex = glm::mat4(glm::inverse(m));
    m_gradientToWorld = glm::mat4(glm::transpose(glm::inverse(glm::dmat3(m))));
    const glm::dvec3 spacing = v.toWorld.spacing() * double(scene.worldScale);
    const double finest = std::min({spacing.x, spacing.y, spacing.z});
    m_step = m_settings.step > 0 ? m_settings.step : float(0.5 * finest);
    const TransferFunction& tf = scene.transfer;
    m_table = tf.table(m_settings.transferEntries, 1.0f / scene.worldScale);
    m_rows = tf.rows();
    m_entries = int(m_table.size()) / m_rows;
    // The shader's |∇v| is per world unit of the scene, the function's per volume unit.
    m_gradientScale = tf.twoDimensional() ? scene.worldScale / tf.gradientMax() : 0.0f;
    m_lo = tf.lo();
    m_scale = 1.0f / (tf.hi() - tf.lo());
    m_surfaceGradient = m_settings.surfaceGradient > 0
                            ? m_settings.surfaceGradient
                            : float((tf.hi() - tf.lo()) / (16.0 * finest));
    for (const Light& l : lights)
        if (l.type == Light::Type::Directional) {
            m_toSun = glm::vec4(-glm::normalize(l.direction), 1.0f);
            m_sunIlluminance = glm::vec4(l.unitColour() * l.intensity, 0.0f);
            break;
        }
    m_ambient = glm::vec4(ambient, 0.0f);

    // The GPU's limits, before anything is allocated: a side past GL_MAX_3D_TEXTURE_SIZE
    // or samples past the texture budget would fail with only a GL error.
    GLint maxSide = 0;
    glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &maxSide);
    if (v.size.x > maxSide || v.size.y > maxSide || v.size.z > maxSide)
        throw Error(fmt::format("volume: {} × {} × {} samples: this GPU's 3-D textures hold at "
                                "most {} a side",
                                v.size.x, v.size.y, v.size.z, maxSide));
    if (double(v.voxelCount()) * 4.0 > double(gpu::textureMemoryBudget()))
        throw Error(fmt::format("volume: {} × {} × {} float samples ({:.1f} GiB) exceed this "
                                "GPU's texture memory",
                                v.size.x, v.size.y, v.size.z,
                                double(v.voxelCount()) * 4.0 / double(1u << 30)));
    // NaN or infinite samples would spread through the linear filter into every neighbour's
    // extinction, transmittance and light: they are drawn as the transfer function's lowest
    // value (and counted: nonFiniteSamples()).
    const float* samples = v.values.data();
    std::vector<float> finite;
    for (const float x : v.values) m_nonFinite += !std::isfinite(x);
    if (m_nonFinite) {
        finite.assign(v.values.begin(), v.values.end());
        for (float& x : finite)
            if (!std::isfinite(x)) x = tf.lo();
        samples = finite.data();
    }
    m_samples = gpu::Texture3D(GL_R32F, v.size.x, v.size.y, v.size.z);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTextureSubImage3D(m_samples.id(), 0, 0, 0, 0, v.size.x, v.size.y, v.size.z, GL_RED, GL_FLOAT,
                        samples);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    m_integral = TransferFunction::integral(m_table, tf.lo(), tf.hi(), m_rows);
    buildBricks(v, samples);
    m_finest = float(finest);
    for (auto [texture, data] :
         {std::pair{&m_transfer, &m_table}, {&m_integralTexture, &m_integral}}) {
        *texture = gpu::Texture2D(GL_RGBA32F, m_entries, m_rows);
        glTextureSubImage2D(texture->id(), 0, 0, 0, m_entries, m_rows, GL_RGBA, GL_FLOAT,
                            data->data());
        glTextureParameteri(texture->id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTextureParameteri(texture->id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTextureParameteri(texture->id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTextureParameteri(texture->id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    }
    computeLight();
}

void VolumePass::buildBricks(const Volume& v, const float* samples) {
    const int B = m_settings.brickSize;
    if (B <= 0) {
        m_bricks = gpu::Texture3D(GL_R8, 1, 1, 1);
        const std::uint8_t one = 255;
        glTextureSubImage3D(m_bricks.id(), 0, 0, 0, 0, 1, 1, 1, GL_RED, GL_UNSIGNED_BYTE, &one);
        return;
    }
    // Brick b holds the cells [bB, (b+1)B): a sample anywhere in them interpolates the
    // samples [bB, (b+1)B] (one more: the apron), so their range bounds every value a ray
    // can read there.
    const glm::ivec3 cells = v.size - 1;
    m_brickCount = (cells + B - 1) / B;
    const std::size_t n = std::size_t(m_brickCount.x) * m_brickCount.y * m_brickCount.z;
    std::vector<std::uint8_t> occupied(n, 0);
    const float lo = m_lo, scale = m_scale;
    // A two-dimensional function's extinction at a value: its largest over the rows (a
    // brick's gradients are not known here).
    std::vector<float> sigma(std::size_t(m_entries), 0.0f);
    for (int r = 0; r < m_rows; ++r)
        for (int i = 0; i < m_entries; ++i)
            sigma[i] = std::max(sigma[i], m_table[std::size_t(r) * m_entries + i].w);
    const auto sigmaAt = [&](float value) {
        const float t = std::clamp((value - lo) * scale, 0.0f, 1.0f) * float(m_entries - 1);
        return std::size_t(t);
    };
    tbb::parallel_for(0, m_brickCount.z, [&](int bz) {
        for (int by = 0; by < m_brickCount.y; ++by)
            for (int bx = 0; bx < m_brickCount.x; ++bx) {
                float mn = std::numeric_limits<float>::max(), mx = -mn;
                const glm::ivec3 b0 = glm::ivec3(bx, by, bz) * B;
                const glm::ivec3 b1 = glm::min(b0 + B, v.size - 1);
                for (int k = b0.z; k <= b1.z; ++k)
                    for (int j = b0.y; j <= b1.y; ++j)
                        for (int i = b0.x; i <= b1.x; ++i) {
                            const float x = samples[v.index(i, j, k)];
                            mn = std::min(mn, x);
                            mx = std::max(mx, x);
                        }
                // Any extinction in the table's texels between them (and one either side:
                // the linear filter reaches them).
                const std::size_t t0 = sigmaAt(mn) > 0 ? sigmaAt(mn) - 1 : 0;
                const std::size_t t1 = std::min(sigmaAt(mx) + 1, sigma.size() - 1);
                bool any = false;
                for (std::size_t t = t0; t <= t1 && !any; ++t) any = sigma[t] > 0.0f;
                occupied[(std::size_t(bz) * m_brickCount.y + by) * m_brickCount.x + bx] =
                    any ? 255 : 0;
            }
    });
    m_emptyShare = float(std::count(occupied.begin(), occupied.end(), 0)) / float(n);
    m_bricks = gpu::Texture3D(GL_R8, m_brickCount.x, m_brickCount.y, m_brickCount.z);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTextureSubImage3D(m_bricks.id(), 0, 0, 0, 0, m_brickCount.x, m_brickCount.y, m_brickCount.z,
                        GL_RED, GL_UNSIGNED_BYTE, occupied.data());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
}

void VolumePass::computeLight() {
    const bool shadows = m_settings.shadows && m_toSun.w > 0;
    if (!shadows && !m_settings.ambientOcclusion) {
        m_light = gpu::Texture3D(GL_RG32F, 1, 1, 1);
        const float one[2] = {1.0f, 1.0f};
        glTextureSubImage3D(m_light.id(), 0, 0, 0, 0, 1, 1, 1, GL_RG, GL_FLOAT, one);
        m_lightSize = glm::ivec3(1);
        return;
    }
    // The grid: lightResolution samples along the box's longest side (in samples), at most
    // the volume's own.
    const int longest = std::max({m_size.x, m_size.y, m_size.z});
    const float f = std::min(1.0f, float(m_settings.lightResolution) / float(longest));
    m_lightSize = glm::max(glm::ivec3(glm::ceil(glm::vec3(m_size) * f)), glm::ivec3(2));
    m_light = gpu::Texture3D(GL_RG32F, m_lightSize.x, m_lightSize.y, m_lightSize.z);
    VolumeBlock block{};
    block.params = params(FrameContext{}, 1, 1);
    if (!shadows) block.params.toSun.w = 0;
    m_block.upload(&block, sizeof(block));
    glFinish();
    const auto t0 = std::chrono::steady_clock::now();
    glUseProgram(m_lightProgram.id());
    glBindBufferBase(GL_UNIFORM_BUFFER, 0, m_block.id());
    glBindTextureUnit(0, m_samples.id());
    glBindTextureUnit(1, m_transfer.id());
    glBindImageTexture(0, m_light.id(), 0, GL_TRUE, 0, GL_WRITE_ONLY, GL_RG32F);
    glDispatchCompute(GLuint((m_lightSize.x + 3) / 4), GLuint((m_lightSize.y + 3) / 4),
                      GLuint((m_lightSize.z + 3) / 4));
    glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT);
    glFinish();
    m_lightMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void VolumePass::setSun(const Light& sun) {
    if (sun.type != Light::Type::Directional)
        throw Error("volume: the sun must be a directional light");
    const glm::vec4 toSun(-glm::normalize(sun.direction), 1.0f);
    m_sunIlluminance = glm::vec4(sun.unitColour() * sun.intensity, 0.0f);
    if (toSun == m_toSun) return; // the illuminance is applied as the march reads the light
    m_toSun = toSun;
    // Without shadows the light volume does not depend on the sun (only the local AO).
    if (m_settings.shadows) computeLight();
}

glsl::VolumeParams VolumePass::params(const FrameContext& frame, int width, int height) const {
    glsl::VolumeParams p{};
    p.worldToIndex = m_worldToIndex;
    p.indexToWorld = m_indexToWorld;
    p.gradientToWorld = m_gradientToWorld;
    p.viewToWorld = glm::inverse(frame.view);
    p.invProjection = glm::inverse(frame.projection);
    p.toSun = m_toSun;
    p.sunIlluminance = m_sunIlluminance;
    p.ambient = m_ambient;
    p.size = glm::vec4(glm::vec3(m_size), 0.0f);
    p.bricks = glm::ivec4(m_brickCount, m_settings.brickSize);
    p.lightSize = glm::vec4(glm::vec3(m_lightSize), 0.0f);
    p.lightVolume = m_lightSize.x > 1 ? 1 : 0;
    p.shadowStep = 2.0f * m_finest;
    p.aoRadius = m_settings.aoRadius > 0 ? m_settings.aoRadius : 12.0f * m_finest;
    p.aoSteps = m_settings.ambientOcclusion ? 6 : 0;
    p.step = m_step;
    p.transferLo = m_lo;
    p.transferScale = m_scale;
    p.transferEntries = float(m_entries);
    p.transferRows = float(m_rows);
    p.gradientScale = m_gradientScale;
    p.surfaceGradient = m_surfaceGradient;
    p.terminate = m_settings.terminate;
    p.maxSteps = m_settings.maxSteps;
    p.jitter = m_settings.jitter ? 1 : 0;
    p.guard = glm::ivec2(0);
    p.frame = frame.index;
    p.shading = m_settings.shading ? 1 : 0;
    p.preintegrate = m_settings.preintegrate ? 1 : 0;
    (void)width;
    (void)height;
    return p;
}

void VolumePass::declare(PassBuilder& b) {
    m_viewDepth = b.read(kGBufferNames[kGBufferViewDepth]);
    const int w = b.frameSize().paddedWidth(), h = b.frameSize().paddedHeight();
    if (m_result.width() != w || m_result.height() != h)
        m_result = gpu::Texture2D(GL_RGBA32F, w, h);
    b.publishTexture("volume.result", m_result);
    b.publishBuffer("volume.params", m_block);
}

void VolumePass::execute(const PassContext& ctx) {
    const int w = ctx.frameSize().paddedWidth(), h = ctx.frameSize().paddedHeight();
    VolumeBlock block{};
    block.params = params(ctx.frame(), w, h);
    m_last = block.params;
    m_block.upload(&block, sizeof(block));
    glBindBufferBase(GL_UNIFORM_BUFFER, 0, m_block.id());
    glBindTextureUnit(0, m_samples.id());
    glBindTextureUnit(1, m_transfer.id());
    glBindTextureUnit(2, ctx.texture(m_viewDepth).id());
    glBindTextureUnit(3, m_integralTexture.id());
    glBindTextureUnit(4, m_bricks.id());
    glBindTextureUnit(5, m_light.id());
    glBindImageTexture(0, m_result.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32F);
    gpu::dispatch2D(m_march, w, h);
    glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
}

} // namespace chiaro::render
