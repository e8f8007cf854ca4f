// FLIP: its ideal value, the reference implementation's constants and closed forms on flat
// fields, monotone growth with noise and blur, the feature term, and HDR-FLIP's exposures.
#include "chiaro/core/error.h"
#include "chiaro/metrics/flip.h"
#include "chiaro/testing/test_util.h"

#include <cmath>
#include <gtest/gtest.h>
#include <random>

using namespace chiaro;

namespace {
Image flat(int w, int h, glm::vec3 c) {
    return chiaro::testing::makeImage(w, h, [c](int, int) { return c; });
}
/// A textured sRGB-encoded picture: smooth colour gradients, squares and fine lines.
Image picture(int w = 128, int h = 96) {
    return chiaro::testing::makeImage(w, h, [](int x, int y) {
        const float sq = ((x / 12 + y / 12) % 2) ? 0.75f : 0.35f;
        const float line = (x % 7 == 0) ? 0.2f : 0.0f;
        return glm::vec3(sq + line, 0.3f + 0.5f * float(y) / 96.0f,
                         0.6f - 0.3f * float(x) / 128.0f);
    });
}
Image noisy(const Image& img, float sigma, unsigned seed = 4) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> n(0, sigma);
    Image out = img.clone();
    for (int y = 0; y < out.height(); ++y)
        for (int i = 0; i < out.width() * 3; ++i)
            out.row(y)[i] = std::clamp(out.row(y)[i] + n(rng), 0.0f, 1.0f);
    return out;
}
Image blurred(const Image& img, int r) {
    Image out(img.width(), img.height(), 3);
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x)
            for (int c = 0; c < 3; ++c) {
                float s = 0;
                int n = 0;
                for (int d = -r; d <= r; ++d)
                    s += img.at(std::clamp(x + d, 0, img.width() - 1), y, c), ++n;
                out.at(x, y, c) = s / float(n);
            }
    return out;
}
} // namespace

TEST(Flip, IdenticalImagesGiveZero) {
    const Image a = picture();
    const Image m = flipLdr(a, a);
    for (int y = 0; y < m.height(); ++y)
        for (int x = 0; x < m.width(); ++x) ASSERT_EQ(m.at(x, y), 0.0f);
    EXPECT_EQ(flipMean(m), 0.0);
}

TEST(Flip, ReferenceConstantsAndFlatFields) {
    // Viewing 0.7 m from a 0.7 m wide 3840-pixel monitor: 67.02 pixels per degree.
    EXPECT_NEAR(flipPixelsPerDegree(0.7, 3840, 0.7), 67.0206, 1e-4);
    EXPECT_NEAR(FlipParams{}.pixelsPerDegree, 67.0206, 1e-4);
    // The largest colour distance, Hunt-adjusted green to blue: 203.30 (the reference's cmax
    // is its 0.7th power, 41.28).
    const float green[3] = {0, 1, 0}, blue[3] = {0, 0, 1}, black[3] = {0, 0, 0},
                white[3] = {1, 1, 1};
    EXPECT_NEAR(flipHyab(green, blue), 203.3017, 2e-3);
    EXPECT_NEAR(flipHyab(black, white), 100.0, 1e-3); // L* 0 to 100, no chroma
    // Flat fields have no features (dEf = 0), so FLIP is the colour term: green vs blue is
    // the maximum, 1; black vs white 0.95 + 0.05 (100^0.7 - 0.4 c) / (0.6 c), c = 41.276:
    // 0.96738.
    const Image g = flipLdr(flat(40, 40, {0, 1, 0}), flat(40, 40, {0, 0, 1}));
    EXPECT_NEAR(g.at(20, 20), 1.0f, 1e-5f);
    const Image bw = flipLdr(flat(40, 40, {0, 0, 0}), flat(40, 40, {1, 1, 1}));
    EXPECT_NEAR(bw.at(20, 20), 0.96738f, 2e-4f);
    EXPECT_NEAR(flipMean(bw), 0.96738, 2e-4);
}

TEST(Flip, GrowsWithNoiseAndBlur) {
    const Image ref = picture();
    double prev = 0;
    for (float sigma : {0.01f, 0.03f, 0.1f}) {
        const double m = flipMean(flipLdr(ref, noisy(ref, sigma)));
        EXPECT_GT(m, prev) << "noise " << sigma;
        prev = m;
    }
    prev = 0;
    for (int r : {1, 2, 4}) {
        const double m = flipMean(flipLdr(ref, blurred(ref, r)));
        EXPECT_GT(m, prev) << "blur " << r;
        prev = m;
    }
}

TEST(Flip, AMovedEdgeIsSeenWhereItMovedOnly) {
    // A dark/light edge two pixels further right in the test: the pixels between differ in
    // colour and in features (high FLIP); far from the edge nothing differs (exactly 0).
    auto edge = [](int at) {
        return chiaro::testing::makeImage(
            96, 32, [at](int x, int) { return glm::vec3(x < at ? 0.2f : 0.8f); });
    };
    const Image m = flipLdr(edge(48), edge(50));
    EXPECT_GT(m.at(49, 16), 0.5f);
    EXPECT_EQ(m.at(5, 16), 0.0f);
    EXPECT_EQ(m.at(90, 16), 0.0f);
}

TEST(Flip, HdrExposureRangeAndIdeal) {
    // Reference luminance in three equal parts, 0.01, 1 and 100: Ymax 100, Ymedian 1.
    Image ref = chiaro::testing::makeImage(60, 40, [](int x, int) {
        const float v = x < 20 ? 0.01f : (x < 40 ? 1.0f : 100.0f);
        return glm::vec3(v);
    });
    const HdrFlipResult same = flipHdr(ref, ref);
    // ACES reaches 0.85 at x85 = 2.118872: start log2(x85 / 100), stop log2(x85 / 1).
    EXPECT_NEAR(same.startExposure, std::log2(2.118872 / 100.0), 1e-4);
    EXPECT_NEAR(same.stopExposure, std::log2(2.118872), 1e-4);
    EXPECT_EQ(same.exposures, int(std::ceil(std::log2(100.0))));
    EXPECT_EQ(flipMean(same.map), 0.0);
    // One stop brighter: visible at every exposure, most where the curve is steep.
    Image brighter = ref.clone();
    for (int y = 0; y < brighter.height(); ++y)
        for (int i = 0; i < brighter.width() * 3; ++i) brighter.row(y)[i] *= 2;
    const HdrFlipResult r = flipHdr(ref, brighter);
    EXPECT_GT(flipMean(r.map), 0.05);
    EXPECT_LE(flipMean(r.map), 1.0);
    EXPECT_THROW(flipHdr(ref, Image(10, 10, 3)), UsageError);
    EXPECT_THROW(flipHdr(flat(8, 8, {0, 0, 0}), flat(8, 8, {0, 0, 0})), UsageError);
}
