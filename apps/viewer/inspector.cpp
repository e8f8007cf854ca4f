#include "inspector.h"

#include "chiaro/gpu/shader_source.h"

#include <fmt/format.h>

namespace chiaro::viewer {

namespace {

bool isDepth(GLenum f) {
    return f == GL_DEPTH_COMPONENT32F || f == GL_DEPTH_COMPONENT24 || f == GL_DEPTH_COMPONENT16 ||
           f == GL_DEPTH_COMPONENT32;
}
bool isOneChannel(GLenum f) {
    return f == GL_R8 || f == GL_R16F || f == GL_R32F || f == GL_R16 || isDepth(f);
}
bool contains(const std::string& s, const char* part) {
    return s.find(part) != std::string::npos;
}

} // namespace

InspectView defaultInspectView(const std::string& name, GLenum format) {
    InspectView v;
    if (format == GL_RGBA8 && name == "display") return v; // raw: already display codes
    if (contains(name, "viewDepth")) {
        v.mode = InspectMode::Grey;
        v.lo = 0.0f;
        v.hi = 20.0f;
        v.unit = "scene units (view depth)";
    } else if (isDepth(format)) {
        v.mode = InspectMode::Grey;
        v.lo = 0.9f; // reversed or not, the interesting part of a depth buffer is near 1
        v.hi = 1.0f;
        v.unit = "window depth";
    } else if (contains(name, "normal") && format == GL_RG16_SNORM) {
        v.mode = InspectMode::Normal;
        v.unit = "octahedral normal";
    } else if (contains(name, "ao") && isOneChannel(format)) {
        v.mode = InspectMode::Grey;
        v.unit = "accessibility (1 open, 0 occluded)";
    } else if (name == "hdr" || name == "bloomed" || contains(name, "emissive") ||
               contains(name, "bloom")) {
        v.mode = InspectMode::FalseColour;
        v.lo = -2.0f; // 0.01 .. 10^5 cd/m²: night to sunlit snow
        v.hi = 5.0f;
        v.unit = "cd/m²";
    } else if (contains(name, "bent")) {
        v.mode = InspectMode::Colour;
        v.lo = 1.0f;
        v.unit = "view-space bent normal";
    } else if (isOneChannel(format)) {
        v.mode = InspectMode::Grey;
    } else if (format == GL_RGBA8) {
        v.mode = InspectMode::Raw;
    } else {
        v.mode = InspectMode::Colour;
        v.lo = 1.0f;
        v.unit = "linear";
    }
    return v;
}

Inspector::Inspector()
    : m_program(gpu::Program::compute(gpu::loadShader("viewer/inspect.comp"))),
      m_sampler(GL_NEAREST, GL_CLAMP_TO_EDGE) {
    glSamplerParameteri(m_sampler.id(), GL_TEXTURE_COMPARE_MODE, GL_NONE);
}

const gpu::Texture2D& Inspector::draw(const gpu::Texture2D& source, const InspectView& view) {
    return run(m_program, source, view);
}

const gpu::Texture2D& Inspector::draw(const gpu::Texture2D& source, const InspectView& view,
                                      const render::HdrTarget& target, const gpu::Buffer& block) {
    if (!target.needsBlock()) return draw(source, view);
    if (m_hdrTarget != target) { // compiled for the renderer's storage, once
        std::vector<std::string> defines = target.defines();
        defines.push_back("CHIARO_INSPECT_HDR_TARGET 1");
        m_hdrProgram = gpu::Program::compute(gpu::loadShader("viewer/inspect.comp", defines));
        m_hdrTarget = target;
    }
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, render::kHdrTargetBlockBinding, block.id());
    return run(m_hdrProgram, source, view);
}

const gpu::Texture2D& Inspector::run(const gpu::Program& program, const gpu::Texture2D& source,
                                     const InspectView& view) {
    if (m_target.width() != source.width() || m_target.height() != source.height())
        m_target = gpu::Texture2D(GL_RGBA8, source.width(), source.height());
    glUseProgram(program.id());
    program.set("uMode", int(view.mode));
    program.set("uChannel", view.channel);
    program.set("uLo", view.lo);
    program.set("uHi", view.hi);
    glBindTextureUnit(0, source.id());
    // A sampler object of its own: no depth comparison (the shadow map's texture compares),
    // plain texel fetches of any format.
    glBindSampler(0, m_sampler.id());
    glBindImageTexture(0, m_target.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA8);
    gpu::dispatch2D(program, source.width(), source.height());
    glBindSampler(0, 0);
    glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_FRAMEBUFFER_BARRIER_BIT |
                    GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
    return m_target;
}

glm::vec4 Inspector::probe(const gpu::Texture2D& source, int x, int y) {
    glm::vec4 v(0.0f);
    if (x < 0 || y < 0 || x >= source.width() || y >= source.height()) return v;
    if (isDepth(source.format()))
        glGetTextureSubImage(source.id(), 0, x, y, 0, 1, 1, 1, GL_DEPTH_COMPONENT, GL_FLOAT,
                             sizeof(float), &v.x);
    else
        glGetTextureSubImage(source.id(), 0, x, y, 0, 1, 1, 1, GL_RGBA, GL_FLOAT, sizeof(v), &v);
    return v;
}

glm::vec4 Inspector::probe(const gpu::Texture2D& source, int x, int y,
                           const render::HdrTarget& target, float preExposure) {
    if (x < 0 || y < 0 || x >= source.width() || y >= source.height()) return glm::vec4(0.0f);
    glm::vec3 c;
    if (const auto encoding = target.encoding()) {
        std::uint32_t texel = 0;
        glGetTextureSubImage(source.id(), 0, x, y, 0, 1, 1, 1, GL_RED_INTEGER, GL_UNSIGNED_INT,
                             sizeof(texel), &texel);
        c = hdr::decode(*encoding, hdr::Texel(texel, 0u));
    } else {
        c = glm::vec3(probe(source, x, y));
    }
    if (target.preExposed) c /= preExposure;
    return glm::vec4(c, 1.0f);
}

std::string describeProbe(const std::string& resource, GLenum format, glm::vec4 v,
                          const InspectView& view) {
    if (view.mode == InspectMode::FalseColour) {
        const float y = 0.2126f * v.x + 0.7152f * v.y + 0.0722f * v.z;
        return fmt::format("{}: Y {:.4g} cd/m² (R {:.4g} G {:.4g} B {:.4g})", resource, y, v.x, v.y,
                           v.z);
    }
    if (isOneChannel(format))
        return fmt::format("{}: {:.5g} {}", resource, v[view.channel], view.unit);
    if (format == GL_RGBA8)
        return fmt::format("{}: {:.0f} {:.0f} {:.0f} (8-bit codes)", resource, v.x * 255, v.y * 255,
                           v.z * 255);
    return fmt::format("{}: {:.4g} {:.4g} {:.4g} {:.4g} {}", resource, v.x, v.y, v.z, v.w,
                       view.unit);
}

} // namespace chiaro::viewer
