#include "chiaro/core/error.h"
#include "chiaro/io/avif.h"
#include "chiaro/io/encode.h"
#include "chiaro/io/hdr_display.h"
#include "chiaro/io/image_io.h"
#include "chiaro/io/png_chunks.h"
#include "chiaro/testing/test_util.h"

#include <cmath>
#include <fstream>
#include <gtest/gtest.h>
#include <iterator>

using namespace chiaro;

namespace {
std::vector<unsigned char> slurpBytes(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}
constexpr double kCode16 = 1.0 / 65535;
} // namespace

TEST(HdrDisplay, PqSignalsOfTheStandard) {
    // SMPTE ST 2084's E' for 0.1, 100, 1000 and 10000 cd/m² (10-bit codes 64, 520, 769,
    // 1023), to a 16-bit code.
    const std::pair<float, double> known[] = {
        {0.1f, 0.0623369}, {100.0f, 0.5080784}, {1000.0f, 0.7518271}, {10000.0f, 1.0}};
    for (auto [nits, signal] : known) {
        EXPECT_NEAR(pqEncode(nits), signal, kCode16) << nits;
        // Through the encoder: a grey of nits / peak display value.
        EXPECT_NEAR(encodeTransfer(nits / 10000.0f, Transfer::Pq, 1, 10000), signal, kCode16);
    }
    EXPECT_TRUE(std::isfinite(pqEncode(0.0f)));
    EXPECT_GE(pqEncode(0.0f), 0.0f);
    EXPECT_LT(pqEncode(0.0f), 1e-6f);
}

TEST(HdrDisplay, HlgSignalsOfTheStandard) {
    // BT.2100: the system gamma is 1.2 at 1000 cd/m² and 1.2 + 0.42 log10(L_W / 1000)
    // elsewhere; peak white is signal 1; BT.2408's reference white, 203 cd/m² on a
    // 1000 cd/m² display, is signal 0.75 (0.74988 for exactly 203; 0.75 is 203.15).
    EXPECT_NEAR(hlgSystemGamma(1000), 1.2f, 1e-6f);
    EXPECT_NEAR(hlgSystemGamma(2000), 1.2f + 0.42f * std::log10(2.0f), 1e-5f);
    EXPECT_NEAR(hlgOetf(1.0f), 1.0f, kCode16);
    EXPECT_NEAR(hlgOetf(1.0f / 12), 0.5f, kCode16);
    const glm::vec3 white = hlgEncodeDisplay(glm::vec3(1000.0f), 1000.0f);
    EXPECT_NEAR(white.x, 1.0, kCode16);
    EXPECT_NEAR(hlgEncodeDisplay(glm::vec3(203.0f), 1000.0f).y, 0.7498774, kCode16);
    EXPECT_NEAR(hlgEncodeDisplay(glm::vec3(203.15215f), 1000.0f).y, 0.75, kCode16);
    EXPECT_NEAR(encodeTransfer(0.203f, Transfer::Hlg, 1, 1000), 0.7498774, kCode16);
    EXPECT_EQ(hlgEncodeDisplay(glm::vec3(0.0f), 1000.0f).x, 0.0f);
}

TEST(HdrDisplay, DecodingReturnsTheLuminances) {
    for (float nits = 0.01f; nits <= 10000.0f; nits *= 1.37f)
        ASSERT_NEAR(pqDecode(pqEncode(nits)), nits, 2e-4 * nits) << nits;
    // (Up to 0.8 of the peak: brighter saturated colours need scene light above 1 on a
    // display with gamma near 1, which HLG clips.)
    for (float peak : {400.0f, 1000.0f, 4000.0f})
        for (float k = 0.001f; k <= 0.8f; k *= 1.5f) {
            const glm::vec3 c = glm::vec3(1.0f, 0.45f, 0.12f) * k * peak;
            const glm::vec3 back = hlgDecodeDisplay(hlgEncodeDisplay(c, peak), peak);
            for (int i = 0; i < 3; ++i)
                ASSERT_NEAR(back[i], c[i], 1e-3 * c[i] + 1e-4f) << peak << " " << k << " " << i;
        }
}

