// The global curves' SIMD kernels: every target gives the portable target's bits, for each
// curve, RGB and RGBA, with and without a saturation exponent.
#include "chiaro/core/simd.h"
#include "chiaro/tonemap/operators.h"

#include <cmath>
#include <cstring>
#include <gtest/gtest.h>
#include <random>

using namespace chiaro;

namespace {
// 40 stops of coloured luminance, black pixels and an odd width.
Image sweep(int channels) {
    Image img(1003, 5, channels);
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> stops(-30.0f, 10.0f), tint(0.2f, 1.0f);
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x) {
            const float L = std::exp2(stops(rng));
            for (int c = 0; c < channels; ++c) img.at(x, y, c) = L * tint(rng);
        }
    img.setRgb(0, 0, glm::vec3(0.0f));
    return img;
}
} // namespace

TEST(GlobalCurveKernels, EveryTargetGivesThePortableTargetsBits) {
    int curves = 0;
    for (Operator op : allOperators()) {
        ToneMapSettings settings;
        if (!globalCurve(op, settings)) continue; // local and histogram operators
        ++curves;
        for (int channels : {3, 4})
            for (double saturation : {1.0, 0.6}) {
                settings.saturation = saturation;
                const Image img = sweep(channels);
                Image reference;
                {
                    const ForceSimdTarget portable(portableSimdTarget());
                    reference = toneMap(img, op, settings).display;
                }
                for (const std::string& target : simdTargets()) {
                    const ForceSimdTarget force(target);
                    const Image d = toneMap(img, op, settings).display;
                    ASSERT_EQ(d.stride(), reference.stride());
                    EXPECT_EQ(std::memcmp(d.data(), reference.data(),
                                          sizeof(float) * d.stride() * std::size_t(d.height())),
                              0)
                        << operatorName(op) << ", " << target << ", " << channels
                        << " channels, saturation " << saturation;
                }
            }
    }
    EXPECT_EQ(curves, 9); // linear, reinhard, ward-contrast, drago and the five filmic curves
}
