#pragma once
// Input files, checked before anything reads them. Every importer and image reader goes
// through here, so a folder, a device, a FIFO or a socket given as an input is refused
// with one line (a FIFO would block the reader forever, /dev/zero would fill memory), and
// a file too large for what it claims to be is refused before it is read.
#include <cstdint>
#include <filesystem>
#include <vector>

namespace chiaro {

/// Returns the size in bytes of `path` (symbolic links followed). Throws IoError naming
/// the file: "no such file", "is a folder", "is not a regular file (a device, FIFO or
/// socket)", "empty file".
std::uint64_t checkInputFile(const std::filesystem::path& path);

/// The whole of `path`, after checkInputFile. Throws IoError when it is larger than
/// `maxBytes` (the message says the limit) or cannot be read.
std::vector<unsigned char> readInputFile(const std::filesystem::path& path, std::uint64_t maxBytes);

} // namespace chiaro
