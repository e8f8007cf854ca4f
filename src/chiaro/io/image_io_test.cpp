#include "chiaro/core/error.h"
#include "chiaro/io/exr.h"
#include "chiaro/io/image_io.h"
#include "chiaro/io/oiio_loader.h"
#include "chiaro/io/png_chunks.h"
#include "chiaro/testing/test_util.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fmt/format.h>
#include <fstream>
#include <gtest/gtest.h>

using namespace chiaro;
using chiaro::testing::makeImage;
using chiaro::testing::tempDir;
namespace fs = std::filesystem;

namespace {
Image sample() {
    return makeImage(13, 7, [](int x, int y) {
        return glm::vec3(0.01f * float(x + 1), 1e-3f * float(y + 1), 150.0f * float(x * y + 1));
    });
}
void writeBytes(const fs::path& p, const std::string& bytes) {
    std::ofstream(p, std::ios::binary) << bytes;
}
std::string readBytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

// OpenImageIO's reading of a file, through the module: the reference chiaro's own readers
// are held to. Its header, and its pixels as RGB (a grey file's value in all three);
// `error` is OpenImageIO's message when it failed.
struct OiioPixels {
    oiio_plugin::Header header;
    Image rgb;
    std::string error;
};
OiioPixels readWithOiio(const fs::path& path) {
    OiioPixels o;
    const oiio_plugin::Api& api = oiioPlugin();
    void* in = api.open(path.c_str(), &o.header, &o.error);
    if (!in) return o;
    const oiio_plugin::Header& h = o.header;
    o.rgb = Image(h.width, h.height, 3);
    const int ch = h.channels >= 3 ? 3 : 1;
    const bool ok = api.read(in, ch, o.rgb.data(), 3, &o.error);
    api.close(in);
    if (!ok) return o;
    if (ch == 1)
        for (int y = 0; y < h.height; ++y)
            for (int x = 0; x < h.width; ++x) o.rgb.setRgb(x, y, glm::vec3(o.rgb.at(x, y, 0)));
    return o;
}
} // namespace

TEST(ImageIo, FloatFormatsRoundTrip) {
    const auto dir = tempDir("io_roundtrip");
    const Image img = sample();
    struct Case {
        const char* name;
        double relTol;
    };
    for (Case c : {Case{"a.exr", 1e-7}, Case{"a.pfm", 0.0}, Case{"a.hdr", 1.0 / 128}}) {
        writeImage(dir / c.name, img);
        ImageInfo info;
        const Image back = readImage(dir / c.name, {}, &info);
        ASSERT_EQ(back.width(), img.width()) << c.name;
        ASSERT_EQ(back.height(), img.height());
        for (int y = 0; y < img.height(); ++y)
            for (int x = 0; x < img.width(); ++x)
                for (int k = 0; k < 3; ++k) {
                    const float v = img.at(x, y, k);
                    // RGBE shares one exponent: small channels next to big ones lose bits.
                    const float tol = float(c.relTol) *
                                      std::max({img.at(x, y, 0), img.at(x, y, 1), img.at(x, y, 2)});
                    EXPECT_NEAR(back.at(x, y, k), v, tol + 1e-30f)
                        << c.name << " " << x << "," << y;
                }
    }
}

TEST(ImageIo, EightBitPngIsSrgbEncoded) {
    const auto dir = tempDir("io_png");
    Image img(4, 1, 3);
    const float values[4] = {0.0f, 0.18f, 0.5f, 1.0f};
    for (int x = 0; x < 4; ++x) img.setRgb(x, 0, glm::vec3(values[x]));
    writeImage(dir / "a.png", img);
    ImageInfo info;
    ReadOptions raw;
    const Image back = readImage(dir / "a.png", raw, &info);
    EXPECT_EQ(info.pixelType, "uint8");
    // OpenImageIO returns codes / 255 without decoding.
    EXPECT_NEAR(back.at(1, 0) * 255, 118, 0.01); // round(0.4614 * 255)
    EXPECT_NEAR(back.at(2, 0) * 255, 188, 0.01);
    EXPECT_NEAR(back.at(3, 0) * 255, 255, 0.01);
    WriteOptions g;
    g.encode.transfer = Transfer::Gamma;
    g.encode.gamma = 2.2f;
    g.encode.bits = 16;
    writeImage(dir / "b.png", img, g);
    const Image b = readImage(dir / "b.png", raw, &info);
    EXPECT_EQ(info.pixelType, "uint16");
    EXPECT_NEAR(b.at(2, 0), std::pow(0.5, 1 / 2.2), 1.0 / 65535);
}

