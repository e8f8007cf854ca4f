#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/io/image_io.h"
#include "chiaro/testing/test_util.h"
#include "chiaro/tonemap/durand.h"
#include "chiaro/tonemap/operators.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <gtest/gtest.h>
#include <iostream>

using namespace chiaro;
using chiaro::testing::makeImage;

namespace {
/// Durand's intensity (20 R + 40 G + B) / 61, which the operator divides the colour by.
float intensity(const float* c) {
    return (20 * c[0] + 40 * c[1] + c[2]) / 61;
}
} // namespace

TEST(Durand, UniformImageMapsToWhiteTimesExposure) {
    // Base = the image, no range to compress (cf = 1, s = 1): every pixel is B99 -> 2^EV.
    const Image img = makeImage(30, 20, [](int, int) { return glm::vec3(4.0f, 2.0f, 1.0f); });
    ToneMapSettings s;
    s.exposureEv = -1;
    const auto r = toneMap(img, Operator::Durand02, s);
    EXPECT_DOUBLE_EQ(r.parameters["compression"].get<double>(), 1.0);
    const float L = intensity(img.row(0));
    for (int y = 0; y < 20; ++y)
        for (int x = 0; x < 30; ++x)
            for (int c = 0; c < 3; ++c)
                ASSERT_NEAR(r.display.at(x, y, c), std::min(1.0f, 0.5f * img.at(x, y, c) / L), 2e-5)
                    << x << "," << y << "," << c;
}

TEST(Durand, BaseLayerStopsAtEdges) {
    // A step of e^7 (seven sigma_r's worth of ln units): the bilateral base of each side is
    // that side alone, up to the edge, at any sigma_s.
    const Image img = makeImage(
        120, 40, [](int x, int) { return glm::vec3(x < 53 ? 1.0f : float(std::exp(7.0))); });
    for (double sigmaS : {1.5, 6.0, 30.0}) {
        DurandParams p;
        p.sigmaS = sigmaS;
        const Image B = durandBase(img, p);
        for (int y = 0; y < 40; ++y)
            for (int x = 0; x < 120; ++x)
                ASSERT_NEAR(B.at(x, y), x < 53 ? 0.0f : 7.0f, 2e-3)
                    << sigmaS << ": " << x << "," << y;
    }
}

TEST(Durand, BaseRangeCompressesToTheBaseContrast) {
    // Two flat regions 10 ln units apart: B1 = 0, B99 = 10, cf = 5 / 10; the bright region
    // maps to 1, the dark one to e^(0.5 (0 - 10)) = e^-5; colours scale by (C/L)^s with
    // Mantiuk et al.'s s = 2.48 cf^0.82 / (1 + 1.48 cf^0.82).
    const glm::vec3 tint(1.6f, 0.9f, 0.5f);
    const Image img = makeImage(
        100, 50, [&](int x, int) { return tint * (x < 50 ? 1.0f : float(std::exp(10.0))); });
    ToneMapSettings s;
    s.durand.sigmaS = 5;
    const auto r = toneMap(img, Operator::Durand02, s);
    EXPECT_NEAR(r.parameters["compression"].get<double>(), 0.5, 1e-3);
    const double p = std::pow(0.5, 0.82), sat = 2.48 * p / (1 + 1.48 * p);
    EXPECT_NEAR(r.parameters["colour_saturation"].get<double>(), sat, 1e-3);
    const float L = intensity(&tint.x);
    for (int c = 0; c < 3; ++c) {
        const double ratio = std::pow(tint[c] / L, sat);
        EXPECT_NEAR(r.display.at(10, 25, c), ratio * std::exp(-5.0), 1e-4) << c;
        EXPECT_NEAR(r.display.at(90, 25, c), std::min(1.0, ratio), 1e-3) << c;
    }
}