TEST(HdrDisplay, Bt709ToBt2020KeepsWhiteAndMovesThePrimariesInward) {
    const glm::vec3 w = bt709ToBt2020(glm::vec3(1.0f));
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(w[i], 1.0f, 1e-6f);
    const glm::vec3 r = bt709ToBt2020(glm::vec3(1, 0, 0)); // BT.2087's first column
    EXPECT_NEAR(r.x, 0.6274, 1e-4);
    EXPECT_NEAR(r.y, 0.0691, 1e-4);
    EXPECT_NEAR(r.z, 0.0164, 1e-4);
    // Luminance is kept: BT.709 Y of a colour = BT.2020 Y of its conversion.
    const glm::vec3 c(0.3f, 0.7f, 0.2f);
    const float y709 = 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z;
    EXPECT_NEAR(glm::dot(glsl::kBt2020Luma, bt709ToBt2020(c)), y709, 2e-4f);
}

TEST(HdrDisplay, PqPngCarriesItsCicpAndNoSrgbChunks) {
    const auto dir = chiaro::testing::tempDir("hdr_display_png");
    Image display(16, 8, 3);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 16; ++x) display.setRgb(x, y, glm::vec3(float(x) / 15.0f));
    WriteOptions wo;
    wo.encode.transfer = Transfer::Pq;
    wo.encode.bits = 16;
    wo.encode.peakNits = 1000;
    writeImage(dir / "pq.png", display, wo);
    const auto bytes = slurpBytes(dir / "pq.png");
    ASSERT_EQ(pngCicp(bytes), kCicpBt2020Pq);
    const auto types = pngChunkTypes(bytes);
    ASSERT_GE(types.size(), 3u);
    EXPECT_EQ(types[0], "IHDR");
    EXPECT_EQ(types[1], "cICP");
    for (const auto& t : types) EXPECT_TRUE(t != "gAMA" && t != "sRGB" && t != "iCCP") << t;
    // The samples are the PQ codes of x / 15 × 1000 cd/m² (grey: BT.2020 = BT.709).
    const Image back = readImage(dir / "pq.png");
    for (int x = 0; x < 16; ++x)
        EXPECT_NEAR(back.at(x, 3, 1), pqEncode(float(x) / 15.0f * 1000.0f), 1.5 * kCode16) << x;
    wo.encode.transfer = Transfer::Hlg;
    writeImage(dir / "hlg.png", display, wo);
    EXPECT_EQ(pngCicp(slurpBytes(dir / "hlg.png")), kCicpBt2020Hlg);
    // Not PNG: refused before anything is written.
    EXPECT_THROW(writeImage(dir / "pq.tif", display, wo), UsageError);
    EXPECT_THROW(writeImage(dir / "pq.exr", display, wo), UsageError);
    EXPECT_FALSE(std::filesystem::exists(dir / "pq.tif"));
    std::vector<unsigned char> notPng = {'n', 'o', 't'};
    EXPECT_THROW(setPngCicp(notPng, kCicpBt2020Pq, "x"), std::runtime_error);
    wo.encode.peakNits = 0;
    EXPECT_THROW(wo.encode.validate(), ParameterError);
}

TEST(HdrDisplay, AvifCarriesItsCicpAndItsSignal) {
    // A PQ ramp through libavif at quality 100 (quantizer 0): the file says BT.2020 PQ,
    // 10 bits, and decodes to the signal within 3 codes of 10 bits (4:4:4 YUV rounding).
    const auto dir = chiaro::testing::tempDir("hdr_display_avif");
    Image display(64, 16, 3);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 64; ++x)
            display.setRgb(x, y, glm::vec3(float(x) / 63.0f, 0.5f * float(y) / 15.0f, 0.2f));
    WriteOptions wo;
    wo.encode.transfer = Transfer::Pq;
    wo.encode.bits = 16;
    wo.jpegQuality = 100;
    writeImage(dir / "pq.avif", display, wo);
    const AvifContents c = decodeAvif(slurpBytes(dir / "pq.avif"));
    EXPECT_EQ(c.cicp, (Cicp{9, 16, 9, 1}));
    EXPECT_EQ(c.depth, 10);
    const EncodedImage want = encodeImage(display, wo.encode);
    double worst = 0;
    for (std::size_t i = 0; i < std::size_t(64 * 16 * 3); ++i)
        worst = std::max(worst, std::fabs(double(c.rgb16.bytes16[i]) - want.bytes16[i]) / 65535);
    EXPECT_LT(worst, 3.0 / 1023) << worst * 1023 << " codes of 10 bits";
    wo.encode.transfer = Transfer::Srgb;
    wo.encode.bits = 8;
    writeImage(dir / "sdr.avif", display, wo);
    const AvifContents s = decodeAvif(slurpBytes(dir / "sdr.avif"));
    EXPECT_EQ(s.cicp, (Cicp{1, 13, 6, 1}));
    EXPECT_EQ(s.depth, 8);
}
