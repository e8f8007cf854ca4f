#include "chiaro/core/error.h"
#include "chiaro/testing/test_util.h"
#include "chiaro/tonemap/operators.h"
#include "chiaro/tonemap/segmented.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace chiaro;
using chiaro::testing::makeImage;

namespace {

/// The sRGB OETF (IEC 61966-2-1), the code value a display shows for linear v.
double srgb(double v) {
    return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
}

/// Texture: a smooth pattern of about ±60% that crosses bin boundaries everywhere.
float texture(int x, int y) {
    return 1.0f + 0.6f * std::sin(float(x) * 0.9f) * std::sin(float(y) * 0.7f + 0.3f);
}

/// Mean and standard deviation of the sRGB-coded luminance over the columns [x0, x1).
struct Stats {
    double mean, sd;
};
Stats codedStats(const Image& display, int x0, int x1) {
    double s = 0, s2 = 0;
    int n = 0;
    for (int y = 0; y < display.height(); ++y)
        for (int x = x0; x < x1; ++x) {
            const double v = srgb(display.at(x, y, 1)); // grey input: G = luminance
            s += v, s2 += v * v, ++n;
        }
    const double m = s / n;
    return {m, std::sqrt(std::max(0.0, s2 / n - m * m))};
}

} // namespace

TEST(Segmented, UniformImageMapsToKeyOverOnePlusKey) {
    // One region everywhere, adapted to itself: x = a, Ld = a / (1 + a), at every c.
    const Image img = makeImage(40, 30, [](int, int) { return glm::vec3(3.0f); });
    for (double c : {0.0, 0.75, 1.0}) {
        ToneMapSettings s;
        s.segmented.key = 0.18;
        s.segmented.localWeight = c;
        const auto r = toneMap(img, Operator::Segmented, s);
        for (int y = 0; y < 30; ++y)
            for (int x = 0; x < 40; ++x)
                ASSERT_NEAR(r.display.at(x, y), 0.18 / 1.18, 1e-5) << c << ": " << x << "," << y;
    }
}

TEST(Segmented, WithoutLocalWeightItIsTheGlobalPhotographicOperator) {
    // c = 0: La is the log-average everywhere, which is Reinhard's eq. 3 with no white point.
    const Image img = makeImage(64, 48, [](int x, int y) {
        return glm::vec3(x < 32 ? 0.02f : 40.0f) * texture(x, y) * glm::vec3(1.0f, 0.8f, 0.6f);
    });
    ToneMapSettings s;
    s.segmented.localWeight = 0;
    s.reinhard.white = ReinhardParams::White::Value;
    s.reinhard.whiteValue = 1e30;
    const auto seg = toneMap(img, Operator::Segmented, s);
    const auto rei = toneMap(img, Operator::Reinhard, s);
    ASSERT_EQ(seg.parameters["key"].get<double>(), rei.parameters["key"].get<double>());
    for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 64; ++x)
            for (int c = 0; c < 3; ++c)
                ASSERT_NEAR(seg.display.at(x, y, c), rei.display.at(x, y, c), 2e-5)
                    << x << "," << y << "," << c;
}

TEST(Segmented, FlatRegionsAdaptToTheirOwnLuminance) {
    // Three flat regions, 10^0, 10^3 and 10^-2 apart: in every layer each is one group, so
    // A(x) is the region's own log luminance, up to its edge. At factor 4 the edges fall
    // inside analysis cells (x = 61, y = 37); the joint bilateral upsampling keeps them
    // within a pixel of where they are (0.02 log10 further out).
    const int W = 160, H = 96;
    auto L = [](int x, int y) { return y >= 37 ? 0.01f : (x < 61 ? 1.0f : 1000.0f); };
    const Image img = makeImage(W, H, [&](int x, int y) { return glm::vec3(L(x, y)); });
    const LuminanceStats st = computeLuminanceStats(img);
    for (int size : {768, 40}) {
        SegmentedParams p;
        p.analysisSize = size;
        SegmentedReport rep;
        const Image A = segmentedAdaptation(img, p, st, &rep);
        EXPECT_EQ(rep.factor, size == 768 ? 1 : 4);
        int off = 0;
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const double want = std::log10(L(x, y));
                const bool nearEdge = std::abs(x - 61) <= 1 || std::abs(y - 37) <= 1;
                const double err = std::fabs(A.at(x, y) - want);
                if (err <= 1e-4) continue;
                ++off;
                ASSERT_NE(size, 768) << x << "," << y << " A " << A.at(x, y) << " want " << want;
                // Off by a little (a cell straddling the edge leaks into the weights), and
                // mostly adapted to its own side even right at the edge.
                ASSERT_LT(err, nearEdge ? 0.5 : 0.02) << x << "," << y;
            }
        if (size == 768) {
            EXPECT_EQ(off, 0);
        }
    }
}

