#include "chiaro/render/passes/tonemap/tonemap_pass.h"

#include "chiaro/core/error.h"

namespace chiaro::render {

ToneMapPass::ToneMapPass()
    : m_program(gpu::Program::compute(gpu::loadShader("passes/tonemap/global_tonemap.comp"))) {}

ToneMapPass::ToneMapPass(const GlobalToneCurve& curve, bool autoWhite, Dither d, std::string input)
    : ToneMapPass() {
    m_curve = curve;
    m_autoWhite = autoWhite;
    dither = d;
    m_inputName = std::move(input);
}

void ToneMapPass::declare(PassBuilder& b) {
    m_input = b.read(m_inputName);
    m_luminance = b.read("luminance");
    m_adaptation = b.read("adaptation");
    m_out = b.createTexture("display", {GL_RGBA8, Extent::Output}, Lifetime::Persistent);
}

void ToneMapPass::execute(const PassContext& ctx) {
    runAuto(ctx.texture(m_input), ctx.texture(m_out), m_curve, ctx.buffer(m_luminance),
            ctx.buffer(m_adaptation), m_autoWhite);
}

void ToneMapPass::run(const gpu::Texture2D& hdr, const gpu::Texture2D& out,
                      const GlobalToneCurve& c, bool srgb) const {
    dispatch(hdr, out, c, srgb, false, false);
}

void ToneMapPass::runAuto(const gpu::Texture2D& hdr, const gpu::Texture2D& out,
                          const GlobalToneCurve& curve, const gpu::Buffer& luminanceResult,
                          const gpu::Buffer& adaptation, bool autoWhite, bool srgb) const {
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, luminanceResult.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, adaptation.id());
    dispatch(hdr, out, curve, srgb, true, autoWhite);
}

void ToneMapPass::dispatch(const gpu::Texture2D& hdr, const gpu::Texture2D& out,
                           const GlobalToneCurve& c, bool srgb, bool autoExposure,
                           bool autoWhite) const {
    if (out.format() != GL_RGBA8 || out.width() != hdr.width() || out.height() != hdr.height())
        throw Error("ToneMapPass: the output must be an RGBA8 texture of the input's size");
    const gpu::Program& p = m_program;
    p.set("uOp", c.shaderOp);
    p.set("uScale", c.scale);
    p.set("uSaturation", c.saturation);
    p.set("uWhiteSq", c.whiteSq);
    p.set("uLwMax", c.lwMax);
    p.set("uBias", c.bias);
    p.set("uLdScale", c.ldScale);
    p.set("uLdmax", c.ldScale * 100.0f); // Drago's ldScale is Ldmax / 100
    p.set("uSrgb", srgb ? 1 : 0);
    p.set("uDither", dither == Dither::Ordered ? 1 : dither == Dither::Noise ? 2 : 0);
    p.set("uAutoExposure", autoExposure ? 1 : 0);
    p.set("uAutoWhite", autoWhite ? 1 : 0);
    glBindTextureUnit(0, hdr.id());
    glBindImageTexture(1, out.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA8);
    gpu::dispatch2D(p, hdr.width(), hdr.height());
    glMemoryBarrier(GL_TEXTURE_UPDATE_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
}

} // namespace chiaro::render
