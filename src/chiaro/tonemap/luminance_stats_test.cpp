#include "chiaro/core/simd.h"
#include "chiaro/testing/test_util.h"
#include "chiaro/tonemap/luminance_kernels.h"
#include "chiaro/tonemap/luminance_stats.h"

#include <cmath>
#include <cstring>
#include <gtest/gtest.h>
#include <limits>
#include <random>
#include <tbb/global_control.h>

using namespace chiaro;
using chiaro::testing::makeImage;

TEST(LuminanceStats, LogAverageIsTheGeometricMean) {
    // Two pixels, luminance 1 and 100: geometric mean 10 (the paper's form, not (1/N) exp).
    Image img = makeImage(2, 1, [](int x, int) { return glm::vec3(x ? 100.0f : 1.0f); });
    StatsOptions o;
    o.delta = 1e-12;
    const LuminanceStats s = computeLuminanceStats(img, o);
    EXPECT_NEAR(s.logAverage, 10.0, 1e-6);
    EXPECT_DOUBLE_EQ(s.min, 1.0);
    EXPECT_DOUBLE_EQ(s.max, 100.0);
    EXPECT_NEAR(s.mean, 50.5, 1e-9);
    EXPECT_NEAR(s.dynamicRangeStops(), std::log2(100.0), 1e-9);
    EXPECT_NEAR(s.dynamicRangeDecades(), 2.0, 1e-9);
}

TEST(LuminanceStats, PercentilesWithinHistogramResolution) {
    // Luminance 1..10000: p percent of the pixels lie at or below 100 p.
    Image img = makeImage(10000, 1, [](int x, int) { return glm::vec3(float(x + 1)); });
    const LuminanceStats s = computeLuminanceStats(img);
    for (double p : {1.0, 10.0, 50.0, 99.0}) {
        const double expected = 100 * p;
        EXPECT_NEAR(s.percentile(p), expected, expected * 0.004) << p;
    }
    EXPECT_NEAR(s.low, 100, 100 * 0.004);
    EXPECT_NEAR(s.high, 9900, 9900 * 0.004);
}

TEST(LuminanceStats, BadPixelsAreCountedAndLeftOut) {
    Image img = makeImage(4, 1, [](int x, int) {
        const float nan = std::numeric_limits<float>::quiet_NaN();
        const float inf = std::numeric_limits<float>::infinity();
        switch (x) {
        case 0:
            return glm::vec3(nan, 1, 1);
        case 1:
            return glm::vec3(1, inf, 1);
        case 2:
            return glm::vec3(1, 1, -2);
        default:
            return glm::vec3(2.0f);
        }
    });
    const LuminanceStats s = computeLuminanceStats(img);
    EXPECT_EQ(s.bad.nan, 1u);
    EXPECT_EQ(s.bad.inf, 1u);
    EXPECT_EQ(s.bad.negative, 1u);
    EXPECT_EQ(s.positive, 1u);
    EXPECT_DOUBLE_EQ(s.max, 2.0);
    const BadPixelCounts fixed = sanitize(img);
    EXPECT_EQ(fixed.total(), 3u);
    EXPECT_EQ(img.at(0, 0, 0), 0.0f);
    EXPECT_EQ(img.at(1, 0, 1), 2.0f); // +Inf -> the largest finite value
    EXPECT_EQ(img.at(2, 0, 2), 0.0f);
    EXPECT_EQ(computeLuminanceStats(img).bad.total(), 0u);
}

TEST(LuminanceStats, BlackImageHasAFiniteLogAverage) {
    Image img(8, 8, 3);
    const LuminanceStats s = computeLuminanceStats(img);
    EXPECT_TRUE(std::isfinite(std::log(s.logAverage)));
    EXPECT_NEAR(s.logAverage, s.delta, s.delta * 1e-5);
    EXPECT_EQ(s.zero, 64u);
    EXPECT_EQ(s.positive, 0u);
    EXPECT_EQ(s.dynamicRangeStops(), 0.0);
}

TEST(LuminanceStats, SameResultForOneAndTwoThreads) {
    Image img = makeImage(333, 257, [](int x, int y) {
        return glm::vec3(std::exp2(float((x * 7 + y * 13) % 97) / 5.0f - 8.0f));
    });
    LuminanceStats a, b;
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
        a = computeLuminanceStats(img);
    }
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
        b = computeLuminanceStats(img);
    }
    EXPECT_EQ(a.logAverage, b.logAverage);
    EXPECT_EQ(a.mean, b.mean);
    EXPECT_EQ(a.low, b.low);
    EXPECT_EQ(a.high, b.high);
}

