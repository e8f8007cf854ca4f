#pragma once
// AVIF still images through libavif (Debian's libavif-dev 0.11, its AV1 encoder): the
// container an HDR photograph is shared in on the web, with the same H.273 code points as
// a PNG's cICP. 8-bit rasters are stored at 8 bits, 16-bit ones at 10 bits (HDR10's depth),
// YUV 4:4:4 full range with the BT.2020 (HDR) or BT.601 (sRGB) matrix.
#include "chiaro/core/image.h"
#include "chiaro/io/png_chunks.h"

#include <filesystem>

namespace chiaro {

struct AvifOptions {
    Cicp cicp{1, 13, 6, 1}; ///< primaries, transfer, matrix (the YUV matrix here), range
    int quality = 95;       ///< 0..100: quantizer (100 - quality) × 63 / 100; 100 is lossless
    int speed = 6;          ///< the AV1 encoder's 0 (slowest) .. 10 (fastest)
};

/// The encoded AVIF file of an 8/16-bit RGB raster, in memory. Throws std::runtime_error
/// with libavif's reason.
std::vector<unsigned char> encodeAvif(const EncodedImage& rgb, const AvifOptions& options);

/// What an AVIF file holds: its code points, its depth, and the pixels as 16-bit RGB.
struct AvifContents {
    Cicp cicp;
    int depth = 0;
    EncodedImage rgb16;
};
/// Decodes an AVIF file in memory (the tests' reader). Throws std::runtime_error.
AvifContents decodeAvif(const std::vector<unsigned char>& file);

} // namespace chiaro