TEST(ImageIo, RadianceExposureHeaderIsDividedOut) {
    const auto dir = tempDir("io_exposure");
    Image img(2, 2, 3);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 2; ++x) img.setRgb(x, y, glm::vec3(4.0f));
    writeImage(dir / "a.hdr", img);
    // Insert two EXPOSURE lines into the header: the pixels were multiplied by 2 * 4.
    std::string bytes = readBytes(dir / "a.hdr");
    const auto pos = bytes.find("\n\n");
    ASSERT_NE(pos, std::string::npos);
    bytes.insert(pos + 1, "EXPOSURE=2\nEXPOSURE=4\n");
    writeBytes(dir / "b.hdr", bytes);
    ImageInfo info;
    const Image back = readImage(dir / "b.hdr", {}, &info);
    EXPECT_DOUBLE_EQ(info.exposureHeader, 8.0);
    EXPECT_NEAR(back.at(0, 0), 0.5f, 1e-6f);
}

TEST(ImageIo, BadInputIsAClearError) {
    const auto dir = tempDir("io_bad");
    auto expectError = [](const fs::path& p, const std::string& words) {
        try {
            readImage(p);
            ADD_FAILURE() << "no error for " << p;
        } catch (const IoError& e) {
            EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find(p.filename().string()), std::string::npos);
        }
    };
    expectError(dir / "missing.hdr", "no such file");
    expectError(dir, "is a folder");
    writeBytes(dir / "empty.exr", "");
    expectError(dir / "empty.exr", "empty");
    writeBytes(dir / "text.hdr", "this is not an image at all\n");
    expectError(dir / "text.hdr", "");
    // Truncated files: a valid header, then the data cut short.
    Image big = makeImage(64, 64, [](int x, int y) { return glm::vec3(float(x + y) + 0.5f); });
    for (const char* name : {"t.hdr", "t.exr"}) {
        writeImage(dir / name, big);
        const std::string bytes = readBytes(dir / name);
        writeBytes(dir / (std::string("cut_") + name), bytes.substr(0, bytes.size() / 2));
        expectError(dir / (std::string("cut_") + name), "");
    }
    // A header that claims 100000 x 100000 pixels is refused before allocation.
    writeBytes(dir / "huge.hdr", "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 100000 +X 100000\n");
    expectError(dir / "huge.hdr", "exceeds the limit");
}

TEST(ImageIo, WriteIsAtomicAndChecksTheFolder) {
    const auto dir = tempDir("io_atomic");
    const Image img = sample();
    EXPECT_THROW(writeImage(dir / "no" / "such" / "a.png", img), IoError);
    EXPECT_THROW(writeImage(dir / "a.xyz", img), UsageError);
    writeImage(dir / "a.png", img);
    size_t files = 0;
    for (auto& e : fs::directory_iterator(dir)) ++files, (void)e;
    EXPECT_EQ(files, 1u); // no temporary left behind
}

TEST(ImageIo, TiledAndDwabExrAreRead) {
    const auto dir = tempDir("io_tiled");
    const Image img = sample();
    writeImage(dir / "scan.exr", img);
    // oiiotool (openimageio-tools) re-encodes it tiled and DWAB-compressed.
    const std::string cmd = "oiiotool '" + (dir / "scan.exr").string() +
                            "' --tile 16 16 --compression dwab -o '" +
                            (dir / "tiled.exr").string() + "' 2>/dev/null";
    if (std::system(cmd.c_str()) != 0) GTEST_SKIP() << "oiiotool not available: skipped";
    ImageInfo info;
    const Image back = readImage(dir / "tiled.exr", {}, &info);
    EXPECT_TRUE(info.tiled);
    EXPECT_EQ(info.compression, "dwab");
    ASSERT_EQ(back.width(), img.width());
    // DWAB is lossy (a DCT on half floats): compare with a relative tolerance.
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x)
            EXPECT_NEAR(back.at(x, y, 2), img.at(x, y, 2), 0.02 * img.at(x, y, 2) + 1e-3);
}

namespace {
std::string floatBytes(std::initializer_list<float> values, bool bigEndian) {
    std::string s;
    for (float v : values) {
        std::uint32_t u;
        std::memcpy(&u, &v, 4);
        if (bigEndian) u = __builtin_bswap32(u);
        s.append(reinterpret_cast<const char*>(&u), 4);
    }
    return s;
}
} // namespace

