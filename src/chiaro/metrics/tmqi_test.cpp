// TMQI: the closed forms of its naturalness, structural fidelity 1 for a display image that
// is a linear map of a textured HDR one, and scores that fall with blur, noise and contrast
// loss.
#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/metrics/tmqi.h"
#include "chiaro/testing/test_util.h"
#include "chiaro/tonemap/operators.h"

#include <cmath>
#include <gtest/gtest.h>
#include <random>

using namespace chiaro;

TEST(Tmqi, NaturalnessClosedForms) {
    // Peak brightness likelihood at a mean luma of 115.94; one sigma (27.99) away exp(-1/2).
    // Contrast likelihood 1 at the Beta(4.4, 10.1) mode, 3.4 / 12.5 of 64.29.
    const double modeStd = 64.29 * 3.4 / 12.5;
    EXPECT_NEAR(tmqiNaturalness(115.94, modeStd), 1.0, 1e-12);
    double b = 0, c = 0;
    EXPECT_NEAR(tmqiNaturalness(115.94 + 27.99, modeStd, &b, &c), std::exp(-0.5), 1e-12);
    EXPECT_NEAR(b, std::exp(-0.5), 1e-12);
    EXPECT_NEAR(c, 1.0, 1e-12);
    EXPECT_EQ(tmqiNaturalness(115.94, 0), 0.0);  // no contrast at all
    EXPECT_EQ(tmqiNaturalness(115.94, 70), 0.0); // beyond the Beta's support
    EXPECT_LT(tmqiNaturalness(115.94, 5), tmqiNaturalness(115.94, 12));
}

namespace {
constexpr int kSide = 192;

/// An HDR scene: a strong random texture on a 100:1 gradient (luminance in cd/m²).
Image texturedScene(unsigned seed = 3) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.3f, 1.7f);
    Image img(kSide, kSide, 3);
    for (int y = 0; y < kSide; ++y)
        for (int x = 0; x < kSide; ++x) {
            const float base = std::pow(100.0f, float(x) / kSide);
            const float v = base * u(rng);
            for (int c = 0; c < 3; ++c) img.at(x, y, c) = v;
        }
    return img;
}

/// Display-encoded values: a * (HDR luminance) + b, clamped, as the file would hold them.
Image linearDisplay(const Image& hdr, float a, float b) {
    Image d(hdr.width(), hdr.height(), 3);
    for (int y = 0; y < hdr.height(); ++y)
        for (int x = 0; x < hdr.width(); ++x) {
            const float v =
                std::clamp(a * luminanceOf(hdr.row(y) + 3 * std::size_t(x)) + b, 0.0f, 1.0f);
            for (int c = 0; c < 3; ++c) d.at(x, y, c) = v;
        }
    return d;
}

/// sRGB-coded output of an operator.
Image encoded(const Image& hdr, Operator op) {
    Image d = toneMap(hdr, op, ToneMapSettings{}).display;
    for (int y = 0; y < d.height(); ++y)
        for (int i = 0; i < d.width() * 3; ++i) d.row(y)[i] = srgbOetf(d.row(y)[i]);
    return d;
}

Image blurred(const Image& img, int radius) {
    Image out(img.width(), img.height(), 3);
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x)
            for (int c = 0; c < 3; ++c) {
                double s = 0;
                int n = 0;
                for (int dy = -radius; dy <= radius; ++dy)
                    for (int dx = -radius; dx <= radius; ++dx) {
                        const int xx = std::clamp(x + dx, 0, img.width() - 1);
                        const int yy = std::clamp(y + dy, 0, img.height() - 1);
                        s += img.at(xx, yy, c), ++n;
                    }
                out.at(x, y, c) = float(s / n);
            }
    return out;
}
} // namespace

TEST(Tmqi, ALinearMapOfTheSceneHasFullStructuralFidelity) {
    // A scene of 10:1 with structure at every scale (32-pixel squares, then per-pixel
    // grain), shown proportionally to its luminance in luma 20 ... 250: every local
    // structure is kept (correlation 1) and every local contrast is visible at every
    // scale, so each scale's S is 1.
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> grain(0.75f, 1.25f);
    Image hdr(kSide, kSide, 3);
    for (int y = 0; y < kSide; ++y)
        for (int x = 0; x < kSide; ++x) {
            const float v = (((x / 32 + y / 32) % 2) ? 1.6f : 0.4f) * grain(rng);
            for (int c = 0; c < 3; ++c) hdr.at(x, y, c) = v;
        }
    const TmqiResult r = tmqi(hdr, linearDisplay(hdr, 0.49f, 0.0f));
    for (double s : r.scales) EXPECT_NEAR(s, 1.0, 2e-3);
    EXPECT_NEAR(r.S, 1.0, 2e-3);
    EXPECT_GT(r.Q, 0.8012 * 0.998);
}

TEST(Tmqi, BlurNoiseAndContrastLossLowerTheScore) {
    const Image hdr = texturedScene();
    const Image good = encoded(hdr, Operator::Reinhard);
    const TmqiResult base = tmqi(hdr, good);
    double prevS = base.S;
    for (int radius : {1, 2, 4}) {
        const TmqiResult r = tmqi(hdr, blurred(good, radius));
        EXPECT_LT(r.S, prevS) << "blur radius " << radius;
        prevS = r.S;
    }
    prevS = base.S;
    for (float sigma : {0.02f, 0.05f, 0.1f}) {
        std::mt19937 rng(9);
        std::normal_distribution<float> n(0, sigma);
        Image noisy = good.clone();
        for (int y = 0; y < noisy.height(); ++y)
            for (int i = 0; i < noisy.width() * 3; i += 3) {
                const float e = n(rng);
                for (int c = 0; c < 3; ++c)
                    noisy.row(y)[i + c] = std::clamp(noisy.row(y)[i + c] + e, 0.0f, 1.0f);
            }
        const TmqiResult r = tmqi(hdr, noisy);
        EXPECT_LT(r.S, prevS) << "noise " << sigma;
        prevS = r.S;
    }
    double prevQ = base.Q;
    for (float k : {0.5f, 0.25f, 0.1f}) { // contrast around the mean, towards flat grey
        Image flat = good.clone();
        for (int y = 0; y < flat.height(); ++y)
            for (int i = 0; i < flat.width() * 3; ++i)
                flat.row(y)[i] = 0.45f + k * (flat.row(y)[i] - 0.45f);
        const TmqiResult r = tmqi(hdr, flat);
        EXPECT_LT(r.Q, prevQ) << "contrast " << k;
        prevQ = r.Q;
    }
}

TEST(Tmqi, RefusesMismatchedAndTinyImages) {
    const Image hdr = texturedScene();
    EXPECT_THROW(tmqi(hdr, Image(kSide, kSide - 1, 3)), UsageError);
    EXPECT_THROW(tmqi(Image(100, 100, 3), Image(100, 100, 3)), UsageError);
}
