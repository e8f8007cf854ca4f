#include "chiaro/render/passes/tonemap/tonemap_pass.h"

#include "chiaro/core/error.h"

namespace chiaro::render {

ToneMapPass::ToneMapPass(const HdrTarget& target)
    : m_program(gpu::Program::compute(
          gpu::loadShader("passes/tonemap/global_tonemap.comp", target.defines()))),
      m_block(sizeof(ToneMapBlock)), m_blueNoise(GL_R32F, 64, 64), m_target(target) {
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTextureSubImage2D(m_blueNoise.id(), 0, 0, 0, 64, 64, GL_RED, GL_FLOAT, blueNoise64().data());
}

ToneMapPass::ToneMapPass(const glsl::GlobalCurve& curve, Dither d, std::string input,
                         const HdrTarget& target)
    : ToneMapPass(input == "hdr" ? target : HdrTarget{}) {
    m_curve = curve;
    dither = d;
    m_inputName = std::move(input);
}

void ToneMapPass::declare(PassBuilder& b) {
    if (m_inputName == "hdr")
        m_hdr.declare(b, m_target);
    else
        m_input = b.read(m_inputName);
    m_luminance = b.read("luminance");
    m_adaptation = b.read("adaptation");
    m_out = b.createTexture("display", {GL_RGBA8, Extent::Output}, Lifetime::Persistent);
}

void ToneMapPass::execute(const PassContext& ctx) {
    runAuto(m_inputName == "hdr" ? m_hdr.bind(ctx) : ctx.texture(m_input), ctx.texture(m_out),
            m_curve, ctx.buffer(m_luminance), ctx.buffer(m_adaptation));
}

namespace {
int ditherKind(Dither d) {
    return d == Dither::Ordered     ? glsl::kDitherOrdered
           : d == Dither::BlueNoise ? glsl::kDitherBlueNoise
                                    : glsl::kDitherNone;
}
} // namespace

void ToneMapPass::run(const gpu::Texture2D& hdr, const gpu::Texture2D& out,
                      const glsl::GlobalCurve& curve, const glsl::FrameLuminance& frame,
                      bool srgb) {
    ToneMapBlock block{};
    block.curve = curve;
    block.frame = frame;
    block.output = {srgb ? 1 : 0, ditherKind(dither), glsl::kFrameFromBlock, blueShift ? 1 : 0};
    dispatch(hdr, out, block);
}

void ToneMapPass::runAuto(const gpu::Texture2D& hdr, const gpu::Texture2D& out,
                          const glsl::GlobalCurve& curve, const gpu::Buffer& luminanceResult,
                          const gpu::Buffer& adaptation, bool srgb) {
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, luminanceResult.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, adaptation.id());
    ToneMapBlock block{};
    block.curve = curve;
    block.output = {srgb ? 1 : 0, ditherKind(dither), glsl::kFrameFromBuffers, blueShift ? 1 : 0};
    dispatch(hdr, out, block);
}

void ToneMapPass::dispatch(const gpu::Texture2D& hdr, const gpu::Texture2D& out,
                           const ToneMapBlock& block) {
    if (out.format() != GL_RGBA8 || out.width() != hdr.width() || out.height() != hdr.height())
        throw Error("ToneMapPass: the output must be an RGBA8 texture of the input's size");
    m_block.upload(&block, sizeof(block));
    glBindBufferBase(GL_UNIFORM_BUFFER, 0, m_block.id());
    glBindTextureUnit(0, hdr.id());
    glBindTextureUnit(2, m_blueNoise.id());
    glBindImageTexture(1, out.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA8);
    gpu::dispatch2D(m_program, hdr.width(), hdr.height());
    glMemoryBarrier(GL_TEXTURE_UPDATE_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
}

} // namespace chiaro::render
