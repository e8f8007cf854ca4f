#include "chiaro/render/passes/tonemap/tonemap_pass.h"

#include "chiaro/core/error.h"
#include "chiaro/tonemap/gaussian.h"

#include <cmath>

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

ToneMapPass::ToneMapPass(const ReinhardLocalParams& local, const glsl::GlobalCurve& curve, Dither d,
                         std::string input, const HdrTarget& target, DisplaySignal signal)
    : ToneMapPass(curve, d, std::move(input), target, signal) {
    setLocal(local);
}

ToneMapPass::ToneMapPass(const DurandParams& durand, const glsl::GlobalCurve& curve, Dither d,
                         std::string input, const HdrTarget& target, DisplaySignal signal)
    : ToneMapPass(curve, d, std::move(input), target, signal) {
    setDurand(durand);
}

void ToneMapPass::setDurand(const DurandParams& durand) {
    m_local.reset();
    m_durand = std::make_unique<DurandGpu>(durand, m_target, toneMapDefines(m_target, m_signal));
}

std::optional<DurandGpu::Report> ToneMapPass::durandReport() const {
    if (!m_durand) return std::nullopt;
    return m_durand->report();
}

namespace {
/// The std140 blocks of gaussian_blur.comp and local_select.comp.
struct BlurBlock {
    std::int32_t radius, horizontal, pad0, pad1;
};
struct LocalBlock {
    std::int32_t scales, halfMask;
    float twoPowPhi, epsilon;
};
constexpr int kMaxLocalBlurs = 13;
constexpr double kAlpha1 = 0.35355339059327373; // 1 / (2 sqrt 2), as reinhard_local.cpp
constexpr float kHalfResSigma = 2.0f;
} // namespace

void ToneMapPass::setLocal(const ReinhardLocalParams& local) {
    local.validate();
    if (local.scales + 1 > kMaxLocalBlurs)
        throw ParameterError("scales", fmt::format("the GPU pass takes at most {} (got {})",
                                                   kMaxLocalBlurs - 1, local.scales));
    m_durand.reset();
    auto l = std::make_unique<Local>();
    l->params = local;
    // m_target is the input's storage (plain float unless the input is `hdr`).
    const std::vector<std::string> defines = toneMapDefines(m_target, m_signal);
    l->luminance = gpu::Program::compute(
        gpu::loadShader("passes/tonemap/local_luminance.comp", m_target.defines()));
    l->half = gpu::Program::compute(gpu::loadShader("passes/tonemap/local_half.comp"));
    l->blur = gpu::Program::compute(gpu::loadShader("passes/tonemap/gaussian_blur.comp"));
    l->select = gpu::Program::compute(gpu::loadShader("passes/tonemap/local_select.comp", defines));
    l->blurBlock = gpu::Buffer(sizeof(BlurBlock));
    l->localBlock = gpu::Buffer(sizeof(LocalBlock));
    m_local = std::move(l);
}

void ToneMapPass::dispatchLocal(const gpu::Texture2D& hdr, const gpu::Texture2D& out) {
    Local& l = *m_local;
    const int W = hdr.width(), H = hdr.height(), blurs = l.params.scales + 1;
    const int hw = (W + 1) / 2, hh = (H + 1) / 2;
    if (l.width != W || l.height != H) { // the blurs' kernels and targets for this size
        l.width = W, l.height = H, l.halfMask = 0;
        l.L = gpu::Texture2D(GL_R32F, W, H);
        l.tmpFull = gpu::Texture2D(GL_R32F, W, H);
        l.halfL = gpu::Texture2D(GL_R32F, hw, hh);
        l.tmpHalf = gpu::Texture2D(GL_R32F, hw, hh);
        l.taps.clear(), l.radius.clear(), l.blurs.clear();
        for (int i = 0; i < blurs; ++i) {
            const float sigma = float(kAlpha1 * std::pow(1.6, i) / std::sqrt(2.0));
            const bool half = !(sigma < kHalfResSigma || std::min(W, H) < 8);
            const std::vector<float> w =
                gaussianKernel(half ? std::sqrt(sigma * sigma - 1.0f) * 0.5f : sigma);
            if (half) l.halfMask |= 1 << i;
            l.taps.emplace_back(w.size() * sizeof(float), w.data());
            l.radius.push_back(int(w.size() / 2));
            l.blurs.emplace_back(GL_R32F, half ? hw : W, half ? hh : H);
        }
    }
    auto barrier = [] {
        glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
    };
    // 1. The scaled luminance (the ToneMapBlock is bound at 0 by the caller).
    glBindTextureUnit(0, hdr.id());
    glBindImageTexture(1, l.L.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R32F);
    gpu::dispatch2D(l.luminance, W, H);
    barrier();
    if (l.halfMask) {
        glBindTextureUnit(0, l.L.id());
        glBindImageTexture(1, l.halfL.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R32F);
        gpu::dispatch2D(l.half, hw, hh);
        barrier();
    }
    // 2. The blurs: rows then columns.
    for (int i = 0; i < blurs; ++i) {
        const bool half = (l.halfMask >> i) & 1;
        const gpu::Texture2D& src = half ? l.halfL : l.L;
        const gpu::Texture2D& tmp = half ? l.tmpHalf : l.tmpFull;
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 3, l.taps[std::size_t(i)].id());
        for (int pass = 0; pass < 2; ++pass) {
            const BlurBlock b{l.radius[std::size_t(i)], pass == 0 ? 1 : 0, 0, 0};
            l.blurBlock.upload(&b, sizeof(b));
            glBindBufferBase(GL_UNIFORM_BUFFER, 1, l.blurBlock.id());
            glBindTextureUnit(0, (pass == 0 ? src : tmp).id());
            const gpu::Texture2D& dst = pass == 0 ? tmp : l.blurs[std::size_t(i)];
            glBindImageTexture(1, dst.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R32F);
            gpu::dispatch2D(l.blur, src.width(), src.height());
            barrier();
        }
    }
    // 3. Scale selection, the colour and the display encoding.
    const LocalBlock lb{l.params.scales, l.halfMask, float(std::exp2(l.params.phi)),
                        float(l.params.epsilon)};
    l.localBlock.upload(&lb, sizeof(lb));
    glBindBufferBase(GL_UNIFORM_BUFFER, 1, l.localBlock.id());
    glBindTextureUnit(0, hdr.id());
    glBindTextureUnit(2, m_blueNoise.id());
    for (int i = 0; i < blurs; ++i) glBindTextureUnit(GLuint(3 + i), l.blurs[std::size_t(i)].id());
    glBindImageTexture(1, out.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, m_signal.format());
    gpu::dispatch2D(l.select, W, H);
    glMemoryBarrier(GL_TEXTURE_UPDATE_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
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
    if (m_local) {
        dispatchLocal(hdr, out);
        return;
    }
    if (m_durand) {
        m_durand->dispatch(hdr, out, m_signal.format(), m_blueNoise, block.curve.saturation);
        return;
    }
    glBindTextureUnit(0, hdr.id());
    glBindTextureUnit(2, m_blueNoise.id());
    glBindImageTexture(1, out.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, m_signal.format());
    gpu::dispatch2D(m_program, hdr.width(), hdr.height());
    glMemoryBarrier(GL_TEXTURE_UPDATE_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
}

} // namespace chiaro::render
