#pragma once
// Display encoding: linear display values in [0,1] -> 8- or 16-bit codes.
// The transfer function is the sRGB OETF unless asked otherwise (a bare power law
// `--gamma 2.2`, or linear), with optional dithering before quantisation so smooth
// gradients do not band: an 8x8 Bayer matrix (ordered) or a 64x64 void-and-cluster
// blue-noise tile (Ulichney 1993), both tiled over the image.
#include "chiaro/core/image.h"

#include <array>
#include <string_view>

namespace chiaro {

enum class Transfer { Srgb, Gamma, Linear };
enum class Dither { None, Ordered, BlueNoise };

struct EncodeOptions {
    Transfer transfer = Transfer::Srgb;
    float gamma = 2.2f; ///< used when transfer == Gamma; range (0, 10]
    int bits = 8;       ///< 8 or 16
    Dither dither = Dither::None;
};

/// Encoded value in [0,1] of a linear display value (clamped to [0,1] first).
float encodeTransfer(float linear, Transfer transfer, float gamma);

/// Encodes the first 3 channels (or 1 for grey images) of a display-linear image.
EncodedImage encodeImage(const Image& displayLinear, const EncodeOptions& options);

/// Dither thresholds in (0,1), mean 1/2: 8x8 Bayer and a 64x64 blue-noise tile.
const std::array<float, 64>& bayer8();
const std::array<float, 64 * 64>& blueNoise64();

Dither parseDither(std::string_view name); ///< "none" | "ordered" | "blue-noise"

} // namespace chiaro
