#pragma once
// Portable float maps, read and written by chiaro itself (no OpenImageIO: oiio_plugin.h
// says why), at the speed of the disk: a PFM is a text header and raw floats.
//
//   "PF" (RGB) or "Pf" (grey), whitespace, width, whitespace, height, whitespace, scale,
//   one whitespace character, then width × height pixels of 32-bit floats, rows from the
//   bottom of the picture to its top; a negative scale means little-endian data, a
//   positive one big-endian. The scale's magnitude is not applied (as OpenImageIO and
//   pfstools read it).
#include "chiaro/core/image.h"

#include <cstdint>
#include <filesystem>

namespace chiaro {

struct ImageInfo;
struct ReadOptions;

/// Whether the file starts as a PFM does ("PF" or "Pf" and whitespace).
bool looksLikePfm(const std::filesystem::path& path);

/// The header; IoError naming the file and the problem.
ImageInfo readPfmInfo(const std::filesystem::path& path);

/// RGB float (grey replicated); IoError for a bad header, a size over options.maxPixels or
/// fewer pixel bytes than the header promises.
Image readPfm(const std::filesystem::path& path, const ReadOptions& options, ImageInfo* info);

/// Writes RGB (or grey for a 1-channel image), little-endian; atomic (atomic_file.h).
void writePfm(const std::filesystem::path& path, const Image& image);

} // namespace chiaro
