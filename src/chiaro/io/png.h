#pragma once
// PNG files read and written by chiaro itself, without OpenImageIO's start-up: read
// through libpng, with its errors and warnings routed into chiaro's one-line IoError
// (through OpenImageIO, libpng printed its own "libpng error: ..." lines to stderr first);
// written by png_encode.cpp, which filters and deflates bands of rows on every core.
//
// The values are OpenImageIO's: codes / 255 (or / 65535 for 16-bit files), not decoded
// (a PNG's sRGB or gamma is the caller's to undo); palettes expanded to RGB, bit depths
// below 8 to 8 bits, grey kept as one channel (replicated to RGB), alpha dropped and the
// colours left as stored (OpenImageIO multiplied them by alpha first, so a transparent
// pixel read black).
#include "chiaro/core/image.h"

#include <filesystem>
#include <vector>

namespace chiaro {

struct ImageInfo;
struct ReadOptions;

/// How the codes of a PNG to write were encoded, which its chunks say to a viewer.
enum class PngTransfer { Srgb, Gamma, Linear, Signal };

struct PngWriteOptions {
    int compression = 6; ///< zlib level, 0..9
    PngTransfer transfer = PngTransfer::Srgb;
    float gamma = 2.2f; ///< Gamma: the codes are v^(1/gamma)
};

/// The PNG file's bytes of 8- or 16-bit codes (1, 3 or 4 channels). Chunks: sRGB (with its
/// gAMA and cHRM) for sRGB codes; gAMA 1/gamma for a power law; gAMA 1 for linear codes;
/// none for a signal (PQ, HLG: the caller adds its cICP). Filters and zlib settings are
/// libpng's defaults; the bytes do not depend on the number of threads. Throws
/// std::runtime_error (zlib out of memory, a size PNG cannot hold).
std::vector<unsigned char> encodePng(const EncodedImage& image, const PngWriteOptions& options);

/// Whether the file starts with PNG's signature.
bool looksLikePng(const std::filesystem::path& path);

/// The header; IoError (naming the file and the problem, one line) for a corrupt one.
ImageInfo readPngInfo(const std::filesystem::path& path);

/// RGB float; IoError for a corrupt or truncated file or a size over options.maxPixels.
Image readPng(const std::filesystem::path& path, const ReadOptions& options, ImageInfo* info);

} // namespace chiaro
