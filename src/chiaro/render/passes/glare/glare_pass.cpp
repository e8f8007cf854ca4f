#include "chiaro/render/passes/glare/glare_pass.h"

#include "chiaro/core/error.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace chiaro::render {

namespace {

constexpr float kDegrees = std::numbers::pi_v<float> / 180.0f;

// The sample's chromatic-aberration colours along a streak (tap 0 is the source's).
constexpr std::array<glm::vec3, 8> kAberration{{{0.5f, 0.5f, 0.5f},
                                                {0.8f, 0.3f, 0.3f},
                                                {1.0f, 0.2f, 0.2f},
                                                {0.5f, 0.2f, 0.6f},
                                                {0.2f, 0.2f, 1.0f},
                                                {0.2f, 0.3f, 0.7f},
                                                {0.2f, 0.6f, 0.2f},
                                                {0.3f, 0.5f, 0.3f}}};

// The ghosts: magnifications about the centre (negative: mirrored through it), tints of unit
// luminance, weights summing to 1. chiaro's own set (the sample's are for its lens).
constexpr std::array<float, 4> kGhostScales{-1.0f, -1.6f, 2.2f, -3.0f};
constexpr std::array<glm::vec3, 4> kGhostTints{
    {{1.0f, 0.85f, 0.6f}, {0.7f, 0.85f, 1.1f}, {0.9f, 1.05f, 0.8f}, {1.1f, 0.9f, 1.05f}}};
constexpr std::array<float, 4> kGhostWeights{0.4f, 0.25f, 0.2f, 0.15f};

int quarter(int n) {
    return std::max(1, (n + 3) / 4);
}

} // namespace

std::vector<StarLine> starLines(StarShape shape, float rotation) {
    // The sample's star library: lines, attenuation, own inclination.
    struct Def {
        int lines;
        float attenuation, inclination;
    };
    Def def{};
    switch (shape) {
    case StarShape::None:
        return {};
    case StarShape::Cross:
        def = {4, 0.85f, 0.0f};
        break;
    case StarShape::CrossFilter:
        def = {4, 0.95f, 0.0f};
        break;
    case StarShape::SnowCross:
        def = {6, 0.96f, 20.0f};
        break;
    case StarShape::Vertical:
        def = {2, 0.96f, 0.0f};
        break;
    case StarShape::SunnyCross:
        def = {8, 0.88f, 0.0f};
        break;
    }
    std::vector<StarLine> lines;
    for (int i = 0; i < def.lines; ++i) {
        StarLine l;
        l.inclinationDegrees = def.inclination + rotation + 360.0f * float(i) / float(def.lines);
        // The sunny cross alternates long (0.95) and short (0.88) streaks.
        l.attenuation = shape == StarShape::SunnyCross && i % 2 == 0 ? 0.95f : def.attenuation;
        lines.push_back(l);
    }
    return lines;
}

void GlarePass::Params::validate() const {
    if (!(starFraction >= 0 && starFraction <= 1))
        throw ParameterError("star fraction", "must be within 0..1");
    if (!(ghostFraction >= 0 && ghostFraction <= 1))
        throw ParameterError("ghost fraction", "must be within 0..1");
    if (starFraction + ghostFraction > 1)
        throw ParameterError("star fraction", "and the ghost fraction must sum to at most 1");
    if (!(threshold >= 0) || !(offset > 0))
        throw ParameterError("glare threshold", "and offset must be >= 0 and > 0");
    if (!(key > 0)) throw ParameterError("glare key", "must be > 0");
    if (!(adapted >= 0)) throw ParameterError("glare adapted luminance", "must be >= 0");
    if (star.size() > 8) throw ParameterError("star", "has at most 8 streaks");
    for (const auto& l : star)
        if (!(l.attenuation > 0 && l.attenuation < 1) || l.passes < 1 || l.passes > 3 ||
            !(l.sampleLength > 0))
            throw ParameterError("star", "streaks need attenuation in (0, 1) and 1..3 passes");
    if (!(chromaticAberration >= 0 && chromaticAberration <= 2))
        throw ParameterError("chromatic aberration", "must be within 0..2");
}