TEST(Durand, DetailIsKeptWhereTheBaseIsFlat) {
    // A fine texture (period 4 px, 10% steps, well under sigma_r) on a flat field beside a
    // region e^10 brighter, sigma_s 20 px: the base range is compressed (cf about 0.5), the
    // texture's base is the field's mean, so the output's neighbour ratios are the input's.
    const Image img = makeImage(200, 80, [](int x, int y) {
        if (x >= 150) return glm::vec3(50.0f * float(std::exp(10.0)));
        return glm::vec3(50.0f * (1.0f + 0.1f * float((x / 2 + y / 2) % 2)));
    });
    ToneMapSettings s;
    s.durand.sigmaS = 20;
    const auto r = toneMap(img, Operator::Durand02, s);
    EXPECT_LT(r.parameters["compression"].get<double>(), 0.6);
    for (int y = 30; y < 50; ++y)
        for (int x = 60; x < 100; ++x) {
            const double in = img.at(x + 1, y, 1) / img.at(x, y, 1);
            const double out = r.display.at(x + 1, y, 1) / r.display.at(x, y, 1);
            ASSERT_NEAR(out, in, 2e-3 * in) << x << "," << y;
        }
}

// pfstools' implementation (Debian pfstmo), which uses Durand's own piecewise-linear
// approximation of the bilateral filter and the intensity (20R + 40G + B) / 61:
//   pfsin memorial.hdr | pfstmo_durand02 | pfsoutpfm ref.pfm
// chiaro with pfstmo's sigma_s = 40 px, compared in log10 luminance where neither is black
// or clipped. (Debian's pfstmo 2.2 anchors B99 at 1 as the paper and chiaro do: two flat
// regions e^10 apart come out as e^-5 and 1.)
TEST(Durand, MatchesPfstmoDurand02) {
    const auto input = chiaro::testing::sharedData("hdr/debevec_memorial.hdr");
    CHIARO_SKIP_WITHOUT(input);
    if (std::system("command -v pfstmo_durand02 >/dev/null 2>&1 && command -v pfsin >/dev/null "
                    "2>&1") != 0)
        GTEST_SKIP() << "pfstmo_durand02 not installed: skipped";
    const auto dir = chiaro::testing::tempDir("durand_pfstmo");
    const auto ref = dir / "pfstmo.pfm";
    const std::string cmd = "pfsin '" + input.string() +
                            "' | pfstmo_durand02 --quiet | pfsoutpfm '" + ref.string() +
                            "' 2>/dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const Image expected = readImage(ref);
    const Image scene = readImage(input);
    ToneMapSettings s;
    s.durand.sigmaS = 40;
    const auto ours = toneMap(scene, Operator::Durand02, s);
    ASSERT_EQ(expected.width(), ours.display.width());
    std::vector<double> diff;
    for (int y = 0; y < scene.height(); ++y)
        for (int x = 0; x < scene.width(); ++x) {
            const double e = luminanceOf(expected.row(y) + 3 * x);
            const double o = luminanceOf(ours.display.row(y) + 3 * x);
            const float* c = ours.display.row(y) + 3 * x;
            if (e < 1e-3 || std::max({c[0], c[1], c[2]}) >= 1.0f || o < 1e-3) continue;
            diff.push_back(std::fabs(std::log10(o / e)));
        }
    ASSERT_GT(diff.size(), scene.pixelCount() / 2);
    std::sort(diff.begin(), diff.end());
    const double median = diff[diff.size() / 2], p99 = diff[diff.size() * 99 / 100];
    std::cout << "[ pfstmo ] durand02 vs chiaro: log10 luminance median " << median << ", 99th "
              << p99 << ", max " << diff.back() << " over " << diff.size() << " pixels\n";
    EXPECT_LT(median, 0.05);
    EXPECT_LT(p99, 0.15);
}

TEST(Durand, RejectsParametersOutOfRange) {
    DurandParams p;
    p.sigmaS = 0;
    EXPECT_THROW(p.validate(), ParameterError);
    p = {};
    p.sigmaR = -1;
    EXPECT_THROW(p.validate(), ParameterError);
    p = {};
    p.baseContrast = 0;
    EXPECT_THROW(p.validate(), ParameterError);
}
