#pragma once
// OpenEXR files read by chiaro itself, through the OpenEXR library: the common HDR format
// without OpenImageIO's start-up (oiio_plugin.h says what that costs), decoded on
// OpenEXR's thread pool (one thread per core) straight into the float RGB image, the
// library converting half to float as it goes.
//
// Handled here: the first part of a file, scanline or tiled, with R, G and B channels of
// any pixel type and any compression. Everything else (a luminance-only or layered file)
// returns nothing and goes to OpenImageIO as before.
#include "chiaro/core/image.h"

#include <filesystem>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace chiaro {

struct ImageInfo;
struct ReadOptions;

/// Whether the file starts with EXR's magic number.
bool looksLikeExr(const std::filesystem::path& path);

/// The header of an RGB EXR; nothing for a file this reader leaves to OpenImageIO.
/// IoError (naming the file and the problem, one line) for a corrupt header.
std::optional<ImageInfo> readExrInfo(const std::filesystem::path& path);

/// RGB float (alpha and other channels dropped, info->droppedAlpha set); nothing for a file
/// this reader leaves to OpenImageIO. IoError for a corrupt or truncated file or a size
/// over options.maxPixels.
std::optional<Image> readExr(const std::filesystem::path& path, const ReadOptions& options,
                             ImageInfo* info);

/// Named float channels of one size and string attributes: a data file (PRT transfer maps'
/// T0..T15), not an image.
struct ExrChannels {
    std::vector<std::string> names;
    std::vector<Image> channels; ///< one channel each, row 0 at the top
    std::map<std::string, std::string> attributes;
};

/// Writes `c` as one EXR of FLOAT channels (ZIP) with its attributes as string attributes.
/// Throws IoError naming the file; Error when the channels differ in size or count.
void writeExrChannels(const std::filesystem::path& path, const ExrChannels& c);

/// Reads every channel of the EXR at `path` (as float), in the file's (alphabetical) order,
/// and its string attributes. IoError naming the file for a file that is not one, is cut
/// short, or has more than `maxPixels` pixels.
ExrChannels readExrChannels(const std::filesystem::path& path,
                            std::size_t maxPixels = std::size_t(1) << 28);

} // namespace chiaro
