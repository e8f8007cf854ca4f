#pragma once
// What every fuzz target shares: the libFuzzer entry point's contract and a scratch file for
// the readers that take a path.
//
// A target returns normally when chiaro accepts the input or refuses it with chiaro::Error
// (the one-line errors a user sees). Anything else escaping — std::bad_alloc, an
// std::out_of_range, a crash, a sanitizer report, a hang — is a finding.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace chiaro::fuzz {

/// `data` written to a file of this process with extension `ext` (readers choose the format
/// by it); the same path every call, so a run leaves one small file in the temp folder.
inline std::filesystem::path inputFile(const std::uint8_t* data, std::size_t size,
                                       const std::string& ext) {
    const std::filesystem::path p = std::filesystem::temp_directory_path() /
                                    ("chiaro-fuzz-" + std::to_string(::getpid()) + ext);
    std::ofstream(p, std::ios::binary | std::ios::trunc)
        .write(reinterpret_cast<const char*>(data), std::streamsize(size));
    return p;
}

} // namespace chiaro::fuzz
