#include "chiaro/render/passes/adaptation/adaptation_pass.h"

#include "chiaro/core/error.h"

#include <cmath>

namespace chiaro::render {

AdaptationPass::AdaptationPass()
    : m_program(gpu::Program::compute(gpu::loadShader("passes/adaptation/adapt_exposure.comp"))),
      m_state(sizeof(AdaptationState)), m_block(sizeof(AdaptationBlock)) {
    const AdaptationState zero{};
    m_state.upload(&zero, sizeof(zero));
}

AdaptationPass::AdaptationPass(const Params& params, std::optional<float> ev100, bool adapt)
    : AdaptationPass() {
    m_params = params;
    m_ev100 = ev100;
    m_adapt = adapt;
    if (!adapt && !ev100) m_params.logAverageTarget = true;
}

void AdaptationPass::declare(PassBuilder& b) {
    m_luminance = b.read("luminance");
    b.publishBuffer("adaptation", m_state);
}

void AdaptationPass::execute(const PassContext& ctx) {
    Params p = m_params;
    if (m_ev100) { // manual: pin the adapted luminance
        const float L = luminanceFromEv100(*m_ev100);
        p.minLuminance = L;
        p.maxLuminance = L * (1.0f + 1e-6f);
    }
    run(ctx.buffer(m_luminance), ctx.frame().dt, p, ctx.frame().cut || !m_adapt);
}

void AdaptationPass::run(const LuminancePass& luminance, float dt, const Params& p, bool reset) {
    run(luminance.result(), dt, p, reset);
}

void AdaptationPass::run(const gpu::Buffer& luminanceResult, float dt, const Params& p,
                         bool reset) {
    if (!(dt >= 0) || !(p.tauLight > 0) || !(p.tauDark > 0) || !(p.minLuminance > 0) ||
        !(p.maxLuminance > p.minLuminance))
        throw Error("adaptation: dt >= 0, positive time constants and 0 < min < max needed");
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, luminanceResult.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, m_state.id());
    AdaptationBlock block{};
    block.params = {dt,
                    p.tauLight,
                    p.tauDark,
                    p.minLuminance,
                    p.maxLuminance,
                    p.key,
                    reset ? 1 : 0,
                    p.logAverageTarget ? 1 : 0};
    m_block.upload(&block, sizeof(block));
    glBindBufferBase(GL_UNIFORM_BUFFER, 0, m_block.id());
    glUseProgram(m_program.id());
    glDispatchCompute(1, 1, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
}

void AdaptationPass::setParams(const Params& params, std::optional<float> ev100) {
    params.validate();
    m_params = params;
    m_ev100 = ev100;
    if (!m_adapt && !ev100) m_params.logAverageTarget = true; // as the constructor decides
}

void AdaptationPass::Params::validate() const {
    if (!(tauLight > 0 && std::isfinite(tauLight)))
        throw ParameterError("adaptation light time", "must be a positive number of seconds");
    if (!(tauDark > 0 && std::isfinite(tauDark)))
        throw ParameterError("adaptation dark time", "must be a positive number of seconds");
    if (!(key > 0 && key <= 1)) throw ParameterError("key", "must be within (0, 1]");
    if (!(minLuminance > 0 && maxLuminance > minLuminance))
        throw ParameterError("adaptation range", "needs 0 < min < max cd/m²");
}

AdaptationState AdaptationPass::read() const {
    AdaptationState s{};
    m_state.download(&s, sizeof(s));
    return s;
}

} // namespace chiaro::render
