#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/io/image_io.h"
#include "chiaro/testing/test_util.h"
#include "chiaro/tonemap/gaussian.h"
#include "chiaro/tonemap/operators.h"
#include "chiaro/tonemap/reinhard_local.h"

#include <cmath>
#include <gtest/gtest.h>
#include <iostream>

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

namespace {
// The paper's algorithm written the plain way: every scale blurred exactly at full
// resolution (gaussian.h), the first scale with |V| > epsilon chosen.
Image referenceLocal(const Image& scene, double key, double logAverage,
                     const ReinhardLocalParams& p) {
    const int W = scene.width(), H = scene.height();
    Image L(W, H, 1);
    const float scale = float(key / logAverage);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) L.at(x, y) = scale * luminance(scene.rgb(x, y));
    std::vector<Image> blurs(std::size_t(p.scales + 1));
    Image scratch;
    for (int i = 0; i <= p.scales; ++i)
        gaussianBlur(L, float(0.35355339059327373 * std::pow(1.6, i) / std::sqrt(2.0)),
                     blurs[std::size_t(i)], scratch);
    Image out(W, H, 3);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            float v1 = blurs[std::size_t(p.scales - 1)].at(x, y);
            for (int i = 0; i < p.scales; ++i) {
                const float a = blurs[std::size_t(i)].at(x, y),
                            b = blurs[std::size_t(i + 1)].at(x, y);
                const double s = std::pow(1.6, i);
                if (std::fabs((a - b) / (std::exp2(p.phi) * key / (s * s) + a)) > p.epsilon) {
                    v1 = a;
                    break;
                }
            }
            const float Lw = luminance(scene.rgb(x, y));
            out.setRgb(x, y,
                       glm::clamp(scene.rgb(x, y) * (L.at(x, y) / (1 + v1)) / Lw, 0.0f, 1.0f));
        }
    return out;
}
} // namespace

TEST(ReinhardLocal, MatchesTheFullResolutionReference) {
    // A scene with edges and texture at every scale: blocks, a gradient, a bright lamp.
    Image img = makeImage(300, 200, [](int x, int y) {
        float v = 0.05f + 0.02f * float(x % 7) + ((x / 40 + y / 40) % 2 ? 0.5f : 0.0f);
        if ((x - 220) * (x - 220) + (y - 60) * (y - 60) < 200) v = 40.0f;
        return glm::vec3(v * (1 + 0.002f * y), v, v * (1.2f - 0.001f * x));
    });
    const auto path = chiaro::testing::sharedData("hdr/debevec_memorial.hdr");
    ReinhardLocalParams p;
    p.key = 0.18;
    for (int which = 0; which < 2; ++which) {
        Image scene = which == 0 ? std::move(img) : (path.empty() ? Image() : readImage(path));
        if (scene.empty()) continue;
        const LuminanceStats st = computeLuminanceStats(scene);
        const Image ours = reinhardLocal(scene, p, st);
        const Image ref = referenceLocal(scene, 0.18, st.logAverage, p);
        double sumSq = 0, worst = 0;
        std::size_t n = 0;
        for (int y = 0; y < scene.height(); ++y)
            for (int x = 0; x < scene.width(); ++x)
                for (int c = 0; c < 3; ++c) {
                    const double d = ours.at(x, y, c) - ref.at(x, y, c);
                    sumSq += d * d, worst = std::max(worst, std::fabs(d)), ++n;
                }
        const double rmse = std::sqrt(sumSq / double(n));
        std::cout << "[ local ] " << (which ? "memorial" : "synthetic") << ": RMSE " << rmse
                  << ", max " << worst << " (display units) vs full-resolution reference\n";
        // Half-resolution blurs for sigma >= 2 px move a few pixels to a neighbouring
        // scale; the picture stays the same to well under one 8-bit code on average.
        EXPECT_LT(rmse, 2e-3);
        EXPECT_LT(worst, 0.15); // where the discrete scale choice flips
    }
}
