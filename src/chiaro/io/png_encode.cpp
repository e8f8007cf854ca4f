// encodePng (png.h): PNG files written by chiaro itself, on every core.
//
// Why not libpng: its writer filters and deflates the rows one after another on one core,
// and zlib is most of the time `chiaro tonemap` spends on a 4K PNG (1.1 of 1.8 s). Here the
// image is cut into bands of rows (about 1 MiB of samples each), and each band is filtered
// and deflated on its own core into a raw deflate stream that ends byte-aligned (a sync
// flush: an empty stored block, no final bit), so the bands simply concatenate into one
// zlib stream. Its Adler-32 is the bands' combined (adler32_combine). The bands depend on
// the image's size only, so the file is the same for any number of threads.
//
// What each band costs in compression: deflate starts it with an empty 32 KiB window,
// which loses a few hundred bytes per MiB of samples (< 0.1%).
//
// Filters and zlib settings are libpng's defaults: for every row the filter (None, Sub,
// Up, Average, Paeth) whose output has the smallest sum of |signed bytes| (libpng's
// heuristic), level `compression`, Z_FILTERED, 15-bit window, memLevel 8.
#include "chiaro/io/png.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <tbb/parallel_for.h>
#include <zlib.h>

namespace chiaro {

namespace {

constexpr std::size_t kBandBytes = std::size_t(1) << 20; // samples per band, about

void putBe32(std::vector<unsigned char>& out, std::uint32_t v) {
    const unsigned char b[4] = {(unsigned char)(v >> 24), (unsigned char)(v >> 16),
                                (unsigned char)(v >> 8), (unsigned char)v};
    out.insert(out.end(), b, b + 4);
}

// One chunk: length, type, the data's pieces in order, CRC-32 of type and data.
void putChunk(std::vector<unsigned char>& out, const char (&type)[5],
              std::initializer_list<std::pair<const unsigned char*, std::size_t>> pieces) {
    std::size_t length = 0;
    for (const auto& [p, n] : pieces) length += n;
    if (length > 0x7fffffffu) throw std::runtime_error("PNG chunk over 2 GiB");
    putBe32(out, std::uint32_t(length));
    const auto* t = reinterpret_cast<const unsigned char*>(type);
    out.insert(out.end(), t, t + 4);
    uLong crc = crc32(0L, t, 4);
    for (const auto& [p, n] : pieces) {
        out.insert(out.end(), p, p + n);
        // zlib's crc32 takes uInt lengths; chunks stay below 2 GiB (checked above).
        crc = crc32(crc, p, uInt(n));
    }
    putBe32(out, std::uint32_t(crc));
}

// |v| of a filtered byte read as signed, libpng's cost of a row.
inline unsigned cost(unsigned char v) {
    return v < 128 ? v : 256u - v;
}

inline unsigned char paeth(unsigned char a, unsigned char b, unsigned char c) {
    const int p = int(a) + int(b) - int(c);
    const int pa = std::abs(p - int(a)), pb = std::abs(p - int(b)), pc = std::abs(p - int(c));
    return pa <= pb && pa <= pc ? a : (pb <= pc ? b : c);
}

// The five filters of one row (`prev`: the row above, zeros for the first), into
// `candidates` (5 x (1 + n) bytes, type byte first); returns the chosen one. Ties go to
// the first in PNG's order, as in libpng.
const unsigned char* filterRow(const unsigned char* row, const unsigned char* prev, std::size_t n,
                               std::size_t bpp, unsigned char* candidates) {
    unsigned char* f[5];
    for (int k = 0; k < 5; ++k) {
        f[k] = candidates + std::size_t(k) * (n + 1);
        f[k][0] = (unsigned char)k;
    }
    // The first bpp bytes have no left neighbour (a = c = 0).
    for (std::size_t i = 0; i < bpp; ++i) {
        f[0][1 + i] = row[i];
        f[1][1 + i] = row[i];
        f[2][1 + i] = (unsigned char)(row[i] - prev[i]);
        f[3][1 + i] = (unsigned char)(row[i] - (prev[i] >> 1));
        f[4][1 + i] = (unsigned char)(row[i] - prev[i]); // Paeth(0, b, 0) = b
    }
    for (std::size_t i = bpp; i < n; ++i) {
        const unsigned char a = row[i - bpp], b = prev[i], c = prev[i - bpp];
        f[0][1 + i] = row[i];
        f[1][1 + i] = (unsigned char)(row[i] - a);
        f[2][1 + i] = (unsigned char)(row[i] - b);
        f[3][1 + i] = (unsigned char)(row[i] - ((unsigned(a) + unsigned(b)) >> 1));
        f[4][1 + i] = (unsigned char)(row[i] - paeth(a, b, c));
    }
    int best = 0;
    std::uint64_t bestCost = ~std::uint64_t(0);
    for (int k = 0; k < 5; ++k) {
        std::uint64_t s = 0;
        for (std::size_t i = 1; i <= n; ++i) s += cost(f[k][i]);
        if (s < bestCost) bestCost = s, best = k;
    }
    return f[best];
}

struct Band {
    std::vector<unsigned char> deflated;
    uLong adler = 1;      // of the band's filtered bytes
    std::size_t size = 0; // filtered bytes
};

// Rows [y0, y1) filtered and deflated; the last band finishes the stream.
Band deflateBand(const EncodedImage& image, int y0, int y1, int level, bool last) {
    const std::size_t bytesPerSample = std::size_t(image.bits / 8);
    const std::size_t bpp = std::size_t(image.channels) * bytesPerSample;
    const std::size_t n = std::size_t(image.width) * bpp;
    // Two rows in PNG's byte order (16-bit samples big-endian), the five candidates.
    std::vector<unsigned char> rows(2 * n), candidates(5 * (n + 1)), filtered;
    const auto* base = static_cast<const unsigned char*>(image.data());
    auto load = [&](int y, unsigned char* dst) {
        const unsigned char* src = base + n * std::size_t(y);
        if (bytesPerSample == 1) {
            std::memcpy(dst, src, n);
            return;
        }
        for (std::size_t i = 0; i < n; i += 2) dst[i] = src[i + 1], dst[i + 1] = src[i];
    };
    unsigned char* cur = rows.data();
    unsigned char* prev = rows.data() + n;
    if (y0 > 0)
        load(y0 - 1, prev);
    else
        std::fill_n(prev, n, 0);

    Band band;
    z_stream z{};
    if (deflateInit2(&z, level, Z_DEFLATED, -15, 8, Z_FILTERED) != Z_OK)
        throw std::runtime_error("cannot start zlib (out of memory)");
    struct End {
        z_stream& z;
        ~End() { deflateEnd(&z); }
    } end{z};
    // Room for a quarter of the samples, grown as needed (deflateBound, the worst case,
    // would hold the whole image again across the bands), trimmed at the end.
    band.deflated.resize(std::max<std::size_t>(4096, (n + 1) * std::size_t(y1 - y0) / 4));
    z.next_out = band.deflated.data();
    z.avail_out = uInt(band.deflated.size());
    for (int y = y0; y < y1; ++y) {
        load(y, cur);
        const unsigned char* f = filterRow(cur, prev, n, bpp, candidates.data());
        band.adler = adler32(band.adler, f, uInt(n + 1));
        band.size += n + 1;
        z.next_in = const_cast<unsigned char*>(f);
        z.avail_in = uInt(n + 1);
        const int flush = y + 1 < y1 ? Z_NO_FLUSH : (last ? Z_FINISH : Z_SYNC_FLUSH);
        for (;;) {
            // zlib wants more than 6 bytes free for a flush; a flush that ends exactly at
            // the end of the buffer would be finished by a second, empty stored block.
            if (z.avail_out < 64) {
                const std::size_t used = band.deflated.size() - z.avail_out;
                band.deflated.resize(band.deflated.size() * 2);
                z.next_out = band.deflated.data() + used;
                z.avail_out = uInt(band.deflated.size() - used);
            }
            const int rc = deflate(&z, flush);
            if (rc == Z_STREAM_ERROR) throw std::runtime_error("zlib failed compressing PNG rows");
            if (flush == Z_FINISH ? rc == Z_STREAM_END : z.avail_in == 0 && z.avail_out > 0) break;
        }
        std::swap(cur, prev);
    }
    band.deflated.resize(band.deflated.size() - z.avail_out);
    band.deflated.shrink_to_fit();
    return band;
}

} // namespace

std::vector<unsigned char> encodePng(const EncodedImage& image, const PngWriteOptions& options) {
    if (image.width <= 0 || image.height <= 0 || (image.bits != 8 && image.bits != 16) ||
        (image.channels != 1 && image.channels != 3 && image.channels != 4))
        throw std::runtime_error("cannot write this image as PNG");
    if (image.width > 0x7fffffff / 8 || image.height > 0x7fffffff / 2)
        throw std::runtime_error("image too large for PNG");
    if (options.transfer == PngTransfer::Gamma && !(options.gamma > 0 && options.gamma < 100))
        throw std::runtime_error("PNG gamma must be within (0, 100)");
    const int level = std::clamp(options.compression, 0, 9);
    const std::size_t rowBytes =
        1 + std::size_t(image.width) * std::size_t(image.channels) * std::size_t(image.bits / 8);
    const int bandRows = int(std::clamp<std::size_t>(kBandBytes / rowBytes, 1, 1u << 20));
    const int bands = (image.height + bandRows - 1) / bandRows;
    std::vector<Band> deflated(static_cast<std::size_t>(bands));
    tbb::parallel_for(0, bands, [&](int b) {
        const int y0 = b * bandRows, y1 = std::min(image.height, y0 + bandRows);
        deflated[std::size_t(b)] = deflateBand(image, y0, y1, level, b + 1 == bands);
    });

    std::vector<unsigned char> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    std::size_t total = 0;
    for (const Band& b : deflated) total += b.deflated.size();
    out.reserve(total + 1024 + std::size_t(bands) * 12);

    std::vector<unsigned char> ihdr;
    putBe32(ihdr, std::uint32_t(image.width));
    putBe32(ihdr, std::uint32_t(image.height));
    const unsigned char colourType = image.channels == 1 ? 0 : image.channels == 3 ? 2 : 6;
    for (unsigned char v : {(unsigned char)image.bits, colourType, (unsigned char)0,
                            (unsigned char)0, (unsigned char)0})
        ihdr.push_back(v);
    putChunk(out, "IHDR", {{ihdr.data(), ihdr.size()}});
    auto gamaChunk = [&](double gamma) { // gAMA: the encoding exponent x 100000
        std::vector<unsigned char> g;
        putBe32(g, std::uint32_t(std::lround(100000.0 * gamma)));
        putChunk(out, "gAMA", {{g.data(), g.size()}});
    };
    switch (options.transfer) {
    case PngTransfer::Srgb: {
        // libpng's png_set_sRGB_gAMA_and_cHRM: sRGB (perceptual), its gAMA and cHRM.
        gamaChunk(0.45455);
        const unsigned char intent = 0;
        putChunk(out, "sRGB", {{&intent, 1}});
        std::vector<unsigned char> c;
        for (std::uint32_t v : {31270u, 32900u, 64000u, 33000u, 30000u, 60000u, 15000u, 6000u})
            putBe32(c, v);
        putChunk(out, "cHRM", {{c.data(), c.size()}});
        break;
    }
    case PngTransfer::Gamma:
        gamaChunk(1.0 / double(options.gamma));
        break;
    case PngTransfer::Linear:
        gamaChunk(1.0);
        break;
    case PngTransfer::Signal:
        break;
    }

    // zlib header: deflate, 32 KiB window, FLEVEL from the level (RFC 1950); then the
    // bands, one IDAT each, and the combined Adler-32 in the last.
    const unsigned char flevel = level < 2 ? 0 : level < 6 ? 1 : level == 6 ? 2 : 3;
    unsigned char header[2] = {0x78, (unsigned char)(flevel << 6)};
    header[1] = (unsigned char)(header[1] + (31 - (0x78 * 256 + header[1]) % 31));
    uLong adler = 1;
    for (const Band& b : deflated) adler = adler32_combine(adler, b.adler, z_off_t(b.size));
    unsigned char trailer[4] = {(unsigned char)(adler >> 24), (unsigned char)(adler >> 16),
                                (unsigned char)(adler >> 8), (unsigned char)adler};
    for (std::size_t b = 0; b < deflated.size(); ++b) {
        const bool first = b == 0, last = b + 1 == deflated.size();
        putChunk(out, "IDAT",
                 {{header, first ? 2u : 0u},
                  {deflated[b].deflated.data(), deflated[b].deflated.size()},
                  {trailer, last ? 4u : 0u}});
        std::vector<unsigned char>().swap(deflated[b].deflated);
    }
    putChunk(out, "IEND", {});
    return out;
}

} // namespace chiaro