TEST(Segmented, SmallGroupsJoinTheirMostSimilarNeighbour) {
    // A 3x3 bright speck (10x) on a dark field beside a field 100x brighter: with a min
    // region of 1% it is assimilated into the dark field it lies on (the most similar
    // neighbour), so it adapts to the dark field and shows its 10:1 contrast; with no
    // minimum it is a region of its own, adapted to itself (mapped like the field).
    const int W = 100, H = 60;
    auto L = [](int x, int y) {
        if (x >= 50) return 100.0f;
        return (x >= 20 && x < 23 && y >= 30 && y < 33) ? 10.0f : 1.0f;
    };
    const Image img = makeImage(W, H, [&](int x, int y) { return glm::vec3(L(x, y)); });
    const LuminanceStats st = computeLuminanceStats(img);
    SegmentedParams p;
    p.minRegion = 0.01; // 60 pixels
    SegmentedReport rep;
    const Image A = segmentedAdaptation(img, p, st, &rep);
    EXPECT_LT(A.at(21, 31), 0.01f); // near log10(1) (the speck raises the mean a little)
    EXPECT_NEAR(A.at(5, 5), 0.0f, 0.01f);
    EXPECT_NEAR(A.at(80, 5), 2.0f, 1e-5f);
    EXPECT_NEAR(rep.regionsPerLayer, 2.0, 1e-9);
    EXPECT_NEAR(rep.groupsPerLayer, 3.0, 1e-9);
    p.minRegion = 0;
    const Image own = segmentedAdaptation(img, p, st);
    EXPECT_NEAR(own.at(21, 31), 1.0f, 1e-5f);
}

TEST(Segmented, TwoTexturedRegionsThousandToOneBothLandInTheMidRange) {
    // The scene: a dark and a bright textured region, 1000:1 apart. A global
    // operator leaves the dark one near black; the segmented operator puts both in the
    // display's mid-range with their texture visible, and no halo at the boundary wider
    // than kHalo pixels (a column's mean departs from its region's by more than 0.02).
    const int W = 240, H = 120, edge = 120;
    const Image img = makeImage(
        W, H, [&](int x, int y) { return glm::vec3((x < edge ? 0.05f : 50.0f) * texture(x, y)); });
    ToneMapSettings s;
    const auto seg = toneMap(img, Operator::Segmented, s);
    const Stats dark = codedStats(seg.display, 0, edge - 20);
    const Stats bright = codedStats(seg.display, edge + 20, W);
    EXPECT_GT(dark.mean, 0.2);
    EXPECT_LT(dark.mean, 0.9);
    EXPECT_GT(bright.mean, 0.2);
    EXPECT_LT(bright.mean, 0.9);
    EXPECT_GT(bright.mean, dark.mean); // the order of the regions is kept
    EXPECT_GE(dark.sd, 0.03);
    EXPECT_GE(bright.sd, 0.03);
    for (Operator op : {Operator::Reinhard, Operator::Drago, Operator::WardHistogram}) {
        const Stats g = codedStats(toneMap(img, op, s).display, 0, edge - 20);
        EXPECT_LT(g.mean, 0.2) << operatorName(op);
    }
    // The halo: the local adaptation is the region's own from kHalo pixels of the edge on
    // (the texture makes the display values themselves vary column by column).
    constexpr int kHalo = 2;
    const LuminanceStats st = computeLuminanceStats(img);
    const Image A = segmentedAdaptation(img, s.segmented, st);
    const double aDark = A.at(10, 60), aBright = A.at(W - 10, 60);
    EXPECT_NEAR(aBright - aDark, 3.0, 0.05);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            if (std::abs(x - edge) < kHalo) continue;
            const double want = x < edge ? aDark : aBright;
            ASSERT_NEAR(A.at(x, y), want, 0.02) << x << "," << y;
        }
}

TEST(Segmented, RejectsParametersOutOfRange) {
    SegmentedParams p;
    p.layers = 0;
    EXPECT_THROW(p.validate(), ParameterError);
    p = {};
    p.localWeight = 1.5;
    EXPECT_THROW(p.validate(), ParameterError);
    p = {};
    p.minRegion = -0.1;
    EXPECT_THROW(p.validate(), ParameterError);
    p = {};
    p.analysisSize = 8;
    EXPECT_THROW(p.validate(), ParameterError);
}
