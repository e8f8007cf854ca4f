#include "chiaro/core/image.h"

#include "chiaro/core/error.h"

#include <algorithm>
#include <limits>

namespace chiaro {

Image::Image(int width, int height, int channels, Storage storage)
    : m_width(width), m_height(height), m_channels(channels) {
    if (width < 0 || height < 0 || channels < 1 || channels > 4)
        throw UsageError(fmt::format("invalid image shape {}x{}x{}", width, height, channels));
    if (std::size_t(width) * std::size_t(height) >
        std::numeric_limits<std::size_t>::max() / 16 / std::size_t(channels))
        throw UsageError(fmt::format("image {}x{} is too large", width, height));
    m_stride = std::size_t(width) * std::size_t(channels);
    const std::size_t n = m_stride * std::size_t(height);
    if (n == 0 || storage == Storage::None) return;
    m_data = allocateLarge<float>(n);
    if (storage == Storage::Zeroed) std::fill_n(m_data.get(), n, 0.0f);
}

Image::Image(int width, int height, int channels)
    : Image(width, height, channels, Storage::Zeroed) {}

Image Image::uninitialised(int width, int height, int channels) {
    return Image(width, height, channels, Storage::Uninitialised);
}

Image Image::view(float* data, int width, int height, int channels) {
    Image v(width, height, channels, Storage::None); // checks the shape
    v.m_view = data;
    return v;
}

Image Image::clone() const {
    Image copy = uninitialised(m_width, m_height, m_channels);
    if (!empty()) std::copy_n(data(), m_stride * std::size_t(m_height), copy.m_data.get());
    return copy;
}

namespace {
// GL's row 0 is the bottom: rows flipped, alpha dropped.
template <class T>
void flipRgbaToRgb(const T* rgba, std::size_t W, std::size_t H, T* rgb) {
    for (std::size_t y = 0; y < H; ++y) {
        const T* src = rgba + (H - 1 - y) * W * 4;
        T* dst = rgb + y * W * 3;
        for (std::size_t x = 0; x < W; ++x)
            for (std::size_t c = 0; c < 3; ++c) dst[x * 3 + c] = src[x * 4 + c];
    }
}
} // namespace

EncodedImage rgbFromGlRgba8(const std::uint8_t* rgba, int width, int height) {
    EncodedImage out;
    out.width = width;
    out.height = height;
    out.channels = 3;
    out.bits = 8;
    const std::size_t W = std::size_t(width), H = std::size_t(height);
    out.bytes8 = allocateLarge<std::uint8_t>(W * H * 3);
    flipRgbaToRgb(rgba, W, H, out.bytes8.get());
    return out;
}

EncodedImage rgbFromGlRgba16(const std::uint16_t* rgba, int width, int height) {
    EncodedImage out;
    out.width = width;
    out.height = height;
    out.channels = 3;
    out.bits = 16;
    const std::size_t W = std::size_t(width), H = std::size_t(height);
    out.bytes16 = allocateLarge<std::uint16_t>(W * H * 3);
    flipRgbaToRgb(rgba, W, H, out.bytes16.get());
    return out;
}

} // namespace chiaro
