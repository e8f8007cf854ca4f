#include "chiaro/core/error.h"
#include "chiaro/testing/test_util.h"
#include "chiaro/tonemap/operators.h"
#include "chiaro/tonemap/reinhard_local.h"

#include <gtest/gtest.h>

using namespace chiaro;
using chiaro::testing::makeImage;

TEST(ReinhardLocal, UniformImageMapsToLOverOnePlusL) {
    // No contrast anywhere: every scale passes, V1 = L, Ld = L / (1 + L) at every pixel,
    // borders included (zero padding would darken them).
    Image img = makeImage(50, 40, [](int, int) { return glm::vec3(2.0f); });
    ToneMapSettings s;
    s.reinhardLocal.key = 0.18;
    const auto r = toneMap(img, Operator::ReinhardLocal, s);
    const double L = 0.18; // the log-average is the pixel value itself
    for (int y = 0; y < 40; ++y)
        for (int x = 0; x < 50; ++x)
            ASSERT_NEAR(r.display.at(x, y), L / (1 + L), 1e-5) << x << "," << y;
}

TEST(ReinhardLocal, DodgesAndBurnsAtAnEdge) {
    // Bright half next to dark half: near the edge the local average mixes both sides, so
    // the dark side right at the edge is darker than far away (a halo-free local contrast
    // boost comes from choosing small scales there).
    Image img = makeImage(200, 20, [](int x, int) { return glm::vec3(x < 100 ? 0.05f : 5.0f); });
    ToneMapSettings s;
    ReinhardLocalReport rep;
    const LuminanceStats st = computeLuminanceStats(img);
    const Image out = reinhardLocal(img, s.reinhardLocal, st, 1, 1, &rep);
    EXPECT_GT(out.at(20, 10), 0.0f);
    EXPECT_LT(out.at(99, 10), out.at(20, 10) * 1.001f);
    EXPECT_GT(out.at(100, 10), out.at(99, 10));
    // Far from the edge both sides are flat and map to L / (1 + L) of their own level.
    const double scale = rep.resolved.scale();
    EXPECT_NEAR(out.at(20, 10), 0.05 * scale / (1 + 0.05 * scale), 1e-4);
    EXPECT_NEAR(out.at(180, 10), 5 * scale / (1 + 5 * scale), 1e-4);
    double total = 0;
    for (double f : rep.scaleHistogram) total += f;
    EXPECT_NEAR(total, 1.0, 1e-9);
}

TEST(ReinhardLocal, RejectsOutOfRangeParameters) {
    Image img(4, 4, 3);
    ToneMapSettings s;
    s.reinhardLocal.phi = 0;
    EXPECT_THROW(toneMap(img, Operator::ReinhardLocal, s), UsageError);
}
