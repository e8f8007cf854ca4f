#include "chiaro/io/pfm.h"

#include "chiaro/core/error.h"
#include "chiaro/core/parallel.h"
#include "chiaro/io/atomic_file.h"
#include "chiaro/io/image_io.h"

#include <atomic>
#include <bit>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <span>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

namespace chiaro {

namespace fs = std::filesystem;

namespace {

/// A file descriptor, closed on scope exit.
class Fd {
  public:
    explicit Fd(const fs::path& path) : m_fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC)) {}
    ~Fd() {
        if (m_fd >= 0) ::close(m_fd);
    }
    Fd(const Fd&) = delete;
    Fd& operator=(const Fd&) = delete;
    int get() const { return m_fd; }

  private:
    int m_fd;
};

struct PfmHeader {
    int channels = 0, width = 0, height = 0;
    bool bigEndian = false;
    std::size_t dataOffset = 0; ///< bytes before the first pixel
    std::uint64_t fileSize = 0;
};

bool isSpace(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

/// Parses the header from the file's first bytes; IoError naming `path` otherwise.
PfmHeader parseHeader(const fs::path& path, int fd) {
    struct stat st {};
    if (::fstat(fd, &st) != 0) throw IoError(path.string(), std::strerror(errno));
    char buf[256];
    const ssize_t n = ::pread(fd, buf, sizeof(buf), 0);
    if (n < 0) throw IoError(path.string(), std::strerror(errno));
    PfmHeader h;
    h.fileSize = std::uint64_t(st.st_size);
    const std::size_t len = std::size_t(n);
    if (len < 3 || buf[0] != 'P' || (buf[1] != 'F' && buf[1] != 'f') || !isSpace(buf[2]))
        throw IoError(path.string(), "not a PFM file (no PF/Pf signature)");
    h.channels = buf[1] == 'F' ? 3 : 1;
    std::size_t i = 2;
    // The three header fields: width, height, scale, each after whitespace.
    auto field = [&](const char* what) {
        while (i < len && isSpace(buf[i])) ++i;
        const std::size_t start = i;
        while (i < len && !isSpace(buf[i])) ++i;
        if (i >= len || i == start)
            throw IoError(path.string(), fmt::format("PFM header: no {} (truncated header)", what));
        return std::string(buf + start, i - start);
    };
    auto integer = [&](const char* what) {
        const std::string s = field(what);
        char* end = nullptr;
        errno = 0;
        const long v = std::strtol(s.c_str(), &end, 10);
        if (*end != '\0' || errno != 0 || v < 1 || v > (1L << 30))
            throw IoError(path.string(), fmt::format("PFM header: bad {} '{}'", what, s));
        return int(v);
    };
    h.width = integer("width");
    h.height = integer("height");
    const std::string scale = field("scale");
    char* end = nullptr;
    const double s = std::strtod(scale.c_str(), &end);
    if (*end != '\0' || !(s == s) || s == 0)
        throw IoError(path.string(), fmt::format("PFM header: bad scale '{}'", scale));
    h.bigEndian = s > 0;
    h.dataOffset = i + 1; // the one whitespace character after the scale
    return h;
}

ImageInfo infoOf(const PfmHeader& h) {
    ImageInfo info;
    info.format = "pfm";
    info.width = h.width, info.height = h.height;
    info.fileChannels = h.channels;
    info.pixelType = "float";
    return info;
}

std::uint32_t swapBytes(std::uint32_t v) {
    return __builtin_bswap32(v);
}

} // namespace

bool looksLikePfm(const fs::path& path) {
    const Fd fd(path);
    char b[3];
    return fd.get() >= 0 && ::pread(fd.get(), b, 3, 0) == 3 && b[0] == 'P' &&
           (b[1] == 'F' || b[1] == 'f') && isSpace(b[2]);
}

ImageInfo readPfmInfo(const fs::path& path) {
    const Fd fd(path);
    if (fd.get() < 0) throw IoError(path.string(), std::strerror(errno));
    return infoOf(parseHeader(path, fd.get()));
}

