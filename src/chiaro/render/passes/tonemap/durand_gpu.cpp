#include "chiaro/render/passes/tonemap/durand_gpu.h"

#include "chiaro/core/error.h"
#include "chiaro/tonemap/gaussian.h"

#include <algorithm>
#include <cmath>

namespace chiaro::render {

namespace {

/// The frame buffer's header before the bins (durand_frame.glsl).
constexpr std::size_t kFrameHeaderBytes = 8 * sizeof(std::uint32_t);

int maxDepthFor(float invCellRange) {
    return std::min(kDurandMaxDepth, int(std::ceil(kDurandMaxRange * invCellRange)) + 2);
}

} // namespace

glsl::DurandGridParams durandGridParams(int width, int height, const DurandParams& params,
                                        float saturation) {
    params.validate();
    const DurandGridGeometry geo = durandGridGeometry(width, height, params);
    glsl::DurandGridParams g{};
    g.width = width, g.height = height;
    g.gridWidth = geo.width, g.gridHeight = geo.height;
    g.maxDepth = maxDepthFor(geo.invCellRange);
    const std::uint64_t bytes = std::uint64_t(g.gridWidth) * std::uint64_t(g.gridHeight) *
                                std::uint64_t(g.maxDepth) * 2 * sizeof(float);
    if (bytes > kDurandMaxGridBytes)
        throw ParameterError("sigma s",
                             fmt::format("the GPU's bilateral grid for {}x{} would take {} MiB "
                                         "(at most {}): take a larger sigma s or sigma r",
                                         width, height, bytes >> 20, kDurandMaxGridBytes >> 20));
    // As the CPU operator: every k-th pixel for its percentiles, about a million in all.
    g.sampleStride =
        int(std::max<std::size_t>(1, std::size_t(width) * std::size_t(height) / 1000000));
    g.spatialRadius = int(gaussianKernel(geo.spatialSigmaCells).size() / 2);
    g.rangeRadius = int(gaussianKernel(geo.rangeSigmaCells).size() / 2);
    g.cell = geo.cell, g.invCell = geo.invCell;
    g.cellRange = geo.cellRange, g.invCellRange = geo.invCellRange;
    g.maxRange = std::min(kDurandMaxRange, float(g.maxDepth - 2) * geo.cellRange);
    // A cell's block is at most (ceil(cell) + 1)^2 pixels; its weight sum must fit 31 bits.
    const double block = std::pow(std::ceil(double(geo.cell)) + 1, 2);
    g.fixedScale = float(std::min(double(1 << 24), std::floor(double(1u << 31) / block)));
    g.baseContrast = float(params.baseContrast);
    g.saturation = saturation;
    return g;
}

DurandGpu::DurandGpu(const DurandParams& params, const HdrTarget& target,
                     const std::vector<std::string>& outputDefines)
    : m_params(params) {
    params.validate();
    const int maxDepth = maxDepthFor(durandGridGeometry(1, 1, params).invCellRange);
    m_range = gpu::Program::compute(
        gpu::loadShader("passes/tonemap/durand_range.comp", target.defines()));
    m_splat = gpu::Program::compute(gpu::loadShader(
        "passes/tonemap/durand_splat.comp", {"DURAND_MAX_DEPTH " + std::to_string(maxDepth)}));
    m_blur = gpu::Program::compute(gpu::loadShader("passes/tonemap/durand_blur.comp"));
    m_slice = gpu::Program::compute(gpu::loadShader("passes/tonemap/durand_slice.comp"));
    m_percentiles =
        gpu::Program::compute(gpu::loadShader("passes/tonemap/durand_percentiles.comp"));
    m_output =
        gpu::Program::compute(gpu::loadShader("passes/tonemap/durand_output.comp", outputDefines));
    m_block = gpu::Buffer(sizeof(DurandBlock));
    m_frame =
        gpu::Buffer(kFrameHeaderBytes + std::size_t(glsl::kDurandBins) * sizeof(std::uint32_t));
}

void DurandGpu::dispatch(const gpu::Texture2D& hdr, const gpu::Texture2D& out, GLenum outFormat,
                         const gpu::Texture2D& blueNoise, float saturation) {
    const int W = hdr.width(), H = hdr.height();
    if (W != m_grid.width || H != m_grid.height || saturation != m_saturation) {
        const glsl::DurandGridParams g = durandGridParams(W, H, m_params, saturation);
        const bool resized = W != m_grid.width || H != m_grid.height;
        m_grid = g, m_saturation = saturation;
        const DurandBlock block{g};
        m_block.upload(&block, sizeof(block));
        if (resized) {
            const DurandGridGeometry geo = durandGridGeometry(W, H, m_params);
            std::vector<float> taps = gaussianKernel(geo.spatialSigmaCells);
            const std::vector<float> range = gaussianKernel(geo.rangeSigmaCells);
            taps.insert(taps.end(), range.begin(), range.end());
            m_taps = gpu::Buffer(taps.size() * sizeof(float), taps.data());
            const std::size_t cells =
                std::size_t(g.gridWidth) * std::size_t(g.gridHeight) * std::size_t(g.maxDepth);
            m_gridA = gpu::Buffer(cells * 2 * sizeof(float));
            m_gridB = gpu::Buffer(cells * 2 * sizeof(float));
            m_l = gpu::Texture2D(GL_R32F, W, H);
            m_base = gpu::Texture2D(GL_R32F, W, H);
        }
    }
    const GLuint zero = 0;
    glClearNamedBufferData(m_frame.id(), GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);
    glBindBufferBase(GL_UNIFORM_BUFFER, 1, m_block.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 4, m_frame.id());
    auto barrier = [] {
        glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_TEXTURE_FETCH_BARRIER_BIT |
                        GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
    };
    // 1. ln intensity and the frame's range.
    glBindTextureUnit(0, hdr.id());
    glBindImageTexture(1, m_l.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R32F);
    gpu::dispatch2D(m_range, W, H);
    barrier();
    // 2. The splat, one group per spatial cell.
    glBindTextureUnit(0, m_l.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 5, m_gridA.id());
    glUseProgram(m_splat.id());
    glDispatchCompute(GLuint(m_grid.gridWidth), GLuint(m_grid.gridHeight), 1);
    barrier();
    // 3. The blur: range, x, y, from A to B and back (A -> B -> A -> B).
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 7, m_taps.id());
    glUseProgram(m_blur.id());
    for (int axis = 0; axis < 3; ++axis) {
        const bool fromA = axis != 1;
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 5, (fromA ? m_gridA : m_gridB).id());
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 6, (fromA ? m_gridB : m_gridA).id());
        m_blur.set("uAxis", axis);
        glDispatchCompute(GLuint((m_grid.maxDepth + 63) / 64), GLuint(m_grid.gridWidth),
                          GLuint(m_grid.gridHeight));
        barrier();
    }
    // 4. The slice from B, and the histogram of the base.
    glBindTextureUnit(0, m_l.id());
    glBindImageTexture(1, m_base.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R32F);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 5, m_gridB.id());
    gpu::dispatch2D(m_slice, W, H);
    barrier();
    // 5. Percentiles and compression.
    glUseProgram(m_percentiles.id());
    glDispatchCompute(1, 1, 1);
    barrier();
    // 6. The output.
    glBindTextureUnit(0, hdr.id());
    glBindTextureUnit(2, blueNoise.id());
    glBindTextureUnit(3, m_base.id());
    glBindImageTexture(1, out.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, outFormat);
    gpu::dispatch2D(m_output, W, H);
    glMemoryBarrier(GL_TEXTURE_UPDATE_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
}

DurandGpu::Report DurandGpu::report() const {
    float v[4] = {};
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    m_frame.download(v, sizeof(v), 4 * sizeof(std::uint32_t));
    return {v[0], v[1], v[2], v[3]};
}

} // namespace chiaro::render
