#include "chiaro/gpu/tonemap_pass.h"

#include "chiaro/core/error.h"

namespace chiaro::gpu {

Texture2D uploadImage(const Image& image) {
    if (image.channels() < 3) throw Error("uploadImage: needs an RGB or RGBA image");
    Texture2D t(GL_RGBA32F, image.width(), image.height());
    std::vector<float> rgba(std::size_t(image.width()) * 4);
    for (int y = 0; y < image.height(); ++y) {
        const float* row = image.row(y);
        for (int x = 0; x < image.width(); ++x) {
            const std::size_t i = std::size_t(x);
            for (int c = 0; c < 3; ++c)
                rgba[4 * i + std::size_t(c)] =
                    row[i * std::size_t(image.channels()) + std::size_t(c)];
            rgba[4 * i + 3] = 1.0f;
        }
        glTextureSubImage2D(t.id(), 0, 0, y, image.width(), 1, GL_RGBA, GL_FLOAT, rgba.data());
    }
    return t;
}

std::vector<std::uint8_t> readRgba8(const Texture2D& texture) {
    std::vector<std::uint8_t> bytes(std::size_t(texture.width()) * std::size_t(texture.height()) *
                                    4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glGetTextureImage(texture.id(), 0, GL_RGBA, GL_UNSIGNED_BYTE, GLsizei(bytes.size()),
                      bytes.data());
    return bytes;
}

ToneMapPass::ToneMapPass()
    : m_program(Program::compute(loadShader("tonemap/global_tonemap.comp"))) {}

void ToneMapPass::run(const Texture2D& hdr, const Texture2D& out, const GlobalToneCurve& c,
                      bool srgb) const {
    if (out.format() != GL_RGBA8 || out.width() != hdr.width() || out.height() != hdr.height())
        throw Error("ToneMapPass: the output must be an RGBA8 texture of the input's size");
    const Program& p = m_program;
    p.set("uOp", c.shaderOp);
    p.set("uScale", c.scale);
    p.set("uSaturation", c.saturation);
    p.set("uWhiteSq", c.whiteSq);
    p.set("uLwMax", c.lwMax);
    p.set("uBias", c.bias);
    p.set("uLdScale", c.ldScale);
    p.set("uSrgb", srgb ? 1 : 0);
    glBindTextureUnit(0, hdr.id());
    glBindImageTexture(1, out.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA8);
    dispatch2D(p, hdr.width(), hdr.height());
    glMemoryBarrier(GL_TEXTURE_UPDATE_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
}

} // namespace chiaro::gpu
