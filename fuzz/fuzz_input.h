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
#include <system_error>
#include <unistd.h>
#include <utility>

namespace chiaro::fuzz {

/// A path in the temp folder that is removed when the process exits normally (a crash
/// leaves it, beside the crash-<hash> file the replayer writes).
struct ScratchPath {
    std::filesystem::path path;
    explicit ScratchPath(std::filesystem::path p) : path(std::move(p)) {}
    ~ScratchPath() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
    ScratchPath(const ScratchPath&) = delete;
    ScratchPath& operator=(const ScratchPath&) = delete;
};

/// `data` written to a file of this process with extension `ext` (readers choose the format
/// by it; a process runs one target, so one extension); the same path every call, removed
/// at exit.
inline std::filesystem::path inputFile(const std::uint8_t* data, std::size_t size,
                                       const std::string& ext) {
    static const ScratchPath file(std::filesystem::temp_directory_path() /
                                  ("chiaro-fuzz-" + std::to_string(::getpid()) + ext));
    std::ofstream(file.path, std::ios::binary | std::ios::trunc)
        .write(reinterpret_cast<const char*>(data), std::streamsize(size));
    return file.path;
}

} // namespace chiaro::fuzz
