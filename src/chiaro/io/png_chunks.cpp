#include "chiaro/io/png_chunks.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace chiaro {

namespace {

constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

std::uint32_t readBe32(const unsigned char* p) {
    return std::uint32_t(p[0]) << 24 | std::uint32_t(p[1]) << 16 | std::uint32_t(p[2]) << 8 |
           std::uint32_t(p[3]);
}
void writeBe32(std::uint32_t v, unsigned char* p) {
    p[0] = (unsigned char)(v >> 24), p[1] = (unsigned char)(v >> 16);
    p[2] = (unsigned char)(v >> 8), p[3] = (unsigned char)v;
}

/// CRC-32 of the PNG specification (ISO 3309, reflected polynomial 0xEDB88320).
std::uint32_t crc32(const unsigned char* p, std::size_t n) {
    static const auto table = [] {
        std::array<std::uint32_t, 256> t{};
        for (std::uint32_t i = 0; i < 256; ++i) {
            std::uint32_t c = i;
            for (int k = 0; k < 8; ++k) c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
            t[i] = c;
        }
        return t;
    }();
    std::uint32_t c = 0xFFFFFFFFu;
    for (std::size_t i = 0; i < n; ++i) c = table[(c ^ p[i]) & 0xFFu] ^ (c >> 8);
    return c ^ 0xFFFFFFFFu;
}

struct Chunk {
    std::size_t offset, length; ///< of the whole chunk (length + type + data + CRC)
    std::string type;
};

/// The chunks, or nothing when `png` is not a well-formed PNG up to IEND.
std::optional<std::vector<Chunk>> chunks(std::span<const unsigned char> png) {
    if (png.size() < 8 || std::memcmp(png.data(), kSignature, 8) != 0) return std::nullopt;
    std::vector<Chunk> out;
    std::size_t at = 8;
    while (at + 12 <= png.size()) {
        const std::size_t len = readBe32(png.data() + at);
        if (len > png.size() - at - 12) return std::nullopt;
        out.push_back(
            {at, len + 12, std::string(reinterpret_cast<const char*>(png.data() + at + 4), 4)});
        at += len + 12;
        if (out.back().type == "IEND") return out;
    }
    return std::nullopt;
}

} // namespace

void setPngCicp(std::vector<unsigned char>& png, Cicp cicp, const std::string& name) {
    const auto list = chunks(png);
    if (!list || list->empty() || list->front().type != "IHDR")
        throw std::runtime_error(name + ": not a PNG file, cannot add its cICP chunk");
    std::vector<unsigned char> out(png.begin(), png.begin() + 8);
    auto copy = [&](const Chunk& c) {
        out.insert(out.end(), png.begin() + std::ptrdiff_t(c.offset),
                   png.begin() + std::ptrdiff_t(c.offset + c.length));
    };
    for (const Chunk& c : *list) {
        if (c.type == "gAMA" || c.type == "cHRM" || c.type == "sRGB" || c.type == "iCCP" ||
            c.type == "cICP")
            continue;
        copy(c);
        if (c.type == "IHDR") {
            unsigned char chunk[16];
            writeBe32(4, chunk);
            std::memcpy(chunk + 4, "cICP", 4);
            chunk[8] = cicp.primaries, chunk[9] = cicp.transfer;
            chunk[10] = cicp.matrix, chunk[11] = cicp.fullRange;
            writeBe32(crc32(chunk + 4, 8), chunk + 12);
            out.insert(out.end(), chunk, chunk + 16);
        }
    }
    png = std::move(out);
}

std::optional<Cicp> pngCicp(std::span<const unsigned char> png) {
    const auto list = chunks(png);
    if (!list) return std::nullopt;
    for (const Chunk& c : *list)
        if (c.type == "cICP" && c.length == 16) {
            const unsigned char* d = png.data() + c.offset + 8;
            return Cicp{d[0], d[1], d[2], d[3]};
        }
    return std::nullopt;
}

std::vector<std::string> pngChunkTypes(std::span<const unsigned char> png) {
    std::vector<std::string> types;
    if (const auto list = chunks(png))
        for (const Chunk& c : *list) types.push_back(c.type);
    return types;
}

} // namespace chiaro