// PFM is chiaro's own reader (pfm.h): both byte orders, grey and RGB, the header's fields
// on one line or several, rows bottom to top; the same pixels as OpenImageIO's reader of
// the same files; and no OpenImageIO module loaded for it.
TEST(ImageIo, PfmIsReadAsOpenImageIoReadsIt) {
    const auto dir = tempDir("io_pfm");
    const bool loadedBefore = oiioPluginLoaded();
    // 2 x 2 grey, big-endian, rows bottom (3, 4) to top (1, 2).
    writeBytes(dir / "grey.pfm", "Pf\n2 2\n1.0\n" + floatBytes({3, 4, 1, 2}, true));
    // 2 x 1 RGB, little-endian, everything on one line.
    writeBytes(dir / "rgb.pfm", "PF 2 1 -1.0\n" + floatBytes({1, 2, 3, 4, 5, 6}, false));
    ImageInfo info;
    const Image grey = readImage(dir / "grey.pfm", {}, &info);
    EXPECT_EQ(info.format, "pfm");
    EXPECT_EQ(info.fileChannels, 1);
    ASSERT_EQ(grey.width(), 2);
    EXPECT_EQ(grey.rgb(0, 0), glm::vec3(1));
    EXPECT_EQ(grey.rgb(1, 0), glm::vec3(2));
    EXPECT_EQ(grey.rgb(0, 1), glm::vec3(3));
    EXPECT_EQ(grey.rgb(1, 1), glm::vec3(4));
    const Image rgb = readImage(dir / "rgb.pfm");
    EXPECT_EQ(rgb.rgb(1, 0), glm::vec3(4, 5, 6));
    writeImage(dir / "sample.pfm", sample());
    const Image back = readImage(dir / "sample.pfm");
    if (!loadedBefore) {
        EXPECT_FALSE(oiioPluginLoaded()) << "PFM needs no OpenImageIO";
    }
    // OpenImageIO's reader of the same files, through the module.
    for (const char* name : {"grey.pfm", "rgb.pfm", "sample.pfm"}) {
        const OiioPixels theirs = readWithOiio(dir / name);
        ASSERT_EQ(theirs.error, "");
        const Image ours = readImage(dir / name);
        ASSERT_EQ(ours.width(), theirs.rgb.width());
        ASSERT_EQ(ours.height(), theirs.rgb.height());
        for (int y = 0; y < ours.height(); ++y)
            for (int x = 0; x < ours.width(); ++x)
                for (int c = 0; c < 3; ++c)
                    EXPECT_EQ(ours.at(x, y, c), theirs.rgb.at(x, y, c))
                        << name << " " << x << "," << y;
    }
    EXPECT_EQ(back.rgb(12, 6), sample().rgb(12, 6));
    // RGBA is written as RGB; grey as grey ("Pf").
    Image rgba(3, 2, 4), one(3, 2, 1);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 3; ++x) {
            for (int c = 0; c < 4; ++c) rgba.row(y)[4 * x + c] = float(10 * y + x) + 0.25f * c;
            one.row(y)[x] = float(y * 3 + x);
        }
    writeImage(dir / "rgba.pfm", rgba);
    writeImage(dir / "one.pfm", one);
    const Image rgbaBack = readImage(dir / "rgba.pfm"),
                oneBack = readImage(dir / "one.pfm", {}, &info);
    EXPECT_EQ(info.fileChannels, 1);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 3; ++x) {
            EXPECT_EQ(rgbaBack.rgb(x, y), glm::vec3(float(10 * y + x)) + glm::vec3(0, 0.25f, 0.5f));
            EXPECT_EQ(oneBack.rgb(x, y), glm::vec3(float(y * 3 + x)));
        }
}

