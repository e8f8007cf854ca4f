#include "chiaro/render/passes/tonemap/tonemap_pass.h"

#include "chiaro/core/error.h"

namespace chiaro::render {

namespace {
std::vector<std::string> toneMapDefines(const HdrTarget& target, const DisplaySignal& signal) {
    std::vector<std::string> d = target.defines();
    if (signal.hdr()) d.emplace_back("CHIARO_DISPLAY_16");
    return d;
}
} // namespace

ToneMapPass::ToneMapPass(const HdrTarget& target, DisplaySignal signal)
    : m_program(gpu::Program::compute(
          gpu::loadShader("passes/tonemap/global_tonemap.comp", toneMapDefines(target, signal)))),
      m_block(sizeof(ToneMapBlock)), m_blueNoise(GL_R32F, 64, 64), m_target(target),
      m_signal(signal) {
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTextureSubImage2D(m_blueNoise.id(), 0, 0, 0, 64, 64, GL_RED, GL_FLOAT, blueNoise64().data());
}

ToneMapPass::ToneMapPass(const glsl::GlobalCurve& curve, Dither d, std::string input,
                         const HdrTarget& target, DisplaySignal signal)
    : ToneMapPass(input == "hdr" ? target : HdrTarget{}, signal) {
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
    m_out = b.createTexture("display", {m_signal.format(), Extent::Output}, Lifetime::Persistent);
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

glsl::ToneMapOutput ToneMapPass::output(bool srgb, int frameSource) const {
    glsl::ToneMapOutput o{};
    o.signal = m_signal.transfer == Transfer::Pq    ? glsl::kSignalPq
               : m_signal.transfer == Transfer::Hlg ? glsl::kSignalHlg
               : srgb                               ? glsl::kSignalSrgb
                                                    : glsl::kSignalLinear;
    o.dither = ditherKind(dither);
    o.frameSource = frameSource;
    o.blueShift = blueShift ? 1 : 0;
    o.peakNits = m_signal.peakNits;
    o.codeStep = m_signal.hdr() ? 1.0f / 65535.0f : 1.0f / 255.0f;
    return o;
}

void ToneMapPass::run(const gpu::Texture2D& hdr, const gpu::Texture2D& out,
                      const glsl::GlobalCurve& curve, const glsl::FrameLuminance& frame,
                      bool srgb) {
    ToneMapBlock block{};
    block.curve = curve;
    block.frame = frame;
    block.output = output(srgb, glsl::kFrameFromBlock);
    dispatch(hdr, out, block);
}

void ToneMapPass::runAuto(const gpu::Texture2D& hdr, const gpu::Texture2D& out,
                          const glsl::GlobalCurve& curve, const gpu::Buffer& luminanceResult,
                          const gpu::Buffer& adaptation, bool srgb) {
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, luminanceResult.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, adaptation.id());
    ToneMapBlock block{};
    block.curve = curve;
    block.output = output(srgb, glsl::kFrameFromBuffers);
    dispatch(hdr, out, block);
}

void ToneMapPass::dispatch(const gpu::Texture2D& hdr, const gpu::Texture2D& out,
                           const ToneMapBlock& block) {
    if (GLenum(out.format()) != m_signal.format() || out.width() != hdr.width() ||
        out.height() != hdr.height())
        throw Error(m_signal.hdr()
                        ? "ToneMapPass: the output must be an RGBA16 texture of the input's size"
                        : "ToneMapPass: the output must be an RGBA8 texture of the input's size");
    m_block.upload(&block, sizeof(block));
    glBindBufferBase(GL_UNIFORM_BUFFER, 0, m_block.id());
    glBindTextureUnit(0, hdr.id());
    glBindTextureUnit(2, m_blueNoise.id());
    glBindImageTexture(1, out.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, m_signal.format());
    gpu::dispatch2D(m_program, hdr.width(), hdr.height());
    glMemoryBarrier(GL_TEXTURE_UPDATE_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
}

} // namespace chiaro::render
