#include "chiaro/core/color.h"
#include "chiaro/io/image_io.h"
#include "chiaro/testing/test_util.h"
#include "chiaro/tonemap/operators.h"
#include "chiaro/tonemap/ward_histogram.h"

#include <algorithm>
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
    p.samples = WardSamples::Foveal; // the paper's form: the curve spans exactly its range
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
        s.ward.samples = WardSamples::Foveal; // pcond's range is wider: tested below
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

TEST(WardHistogram, HumanCeilingMatchesVisibility) {
    // 18-stop ramps, the same shape at two absolute levels. Above ~80 cd/m^2 the TVI is
    // Weber's law (dLt proportional to L), so the human ceiling equals the linear one and
    // the outputs are identical. In a scotopic scene (1e-5 .. 2.6 cd/m^2) contrast
    // sensitivity is poor: the human ceiling trims the histogram below the tolerance, the
    // mapping falls back to Ward 1994's visibility scale, and the image is shown dim, as it
    // is seen — darker on average than the linear ceiling's histogram-equalised result.
    auto meanDisplay = [](const Image& out) {
        double m = 0;
        for (int x = 0; x < out.width(); ++x) m += out.at(x, 10, 1);
        return m / out.width();
    };
    WardHistogramParams lin, hum;
    lin.samples = hum.samples = WardSamples::Foveal; // 2.6e8 cd/m²: past pcond's 1e7 cap
    hum.sensitivity = true;
    WardHistogramReport rl, rh;
    const Image night = makeRamp(300, 20, 1e-5 / 179, 18);
    const double nightLinear = meanDisplay(wardHistogram(night, lin, 1, 1, &rl));
    const double nightHuman = meanDisplay(wardHistogram(night, hum, 1, 1, &rh));
    EXPECT_FALSE(rl.linear);
    EXPECT_TRUE(rh.linear);
    EXPECT_LT(nightHuman, 0.6 * nightLinear);
    const Image day = makeRamp(300, 20, 1e3 / 179, 18); // 1000 cd/m^2 and up: photopic
    const Image a = wardHistogram(day, lin, 1, 1, &rl), b = wardHistogram(day, hum, 1, 1, &rh);
    EXPECT_FALSE(rh.linear); // the report is refreshed by every call
    for (int x = 0; x < 300; x += 13) EXPECT_NEAR(a.at(x, 10, 1), b.at(x, 10, 1), 1e-3) << x;
}

// Thin images with every human-vision option (pcond -h): the foveal grid is never finer
// than the pixels (a 1 × 1000 image at 40° once got 40 × 40 000 samples and a quadratic veil
// that did not finish), the result is finite and in [0, 1], and the veil of a uniform
// image is that image (its weights are a mean, positive within 90°).
TEST(WardHistogram, ThinAndSinglePixelImagesWithEveryHumanOption) {
    WardHistogramParams p;
    p.sensitivity = p.veil = p.acuity = p.scotopic = true;
    p.nitsPerUnit = 1;
    for (const auto& [w, h] : {std::pair{1, 1000}, {1000, 1}, {1, 1}, {2, 5000}}) {
        const Image img = makeImage(w, h, [&](int x, int y) {
            return glm::vec3(float(std::pow(10.0, 4.0 * (x + y) / double(w + h))));
        });
        WardHistogramReport rep;
        const Image out = wardHistogram(img, p, 1, 1, &rep);
        EXPECT_LE(rep.fovealWidth, w);
        EXPECT_LE(rep.fovealHeight, h);
        ASSERT_EQ(out.width(), w);
        for (std::size_t i = 0; i < out.pixelCount() * std::size_t(out.channels()); ++i) {
            ASSERT_TRUE(out.data()[i] >= 0.0f && out.data()[i] <= 1.0f) << w << "x" << h;
        }
    }
    // A uniform thin image: the veil (8% of each sample replaced by the mean of the others)
    // leaves it uniform, so every pixel maps to the same value.
    p.acuity = p.scotopic = p.sensitivity = false;
    const Image flat = makeImage(1, 300, [](int, int) { return glm::vec3(50.0f); });
    const Image out = wardHistogram(flat, p, 1, 1);
    for (int y = 1; y < 300; ++y) ASSERT_NEAR(out.at(0, y), out.at(0, 0), 1e-5f) << y;
}

// pcond's histogram (WardSamples::Pcond) on a sky of 50…5000 cd/m² with a 0.5° sun disc of
// 1.6e9 (past pcond's 1e7 cap, so it maps to white and stays out of the histogram): the disc is
// smaller than a foveal sample, so the paper's foveal histogram never sees it, while pcond's point
// samples do; its range then runs to pcond's 1e7 cap, and its bottom bin lies below the image's
// minimum (pcond duplicates it).
TEST(WardHistogram, PcondSamplesReachASunDiscTheFovealImageAverages) {
    const int W = 1600, H = 880; // 40° × 22°: 40 px a degree, the disc 20 px across
    const Image img = makeImage(W, H, [&](int x, int y) {
        const double dx = x - 1000.5, dy = y - 300.5;
        const double sky = 50.0 * std::pow(100.0, double(y) / H); // 50 … 5000: a range to map
        return glm::vec3(float(dx * dx + dy * dy <= 10.0 * 10.0 ? 1.6e9 : sky));
    });
    WardHistogramParams p;
    p.nitsPerUnit = 1;
    WardHistogramReport pcond, foveal;
    wardHistogram(img, p, 1, 1, &pcond);
    p.samples = WardSamples::Foveal;
    wardHistogram(img, p, 1, 1, &foveal);
    EXPECT_GE(pcond.worldMax, 1.6e9 * 0.999); // a point sample hit the disc
    EXPECT_LT(foveal.worldMax, 1.6e9 * 0.5);  // one foveal sample is 1/5 disc, 4/5 sky
    EXPECT_LE(pcond.worldMin, foveal.worldMin);
    ASSERT_FALSE(pcond.linear);
    // The curve spans the display from the image's minimum to pcond's 1e7 cap.
    EXPECT_NEAR(pcond.curve.back()[2], p.ldmax, 1e-6 * p.ldmax);
    EXPECT_GT(pcond.curve.front()[2], p.ldmax / p.contrast); // the bottom bin's false samples
}

// On an ordinary image the two histograms give nearly the same curve (issue 15: the
// curves agreed within 0.005 log10 median where no small bright source is present).
TEST(WardHistogram, PcondAndFovealSamplesAgreeOnAnOrdinaryImage) {
    const auto path = chiaro::testing::sharedData("hdr/debevec_memorial.hdr");
    CHIARO_SKIP_WITHOUT(path);
    const Image img = readImage(path);
    WardHistogramParams p;
    WardHistogramReport a, b;
    const Image pa = wardHistogram(img, p, 1, 1, &a);
    p.samples = WardSamples::Foveal;
    const Image pb = wardHistogram(img, p, 1, 1, &b);
    std::vector<double> d;
    for (int y = 0; y < img.height(); y += 4)
        for (int x = 0; x < img.width(); x += 4) {
            const double la = luminance(pa.rgb(x, y)), lb = luminance(pb.rgb(x, y));
            if (la > 0.02 && lb > 0.02) d.push_back(std::abs(std::log10(la / lb)));
        }
    ASSERT_FALSE(d.empty());
    std::nth_element(d.begin(), d.begin() + std::ptrdiff_t(d.size() / 2), d.end());
    EXPECT_LT(d[d.size() / 2], 0.05);
}
