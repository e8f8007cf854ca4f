#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/core/simd.h"
#include "chiaro/io/image_io.h"
#include "chiaro/testing/test_util.h"
#include "chiaro/tonemap/gaussian.h"
#include "chiaro/tonemap/operators.h"
#include "chiaro/tonemap/reinhard_local.h"
#include "chiaro/tonemap/reinhard_local_kernels.h"

#include <cmath>
#include <cstring>
#include <gtest/gtest.h>
#include <iostream>
#include <random>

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

TEST(ReinhardLocal, TinyAndThinImagesAtEveryScaleCount) {
    // Every path of the band walk: images too small for half resolution (all scales at
    // full resolution, kernels wider than the image and than the shared vertical pass),
    // odd sizes, a band shorter than the kernels, 1 to 16 scales. A uniform image has no
    // contrast: L / (1 + L) everywhere.
    for (const auto& [w, h] :
         {std::pair{1, 1}, {3, 2}, {7, 9}, {8, 8}, {1, 100}, {100, 1}, {9, 70}, {65, 3}})
        for (int scales : {1, 8, 16}) {
            const Image img = makeImage(w, h, [](int, int) { return glm::vec3(2.0f); });
            ReinhardLocalParams p;
            p.key = 0.18, p.scales = scales;
            const Image out = reinhardLocal(img, p, computeLuminanceStats(img));
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x)
                    ASSERT_NEAR(out.at(x, y), 0.18 / 1.18, 1e-5)
                        << w << "x" << h << ", " << scales << " scales, at " << x << "," << y;
        }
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

TEST(ReinhardLocal, ScaleChoiceIsTheFirstScaleWithContrastOnEveryTarget) {
    // Blurred rows with contrast at random scales: the kernel's choice is the paper's (the
    // first i with |(V1 - V2) / (bias_i + V1)| > epsilon, else the last scale), its factor
    // scale / (1 + V1) there, and every target gives the portable target's bits.
    constexpr int kScales = 8, kWidth = 1003;
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> level(0.01f, 4.0f), jump(0.0f, 1.0f);
    std::vector<std::vector<float>> rows(kScales + 1, std::vector<float>(kWidth));
    for (int x = 0; x < kWidth; ++x) {
        float v = level(rng);
        for (int i = 0; i <= kScales; ++i) {
            rows[std::size_t(i)][std::size_t(x)] = v;
            v *= jump(rng) < 0.15f ? 1.5f : 1.0f + 0.01f * jump(rng); // rare strong steps
        }
    }
    std::vector<const float*> v;
    for (const auto& r : rows) v.push_back(r.data());
    std::vector<float> bias(kScales);
    for (int i = 0; i < kScales; ++i) bias[std::size_t(i)] = 0.5f / float(std::pow(1.6, 2 * i));
    const float eps = 0.05f, scale = 0.7f;
    std::vector<float> factor(kWidth), index(kWidth);
    {
        const ForceSimdTarget portable(portableSimdTarget());
        kernels::selectScaleSpan(v.data(), bias.data(), kScales, eps, scale, kWidth, factor.data(),
                                 index.data());
    }
    int picked[kScales] = {};
    for (int x = 0; x < kWidth; ++x) {
        int expected = kScales - 1;
        for (int i = 0; i < kScales; ++i) {
            const double v1 = rows[std::size_t(i)][std::size_t(x)],
                         v2 = rows[std::size_t(i + 1)][std::size_t(x)];
            if (std::fabs((v1 - v2) / (bias[std::size_t(i)] + v1)) > eps) {
                expected = i;
                break;
            }
        }
        ++picked[expected];
        ASSERT_EQ(index[std::size_t(x)], float(expected)) << x;
        EXPECT_FLOAT_EQ(factor[std::size_t(x)],
                        scale / (1.0f + rows[std::size_t(expected)][std::size_t(x)]));
    }
    for (int i = 0; i < kScales; ++i) EXPECT_GT(picked[i], 0) << "no pixel chose scale " << i;
    for (const std::string& target : simdTargets()) {
        const ForceSimdTarget force(target);
        std::vector<float> f(kWidth), idx(kWidth);
        kernels::selectScaleSpan(v.data(), bias.data(), kScales, eps, scale, kWidth, f.data(),
                                 idx.data());
        EXPECT_EQ(std::memcmp(f.data(), factor.data(), sizeof(float) * f.size()), 0) << target;
        EXPECT_EQ(std::memcmp(idx.data(), index.data(), sizeof(float) * idx.size()), 0) << target;
    }
}

TEST(ReinhardLocal, ToneMapWithTheStatisticsHalfLuminanceGivesTheSameBytes) {
    // toneMap hands Reinhard local the half-resolution luminance that the statistics pass
    // measured; the operator on its own computes it from the scene. The same 8-bit codes,
    // and with a bad pixel (toneMap cleans a copy, the measured luminance is not used) the
    // codes of the operator on the cleaned scene with the statistics of the scene as read.
    Image img = makeImage(301, 203, [](int x, int y) {
        float v = 0.05f + 0.02f * float(x % 7) + ((x / 40 + y / 40) % 2 ? 0.5f : 0.0f);
        if ((x - 220) * (x - 220) + (y - 60) * (y - 60) < 200) v = 40.0f;
        return glm::vec3(v * (1 + 0.002f * y), v, v * (1.2f - 0.001f * x));
    });
    const EncodeOptions srgb8;
    for (int bad = 0; bad < 2; ++bad) {
        if (bad) img.at(10, 10, 1) = -1.0f;
        ToneMapSettings s;
        const ToneMapResult r = toneMap(img, Operator::ReinhardLocal, s, &srgb8);
        Image clean = img.clone();
        sanitize(clean);
        const LuminanceStats st = computeLuminanceStats(img); // as measured, bad pixels out
        const DisplayEncoder encoder(srgb8);
        DisplayOutput out;
        reinhardLocal(clean, s.reinhardLocal, st, 1, 1, nullptr, &encoder, out);
        const std::size_t n = std::size_t(img.width()) * std::size_t(img.height()) * 3;
        ASSERT_TRUE(r.encoded.bytes8 && out.encoded.bytes8);
        EXPECT_EQ(std::memcmp(r.encoded.bytes8.get(), out.encoded.bytes8.get(), n), 0)
            << (bad ? "with" : "without") << " a bad pixel";
    }
}
