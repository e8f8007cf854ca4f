#include "chiaro/io/image_io.h"
#include "chiaro/testing/test_util.h"
#include "chiaro/tonemap/operators.h"
#include "chiaro/tonemap/ward_histogram.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace chiaro;
using chiaro::testing::makeImage;
using chiaro::testing::makeRamp;

TEST(WardHistogram, ThresholdVersusIntensityKnownValues) {
    // Ferwerda 1996 / Ward 1997 table: photopic Weber regime, log dL = log La - 1.255.
    EXPECT_NEAR(thresholdVersusIntensity(1000.0), std::pow(10.0, 3 - 1.255), 1e-9);
    EXPECT_NEAR(thresholdVersusIntensity(1e-5), 1.38e-3, 1e-12); // absolute rod threshold
    EXPECT_NEAR(thresholdVersusIntensity(0.1), std::pow(10.0, -1 - 0.395), 1e-12);
    // Continuous at the regime boundaries (within a few percent, as tabulated).
    for (double l : {-1.44, -0.0184, 1.9}) {
        const double a = thresholdVersusIntensity(std::pow(10.0, l - 1e-9));
        const double b = thresholdVersusIntensity(std::pow(10.0, l + 1e-9));
        EXPECT_NEAR(a / b, 1.0, 0.05) << l;
    }
    EXPECT_NEAR(visualAcuity(100.0), 17.25 * std::atan(1.4 * 2 + 0.35) + 25.72, 1e-9);
}

TEST(WardHistogram, LinearCeilingNeverExaggeratesContrast) {
    // A 20-stop ramp in cd/m^2: the mapping is monotone and its log-log slope stays <= 1.
    const Image img = makeRamp(400, 30, 1e-3 / 179, 20);
    WardHistogramParams p;
    WardHistogramReport rep;
    wardHistogram(img, p, 1, 1, &rep);
    ASSERT_FALSE(rep.linear);
    ASSERT_GE(rep.curve.size(), 2u);
    for (std::size_t i = 1; i < rep.curve.size(); ++i) {
        EXPECT_GE(rep.curve[i][2], rep.curve[i - 1][2]);
        const double slope = std::log(rep.curve[i][2] / rep.curve[i - 1][2]) /
                             std::log(rep.curve[i][0] / rep.curve[i - 1][0]);
        EXPECT_LE(slope, 1.0 + 0.05) << i;
    }
    EXPECT_NEAR(rep.curve.front()[2], p.ldmax / p.contrast, 1e-6);
    EXPECT_NEAR(rep.curve.back()[2], p.ldmax, 1e-6);
}

TEST(WardHistogram, DegeneratesToLinearWhenTheRangeFits) {
    // 3 stops (8:1) fit a 100:1 display: the histogram trims away and the map is linear.
    const Image img = makeRamp(200, 20, 0.1, 3);
    WardHistogramParams p;
    WardHistogramReport rep;
    const Image out = wardHistogram(img, p, 1, 1, &rep);
    EXPECT_TRUE(rep.linear);
    // Proportional below the brightest foveal sample (which maps to Ldmax).
    const double ratio = out.at(150, 10) / out.at(20, 10);
    EXPECT_NEAR(ratio, img.at(150, 10) / img.at(20, 10), 1e-4 * ratio);
}

TEST(WardHistogram, MemorialCurveIsMonotoneAndSpansTheDisplay) {
    const auto path = chiaro::testing::sharedData("hdr/debevec_memorial.hdr");
    CHIARO_SKIP_WITHOUT(path);
    const Image img = readImage(path);
    for (bool human : {false, true}) {
        ToneMapSettings s;
        s.ward.sensitivity = s.ward.veil = s.ward.acuity = s.ward.scotopic = human;
        const auto r = toneMap(img, Operator::WardHistogram, s);
        ASSERT_FALSE(r.curve.empty());
        for (std::size_t i = 1; i < r.curve.size(); ++i)
            ASSERT_GE(r.curve[i][2], r.curve[i - 1][2]);
        EXPECT_NEAR(r.curve.front()[2], 1.0, 1e-6);  // Ldmin = 100 / 100
        EXPECT_NEAR(r.curve.back()[2], 100.0, 1e-6); // Ldmax
        EXPECT_FALSE(r.parameters["linear_fallback"].get<bool>());
        std::cout << "[ memorial ] ward-histogram human=" << human
                  << " iterations=" << r.parameters["iterations"]
                  << " trimmed=" << r.parameters["trimmed_fraction"] << "\n";
    }
}

TEST(WardHistogram, HumanCeilingIsBelowTheLinearOneInTheDark) {
    // In a scotopic scene contrast sensitivity is poor, so the human ceiling compresses
    // the dark end further than the linear ceiling (the mapping is steeper nowhere).
    const Image img = makeRamp(300, 20, 1e-5 / 179, 18);
    WardHistogramParams lin, hum;
    hum.sensitivity = true;
    WardHistogramReport rl, rh;
    wardHistogram(img, lin, 1, 1, &rl);
    wardHistogram(img, hum, 1, 1, &rh);
    EXPECT_GE(rh.trimmedFraction, rl.trimmedFraction);
}
