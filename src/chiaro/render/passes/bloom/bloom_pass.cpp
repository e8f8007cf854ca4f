#include "chiaro/render/passes/bloom/bloom_pass.h"

#include "chiaro/core/error.h"
#include "chiaro/hdr/spencer_glare.h"

#include <algorithm>
#include <cmath>
#include <glm/trigonometric.hpp>

namespace chiaro::render {

namespace {
// Game bloom stops at levels of 5 texels; a chain asked for more than 6 levels (the eye's
// glare, whose veil reaches across the frame) goes down to 2 texels.
int chainLevels(int width, int height, int wanted) {
    const int smallest = wanted > 6 ? 1 : 4;
    int levels = 1, w = std::max(1, width / 2), h = std::max(1, height / 2);
    while (levels < wanted && w > smallest && h > smallest) {
        w /= 2;
        h /= 2;
        ++levels;
    }
    return levels;
}
} // namespace

BloomPass::BloomPass(int width, int height, int levels, const HdrTarget& target)
    : m_target(target), m_levels(chainLevels(width, height, levels)),
      m_chain(GL_RGBA16F, std::max(1, width / 2), std::max(1, height / 2), m_levels),
      m_prefilter(gpu::Program::compute(
          gpu::loadShader("passes/bloom/bloom_prefilter.comp", target.defines()))),
      m_down(gpu::Program::compute(gpu::loadShader("passes/bloom/bloom_down.comp"))),
      m_up(gpu::Program::compute(gpu::loadShader("passes/bloom/bloom_up.comp"))),
      m_composite(gpu::Program::compute(
          gpu::loadShader("passes/bloom/bloom_composite.comp", target.defines()))),
      m_eyeComposite(gpu::Program::compute(
          gpu::loadShader("passes/bloom/bloom_eye_composite.comp", target.defines()))),
      m_block(sizeof(BloomBlock)) {
    glTextureParameteri(m_chain.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
}

BloomPass::BloomPass(int width, int height, const Params& params, int levels,
                     const HdrTarget& target)
    : BloomPass(width, height, levels, target) {
    m_params = params;
}

void BloomPass::declare(PassBuilder& b) {
    const FrameSize& s = b.frameSize();
    if (std::max(1, s.width / 2) != m_chain.width() ||
        std::max(1, s.height / 2) != m_chain.height())
        throw Error("bloom: made for another frame size than the graph's");
    m_hdr.declare(b, m_target);
    m_adaptation = b.read("adaptation");
    m_out = b.createTexture("bloomed", {GL_RGBA16F, Extent::Output});
    b.publishTexture("bloom.chain", m_chain); // its levels, for the pipeline views
}

void BloomPass::execute(const PassContext& ctx) {
    // The angle of a pixel at the centre of the output camera (small-angle).
    const Camera& cam = ctx.frame().camera;
    const float fovX =
        2.0f * std::atan(std::tan(glm::radians(cam.fovYDegrees) * 0.5f) * cam.aspect());
    run(m_hdr.bind(ctx), ctx.texture(m_out), m_params, &ctx.buffer(m_adaptation),
        glm::degrees(fovX) / float(std::max(cam.width, 1)));
}

std::vector<float> BloomPass::eyeWeights(int levels, float degreesPerPixel, float frameRadius) {
    // Level l is a box blur 2^(l+1) pixels wide, read bilinearly: it holds the PSF's light
    // out to about 0.75 of its width. The pixel keeps what falls within the first level's
    // reach; each level gets the annulus up to the next one's; the last takes the rest.
    const auto weights = hdr::spencerWeights(0.0);
    const auto within = [&](double px) {
        return hdr::spencerEnergyWithin(px * degreesPerPixel, weights);
    };
    // The PSF over the visual field (90°) is the whole; what falls past the frame's corners
    // leaves it (as in chiaro glare), and the rest past the last level's reach goes to the
    // last level.
    const double total = hdr::spencerEnergyWithin(90.0, weights);
    const double inFrame = within(std::max(double(frameRadius), 1.0));
    std::vector<float> w(std::size_t(levels) + 1);
    double previous = within(0.75);
    w[0] = float(previous / total);
    for (int l = 0; l < levels; ++l) {
        const double next =
            l + 1 < levels ? std::min(within(0.75 * std::exp2(l + 2)), inFrame) : inFrame;
        w[std::size_t(l) + 1] = float(std::max(0.0, next - previous) / total);
        previous = std::max(previous, next);
    }
    return w;
}

void BloomPass::Params::validate() const {
    if (!(strength >= 0 && strength <= 1))
        throw ParameterError("bloom strength",
                             fmt::format("must be within 0..1 (got {})", strength));
    if (!(threshold >= 0)) throw ParameterError("bloom threshold", "must be >= 0");
    if (!(knee >= 0 && knee <= 1)) throw ParameterError("bloom knee", "must be within 0..1");
}

void BloomPass::setParams(const Params& params) {
    params.validate();
    m_params = params;
}

void BloomPass::run(const gpu::Texture2D& hdr, const gpu::Texture2D& out, const Params& given,
                    const gpu::Buffer* adaptation, float degreesPerPixel) const {
    given.validate();
    Params p = given;
    if (p.eye) { // the whole frame goes down the chain: no threshold, box filter
        p.relative = false;
        p.threshold = 0.0f;
        p.knee = 0.0f;
        p.filter = Params::Filter::Box;
    }
    if (p.relative && !adaptation)
        throw Error("bloom: a relative threshold needs the adaptation state");
    if (adaptation) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, adaptation->id());
    const auto barrier = [] {
        glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
    };
    auto levelSize = [&](int level) {
        return glm::ivec2(std::max(1, m_chain.width() >> level),
                          std::max(1, m_chain.height() >> level));
    };
    BloomBlock block{};
    block.params = {p.threshold, p.relative ? 1 : 0, p.knee, p.strength, int(p.filter)};
    m_block.upload(&block, sizeof(block));
    glBindBufferBase(GL_UNIFORM_BUFFER, 0, m_block.id());
    glBindTextureUnit(0, hdr.id());
    glBindImageTexture(0, m_chain.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA16F);
    gpu::dispatch2D(m_prefilter, levelSize(0).x, levelSize(0).y);
    barrier();
    glBindTextureUnit(0, m_chain.id());
    for (int level = 1; level < m_levels; ++level) {
        m_down.set("uSrcLevel", level - 1);
        glBindImageTexture(0, m_chain.id(), level, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA16F);
        gpu::dispatch2D(m_down, levelSize(level).x, levelSize(level).y);
        barrier();
    }
    if (p.eye) {
        const std::vector<float> w = eyeWeights(
            m_levels, degreesPerPixel, 0.5f * std::hypot(float(hdr.width()), float(hdr.height())));
        m_eyeComposite.set("uCentre", w[0]);
        glProgramUniform1fv(m_eyeComposite.id(), m_eyeComposite.uniform("uWeights[0]"),
                            GLsizei(m_levels), w.data() + 1);
        m_eyeComposite.set("uLevels", m_levels);
        glBindTextureUnit(0, hdr.id());
        glBindTextureUnit(1, m_chain.id());
        glBindImageTexture(0, out.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA16F);
        gpu::dispatch2D(m_eyeComposite, hdr.width(), hdr.height());
        barrier();
        return;
    }
    for (int level = m_levels - 2; level >= 0; --level) {
        m_up.set("uDstLevel", level);
        glBindImageTexture(0, m_chain.id(), level, GL_FALSE, 0, GL_READ_WRITE, GL_RGBA16F);
        gpu::dispatch2D(m_up, levelSize(level).x, levelSize(level).y);
        barrier();
    }
    glBindTextureUnit(0, hdr.id());
    glBindTextureUnit(1, m_chain.id());
    glBindImageTexture(0, out.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA16F);
    gpu::dispatch2D(m_composite, hdr.width(), hdr.height());
    barrier();
}

} // namespace chiaro::render
