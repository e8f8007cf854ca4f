// The global curves' SIMD kernels: every target gives the portable target's bits, for each
// curve, RGB and RGBA, with and without a saturation exponent.
#include "chiaro/core/simd.h"
#include "chiaro/tonemap/luminance_stats.h"
#include "chiaro/tonemap/operators.h"

#include <cmath>
#include <cstring>
#include <gtest/gtest.h>
#include <limits>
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

// A read-only input with bad pixels is not copied for a global curve: the rows with bad
// pixels are cleaned span by span as they are mapped. The result must be the cleaned
// frame's mapped with the same curve (the statistics leave bad pixels out, so the curve is
// given as the dirty frame's), for float and 8-bit output, and the in-place path's.
TEST(GlobalCurveKernels, BadPixelsAreCleanedSpanBySpanAsInACleanCopy) {
    Image img = sweep(3);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    img.setRgb(5, 1, glm::vec3(-1.0f, 0.5f, 0.5f));
    img.setRgb(1002, 3, glm::vec3(nan, 1.0f, 2.0f));
    img.setRgb(300, 3, glm::vec3(0.1f, -0.0f, -3.0f));
    Image clean = img.clone();
    const BadPixelCounts bad = sanitize(clean);
    ASSERT_EQ(bad.total(), 3u);
    const EncodeOptions srgb8;
    for (Operator op : allOperators()) {
        ToneMapSettings settings;
        if (!globalCurve(op, settings)) continue;
        const ToneMapResult fromDirty = toneMap(img, op, settings);
        ToneMapSettings sameCurve = settings;
        sameCurve.frame = frameLuminance(fromDirty.stats);
        const ToneMapResult fromClean = toneMap(clean, op, sameCurve);
        const ToneMapResult inPlace = toneMap(img.clone(), op, settings);
        EXPECT_EQ(fromDirty.stats.bad.total(), 3u);
        EXPECT_EQ(fromDirty.warnings.size(), 1u) << operatorName(op);
        for (const ToneMapResult* r : {&fromDirty, &inPlace})
            EXPECT_EQ(std::memcmp(r->display.data(), fromClean.display.data(),
                                  sizeof(float) * fromClean.display.stride() *
                                      std::size_t(fromClean.display.height())),
                      0)
                << operatorName(op);
        const ToneMapResult codesClean = toneMap(clean, op, sameCurve, &srgb8);
        const ToneMapResult codesDirty = toneMap(img, op, settings, &srgb8);
        EXPECT_EQ(std::memcmp(codesDirty.encoded.bytes8.get(), codesClean.encoded.bytes8.get(),
                              std::size_t(img.width()) * std::size_t(img.height()) * 3),
                  0)
            << operatorName(op);
    }
}

// An owned RGB frame mapped to float by a luminance curve is mapped in place (its buffer
// becomes the result): the same floats as the read-only path, with and without saturation
// and bad pixels.
TEST(GlobalCurveKernels, InPlaceMappingGivesTheReadOnlyPathsFloats) {
    Image img = sweep(3);
    img.setRgb(7, 2, glm::vec3(-1.0f, 0.5f, std::numeric_limits<float>::quiet_NaN()));
    int inPlace = 0;
    for (Operator op : allOperators())
        for (double saturation : {1.0, 0.7}) {
            ToneMapSettings settings;
            settings.saturation = saturation;
            if (!globalCurve(op, settings)) continue;
            const ToneMapResult reference = toneMap(img, op, settings);
            Image owned = img.clone();
            const float* buffer = owned.data();
            const ToneMapResult r = toneMap(std::move(owned), op, settings);
            inPlace += r.display.data() == buffer;
            ASSERT_EQ(r.display.stride(), reference.display.stride());
            EXPECT_EQ(
                std::memcmp(r.display.data(), reference.display.data(),
                            sizeof(float) * r.display.stride() * std::size_t(r.display.height())),
                0)
                << operatorName(op) << ", saturation " << saturation;
        }
    EXPECT_EQ(inPlace, 8); // linear, reinhard, ward-contrast and drago, both saturations
}
