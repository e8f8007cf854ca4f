#include "chiaro/render/passes/luminance/luminance_pass.h"

#include "chiaro/core/error.h"

#include <array>
#include <cstring>

namespace chiaro::render {

namespace {
constexpr int kGroups = 32; // measurement work-groups (≤ 64, the partials' size)
constexpr int kBins = 256;
struct MeasureBlock {
    std::uint32_t minBits, maxBits, positive, groups;
    float partials[64];
    std::uint32_t bins[kBins];
};
} // namespace

LuminancePass::LuminancePass() : LuminancePass(Params{}) {}

LuminancePass::LuminancePass(const Params& params, const HdrTarget& target)
    : m_params(params), m_target(target),
      m_measure(gpu::Program::compute(
          gpu::loadShader("passes/luminance/measure_luminance.comp", target.defines()))),
      m_resolve(gpu::Program::compute(gpu::loadShader("passes/luminance/resolve_luminance.comp"))),
      m_measureBuffer(sizeof(MeasureBlock)), m_result(sizeof(LuminanceResult)),
      m_block(sizeof(LuminanceBlock)) {}

void LuminancePass::declare(PassBuilder& b) {
    m_hdr.declare(b, m_target);
    b.publishBuffer("luminance", m_result);
}

void LuminancePass::execute(const PassContext& ctx) {
    run(m_hdr.bind(ctx), m_params);
}

void LuminancePass::run(const gpu::Texture2D& hdr, const Params& params) {
    if (!(params.lowPercentile >= 0 && params.lowPercentile < params.highPercentile &&
          params.highPercentile <= 100))
        throw Error("luminance: percentiles must satisfy 0 <= low < high <= 100");
    static const MeasureBlock kReset = [] {
        MeasureBlock b{};
        b.minBits = 0x7f800000u;
        b.groups = kGroups;
        return b;
    }();
    m_measureBuffer.upload(&kReset, sizeof(kReset));
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, m_measureBuffer.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, m_result.id());
    glBindTextureUnit(0, hdr.id());
    LuminanceBlock block{};
    block.params = {params.delta, params.lowPercentile, params.highPercentile,
                    float(hdr.width()) * float(hdr.height())};
    m_block.upload(&block, sizeof(block));
    glBindBufferBase(GL_UNIFORM_BUFFER, 0, m_block.id());
    glUseProgram(m_measure.id());
    glDispatchCompute(kGroups, 1, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    glUseProgram(m_resolve.id());
    glDispatchCompute(1, 1, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
}

LuminanceResult LuminancePass::read() const {
    LuminanceResult r{};
    m_result.download(&r, sizeof(r));
    return r;
}

std::vector<std::uint32_t> LuminancePass::histogram() const {
    // The Measure buffer: four uints, 64 partial sums, then the bins (std430).
    constexpr std::size_t kBinsOffset = 4 * sizeof(std::uint32_t) + 64 * sizeof(float);
    std::vector<std::uint32_t> bins(kLuminanceHistogramBins);
    m_measureBuffer.download(bins.data(), bins.size() * sizeof(std::uint32_t), kBinsOffset);
    return bins;
}

} // namespace chiaro::render
