#include "chiaro/core/error.h"
#include "chiaro/io/image_io.h"
#include "chiaro/testing/test_util.h"

#include <cstdlib>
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
