#include "chiaro/core/color.h"
#include "chiaro/testing/test_util.h"
#include "chiaro/tonemap/operators.h"
#include "chiaro/tonemap/reinhard.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace chiaro;
using chiaro::testing::makeImage;
using chiaro::testing::makeRamp;

TEST(Reinhard, AutomaticParametersKnownValues) {
    // The formulas are the float ones the GPU shares (global_tone_map.glsl): float precision.
    // Symmetric range around the log-average: the exponent is 0, so a = 0.18 exactly.
    EXPECT_NEAR(reinhardAutoKey(1.0, 1.0 / 64, 64.0), 0.18, 1e-7);
    // Log-average at the top of the range: (2*6 - (-6) - 6) / 12 = 1 -> a = 0.18 * 4.
    EXPECT_NEAR(reinhardAutoKey(64.0, 1.0 / 64, 64.0), 0.72, 1e-7);
    // ... at the bottom: exponent -1 -> a = 0.045 (a dark, low-key image).
    EXPECT_NEAR(reinhardAutoKey(1.0 / 64, 1.0 / 64, 64.0), 0.045, 1e-7);
    // Lwhite = 1.5 * 2^(12 - 5) = 192 for a 12-stop range.
    EXPECT_NEAR(reinhardAutoWhite(1.0 / 64, 64.0), 192.0, 1e-4);
}

TEST(Reinhard, FixedParametersKnownValue) {
    // One pixel of luminance 2 among pixels of luminance 0.5: check eq. 2 and 4 by hand.
    Image img = makeImage(2, 1, [](int x, int) { return glm::vec3(x ? 2.0f : 0.5f); });
    ToneMapSettings s;
    s.stats.delta = 1e-9;
    s.reinhard.key = 0.18;
    s.reinhard.white = ReinhardParams::White::Max;
    const ToneMapResult r = toneMap(img, Operator::Reinhard, s);
    const double logAvg = 1.0; // sqrt(0.5 * 2)
    const double L = 0.18 / logAvg * 2.0, white = L;
    const double Ld = L * (1 + L / (white * white)) / (1 + L);
    EXPECT_NEAR(r.display.at(1, 0, 0), Ld, 1e-6);
    EXPECT_NEAR(r.display.at(1, 0, 0), 1.0, 1e-6); // Lwhite = max: the brightest pixel is white
    EXPECT_NEAR(r.parameters["key"].get<double>(), 0.18, 1e-12);
    EXPECT_NEAR(r.parameters["white"].get<double>(), white, 1e-6);
}

TEST(Reinhard, AutoKeyFollowsTheImageKey) {
    // A low-key image (most pixels dark, a few bright) gets a lower key than a high-key one.
    auto image = [](float darkShare) {
        return makeImage(
            100, 10, [=](int x, int) { return glm::vec3(x < darkShare * 100 ? 0.01f : 10.0f); });
    };
    ToneMapSettings s;
    const auto low = toneMap(image(0.9f), Operator::Reinhard, s);
    const auto high = toneMap(image(0.1f), Operator::Reinhard, s);
    EXPECT_LT(low.parameters["key"].get<double>(), 0.18);
    EXPECT_GT(high.parameters["key"].get<double>(), 0.18);
    EXPECT_TRUE(low.parameters["key_estimated"].get<bool>());
}

TEST(Reinhard, ScaleInvariantAndRespondsToExposure) {
    const Image a = makeRamp(64, 2, 1e-3, 16);
    Image b = a.clone();
    for (int y = 0; y < b.height(); ++y)
        for (std::size_t i = 0; i < b.stride(); ++i) b.row(y)[i] *= 1000.0f;
    ToneMapSettings s;
    s.stats.delta = 1e-12;
    const auto ra = toneMap(a, Operator::Reinhard, s), rb = toneMap(b, Operator::Reinhard, s);
    for (int x = 0; x < 64; x += 7) EXPECT_NEAR(ra.display.at(x, 0), rb.display.at(x, 0), 1e-4);
    s.exposureEv = 1;
    const auto brighter = toneMap(a, Operator::Reinhard, s);
    EXPECT_GT(brighter.display.at(32, 0), ra.display.at(32, 0));
}

TEST(Reinhard, SaturationExponent) {
    Image img = makeImage(1, 1, [](int, int) { return glm::vec3(0.5f, 0.25f, 0.125f); });
    ToneMapSettings s;
    s.saturation = 0.5;
    s.reinhard.key = 0.18;
    s.reinhard.white = ReinhardParams::White::Value;
    s.reinhard.whiteValue = 1e6; // no burn-out: no channel clamps
    const auto r = toneMap(img, Operator::Reinhard, s);
    const double ratio = r.display.at(0, 0, 0) / r.display.at(0, 0, 2);
    // (C/L)^s: the red/blue ratio 4 becomes 4^0.5 = 2.
    EXPECT_NEAR(ratio, 2.0, 1e-4);
}

TEST(Reinhard, LibraryFunctionEqualsTheToneMapPath) {
    const Image img = makeRamp(97, 3, 1e-3, 14);
    ToneMapSettings s;
    const ToneMapResult r = toneMap(img, Operator::Reinhard, s);
    const ReinhardResolved rp = resolveReinhard(s.reinhard, r.stats);
    const Image direct = reinhardGlobal(img, rp);
    for (int x = 0; x < img.width(); ++x) ASSERT_EQ(direct.at(x, 1, 1), r.display.at(x, 1, 1)) << x;
}
