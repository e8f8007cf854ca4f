#include "chiaro/core/color.h"
#include "chiaro/io/encode.h"

#include <cmath>
#include <gtest/gtest.h>
#include <numeric>

using namespace chiaro;

TEST(Encode, EightBitLookupMatchesExactOetf) {
    Image img(4096, 1, 3);
    for (int x = 0; x < 4096; ++x) img.setRgb(x, 0, glm::vec3(float(x) / 4095.0f));
    const EncodedImage e = encodeImage(img, {});
    int mismatches = 0;
    for (int x = 0; x < 4096; ++x) {
        const int exact = int(std::lround(srgbOetf(float(x) / 4095.0f) * 255.0f));
        const int got = e.bytes8[std::size_t(3 * x)];
        EXPECT_LE(std::abs(got - exact), 1);
        mismatches += got != exact;
    }
    EXPECT_LE(mismatches, 4); // only at exact code boundaries
}

TEST(Encode, DitheredFlatFieldAveragesToTheTrueValue) {
    // 0.5 code-steps between two codes: plain rounding is biased, dithering is not.
    const float target = (100.5f / 255.0f);
    Image img(64, 64, 3);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) img.setRgb(x, y, glm::vec3(target));
    for (Dither d : {Dither::Ordered, Dither::BlueNoise}) {
        EncodeOptions o;
        o.transfer = Transfer::Linear;
        o.dither = d;
        const EncodedImage e = encodeImage(img, o);
        double mean = 0;
        for (int i = 0; i < 64 * 64; ++i) mean += e.bytes8[std::size_t(3 * i)];
        EXPECT_NEAR(mean / (64 * 64), 100.5, 0.02);
    }
}

TEST(Encode, BlueNoiseIsAPermutationWithLittleLowFrequencyEnergy) {
    const auto& t = blueNoise64();
    std::vector<float> sorted(t.begin(), t.end());
    std::sort(sorted.begin(), sorted.end());
    for (int i = 0; i < 4096; ++i) ASSERT_FLOAT_EQ(sorted[std::size_t(i)], (i + 0.5f) / 4096.0f);
    // 8x8 block means of blue noise stay close to 1/2 (white noise: sd ~ 0.036).
    double worst = 0;
    for (int by = 0; by < 8; ++by)
        for (int bx = 0; bx < 8; ++bx) {
            double m = 0;
            for (int y = 0; y < 8; ++y)
                for (int x = 0; x < 8; ++x) m += t[std::size_t((by * 8 + y) * 64 + bx * 8 + x)];
            worst = std::max(worst, std::fabs(m / 64 - 0.5));
        }
    EXPECT_LT(worst, 0.03);
}

TEST(Encode, SixteenBitMatchesExactOetfWithinOneCode) {
    Image img(8192, 1, 3);
    for (int x = 0; x < 8192; ++x) img.setRgb(x, 0, glm::vec3(std::pow(float(x) / 8191.0f, 2.0f)));
    EncodeOptions o;
    o.bits = 16;
    const EncodedImage e = encodeImage(img, o);
    for (int x = 0; x < 8192; ++x) {
        const double exact = srgbOetf(std::pow(float(x) / 8191.0f, 2.0f)) * 65535.0;
        ASSERT_LE(std::fabs(double(e.bytes16[std::size_t(3 * x)]) - exact), 0.5 + 0.13) << x;
    }
}
