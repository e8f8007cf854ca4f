#include "chiaro/render/passes/environment/environment_pass.h"

#include "chiaro/core/error.h"
#include "chiaro/env/environment.h"
#include "chiaro/env/prefilter.h"
#include "chiaro/gpu/shader_source.h"
#include "chiaro/gpu/transfer.h"

#include <cmath>
#include <fmt/format.h>
#include <vector>

namespace chiaro::render {

void EnvironmentPass::Params::validate() const {
    if (size < 8 || size > 2048 || (size & (size - 1)) != 0)
        throw ParameterError("environment size", "must be a power of two within 8..2048");
    const int maxLevels = int(std::log2(double(size))) + 1;
    if (levels < 2 || levels > maxLevels)
        throw ParameterError("environment levels",
                             fmt::format("must be within 2..{} for faces of {}", maxLevels, size));
    if (samples < 1 || samples > 4096)
        throw ParameterError("environment samples", "must be within 1..4096");
}

namespace {
int fullChain(int size) {
    return int(std::log2(double(size))) + 1;
}

gpu::Texture2D uploadDfg() {
    const Image t = env::dfgTable(32, 1024);
    gpu::Texture2D tex(GL_RG32F, t.width(), t.height());
    glTextureSubImage2D(tex.id(), 0, 0, 0, t.width(), t.height(), GL_RG, GL_FLOAT, t.data());
    return tex;
}
} // namespace

EnvironmentPass::EnvironmentPass(const Image& equirect, const Params& params)
    : m_params(params),
      m_toCube(gpu::Program::compute(gpu::loadShader("passes/environment/equirect_to_cube.comp"))),
      m_prefilter(gpu::Program::compute(gpu::loadShader("passes/environment/prefilter.comp"))),
      m_dfg(uploadDfg()) {
    params.validate();
    m_radiance = gpu::TextureCube(GL_RGBA32F, params.size, fullChain(params.size));
    m_specular = gpu::TextureCube(GL_RGBA32F, params.size, params.levels);
    update(equirect);
}

void EnvironmentPass::update(const Image& equirect) {
    if (equirect.width() != 2 * equirect.height() || equirect.width() < 8 ||
        equirect.channels() < 3)
        throw Error("environment: the radiance must be a 2:1 RGB equirect of at least 8x4");
    m_sh9 = env::projectSh9(equirect);
    const Image reduced = env::downsampleEquirect(equirect, 4 * m_params.size);
    m_equirect = gpu::uploadImage(reduced);
    glTextureParameteri(m_equirect.id(), GL_TEXTURE_WRAP_S, GL_REPEAT);
    m_dirty = true;
}

void EnvironmentPass::declare(PassBuilder& b) {
    b.publishTexture("env.dfg", m_dfg);
}

void EnvironmentPass::execute(const PassContext&) {
    prefilter();
}

void EnvironmentPass::prefilter() {
    if (!m_dirty) return;
    glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
    const int n = m_params.size;
    auto groups = [](int s) { return GLuint((s + 7) / 8); };
    glUseProgram(m_toCube.id());
    glBindTextureUnit(0, m_equirect.id());
    glBindImageTexture(0, m_radiance.id(), 0, GL_TRUE, 0, GL_WRITE_ONLY, GL_RGBA32F);
    glDispatchCompute(groups(n), groups(n), 6);
    // glGenerateTextureMipmap reads the image stores by means no single bit names.
    glMemoryBarrier(GL_ALL_BARRIER_BITS);
    glGenerateTextureMipmap(m_radiance.id());

    glUseProgram(m_prefilter.id());
    glBindTextureUnit(0, m_radiance.id());
    m_prefilter.set("uSamples", m_params.samples);
    m_prefilter.set("uTexel0", float(4.0 * 3.14159265358979 / (6.0 * double(n) * double(n))));
    for (int level = 0; level < m_params.levels; ++level) {
        const int s = std::max(n >> level, 1);
        m_prefilter.set("uRoughness", float(level) / float(m_params.levels - 1));
        glBindImageTexture(0, m_specular.id(), level, GL_TRUE, 0, GL_WRITE_ONLY, GL_RGBA32F);
        glDispatchCompute(groups(s), groups(s), 6);
    }
    glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
    m_dirty = false;
}

} // namespace chiaro::render