namespace {
// The composite reads `hdr` itself when it is the input (no bloom): through the target.
std::vector<std::string> compositeDefines(const HdrTarget& target, const std::string& input) {
    std::vector<std::string> d = target.defines();
    if (input == "hdr") d.push_back("CHIARO_GLARE_INPUT_HDR 1");
    return d;
}
} // namespace

GlarePass::GlarePass(int width, int height, const Params& params, std::string input,
                     const HdrTarget& target)
    : m_params(params), m_inputName(std::move(input)), m_target(target),
      m_bright(GL_RGBA16F, quarter(width), quarter(height),
               gpu::fullMipLevels(quarter(width), quarter(height))),
      m_lineA(GL_RGBA16F, quarter(width), quarter(height)),
      m_lineB(GL_RGBA16F, quarter(width), quarter(height)),
      m_star(GL_RGBA16F, quarter(width), quarter(height)),
      m_ghost(GL_RGBA16F, quarter(width), quarter(height)),
      m_brightProgram(gpu::Program::compute(
          gpu::loadShader("passes/glare/glare_bright.comp", target.defines()))),
      m_starProgram(gpu::Program::compute(gpu::loadShader("passes/glare/glare_star.comp"))),
      m_ghostProgram(gpu::Program::compute(gpu::loadShader("passes/glare/glare_ghost.comp"))),
      m_composite(gpu::Program::compute(gpu::loadShader("passes/glare/glare_composite.comp",
                                                        compositeDefines(target, m_inputName)))),
      m_block(sizeof(GlareBlock)) {
    params.validate();
    for (const gpu::Texture2D* t : {&m_lineA, &m_lineB, &m_star, &m_ghost}) {
        glTextureParameteri(t->id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTextureParameteri(t->id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTextureParameteri(t->id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTextureParameteri(t->id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    }
    glTextureParameteri(m_bright.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTextureParameteri(m_bright.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(m_bright.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

void GlarePass::setParams(const Params& params) {
    params.validate();
    m_params = params;
}

void GlarePass::declare(PassBuilder& b) {
    const FrameSize& s = b.frameSize();
    if (quarter(s.width) != m_star.width() || quarter(s.height) != m_star.height())
        throw Error("glare: made for another frame size than the graph's");
    m_input = b.read(m_inputName);
    m_hdr.declare(b, m_target);
    m_adaptation = b.read("adaptation");
    m_out = b.createTexture("glared", {GL_RGBA16F, Extent::Output});
    b.publishTexture("glare.bright", m_bright);
    b.publishTexture("glare.star", m_star);
    b.publishTexture("glare.ghosts", m_ghost);
}

void GlarePass::execute(const PassContext& ctx) {
    const gpu::Texture2D& hdr = m_hdr.bind(ctx);
    run(ctx.texture(m_input), hdr, ctx.texture(m_out), &ctx.buffer(m_adaptation));
}

void GlarePass::run(const gpu::Texture2D& input, const gpu::Texture2D& hdr,
                    const gpu::Texture2D& out, const gpu::Buffer* adaptation) const {
    const Params& p = m_params;
    if (p.adapted <= 0.0f && !adaptation)
        throw Error("glare: a bright pass relative to the adaptation needs its state");
    if (adaptation) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, adaptation->id());
    const auto barrier = [] {
        glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
    };
    GlareBlock block{};
    // Without streaks the star moves nothing (its fraction would only be taken away).
    block.params = {
        p.threshold,     p.offset, p.key, p.adapted, p.star.empty() ? 0.0f : p.starFraction,
        p.ghostFraction, 0.0f,     0.0f};
    m_block.upload(&block, sizeof(block));
    glBindBufferBase(GL_UNIFORM_BUFFER, 0, m_block.id());
    const int qw = m_star.width(), qh = m_star.height();

    // The bright part, and its MIP chain for the ghosts' minification.
    glBindTextureUnit(0, hdr.id());
    glBindImageTexture(0, m_bright.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA16F);
    gpu::dispatch2D(m_brightProgram, qw, qh);
    barrier();
    glGenerateTextureMipmap(m_bright.id());

    // The star: each streak's passes ping-pong between the line textures; the last one adds
    // streak / lines into the star.
    const float zero[4] = {0, 0, 0, 0};
    glClearTexImage(m_star.id(), 0, GL_RGBA, GL_FLOAT, zero);
    barrier();
    glUseProgram(m_starProgram.id());
    const GLint stepLocation = m_starProgram.uniform("uStep");
    const GLint weightsLocation = m_starProgram.uniform("uWeights[0]");
    const GLint accumulateLocation = m_starProgram.uniform("uAccumulate");
    const float ca = p.chromaticAberration;
    for (const StarLine& line : p.star) {
        const float angle = line.inclinationDegrees * kDegrees;
        // On screen, counter-clockwise from +x; texture rows run down the screen.
        const glm::vec2 direction(std::cos(angle), -std::sin(angle));
        const gpu::Texture2D* src = &m_bright;
        for (int pass = 0; pass < line.passes; ++pass) {
            const float scale = std::pow(8.0f, float(pass));
            std::array<glm::vec3, 8> w{};
            glm::vec3 sum(0.0f);
            for (int k = 0; k < 8; ++k) {
                const float fade = std::pow(line.attenuation, scale * float(k));
                // Colours only on the last pass: the earlier ones build the streak's length.
                const glm::vec3 tint =
                    pass == line.passes - 1
                        ? glm::max(glm::mix(glm::vec3(0.5f), kAberration[std::size_t(k)], ca),
                                   glm::vec3(0.0f))
                        : glm::vec3(1.0f);
                w[std::size_t(k)] = tint * fade;
                sum += w[std::size_t(k)];
            }
            for (auto& v : w) v /= glm::max(sum, glm::vec3(1e-9f)); // each channel sums to 1
            const bool last = pass == line.passes - 1;
            const gpu::Texture2D* dst = last ? &m_star : (src == &m_lineA ? &m_lineB : &m_lineA);
            glProgramUniform2f(m_starProgram.id(), stepLocation,
                               direction.x * line.sampleLength * scale,
                               direction.y * line.sampleLength * scale);
            glProgramUniform3fv(m_starProgram.id(), weightsLocation, 8, &w[0].x);
            glProgramUniform1f(m_starProgram.id(), accumulateLocation,
                               last ? 1.0f / float(p.star.size()) : 0.0f);
            glBindTextureUnit(0, src->id());
            glBindImageTexture(0, dst->id(), 0, GL_FALSE, 0, GL_READ_WRITE, GL_RGBA16F);
            gpu::dispatch2D(m_starProgram, qw, qh);
            barrier();
            src = dst;
        }
    }

    // The ghosts.
    // Tints of unit luminance, weighted; then scaled so that no channel's sum exceeds 1:
    // the ghosts add no energy in any channel.
    std::array<glm::vec3, 4> tints{};
    glm::vec3 sum(0.0f);
    for (std::size_t i = 0; i < 4; ++i) {
        const glm::vec3 t = kGhostTints[i];
        tints[i] = t / (0.2126f * t.x + 0.7152f * t.y + 0.0722f * t.z) * kGhostWeights[i];
        sum += tints[i];
    }
    const float largest = std::max({sum.x, sum.y, sum.z, 1.0f});
    for (auto& t : tints) t /= largest;
    glProgramUniform1fv(m_ghostProgram.id(), m_ghostProgram.uniform("uScales[0]"), 4,
                        kGhostScales.data());
    glProgramUniform3fv(m_ghostProgram.id(), m_ghostProgram.uniform("uTints[0]"), 4, &tints[0].x);
    glBindTextureUnit(0, m_bright.id());
    glBindImageTexture(0, m_ghost.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA16F);
    gpu::dispatch2D(m_ghostProgram, qw, qh);
    barrier();

    glBindTextureUnit(0, input.id());
    glBindTextureUnit(1, hdr.id());
    glBindTextureUnit(2, m_star.id());
    glBindTextureUnit(3, m_ghost.id());
    glBindImageTexture(0, out.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA16F);
    gpu::dispatch2D(m_composite, input.width(), input.height());
    barrier();
}

} // namespace chiaro::render