Image readPfm(const fs::path& path, const ReadOptions& options, ImageInfo* infoOut) {
    const Fd fd(path);
    if (fd.get() < 0) throw IoError(path.string(), std::strerror(errno));
    const PfmHeader h = parseHeader(path, fd.get());
    options.checkPixels(path, h.width, h.height);
    const std::size_t rowBytes = std::size_t(h.width) * std::size_t(h.channels) * sizeof(float);
    const std::uint64_t need = std::uint64_t(rowBytes) * std::uint64_t(h.height);
    if (h.fileSize < h.dataOffset || h.fileSize - h.dataOffset < need)
        throw IoError(path.string(),
                      fmt::format("truncated PFM: {}x{}x{} floats need {} bytes of pixels, the "
                                  "file has {}",
                                  h.width, h.height, h.channels, need,
                                  h.fileSize < h.dataOffset ? 0 : h.fileSize - h.dataOffset));
    Image image = Image::uninitialised(h.width, h.height, 3);
    // Rows straight into the image (bottom row first in the file), in parallel so that the
    // page faults of the fresh buffer and the copies from the page cache overlap.
    std::atomic<int> failed{0};
    parallelRows(h.height, [&](int y0, int y1) {
        std::vector<float> grey(h.channels == 1 ? std::size_t(h.width) : 0);
        for (int y = y0; y < y1 && !failed.load(std::memory_order_relaxed); ++y) {
            float* dst = h.channels == 3 ? image.row(y) : grey.data();
            const off_t at = off_t(h.dataOffset + std::size_t(h.height - 1 - y) * rowBytes);
            std::size_t done = 0;
            while (done < rowBytes) {
                const ssize_t r = ::pread(fd.get(), reinterpret_cast<char*>(dst) + done,
                                          rowBytes - done, at + off_t(done));
                if (r <= 0) {
                    if (r < 0 && errno == EINTR) continue;
                    failed.store(r < 0 ? errno : -1);
                    return;
                }
                done += std::size_t(r);
            }
            const std::size_t floats = rowBytes / sizeof(float);
            if (h.bigEndian != (std::endian::native == std::endian::big)) {
                auto* u = reinterpret_cast<std::uint32_t*>(dst);
                for (std::size_t k = 0; k < floats; ++k) u[k] = swapBytes(u[k]);
            }
            if (h.channels == 1) {
                float* p = image.row(y);
                for (int x = 0; x < h.width; ++x)
                    p[3 * x] = p[3 * x + 1] = p[3 * x + 2] = grey[std::size_t(x)];
            }
        }
    });
    if (const int e = failed.load())
        throw IoError(path.string(), e > 0 ? std::string("cannot read pixels: ") + std::strerror(e)
                                           : std::string("cannot read pixels: file shrank"));
    if (infoOut) *infoOut = infoOf(h);
    return image;
}

void writePfm(const fs::path& target, const Image& image) {
    AtomicFile file(target);
    const int ch = image.channels() == 1 ? 1 : 3;
    // "PF" = RGB, "Pf" = grey; a negative scale means little-endian; rows bottom to top.
    const std::string header =
        fmt::format("{}\n{} {}\n-1.0\n", ch == 3 ? "PF" : "Pf", image.width(), image.height());
    const std::size_t rowBytes = std::size_t(image.width()) * std::size_t(ch) * sizeof(float);
    // The rows are written from the image itself where it holds them as the file does
    // (RGB or grey): no copy of the whole picture. An RGBA image is copied without alpha.
    Image packed;
    const Image* src = &image;
    if (image.channels() != ch) {
        packed = Image::uninitialised(image.width(), image.height(), ch);
        parallelRows(image.height(), [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y)
                for (int x = 0; x < image.width(); ++x)
                    for (int c = 0; c < ch; ++c)
                        packed.row(y)[std::size_t(x * ch + c)] =
                            image.row(y)[std::size_t(x) * image.channels() + c];
        });
        src = &packed;
    }
    std::vector<std::span<const unsigned char>> pieces;
    pieces.reserve(std::size_t(image.height()) + 1);
    pieces.emplace_back(reinterpret_cast<const unsigned char*>(header.data()), header.size());
    for (int y = image.height() - 1; y >= 0; --y)
        pieces.emplace_back(reinterpret_cast<const unsigned char*>(src->row(y)), rowBytes);
    writeFileChecked(file.tempPath(), pieces, target.string());
    file.commit();
}

} // namespace chiaro
