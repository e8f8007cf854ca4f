#include "chiaro/render/hdr_target.h"

#include "chiaro/core/error.h"
#include "chiaro/core/glsl.h"
#include "chiaro/gpu/transfer.h"

#include <bit>
#include <fmt/format.h>

namespace chiaro::glsl {
#include "common/pre_exposure.glsl"
} // namespace chiaro::glsl

namespace chiaro::render {

HdrTarget HdrTarget::make(HdrStorage storage, bool preExpose) {
    HdrTarget t;
    t.storage = storage;
    t.preExposed = preExpose && storage != HdrStorage::Rgba16f && storage != HdrStorage::Rgba32f;
    return t;
}

GLenum HdrTarget::textureFormat() const {
    switch (storage) {
    case HdrStorage::Rgba16f:
        return GL_RGBA16F;
    case HdrStorage::Rgba32f:
        return GL_RGBA32F;
    case HdrStorage::R11g11b10f:
        return GL_R11F_G11F_B10F;
    default:
        return GL_R32UI;
    }
}

std::optional<hdr::HdrFormat> HdrTarget::encoding() const {
    switch (storage) {
    case HdrStorage::Rgbe8:
        return hdr::HdrFormat::Rgbe8;
    case HdrStorage::Rgbm6:
        return hdr::HdrFormat::Rgbm6;
    case HdrStorage::Rgbm8:
        return hdr::HdrFormat::Rgbm8;
    case HdrStorage::Rgbd:
        return hdr::HdrFormat::Rgbd;
    case HdrStorage::LogLuv32:
        return hdr::HdrFormat::LogLuv32;
    case HdrStorage::LogLuv24:
        return hdr::HdrFormat::LogLuv24;
    case HdrStorage::Rgb9e5:
        return hdr::HdrFormat::Rgb9e5;
    default:
        return std::nullopt;
    }
}

int HdrTarget::bitsPerPixel() const {
    return storage == HdrStorage::Rgba16f ? 64 : storage == HdrStorage::Rgba32f ? 128 : 32;
}

float HdrTarget::largest() const {
    if (const auto e = encoding()) return hdr::formatInfo(*e).largest;
    return storage == HdrStorage::Rgba16f      ? 65504.0f
           : storage == HdrStorage::R11g11b10f ? 64512.0f // the 10-bit blue channel's top
                                               : 3.0e38f;
}

float HdrTarget::preExposureTop() const {
    const auto e = encoding();
    return e && hdr::formatInfo(*e).fixedRange ? hdr::formatInfo(*e).largest : 0.0f;
}

float HdrTarget::preExposureFloor() const {
    // RGBM and RGBD lose precision gradually below their range: their floor is where the
    // rounding error reaches 20%, a linear 8-bit code of 2.5 (RGBM's multiplier bottoms out at
    // 1/255, so v = 2.5 · range / 255²; RGBD's divisor at 1, so v = 2.5/255). At the darks'
    // adapted / 64 that is about ±2 codes of an 8-bit display, and every stop up halves it;
    // a stricter floor would clip the highlights (sunlit floors, windows) to white instead.
    // LogLuv24's steps are 1.1% everywhere down to its lowest code, 2^-12, and black below.
    switch (storage) {
    case HdrStorage::Rgbm6:
        return 6.0f * 2.5f / (255.0f * 255.0f);
    case HdrStorage::Rgbm8:
        return 8.0f * 2.5f / (255.0f * 255.0f);
    case HdrStorage::Rgbd:
        return 2.5f / 255.0f;
    case HdrStorage::LogLuv24:
        return 1.0f / 4096.0f;
    default:
        return 0.0f;
    }
}

float HdrTarget::nextPreExposure(float exposure, float adapted, float high, float previous) const {
    return glsl::nextPreExposure(exposure, adapted, high, previous, preExposureTop(),
                                 preExposureFloor());
}

std::vector<std::string> HdrTarget::defines() const {
    std::vector<std::string> d;
    if (const auto e = encoding()) {
        const hdr::HdrFormatInfo& info = hdr::formatInfo(*e);
        d.push_back(fmt::format("CHIARO_HDR_ENCODING {}", info.glslFormat));
        d.push_back(fmt::format("CHIARO_HDR_PARAM {:.1f}f", info.parameter));
    } else {
        d.push_back(std::string("CHIARO_HDR_FORMAT ") + (storage == HdrStorage::Rgba16f ? "rgba16f"
                                                         : storage == HdrStorage::Rgba32f
                                                             ? "rgba32f"
                                                             : "r11f_g11f_b10f"));
        d.push_back(fmt::format("CHIARO_HDR_LARGEST {:.7g}", largest()));
    }
    if (preExposed) d.push_back("CHIARO_HDR_PRE_EXPOSED 1");
    return d;
}

std::vector<std::uint32_t> HdrTarget::block(float preExposure) const {
    std::vector<std::uint32_t> words{std::bit_cast<std::uint32_t>(preExposure), 0u};
    if (storage == HdrStorage::LogLuv24)
        for (const glm::uvec2 row : hdr::logLuv24Rows()) {
            words.push_back(row.x);
            words.push_back(row.y);
        }
    return words;
}

Image HdrTarget::read(const gpu::Texture2D& texture, float preExposure) const {
    if (texture.format() != textureFormat())
        throw Error(fmt::format("HDR target: the texture is not {}", name()));
    Image img;
    if (const auto e = encoding()) {
        const std::vector<std::uint32_t> texels = gpu::readR32ui(texture);
        const int W = texture.width(), H = texture.height();
        img = Image(W, H, 3);
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x)
                img.setRgb(
                    x, y,
                    hdr::decode(
                        *e,
                        hdr::Texel(texels[std::size_t(H - 1 - y) * std::size_t(W) + std::size_t(x)],
                                   0u)));
    } else {
        img = gpu::readImage(texture, /*flipRows=*/true);
    }
    if (preExposed) {
        // Divided, as hdr_target.glsl divides: the same value on both sides.
        float* p = img.data();
        const std::size_t n = img.pixelCount() * std::size_t(img.channels());
        for (std::size_t i = 0; i < n; ++i) p[i] /= preExposure;
    }
    return img;
}

void HdrTargetInput::declare(PassBuilder& b, const HdrTarget& target) {
    m_hdr = b.read("hdr");
    m_block = target.needsBlock() ? b.read("hdr.block") : ResourceId{};
}

const gpu::Texture2D& HdrTargetInput::bind(const PassContext& ctx) const {
    if (m_block.valid())
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kHdrTargetBlockBinding,
                         ctx.buffer(m_block).id());
    return ctx.texture(m_hdr);
}

} // namespace chiaro::render