// PfmMapping: the pixels mapped, top row first and 32-byte aligned, then put in the file's
// order, in place or copied in. The file reads back (ours and OpenImageIO's reader) as
// writePfm's does, and its header is padded to 32 bytes by the scale's zeros.
TEST(ImageIo, PfmMappingWritesWhatWritePfmWrites) {
    const auto dir = tempDir("io_pfm_mapping");
    const Image ref = sample();
    writeImage(dir / "plain.pfm", ref);
    Image rgba(ref.width(), ref.height(), 4);
    for (int y = 0; y < ref.height(); ++y)
        for (int x = 0; x < ref.width(); ++x) {
            rgba.setRgb(x, y, ref.rgb(x, y));
            rgba.at(x, y, 3) = 0.5f;
        }
    for (int source = 0; source < 3; ++source) { // in place, an RGB copy, an RGBA copy
        const fs::path path = dir / fmt::format("mapped{}.pfm", source);
        std::unique_ptr<PfmMapping> m = PfmMapping::create(path, ref.width(), ref.height(), "x");
        ASSERT_TRUE(m) << "this file system takes fallocate and mmap";
        Image view = m->view();
        EXPECT_EQ(reinterpret_cast<std::uintptr_t>(view.data()) % 32, 0u);
        EXPECT_FALSE(view.ownsData());
        if (source == 0)
            for (int y = 0; y < ref.height(); ++y)
                std::copy(ref.row(y), ref.row(y) + 3 * ref.width(), view.row(y));
        m->finish(source == 0 ? view : source == 1 ? ref : rgba);
        EXPECT_THROW(m->finish(ref), std::logic_error);
        const std::string bytes = readBytes(path), plain = readBytes(dir / "plain.pfm");
        EXPECT_EQ(bytes.substr(0, 32), "PF\n13 7\n-1.00000000000000000000\n");
        EXPECT_EQ(bytes.substr(32), plain.substr(plain.size() - 13 * 7 * 12)) << source;
        const OiioPixels theirs = readWithOiio(path);
        ASSERT_EQ(theirs.error, "");
        for (int y = 0; y < ref.height(); ++y)
            for (int x = 0; x < ref.width(); ++x) EXPECT_EQ(theirs.rgb.rgb(x, y), ref.rgb(x, y));
    }
    std::unique_ptr<PfmMapping> m = PfmMapping::create(dir / "small.pfm", 2, 2, "x");
    EXPECT_THROW(m->finish(ref), std::logic_error) << "another size";
}

// ReadOptions::allocate: every reader decodes into the image it is handed (here a view of
// a PfmMapping, the CLI's case), with the pixels its own allocation would get; a hook that
// hands out the wrong size is a logic_error, not a write past the end.
TEST(ImageIo, ReadersDecodeIntoTheImageAllocateGives) {
    const auto dir = tempDir("io_allocate");
    const Image ref = sample();
    for (const char* name : {"a.pfm", "a.exr", "a.png", "a.hdr", "a.tif"}) {
        SCOPED_TRACE(name);
        writeImage(dir / name, ref);
        const Image own = readImage(dir / name);
        std::unique_ptr<PfmMapping> m;
        ReadOptions ro;
        int calls = 0;
        ro.allocate = [&](int w, int h) {
            ++calls;
            m = PfmMapping::create(dir / "into.pfm", w, h, "into.pfm");
            return m->view();
        };
        const Image into = readImage(dir / name, ro);
        EXPECT_EQ(calls, 1);
        ASSERT_TRUE(m);
        EXPECT_EQ(into.data(), m->view().data());
        for (int y = 0; y < ref.height(); ++y)
            for (int x = 0; x < 3 * ref.width(); ++x)
                ASSERT_EQ(into.row(y)[x], own.row(y)[x]) << x << "," << y;
        ro.allocate = [](int w, int h) { return Image::uninitialised(w + 1, h, 3); };
        EXPECT_THROW(readImage(dir / name, ro), std::logic_error);
    }
}

TEST(ImageIo, BadPfmIsAOneLineError) {
    const auto dir = tempDir("io_pfm_bad");
    auto expectError = [&](const std::string& name, const std::string& bytes,
                           const std::string& words) {
        writeBytes(dir / name, bytes);
        try {
            readImage(dir / name);
            ADD_FAILURE() << "no error for " << name;
        } catch (const IoError& e) {
            const std::string m = e.what();
            EXPECT_NE(m.find(words), std::string::npos) << m;
            EXPECT_NE(m.find(name), std::string::npos) << m;
            EXPECT_EQ(m.find('\n'), std::string::npos) << m;
        }
    };
    expectError("cut.pfm", "PF\n4 4\n-1\n" + floatBytes({1, 2, 3}, false), "truncated PFM");
    expectError("width.pfm", "PF\n-4 4\n-1\n", "bad width");
    expectError("letters.pfm", "PF\n4x 4\n-1\n", "bad width");
    expectError("scale.pfm", "PF\n4 4\nnan\n", "bad scale");
    expectError("header.pfm", "PF\n4", "truncated header");
    expectError("huge.pfm", "PF\n100000 100000\n-1\n", "exceeds the limit");
}

