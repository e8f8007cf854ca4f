#pragma once
// Display encoding: linear display values in [0,1] -> 8- or 16-bit codes.
// The transfer function is the sRGB OETF unless asked otherwise (a bare power law
// `--gamma 2.2`, or linear), with optional dithering before quantisation so smooth
// gradients do not band: an 8x8 Bayer matrix (ordered) or a 64x64 void-and-cluster
// blue-noise tile (Ulichney 1993), both tiled over the image.
// For an HDR display (BT.2100, shaders/common/hdr_display.glsl) the display value v in
// [0, 1] is v × peakNits cd/m² in BT.709 primaries: converted to BT.2020, then the PQ
// (SMPTE ST 2084) or HLG (ARIB STD-B67) signal.
#include "chiaro/core/image.h"

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace chiaro {

enum class Transfer { Srgb, Gamma, Linear, Pq, Hlg };
enum class Dither { None, Ordered, BlueNoise };

struct EncodeOptions {
    Transfer transfer = Transfer::Srgb;
    float gamma = 2.2f; ///< used when transfer == Gamma; range (0, 10]
    int bits = 8;       ///< 8 or 16
    Dither dither = Dither::None;
    float peakNits = 1000; ///< display peak, cd/m², for Pq and Hlg; (0, 10000]
    bool hdr() const { return transfer == Transfer::Pq || transfer == Transfer::Hlg; }
    /// Throws ParameterError for bits other than 8 and 16, a gamma outside (0, 10] or a
    /// peak outside (0, 10000] cd/m².
    void validate() const;
};

/// Encoded value in [0,1] of a linear display value (clamped to [0,1] first); for Pq and
/// Hlg, of a grey of that value × peakNits cd/m².
float encodeTransfer(float linear, Transfer transfer, float gamma, float peakNits = 1000);

/// Encodes rows of display-linear RGB; one object per image, shared by threads. Rows are
/// independent (dither thresholds are keyed by the pixel position), so an operator can
/// encode each row as soon as it is mapped and never store the float display image.
class DisplayEncoder {
  public:
    explicit DisplayEncoder(const EncodeOptions& options); ///< validates the options
    const EncodeOptions& options() const { return m_options; }
    EncodedImage allocate(int width, int height) const;
    /// src: `width` pixels of `channels` floats (the first 3 are used); row index y.
    void encodeRow(const float* src, int width, int channels, int y, std::uint8_t* dst) const;
    void encodeRow(const float* src, int width, int channels, int y, std::uint16_t* dst) const;
    void encodeRowInto(const float* src, int width, int channels, int y, EncodedImage& out) const;
    /// `count` pixels of row y starting at column x0 (a span of a row still in cache).
    void encodeSpan(const float* src, int count, int channels, int x0, int y,
                    EncodedImage& out) const;

  private:
    template <class T>
    void encodeRowImpl(const float* src, int width, int channels, int xStart, int y, T* dst) const;
    EncodeOptions m_options;
    float m_maxCode = 255;
    const float* m_thresholds = nullptr;
    int m_tile = 1;
    /// A span's 256 pixels from any phase of a 64-wide tile, and a padded vector more.
    static constexpr int kValueOffsetsRow = 3 * (256 + 64 + 8);
    std::vector<float> m_valueOffsets; ///< see the constructor
};

/// Encodes the first 3 channels of a display-linear image.
EncodedImage encodeImage(const Image& displayLinear, const EncodeOptions& options);

/// Dither thresholds in (0,1), mean 1/2: 8x8 Bayer and a 64x64 blue-noise tile.
const std::array<float, 64>& bayer8();
const std::array<float, 64 * 64>& blueNoise64();

Dither parseDither(std::string_view name); ///< "none" | "ordered" | "blue-noise"
/// The names parseDither takes, for a CLI's list of choices.
const std::vector<std::string>& ditherNames();

} // namespace chiaro
