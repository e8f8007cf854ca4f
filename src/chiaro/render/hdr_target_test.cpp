#include "chiaro/render/hdr_target.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace chiaro;
using namespace chiaro::render;

// The storage table: GL formats, bits, who is pre-exposed, what readers are told.
TEST(HdrTarget, StoragesAndTheirDefines) {
    EXPECT_EQ(HdrTarget::make(HdrStorage::Rgba16f, true).textureFormat(), GLenum(GL_RGBA16F));
    EXPECT_FALSE(HdrTarget::make(HdrStorage::Rgba16f, true).preExposed);
    EXPECT_FALSE(HdrTarget::make(HdrStorage::Rgba32f, true).needsBlock());
    EXPECT_EQ(HdrTarget::make(HdrStorage::Rgba32f, true).bitsPerPixel(), 128);
    const HdrTarget r11 = HdrTarget::make(HdrStorage::R11g11b10f, true);
    EXPECT_TRUE(r11.preExposed);
    EXPECT_EQ(r11.textureFormat(), GLenum(GL_R11F_G11F_B10F));
    EXPECT_FALSE(r11.encoding());
    for (HdrStorage s : {HdrStorage::Rgbe8, HdrStorage::Rgbm6, HdrStorage::Rgbm8, HdrStorage::Rgbd,
                         HdrStorage::LogLuv32, HdrStorage::LogLuv24, HdrStorage::Rgb9e5}) {
        const HdrTarget t = HdrTarget::make(s, false);
        EXPECT_EQ(t.textureFormat(), GLenum(GL_R32UI)) << t.name();
        EXPECT_EQ(t.bitsPerPixel(), 32) << t.name();
        EXPECT_TRUE(t.needsBlock()) << t.name(); // packed: decoded even without pre-exposure
        ASSERT_TRUE(t.encoding()) << t.name();
        EXPECT_EQ(hdr::formatInfo(*t.encoding()).name, t.name());
    }
    // LogLuv24's block carries its row table after the pre-exposure and the padding.
    const auto block = HdrTarget::make(HdrStorage::LogLuv24, true).block(0.5f);
    EXPECT_EQ(block.size(), 2 + 2 * hdr::logLuv24Rows().size());
    EXPECT_EQ(block[0], 0x3f000000u);
    EXPECT_EQ(HdrTarget::make(HdrStorage::Rgbe8, true).block(1).size(), 2u);
}

// common/pre_exposure.glsl: the wide range stores the adapted luminance at the key; the fixed
// range fits its top to 4 × the high percentile, keeps the darks (adapted / 64) above its
// floor, and drops 8 stops at once from a clipped frame.
TEST(HdrTarget, NextPreExposure) {
    const HdrTarget rgbe = HdrTarget::make(HdrStorage::Rgbe8, true);
    EXPECT_EQ(rgbe.nextPreExposure(0.02f, 9.0f, 1e4f, 1.0f), 0.02f);
    const HdrTarget rgbm = HdrTarget::make(HdrStorage::Rgbm6, true);
    EXPECT_EQ(rgbm.preExposureTop(), 6.0f);
    EXPECT_NEAR(rgbm.preExposureFloor(), 15.0f / 65025.0f, 1e-9f);
    // Highlights 9× the adapted luminance: they fit, the darks stay above the floor.
    EXPECT_FLOAT_EQ(rgbm.nextPreExposure(0.006f, 30.0f, 270.0f, 0.005f), 6.0f / (4 * 270.0f));
    // Highlights 1000× (not near the top at the previous 1e-4): fitting them would lose
    // the darks, which win.
    EXPECT_FLOAT_EQ(rgbm.nextPreExposure(0.02f, 9.0f, 9000.0f, 1e-4f),
                    64 * rgbm.preExposureFloor() / 9.0f);
    // Near the top (0.7 × 6 at the previous pre-exposure) counts as clipped.
    EXPECT_FLOAT_EQ(rgbm.nextPreExposure(0.0018f, 100.0f, 4.3f, 1.0f), 1.0f / 256);
    EXPECT_FLOAT_EQ(rgbm.nextPreExposure(0.0018f, 100.0f, 4.1f, 1.0f), 6.0f / (4 * 4.1f));
    // Nothing measured yet (zeros, NaN): the previous value stays.
    EXPECT_EQ(rgbe.nextPreExposure(0.0f, 0.0f, 0.0f, 0.25f), 0.25f);
    EXPECT_EQ(rgbe.nextPreExposure(std::nanf(""), 1.0f, 1.0f, 0.25f), 0.25f);
    // A clipped frame (its high percentile at the top): 8 stops down, the darks still kept.
    EXPECT_FLOAT_EQ(rgbm.nextPreExposure(0.0018f, 100.0f, 6.0f, 1.0f), 1.0f / 256);
    // A black frame keeps what it had.
    EXPECT_FLOAT_EQ(rgbm.nextPreExposure(0.02f, 0.0f, 0.0f, 0.3f), 0.3f);
    EXPECT_FLOAT_EQ(HdrTarget::make(HdrStorage::LogLuv24, true).preExposureTop(), 15.74f);
}
