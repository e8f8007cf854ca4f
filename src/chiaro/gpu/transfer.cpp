#include "chiaro/gpu/transfer.h"

#include "chiaro/core/error.h"

#include <algorithm>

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

std::vector<std::uint16_t> readRgba16(const Texture2D& texture) {
    std::vector<std::uint16_t> v(std::size_t(texture.width()) * std::size_t(texture.height()) * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 2);
    glGetTextureImage(texture.id(), 0, GL_RGBA, GL_UNSIGNED_SHORT,
                      GLsizei(v.size() * sizeof(std::uint16_t)), v.data());
    return v;
}

std::vector<float> readFloats(const Texture2D& texture, GLenum format, int components, int level) {
    const int w = std::max(1, texture.width() >> level), h = std::max(1, texture.height() >> level);
    std::vector<float> v(std::size_t(w) * std::size_t(h) * std::size_t(components));
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glGetTextureImage(texture.id(), level, format, GL_FLOAT, GLsizei(v.size() * sizeof(float)),
                      v.data());
    return v;
}

std::vector<std::uint32_t> readR32ui(const Texture2D& texture) {
    if (texture.format() != GL_R32UI) throw Error("readR32ui: the texture is not R32UI");
    std::vector<std::uint32_t> v(std::size_t(texture.width()) * std::size_t(texture.height()));
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glGetTextureImage(texture.id(), 0, GL_RED_INTEGER, GL_UNSIGNED_INT,
                      GLsizei(v.size() * sizeof(std::uint32_t)), v.data());
    return v;
}

Image readImage(const Texture2D& texture, bool flipRows) {
    const std::vector<float> rgba = readFloats(texture, GL_RGBA, 4);
    const int W = texture.width(), H = texture.height();
    Image img(W, H, 3);
    for (int y = 0; y < H; ++y) {
        const int src = flipRows ? H - 1 - y : y;
        for (int x = 0; x < W; ++x) {
            const float* p = rgba.data() + (std::size_t(src) * std::size_t(W) + std::size_t(x)) * 4;
            img.setRgb(x, y, glm::vec3(p[0], p[1], p[2]));
        }
    }
    return img;
}

} // namespace chiaro::gpu
