#include "chiaro/render/passes/ssao/ssao_pass.h"

#include "chiaro/ao/raytraced.h"
#include "chiaro/core/error.h"
#include "chiaro/io/encode.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <glm/matrix.hpp>
#include <glm/trigonometric.hpp>

namespace chiaro::render {

const char* ssaoMethodName(SsaoMethod m) {
    return enumName<SsaoMethod>(kSsaoMethodNames, m).data(); // the table's literals end in NUL
}

SsaoMethod parseSsaoMethod(std::string_view name) {
    return parseEnum<SsaoMethod>(kSsaoMethodNames, name, "AO method");
}

SsaoQuality parseSsaoQuality(std::string_view name) {
    return parseEnum<SsaoQuality>(kSsaoQualityNames, name, "AO quality");
}

SsaoNoise parseSsaoNoise(std::string_view name) {
    return parseEnum<SsaoNoise>(kSsaoNoiseNames, name, "AO noise");
}

void SsaoParams::applyQuality(SsaoQuality q) {
    const int i = int(q);
    static constexpr int kPoints[4] = {8, 16, 32, 64};
    static constexpr int kHbao[4][2] = {{4, 3}, {6, 4}, {8, 6}, {16, 8}};
    static constexpr int kGtao[4][2] = {{1, 4}, {2, 4}, {2, 6}, {4, 10}};
    crytek.samples = hemisphere.samples = kPoints[i];
    hbao.directions = kHbao[i][0];
    hbao.steps = kHbao[i][1];
    gtao.slices = kGtao[i][0];
    gtao.steps = kGtao[i][1];
}

void SsaoParams::validate() const {
    if (!(std::isfinite(radius) && radius > 0))
        throw ParameterError("radius", fmt::format("must be a positive number (got {})", radius));
    if (!(crytek.epsilon >= 0 && hemisphere.bias >= 0 && std::isfinite(crytek.epsilon) &&
          std::isfinite(hemisphere.bias)))
        throw UsageError("AO bias/epsilon must be >= 0");
    if (!(hbao.tangentBiasDegrees >= 0 && hbao.tangentBiasDegrees < 90))
        throw UsageError("HBAO tangent bias must be within [0, 90) degrees");
    if (!(gtao.falloff > 0 && gtao.falloff <= 1))
        throw ParameterError("GTAO falloff", "must be within (0, 1] (a fraction of the radius)");
    if (!(gtao.thickness >= 0 && gtao.thickness <= 1))
        throw ParameterError("GTAO thickness", "must be within [0, 1]");
    if (!(blurDepthSigma > 0 && std::isfinite(blurDepthSigma)))
        throw UsageError("AO blur depth sigma must be positive");
    if (!(maxPixelRadius >= 1 && std::isfinite(maxPixelRadius)))
        throw UsageError("AO max pixel radius must be >= 1");
}

std::vector<std::string> SsaoParams::clampCounts() {
    std::vector<std::string> warnings;
    auto clampOne = [&](int& v, int lo, int hi, const char* what) {
        const int c = std::clamp(v, lo, hi);
        if (c != v)
            warnings.push_back(
                fmt::format("{} {} is outside {}..{}: clamped to {}", what, v, lo, hi, c));
        v = c;
    };
    clampOne(crytek.samples, 1, 256, "crytek samples");
    clampOne(hemisphere.samples, 1, 256, "hemisphere samples");
    clampOne(hbao.directions, 1, 64, "hbao directions");
    clampOne(hbao.steps, 1, 64, "hbao steps");
    clampOne(gtao.slices, 1, 64, "gtao slices");
    clampOne(gtao.steps, 1, 64, "gtao steps");
    clampOne(iterations, 1, 256, "AO iterations");
    clampOne(blurRadius, 0, 16, "AO blur radius");
    clampOne(temporalFrames, 1, 256, "AO temporal frames");
    return warnings;
}

glsl::SsaoSettings shaderSettings(const SsaoParams& p) {
    glsl::SsaoSettings s{};
    s.radius = p.radius;
    s.maxPixelRadius = p.maxPixelRadius;
    s.halo = p.haloFix ? 1 : 0;
    switch (p.method) {
    case SsaoMethod::Crytek:
        s.samples = p.crytek.samples;
        s.bias = p.crytek.epsilon;
        s.normalise = p.crytek.normalise ? 1 : 0;
        break;
    case SsaoMethod::Hemisphere:
        s.samples = p.hemisphere.samples;
        s.bias = p.hemisphere.bias;
        break;
    case SsaoMethod::Hbao:
        s.samples = p.hbao.directions;
        s.steps = p.hbao.steps;
        s.bias = glm::radians(p.hbao.tangentBiasDegrees);
        s.falloff = p.hbao.attenuation ? 1.0f : 0.0f;
        s.halo = 0;
        break;
    case SsaoMethod::Gtao:
        s.samples = p.gtao.slices;
        s.steps = p.gtao.steps;
        s.falloff = p.gtao.falloff;
        s.thickness = p.gtao.thickness;
        s.depthMips = p.gtao.depthMips ? 1 : 0;
        s.halo = 0;
        break;
    }
    return s;
}

SsaoEstimateBlock estimateBlock(const SsaoParams& p, int width, int height,
                                const glm::mat4& projection, int frame) {
    const float far = projection[3][2] / (1.0f + projection[2][2]);
    SsaoEstimateBlock block{};
    block.settings = shaderSettings(p);
    block.camera = {glm::vec2(width, height),
                    glm::vec2(1.0f / projection[0][0], 1.0f / projection[1][1])};
    block.frame.backgroundDepth = far * 0.999f; // linear depths at or beyond: sky
    block.frame.scale = p.halfResolution ? 2 : 1;
    block.frame.noiseKind = int(p.noise);
    block.frame.frame = frame;
    block.frame.iterations = p.iterations;
    block.frame.writeBent = p.method == SsaoMethod::Gtao ? 1 : 0;
    return block;
}

Camera guardBandCamera(const Camera& camera, int pixels) {
    if (pixels <= 0) return camera;
    Camera c = camera;
    c.width = camera.width + 2 * pixels;
    c.height = camera.height + 2 * pixels;
    const float t =
        std::tan(glm::radians(camera.fovYDegrees) * 0.5f) * float(c.height) / float(camera.height);
    c.fovYDegrees = glm::degrees(2.0f * std::atan(t));
    return c;
}

namespace {
constexpr GLbitfield kBarrier = GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT;

int depthLevels(int w, int h) {
    int levels = 1;
    while (levels < ScreenSpaceAoPass::kDepthLevels && std::max(w, h) >> levels >= 1) ++levels;
    return levels;
}

gpu::Texture2D blueNoiseTexture() {
    gpu::Texture2D t(GL_R32F, 64, 64);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTextureSubImage2D(t.id(), 0, 0, 0, 64, 64, GL_RED, GL_FLOAT, blueNoise64().data());
    return t;
}

gpu::Program makeEstimateProgram(SsaoMethod m) {
    return gpu::Program::compute(gpu::loadShader("passes/ssao/estimate.comp",
                                                 {fmt::format("CHIARO_SSAO_METHOD {}", int(m))}));
}

struct Timed { // begins a timer on construction, ends it on destruction
    gpu::GpuTimers* timers;
    Timed(gpu::GpuTimers* t, const char* name) : timers(t) {
        if (timers) timers->begin(name);
    }
    ~Timed() {
        if (timers) timers->end();
    }
    Timed(const Timed&) = delete;
    Timed& operator=(const Timed&) = delete;
};
} // namespace

BilateralBlurPass::BilateralBlurPass(bool rgba)
    : m_rgba(rgba),
      m_program(gpu::Program::compute(gpu::loadShader(
          "passes/ssao/bilateral_blur.comp",
          rgba ? std::vector<std::string>{"CHIARO_BLUR_RGBA 1"} : std::vector<std::string>{}))) {}

void BilateralBlurPass::run(const gpu::Texture2D& in, const gpu::Texture2D& linearDepth,
                            const gpu::Texture2D& tmp, const gpu::Texture2D& out, int radius,
                            float depthSigma, int depthLevel) const {
    m_program.set("uRadius", radius);
    m_program.set("uDepthSigma", depthSigma);
    m_program.set("uDepthLevel", depthLevel);
    const gpu::Texture2D* src[2] = {&in, &tmp};
    const gpu::Texture2D* dst[2] = {&tmp, &out};
    for (int pass = 0; pass < 2; ++pass) {
        m_program.set("uDirection", glm::ivec2(pass == 0, pass == 1));
        glBindTextureUnit(0, src[pass]->id());
        glBindTextureUnit(1, linearDepth.id());
        glBindImageTexture(0, dst[pass]->id(), 0, GL_FALSE, 0, GL_WRITE_ONLY,
                           m_rgba ? GL_RGBA16F : GL_R16F);
        gpu::dispatch2D(m_program, out.width(), out.height());
        glMemoryBarrier(kBarrier);
    }
}

ScreenSpaceAoPass::ScreenSpaceAoPass(int width, int height, const SsaoParams& params)
    : m_width(width), m_height(height), m_params(params),
      m_linear(gpu::Program::compute(gpu::loadShader("passes/ssao/linear_depth.comp"))),
      m_mip(gpu::Program::compute(gpu::loadShader("passes/ssao/depth_mip.comp"))),
      m_depthBlur(gpu::Program::compute(gpu::loadShader("passes/ssao/depth_blur.comp"))),
      m_estimate(makeEstimateProgram(params.method)),
      m_upsample(gpu::Program::compute(gpu::loadShader("passes/ssao/upsample.comp"))),
      m_temporal(gpu::Program::compute(gpu::loadShader("passes/ssao/temporal.comp"))),
      m_estimateBlock(sizeof(SsaoEstimateBlock)) {
    m_params.validate();
    if (!m_params.clampCounts().empty())
        throw UsageError("AO sample counts out of range: call SsaoParams::clampCounts first");
    const int ew = params.halfResolution ? (width + 1) / 2 : width;
    const int eh = params.halfResolution ? (height + 1) / 2 : height;
    m_depth = gpu::Texture2D(GL_R32F, width, height, depthLevels(width, height));
    m_blurredDepth = gpu::Texture2D(GL_R32F, width, height);
    m_tmpDepth = gpu::Texture2D(GL_R32F, width, height);
    m_blueNoise = blueNoiseTexture();
    m_raw = gpu::Texture2D(GL_R16F, ew, eh);
    m_bent = gpu::Texture2D(GL_RGBA16F, ew, eh);
    if (params.blurBentNormals && params.method == SsaoMethod::Gtao && params.blur &&
        params.blurRadius > 0) {
        m_blurRgba.emplace(true);
        m_bentTmp = gpu::Texture2D(GL_RGBA16F, ew, eh);
        m_bentBlurred = gpu::Texture2D(GL_RGBA16F, ew, eh);
    }
    m_full = gpu::Texture2D(GL_R16F, width, height);
    m_temporalOut = gpu::Texture2D(GL_R16F, width, height);
    m_blurTmp = gpu::Texture2D(GL_R16F, width, height);
    m_blurOut = gpu::Texture2D(GL_R16F, width, height);
    for (auto& h : m_history) h = gpu::Texture2D(GL_RG16F, width, height);
    m_historyDepth[0] = gpu::Texture2D(GL_R32F, width, height);
    // The chain's last stage is known from the parameters: its output is the result.
    m_result = &m_raw;
    if (params.halfResolution) m_result = &m_full;
    if (params.temporal) m_result = &m_temporalOut;
    if (params.blur && params.blurRadius > 0) m_result = &m_blurOut;
}

void ScreenSpaceAoPass::setParams(const SsaoParams& params) {
    params.validate();
    SsaoParams same = params; // what may change: the numbers of the estimate's block
    same.radius = m_params.radius;
    same.gtao.falloff = m_params.gtao.falloff;
    same.gtao.thickness = m_params.gtao.thickness;
    if (!(same == m_params))
        throw Error("ssao: only the radius, falloff and thickness change without a new pass");
    m_params = params;
}

void ScreenSpaceAoPass::declare(PassBuilder& b) {
    const FrameSize& s = b.frameSize();
    if (s.paddedWidth() != m_width || s.paddedHeight() != m_height)
        throw Error("screen-space AO: made for another G-buffer size than the graph's");
    m_gbuffer = {};
    for (GBufferTarget t : {kGBufferNormal, kGBufferViewDepth})
        m_gbuffer[std::size_t(t)] = b.read(kGBufferNames[t]);
    b.publishTexture("ao", *m_result);
    b.publishTexture("ao.bentNormals", bentNormals());
}

void ScreenSpaceAoPass::execute(const PassContext& ctx) {
    run(GBufferPass::view(ctx, m_gbuffer), ctx.frame().view, ctx.frame().projection,
        ctx.frame().cut, &ctx.timers());
}

void ScreenSpaceAoPass::run(const GBufferView& g, const glm::mat4& view,
                            const glm::mat4& projection, bool cut, gpu::GpuTimers* timers) {
    if (g.width() != m_width || g.height() != m_height)
        throw Error("screen-space AO: the G-buffer's size differs from the pass's");
    const SsaoParams& p = m_params;
    const glm::vec2 depthParams(projection[3][2], projection[2][2]);
    const float far = depthParams.x / (1.0f + depthParams.y);
    const glm::vec2 ndcToView(1.0f / projection[0][0], 1.0f / projection[1][1]);
    {
        Timed t(timers, "ao.prepare");
        m_linear.set("uFar", far);
        glBindTextureUnit(0, g.viewDepth->id());
        glBindImageTexture(0, m_depth.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R32F);
        gpu::dispatch2D(m_linear, m_width, m_height);
        glMemoryBarrier(kBarrier);
        GLint levels = 1;
        glGetTextureParameteriv(m_depth.id(), GL_TEXTURE_IMMUTABLE_LEVELS, &levels);
        m_mip.set("uRadius", p.radius);
        for (int level = 1; level < levels; ++level) {
            m_mip.set("uSrcLevel", level - 1);
            glBindTextureUnit(0, m_depth.id());
            glBindImageTexture(0, m_depth.id(), level, GL_FALSE, 0, GL_WRITE_ONLY, GL_R32F);
            gpu::dispatch2D(m_mip, std::max(1, m_width >> level), std::max(1, m_height >> level));
            glMemoryBarrier(kBarrier);
        }
        if (p.haloFix) {
            const gpu::Texture2D* src[2] = {&m_depth, &m_tmpDepth};
            const gpu::Texture2D* dst[2] = {&m_tmpDepth, &m_blurredDepth};
            m_depthBlur.set("uRadius", 4);
            for (int pass = 0; pass < 2; ++pass) {
                m_depthBlur.set("uDirection", glm::ivec2(pass == 0, pass == 1));
                glBindTextureUnit(0, src[pass]->id());
                glBindImageTexture(0, dst[pass]->id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R32F);
                gpu::dispatch2D(m_depthBlur, m_width, m_height);
                glMemoryBarrier(kBarrier);
            }
        }
    }
    {
        Timed t(timers, "ao.estimate");
        const SsaoEstimateBlock block =
            estimateBlock(p, m_width, m_height, projection, p.temporal ? m_frame : 0);
        m_estimateBlock.upload(&block, sizeof(block));
        glBindBufferBase(GL_UNIFORM_BUFFER, 0, m_estimateBlock.id());
        const gpu::Program& e = m_estimate;
        const GLuint textures[4] = {m_depth.id(), p.haloFix ? m_blurredDepth.id() : m_depth.id(),
                                    g.normal->id(), m_blueNoise.id()};
        glBindTextures(0, 4, textures);
        glBindImageTexture(0, m_raw.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R16F);
        glBindImageTexture(1, m_bent.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA16F);
        gpu::dispatch2D(e, m_raw.width(), m_raw.height());
        glMemoryBarrier(kBarrier);
    }
    const gpu::Texture2D* current = &m_raw;
    if (p.halfResolution) {
        Timed t(timers, "ao.upsample");
        glBindTextureUnit(0, m_raw.id());
        glBindTextureUnit(1, m_depth.id());
        glBindImageTexture(0, m_full.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R16F);
        gpu::dispatch2D(m_upsample, m_width, m_height);
        glMemoryBarrier(kBarrier);
        current = &m_full;
    }
    if (p.temporal) {
        Timed t(timers, "ao.temporal");
        const gpu::Program& tp = m_temporal;
        tp.set("uNdcToView", ndcToView);
        tp.set("uCurrentToPrevious", m_previousView * glm::inverse(view));
        tp.set("uBackgroundDepth", far * 0.999f);
        tp.set("uMaxFrames", p.temporalFrames);
        tp.set("uReset", cut || !m_haveHistory ? 1 : 0);
        const int next = 1 - m_historyIndex;
        const GLuint textures[4] = {current->id(), m_depth.id(), m_history[m_historyIndex].id(),
                                    m_historyDepth[0].id()};
        glBindTextures(0, 4, textures);
        glBindImageTexture(0, m_history[next].id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RG16F);
        glBindImageTexture(1, m_temporalOut.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R16F);
        gpu::dispatch2D(tp, m_width, m_height);
        glMemoryBarrier(kBarrier | GL_TEXTURE_UPDATE_BARRIER_BIT);
        glCopyImageSubData(m_depth.id(), GL_TEXTURE_2D, 0, 0, 0, 0, m_historyDepth[0].id(),
                           GL_TEXTURE_2D, 0, 0, 0, 0, m_width, m_height, 1);
        m_historyIndex = next;
        m_haveHistory = true;
        m_previousView = view;
        ++m_frame;
        current = &m_temporalOut;
    }
    if (p.blur && p.blurRadius > 0) {
        Timed t(timers, "ao.blur");
        m_blur.run(*current, m_depth, m_blurTmp, m_blurOut, p.blurRadius, p.blurDepthSigma);
        current = &m_blurOut;
        if (m_blurRgba)
            m_blurRgba->run(m_bent, m_depth, m_bentTmp, m_bentBlurred, p.blurRadius,
                            p.blurDepthSigma, p.halfResolution ? 1 : 0);
    }
    if (current != m_result) throw Error("screen-space AO: the chain ended elsewhere than planned");
}

} // namespace chiaro::render