// EXR with R, G and B is chiaro's own reader (exr.h, through OpenEXR): the same pixels and
// header facts as OpenImageIO's reader, for half and float, scanline and tiled, RGBA and a
// data window off the origin; no OpenImageIO module loaded for it; a luminance-only file
// still read (by OpenImageIO); a truncated one a one-line error naming it.
TEST(ImageIo, ExrIsReadAsOpenImageIoReadsIt) {
    const auto dir = tempDir("io_exr");
    const bool loadedBefore = oiioPluginLoaded();
    // The files come from oiiotool (another process), made from chiaro's own PFM, so that
    // nothing here loads OpenImageIO before the first read.
    writeImage(dir / "src.pfm", sample());
    const auto oiiotool = [&](const std::string& args, const char* out) {
        const std::string cmd = "oiiotool '" + (dir / "src.pfm").string() + "' " + args + " -o '" +
                                (dir / out).string() + "' 2>/dev/null";
        return std::system(cmd.c_str()) == 0;
    };
    if (!oiiotool("-d float", "float.exr") || !oiiotool("-d half", "half.exr") ||
        !oiiotool("-d half --tile 16 16 --compression zip", "tiled.exr") ||
        !oiiotool("-d half --ch R,G,B,A=0.5", "rgba.exr") ||
        !oiiotool("-d half --origin +5+7", "window.exr") ||
        !oiiotool("-d half --ch Y=G", "grey.exr"))
        GTEST_SKIP() << "oiiotool not available: skipped";
    if (!loadedBefore) {
        (void)readImage(dir / "half.exr");
        EXPECT_FALSE(oiioPluginLoaded()) << "an RGB EXR needs no OpenImageIO";
    }
    for (const char* name : {"float.exr", "half.exr", "tiled.exr", "rgba.exr", "window.exr"}) {
        SCOPED_TRACE(name);
        ImageInfo info;
        const Image ours = readImage(dir / name, {}, &info);
        const OiioPixels theirs = readWithOiio(dir / name);
        ASSERT_EQ(theirs.error, "");
        const oiio_plugin::Header& h = theirs.header;
        EXPECT_EQ(info.width, h.width);
        EXPECT_EQ(info.fileChannels, h.channels);
        EXPECT_EQ(info.pixelType, h.pixelType);
        EXPECT_EQ(info.compression, h.compression);
        EXPECT_EQ(info.tiled, h.tiled);
        EXPECT_EQ(info.droppedAlpha, h.channels > 3);
        EXPECT_EQ(info.pixelType, name == std::string("float.exr") ? "float" : "half");
        ASSERT_EQ(ours.width(), h.width);
        ASSERT_EQ(ours.height(), h.height);
        EXPECT_EQ(
            std::memcmp(ours.data(), theirs.rgb.data(), ours.pixelCount() * 3 * sizeof(float)), 0);
    }
    ImageInfo info;
    const Image grey = readImage(dir / "grey.exr", {}, &info);
    EXPECT_EQ(info.fileChannels, 1);
    EXPECT_EQ(grey.rgb(3, 2), glm::vec3(readImage(dir / "half.exr").at(3, 2, 1)));
    const std::string bytes = readBytes(dir / "tiled.exr");
    writeBytes(dir / "cut.exr", bytes.substr(0, bytes.size() * 2 / 3));
    try {
        (void)readImage(dir / "cut.exr");
        ADD_FAILURE() << "no error for a truncated EXR";
    } catch (const IoError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("cut.exr"), std::string::npos) << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
}

