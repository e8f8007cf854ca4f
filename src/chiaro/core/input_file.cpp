#include "chiaro/core/input_file.h"

#include "chiaro/core/error.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

namespace chiaro {

namespace fs = std::filesystem;

std::uint64_t checkInputFile(const fs::path& path) {
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (!fs::exists(status)) throw IoError(path.string(), "no such file");
    if (fs::is_directory(status)) throw IoError(path.string(), "is a folder");
    if (!fs::is_regular_file(status))
        throw IoError(path.string(), "is not a regular file (a device, FIFO or socket)");
    const std::uintmax_t size = fs::file_size(path, ec);
    if (ec) throw IoError(path.string(), "cannot read: " + ec.message());
    if (size == 0) throw IoError(path.string(), "empty file");
    return size;
}

std::vector<unsigned char> readInputFile(const fs::path& path, std::uint64_t maxBytes) {
    const std::uint64_t size = checkInputFile(path);
    if (size > maxBytes)
        throw IoError(path.string(),
                      fmt::format("{} bytes, more than the limit of {}", size, maxBytes));
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                         &std::fclose);
    if (!file) throw IoError(path.string(), fmt::format("cannot open: {}", std::strerror(errno)));
    std::vector<unsigned char> bytes(static_cast<std::size_t>(size));
    if (std::fread(bytes.data(), 1, bytes.size(), file.get()) != bytes.size())
        throw IoError(path.string(), "cannot read: the file ended early or changed");
    return bytes;
}

} // namespace chiaro