TEST(LuminanceStatsKernels, EveryTargetGivesThePortableTargetsBits) {
    // A 40-stop sweep with bad pixels (NaN, +-Inf, negative), black ones and an odd width,
    // in RGB and RGBA; every statistic bit for bit, the histogram count for count.
    for (int channels : {3, 4}) {
        Image img(1001, 7, channels);
        std::mt19937 rng(3);
        std::uniform_real_distribution<float> stops(-30.0f, 10.0f);
        for (int y = 0; y < img.height(); ++y)
            for (int x = 0; x < img.width(); ++x)
                for (int c = 0; c < channels; ++c) img.at(x, y, c) = std::exp2(stops(rng));
        img.at(3, 0, 1) = std::numeric_limits<float>::quiet_NaN();
        img.at(500, 2, 0) = std::numeric_limits<float>::infinity();
        img.at(1000, 6, 2) = -1.0f;
        img.setRgb(17, 3, glm::vec3(0.0f));
        LuminanceStats reference;
        {
            const ForceSimdTarget portable(portableSimdTarget());
            reference = computeLuminanceStats(img);
        }
        for (const std::string& target : simdTargets()) {
            const ForceSimdTarget force(target);
            const LuminanceStats s = computeLuminanceStats(img);
            EXPECT_EQ(s.logAverage, reference.logAverage) << target;
            EXPECT_EQ(s.mean, reference.mean) << target;
            EXPECT_EQ(s.min, reference.min) << target;
            EXPECT_EQ(s.max, reference.max) << target;
            EXPECT_EQ(s.zero, reference.zero) << target;
            EXPECT_EQ(s.positive, reference.positive) << target;
            EXPECT_EQ(s.bad.nan + s.bad.inf + s.bad.negative, 3u) << target;
            EXPECT_EQ(s.histogram.counts, reference.histogram.counts) << target;
        }
    }
}

TEST(LuminanceStats, HalfResolutionLuminanceOnTheWayIsThe2x2MeansBitForBit) {
    // What Reinhard local blurs, measured by the statistics pass: the same statistics, and
    // each half-resolution pixel the 2x2 mean of the luminance rows (last column and row
    // repeated at odd sizes), bit for bit, RGB and RGBA.
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> stops(-12.0f, 12.0f);
    for (const auto& [w, h] : {std::pair{1, 1}, {3, 5}, {16, 17}, {33, 32}, {100, 37}})
        for (int ch : {3, 4}) {
            Image img(w, h, ch);
            for (std::size_t i = 0; i < img.pixelCount() * std::size_t(ch); ++i)
                img.data()[i] = std::exp2(stops(rng));
            Image half;
            const LuminanceStats with = computeLuminanceStats(img, {}, half);
            const LuminanceStats without = computeLuminanceStats(img);
            EXPECT_EQ(with.logAverage, without.logAverage);
            EXPECT_EQ(with.min, without.min);
            EXPECT_EQ(with.max, without.max);
            EXPECT_EQ(with.histogram.counts, without.histogram.counts);
            ASSERT_EQ(half.width(), (w + 1) / 2);
            ASSERT_EQ(half.height(), (h + 1) / 2);
            std::vector<float> l0(static_cast<std::size_t>(w)), l1(static_cast<std::size_t>(w)),
                expected(std::size_t(half.width()));
            for (int y = 0; y < half.height(); ++y) {
                kernels::luminanceSpan(img.row(2 * y), w, ch, l0.data());
                kernels::luminanceSpan(img.row(std::min(2 * y + 1, h - 1)), w, ch, l1.data());
                halfResolutionMean(l0.data(), l1.data(), w, expected.data());
                EXPECT_EQ(
                    std::memcmp(half.row(y), expected.data(), sizeof(float) * expected.size()), 0)
                    << w << "x" << h << ", " << ch << " channels, row " << y;
            }
        }
    // The 2x2 mean itself, known values: (1 + 2 + 3 + 4) / 4, the odd column repeated.
    const float a[3] = {1, 2, 5}, b[3] = {3, 4, 7};
    float m[2];
    halfResolutionMean(a, b, 3, m);
    EXPECT_EQ(m[0], 2.5f);
    EXPECT_EQ(m[1], 6.0f);
}