// PNG is chiaro's own reader and writer (png.h, through libpng): OpenImageIO's pixels for
// 8/16-bit, grey and opaque RGBA files; a palette with tRNS, interlaced, gives its colours
// as stored (OpenImageIO multiplies them by alpha); the chunks say how the codes were
// encoded; a corrupt file is one IoError line and libpng prints nothing.
TEST(ImageIo, PngIsReadAsOpenImageIoReadsIt) {
    const auto dir = tempDir("io_png_own");
    const fs::path corpus = fs::path(CHIARO_SOURCE_DIR) / "fuzz" / "corpus" / "png";
    // fuzz/corpus/png/palette_interlaced.png: 4x4 Adam7, pixel (x, y) = palette entry
    // (x + y) mod 4 of red, green, blue, white, with alphas 255, 128, 0, 255.
    const Image palette = readImage(corpus / "palette_interlaced.png");
    const glm::vec3 entries[4] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x)
            EXPECT_EQ(palette.rgb(x, y), entries[(x + y) % 4]) << x << "," << y;
    for (const char* name : {"rgb8.png", "grey16.png", "rgba8.png"}) {
        SCOPED_TRACE(name);
        ImageInfo info;
        const Image ours = readImage(corpus / name, {}, &info);
        const OiioPixels theirs = readWithOiio(corpus / name);
        ASSERT_EQ(theirs.error, "");
        const oiio_plugin::Header& h = theirs.header;
        EXPECT_EQ(info.width, h.width);
        EXPECT_EQ(info.pixelType, h.pixelType);
        ASSERT_EQ(ours.width(), h.width);
        ASSERT_EQ(ours.height(), h.height);
        for (int y = 0; y < h.height; ++y)
            for (int x = 0; x < h.width; ++x)
                for (int c = 0; c < 3; ++c)
                    EXPECT_NEAR(ours.at(x, y, c), theirs.rgb.at(x, y, c), 1e-7) << x << "," << y;
    }
    // Chunks: sRGB for sRGB codes, gAMA 1/2.2 (45455) for a 2.2 power law, gAMA 1 for linear.
    Image img(3, 2, 3);
    for (int i = 0; i < 6; ++i) img.row(i / 3)[3 * (i % 3)] = float(i) / 5;
    const auto chunks = [&](Transfer t) {
        WriteOptions o;
        o.encode.transfer = t;
        writeImage(dir / "c.png", img, o);
        const std::string bytes = readBytes(dir / "c.png");
        return pngChunkTypes(
            std::span(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size()));
    };
    const auto has = [](const std::vector<std::string>& v, const char* t) {
        return std::find(v.begin(), v.end(), t) != v.end();
    };
    EXPECT_TRUE(has(chunks(Transfer::Srgb), "sRGB"));
    const auto gamma = chunks(Transfer::Gamma);
    EXPECT_TRUE(has(gamma, "gAMA") && !has(gamma, "sRGB"));
    const std::string g = readBytes(dir / "c.png");
    const std::size_t at = g.find("gAMA");
    ASSERT_NE(at, std::string::npos);
    const auto* p = reinterpret_cast<const unsigned char*>(g.data() + at + 4);
    EXPECT_EQ((p[0] << 24) | (p[1] << 16) | (p[2] << 8) | p[3], 45455);
    // A flipped byte in the pixel data: libpng's CRC error, as one line.
    std::string bad = readBytes(corpus / "rgb8.png");
    bad[bad.find("IDAT") + 10] ^= 0x5a;
    writeBytes(dir / "bad.png", bad);
    try {
        (void)readImage(dir / "bad.png");
        ADD_FAILURE() << "no error for a corrupt PNG";
    } catch (const IoError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("bad.png: "), std::string::npos) << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
}

// Named float channels (PRT transfer maps): written and read back bit for bit with their
// names and string attributes; a truncated file or another format is one IoError.
TEST(ImageIo, NamedExrChannelsRoundTripAndBadFilesAreErrors) {
    const auto dir = chiaro::testing::tempDir("exr_channels");
    ExrChannels c;
    for (int k = 0; k < 3; ++k) {
        c.names.push_back(fmt::format("T{:02d}", k));
        Image m(5, 3, 1);
        for (std::size_t i = 0; i < m.pixelCount(); ++i) m.data()[i] = float(k) + 0.1f * float(i);
        c.channels.push_back(std::move(m));
    }
    c.attributes["chiaroPrt"] = "order=3 kind=shadowed\nline two";
    const fs::path path = dir / "maps.exr";
    writeExrChannels(path, c);
    const ExrChannels back = readExrChannels(path);
    ASSERT_EQ(back.names, c.names);
    for (int k = 0; k < 3; ++k)
        for (std::size_t i = 0; i < 15; ++i)
            ASSERT_EQ(back.channels[std::size_t(k)].data()[i],
                      c.channels[std::size_t(k)].data()[i]);
    EXPECT_EQ(back.attributes.at("chiaroPrt"), c.attributes.at("chiaroPrt"));
    std::string bytes;
    {
        std::ifstream in(path, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    std::ofstream(dir / "cut.exr", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    EXPECT_THROW(readExrChannels(dir / "cut.exr"), IoError);
    std::ofstream(dir / "text.exr") << "not an exr";
    EXPECT_THROW(readExrChannels(dir / "text.exr"), IoError);
    EXPECT_THROW(readExrChannels(dir / "missing.exr"), IoError);
    EXPECT_THROW(readExrChannels(path, 10), IoError); // more pixels than allowed
}
