#include "chiaro/gpu/exposure_passes.h"

#include "chiaro/core/error.h"

#include <array>
#include <cstring>

namespace chiaro::gpu {

namespace {
constexpr int kGroups = 32; // measurement work-groups (≤ 64, the partials' size)
constexpr int kBins = 256;
struct MeasureBlock {
    std::uint32_t minBits, maxBits, positive, groups;
    float partials[64];
    std::uint32_t bins[kBins];
};
} // namespace

LuminancePass::LuminancePass()
    : m_measure(Program::compute(loadShader("exposure/measure_luminance.comp"))),
      m_resolve(Program::compute(loadShader("exposure/resolve_luminance.comp"))),
      m_measureBuffer(sizeof(MeasureBlock)), m_result(sizeof(LuminanceResult)) {}

void LuminancePass::run(const Texture2D& hdr, const Params& params) {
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
    m_measure.set("uDelta", params.delta);
    glUseProgram(m_measure.id());
    glDispatchCompute(kGroups, 1, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    m_resolve.set("uDelta", params.delta);
    m_resolve.set("uLowPercentile", params.lowPercentile);
    m_resolve.set("uHighPercentile", params.highPercentile);
    m_resolve.set("uPixelCount", float(hdr.width()) * float(hdr.height()));
    glUseProgram(m_resolve.id());
    glDispatchCompute(1, 1, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
}

LuminanceResult LuminancePass::read() const {
    LuminanceResult r{};
    m_result.download(&r, sizeof(r));
    return r;
}

AdaptationPass::AdaptationPass()
    : m_program(Program::compute(loadShader("exposure/adapt_exposure.comp"))),
      m_state(sizeof(AdaptationState)) {
    const AdaptationState zero{};
    m_state.upload(&zero, sizeof(zero));
}

void AdaptationPass::run(const LuminancePass& luminance, float dt, const Params& p, bool reset) {
    if (!(dt >= 0) || !(p.tauLight > 0) || !(p.tauDark > 0) || !(p.minLuminance > 0) ||
        !(p.maxLuminance > p.minLuminance))
        throw Error("adaptation: dt >= 0, positive time constants and 0 < min < max needed");
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, luminance.result().id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, m_state.id());
    m_program.set("uDt", dt);
    m_program.set("uTauLight", p.tauLight);
    m_program.set("uTauDark", p.tauDark);
    m_program.set("uMinLuminance", p.minLuminance);
    m_program.set("uMaxLuminance", p.maxLuminance);
    m_program.set("uKey", p.key);
    m_program.set("uReset", reset ? 1 : 0);
    glUseProgram(m_program.id());
    glDispatchCompute(1, 1, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
}

AdaptationState AdaptationPass::read() const {
    AdaptationState s{};
    m_state.download(&s, sizeof(s));
    return s;
}

} // namespace chiaro::gpu
