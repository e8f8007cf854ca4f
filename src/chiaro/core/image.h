#pragma once
// Image: a CPU raster of 32-bit floats, interleaved channels, row-major, top row first.
// Values are linear scene- or display-referred RGB (Rec.709 primaries) unless a caller
// says otherwise. No per-pixel virtual calls: hot loops take `row(y)` and index it.
#include "chiaro/core/large_buffer.h"

#include <cstddef>
#include <cstdint>
#include <glm/vec3.hpp>
#include <memory>

namespace chiaro {

class Image {
  public:
    Image() = default;
    /// Allocates width*height*channels floats, set to zero. channels in 1..4.
    Image(int width, int height, int channels);
    /// Same, but the content is left uninitialised (for buffers about to be overwritten).
    static Image uninitialised(int width, int height, int channels);
    /// An image over `width` × `height` × `channels` floats it does not own (row-major,
    /// rows `width · channels` apart): a numpy array's, a mapped file's. The memory must
    /// outlive the image; clone() makes an owning copy. For readers: an operator that works
    /// in place on an Image&& it is given would write into that memory.
    static Image view(float* data, int width, int height, int channels);

    Image(Image&&) noexcept = default;
    Image& operator=(Image&&) noexcept = default;
    Image(const Image&) = delete; // copies of frames are explicit: clone()
    Image& operator=(const Image&) = delete;
    Image clone() const;

    int width() const { return m_width; }
    int height() const { return m_height; }
    int channels() const { return m_channels; }
    /// Floats between the starts of two rows.
    std::size_t stride() const { return m_stride; }
    std::size_t pixelCount() const { return std::size_t(m_width) * std::size_t(m_height); }
    bool empty() const { return pixelCount() == 0; }

    float* row(int y) { return data() + std::size_t(y) * m_stride; }
    const float* row(int y) const { return data() + std::size_t(y) * m_stride; }
    float* data() { return m_view ? m_view : m_data.get(); }
    const float* data() const { return m_view ? m_view : m_data.get(); }
    /// False for a view().
    bool ownsData() const { return m_view == nullptr; }

    /// RGB of a pixel of a 3- or 4-channel image (convenience; not for hot loops).
    glm::vec3 rgb(int x, int y) const {
        const float* p = row(y) + std::size_t(x) * m_channels;
        return {p[0], p[1], p[2]};
    }
    void setRgb(int x, int y, glm::vec3 c) {
        float* p = row(y) + std::size_t(x) * m_channels;
        p[0] = c.x, p[1] = c.y, p[2] = c.z;
    }
    float& at(int x, int y, int c = 0) { return row(y)[std::size_t(x) * m_channels + c]; }
    float at(int x, int y, int c = 0) const { return row(y)[std::size_t(x) * m_channels + c]; }

  private:
    enum class Storage { Zeroed, Uninitialised, None };
    Image(int width, int height, int channels, Storage storage);
    int m_width = 0, m_height = 0, m_channels = 0;
    std::size_t m_stride = 0;
    LargeBuffer<float> m_data;
    float* m_view = nullptr; ///< set for a view(): the memory, not ours
};

/// An 8- or 16-bit display-encoded raster, ready to be written to PNG/JPEG/TIFF.
struct EncodedImage {
    int width = 0, height = 0, channels = 3;
    int bits = 8;                     ///< 8 or 16
    LargeBuffer<std::uint8_t> bytes8; ///< allocateLarge<std::uint8_t>()
    LargeBuffer<std::uint16_t> bytes16;
    const void* data() const {
        return bits == 8 ? static_cast<const void*>(bytes8.get()) : bytes16.get();
    }
};

/// 8-bit RGB from `width` × `height` RGBA8 pixels as OpenGL reads them back (row 0 at the
/// bottom): row 0 at the top, alpha dropped.
EncodedImage rgbFromGlRgba8(const std::uint8_t* rgba, int width, int height);
/// The same for 16-bit RGBA (an RGBA16 texture: the HDR display signal).
EncodedImage rgbFromGlRgba16(const std::uint16_t* rgba, int width, int height);

} // namespace chiaro
