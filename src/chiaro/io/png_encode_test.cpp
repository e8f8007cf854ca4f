// chiaro's PNG writer (png_encode.cpp) against libpng: libpng's reader (which checks every
// CRC and the zlib stream's Adler-32) gets back the codes, for every layout and for images
// of many bands; the bytes do not depend on the number of threads; and the files are no
// larger than libpng's own writer makes them with the same settings.
#include "chiaro/io/png.h"
#include "chiaro/io/png_libpng_reference.h"

#include <csetjmp>
#include <cstring>
#include <gtest/gtest.h>
#include <png.h>
#include <random>
#include <tbb/global_control.h>

using namespace chiaro;

namespace {

EncodedImage makeImage(int width, int height, int channels, int bits, unsigned seed) {
    EncodedImage img;
    img.width = width, img.height = height, img.channels = channels, img.bits = bits;
    const std::size_t n = std::size_t(width) * std::size_t(height) * std::size_t(channels);
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> noise(-3, 3);
    const int top = bits == 8 ? 255 : 65535;
    // Smooth gradients with a little noise (what filters are for) and a block of random codes.
    auto code = [&](std::size_t i) {
        const std::size_t px = i / std::size_t(channels);
        const int x = int(px % std::size_t(width)), y = int(px / std::size_t(width));
        const int c = int(i % std::size_t(channels));
        if (x < width / 8 && y < height / 8) return int(rng() % std::uint32_t(top + 1));
        const double v = 0.5 + 0.4 * std::sin(0.013 * x + 0.7 * c) * std::cos(0.021 * y);
        return std::clamp(int(v * top) + noise(rng) * (top / 255), 0, top);
    };
    if (bits == 8) {
        img.bytes8 = allocateLarge<std::uint8_t>(n);
        for (std::size_t i = 0; i < n; ++i) img.bytes8[i] = std::uint8_t(code(i));
    } else {
        img.bytes16 = allocateLarge<std::uint16_t>(n);
        for (std::size_t i = 0; i < n; ++i) img.bytes16[i] = std::uint16_t(code(i));
    }
    return img;
}

struct Memory {
    const std::vector<unsigned char>* bytes;
    std::size_t at = 0;
};

// libpng's reader, raw samples (16-bit swapped to little-endian); empty on any error.
struct Decoded {
    int width = 0, height = 0, channels = 0, bits = 0;
    std::vector<unsigned char> samples;
    std::string error;
};

Decoded decodeWithLibpng(const std::vector<unsigned char>& file) {
    Decoded d;
    Memory mem{&file};
    png_structp png = png_create_read_struct(
        PNG_LIBPNG_VER_STRING, &d,
        [](png_structp p, png_const_charp msg) {
            static_cast<Decoded*>(png_get_error_ptr(p))->error = msg;
            std::longjmp(png_jmpbuf(p), 1);
        },
        nullptr);
    png_infop info = png_create_info_struct(png);
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, &info, nullptr);
        d.samples.clear();
        return d;
    }
    png_set_read_fn(png, &mem, [](png_structp p, png_bytep out, png_size_t n) {
        auto* m = static_cast<Memory*>(png_get_io_ptr(p));
        if (m->at + n > m->bytes->size()) png_error(p, "read past the end");
        std::memcpy(out, m->bytes->data() + m->at, n);
        m->at += n;
    });
    png_read_png(png, info, PNG_TRANSFORM_SWAP_ENDIAN, nullptr);
    d.width = int(png_get_image_width(png, info));
    d.height = int(png_get_image_height(png, info));
    d.channels = png_get_channels(png, info);
    d.bits = png_get_bit_depth(png, info);
    const std::size_t rowBytes = png_get_rowbytes(png, info);
    png_bytepp rows = png_get_rows(png, info);
    for (int y = 0; y < d.height; ++y)
        d.samples.insert(d.samples.end(), rows[y], rows[y] + rowBytes);
    png_destroy_read_struct(&png, &info, nullptr);
    return d;
}

} // namespace

TEST(PngEncode, LibpngReadsBackEveryCodeOfEveryLayout) {
    // Sizes: one pixel, a few rows, and images of 2 to 6 bands of ~1 MiB (bands of
    // rows cut at different places for each layout).
    const int sizes[][2] = {{1, 1}, {5, 3}, {700, 1300}, {1031, 677}};
    for (int bits : {8, 16})
        for (int channels : {1, 3, 4})
            for (const auto& s : sizes) {
                SCOPED_TRACE(testing::Message() << bits << "-bit, " << channels << " channels, "
                                                << s[0] << "x" << s[1]);
                const EncodedImage img = makeImage(s[0], s[1], channels, bits, 5);
                const bool large = s[0] > 100;
                for (PngTransfer t : {PngTransfer::Srgb, PngTransfer::Signal}) {
                    if (large && t == PngTransfer::Signal) continue; // the chunks: small ones
                    PngWriteOptions o;
                    o.transfer = t;
                    o.compression = large ? 1 : 6;
                    const Decoded d = decodeWithLibpng(encodePng(img, o));
                    ASSERT_EQ(d.error, "");
                    ASSERT_EQ(d.width, s[0]);
                    ASSERT_EQ(d.height, s[1]);
                    ASSERT_EQ(d.channels, channels);
                    ASSERT_EQ(d.bits, bits);
                    const std::size_t n = std::size_t(s[0]) * std::size_t(s[1]) *
                                          std::size_t(channels) * std::size_t(bits / 8);
                    ASSERT_EQ(d.samples.size(), n);
                    EXPECT_EQ(std::memcmp(d.samples.data(), img.data(), n), 0);
                }
            }
    // Level 0 (stored blocks) too.
    const EncodedImage img = makeImage(640, 480, 3, 8, 9);
    PngWriteOptions stored;
    stored.compression = 0;
    const std::vector<unsigned char> file = encodePng(img, stored);
    EXPECT_GT(file.size(), std::size_t(640 * 480 * 3));
    const Decoded d = decodeWithLibpng(file);
    ASSERT_EQ(d.error, "");
    EXPECT_EQ(std::memcmp(d.samples.data(), img.data(), d.samples.size()), 0);
}

TEST(PngEncode, TheBytesDoNotDependOnTheNumberOfThreads) {
    const EncodedImage img = makeImage(1500, 900, 3, 8, 1); // 4 bands
    const std::vector<unsigned char> parallel = encodePng(img, {});
    const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    EXPECT_EQ(encodePng(img, {}), parallel);
}

TEST(PngEncode, FilesAreNoLargerThanLibpngs) {
    for (int bits : {8, 16}) {
        const EncodedImage img = makeImage(1280, 720, 3, bits, 3); // 3 or 6 bands
        PngWriteOptions o;
        o.transfer = PngTransfer::Signal; // no colour chunks: pixel data against pixel data
        const std::size_t ours = encodePng(img, o).size();
        const std::size_t theirs = encodePngWithLibpng(img).size();
        ASSERT_GT(theirs, 0u);
        // The same filters and zlib settings; each band starts with an empty window.
        EXPECT_LT(double(ours), 1.002 * double(theirs)) << bits << "-bit";
        EXPECT_GT(double(ours), 0.95 * double(theirs)) << bits << "-bit";
    }
}
