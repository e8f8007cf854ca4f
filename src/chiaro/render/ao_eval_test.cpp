// The AO evaluation harness: its metrics on images with known errors, its views, and one
// small end-to-end comparison (the methods' numbers and images, with the guard band).
#include "chiaro/core/error.h"
#include "chiaro/gpu/context.h"
#include "chiaro/render/ao_eval.h"
#include "chiaro/render/test_scenes.h"
#include "chiaro/scene/procedural.h"
#include "chiaro/testing/test_util.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace chiaro;
using namespace chiaro::render;

namespace {
/// The crease of test_scenes::floorMeetingWall seen from above and to the side.
Camera creaseView(int width, int height) {
    Camera c;
    c.eye = {-1.2f, 1.2f, 2.2f};
    c.target = {1.0f, 0.3f, 0.0f};
    c.width = width;
    c.height = height;
    return c;
}

/// A comparison at the camera's size, R = 0.5, with no timing runs (a unit test).
AoEvalSettings settingsFor(const Camera& c, int referenceSamples) {
    AoEvalSettings settings;
    settings.width = c.width;
    settings.height = c.height;
    settings.radius = 0.5f;
    settings.referenceSamples = referenceSamples;
    settings.edge = 16;
    settings.timeWidth = 0;
    return settings;
}

Image filled(int w, int h, float v) {
    Image img(w, h, 1);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) img.at(x, y) = v;
    return img;
}
} // namespace

TEST(AoEval, MetricsOfKnownErrors) {
    const int W = 40, H = 30, edge = 5;
    Image ref = filled(W, H, 0.5f), depth = filled(W, H, 1.0f);
    // +0.1 everywhere, +0.3 more in the edge region, and a pixel without geometry whose
    // value is absurd (it must not count).
    Image ao = filled(W, H, 0.6f);
    std::size_t edgePixels = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            if (x < edge || y < edge || x >= W - edge || y >= H - edge) {
                ao.at(x, y) = 0.9f;
                ++edgePixels;
            }
    depth.at(20, 15) = 0.0f;
    ao.at(20, 15) = -100.0f;
    AoMetricsAccumulator acc(edge);
    acc.add(ao, ref, depth);
    const AoMetrics m = acc.finish();
    const std::size_t n = std::size_t(W * H - 1), inner = n - edgePixels;
    EXPECT_EQ(m.pixels, n);
    EXPECT_EQ(m.edgePixels, edgePixels);
    EXPECT_NEAR(m.edgeRmse, 0.4, 1e-6);
    EXPECT_NEAR(m.interiorRmse, 0.1, 1e-6);
    EXPECT_NEAR(m.edgeExcess, std::sqrt(0.16 - 0.01), 1e-6);
    const double mse = (0.16 * double(edgePixels) + 0.01 * double(inner)) / double(n);
    EXPECT_NEAR(m.rmse, std::sqrt(mse), 1e-6);
    EXPECT_NEAR(m.bias, (0.4 * double(edgePixels) + 0.1 * double(inner)) / double(n), 1e-6);
    // A constant error has no high-pass except where the step between the regions is.
    EXPECT_GT(m.noise, 0.0);
    EXPECT_LT(m.noise, 0.1);

    // A checkerboard of ±0.05 on the right answer: no bias, RMSE 0.05, all of it noise.
    Image checker = filled(W, H, 0.5f);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) checker.at(x, y) += (x + y) % 2 ? 0.05f : -0.05f;
    AoMetricsAccumulator acc2(edge);
    acc2.add(checker, ref, filled(W, H, 1.0f));
    const AoMetrics c = acc2.finish();
    EXPECT_NEAR(c.rmse, 0.05, 1e-6);
    EXPECT_NEAR(c.bias, 0.0, 1e-6);
    // e − its 3×3 mean: 5 of the 9 share the centre's sign, so 0.05 − 0.05/9
    EXPECT_NEAR(c.noise, 0.05 * 8.0 / 9.0, 1e-5);

    AoMetricsAccumulator bad(edge);
    EXPECT_THROW(bad.add(filled(4, 4, 1), ref, depth), Error);
}

TEST(AoEval, ViewsLookAtTheSceneFromOutsideAndInside) {
    RenderScene s;
    s.name = "box";
    s.objects.push_back({makeBox({-2, 0, -2}, {2, 3, 2}), Material{}, glm::mat4(1.0f)});
    for (bool inside : {false, true}) {
        const auto views = aoEvalViews(s, 5, 64, 48, inside);
        ASSERT_EQ(views.size(), 5u);
        for (const Camera& c : views) {
            EXPECT_EQ(c.width, 64);
            const bool in = glm::all(
                glm::lessThan(glm::abs(c.eye - glm::vec3(0, 1.5f, 0)), glm::vec3(2, 1.5f, 2)));
            EXPECT_EQ(in, inside);
        }
        EXPECT_GT(glm::length(views[0].eye - views[1].eye), 0.1f); // different views
    }
    EXPECT_THROW(aoEvalViews(s, 0, 64, 48, false), UsageError);
}

// A floor meeting a wall, seen so that the wall runs out of the right side of the frame:
// GTAO's error against the reference is small and below Crytek's, and the guard band
// lowers the edge error.
TEST(AoEval, EvaluatesMethodsAgainstTheReference) {
    gpu::EglContext context;
    const RenderScene s = test_scenes::floorMeetingWall();
    const Camera c = creaseView(160, 90);
    std::vector<AoEvalVariant> variants(3);
    for (auto& v : variants) {
        v.params.method = SsaoMethod::Gtao;
        v.params.radius = 0.5f;
    }
    variants[0].name = "gtao";
    variants[1].name = "crytek";
    variants[1].params.method = SsaoMethod::Crytek;
    variants[2].name = "gtao+guardband";
    variants[2].guardBand = 24;
    const AoEvalSettings settings = settingsFor(c, 128);
    const AoEvalResult r = evaluateAo(s, {c}, variants, settings);
    ASSERT_EQ(r.methods.size(), 3u);
    ASSERT_EQ(r.references.size(), 1u);
    const AoMetrics &gtao = r.methods[0].metrics, &crytek = r.methods[1].metrics,
                    &guarded = r.methods[2].metrics;
    EXPECT_GT(gtao.pixels, std::size_t(c.width * c.height / 2));
    EXPECT_LT(gtao.rmse, 0.08);
    EXPECT_LT(gtao.rmse, crytek.rmse);
    EXPECT_LT(guarded.edgeRmse, gtao.edgeRmse);
    EXPECT_EQ(r.methods[0].images[0].width(), c.width);
    EXPECT_EQ(r.methods[2].images[0].width(), c.width); // cropped back
    EXPECT_GT(r.referenceRays, 0u);
    const Image sheet = aoEvalSheet(r, variants, 80);
    EXPECT_EQ(sheet.width(), 4 * (80 + 4) + 4);
}

// With an environment, each method's diffuse lighting is scored against the ray-traced
// shadowed irradiance. Under a uniform environment the irradiance shadowed within R is
// pi L A exactly (the same rays), so the ray-traced AO lights it perfectly. Under a sky
// bright overhead AO still beats no AO; whether the bent normal helps depends on the scene
// (here, on the floor by the wall, it tilts away from the bright zenith and does not:
// docs/ao.md has the figures for the built-in scenes, where it does).
TEST(AoEval, EnvironmentLightingIsScoredAgainstTheShadowedIrradiance) {
    gpu::EglContext context;
    const RenderScene s = test_scenes::floorMeetingWall();
    const Camera c = creaseView(120, 68);
    std::vector<AoEvalVariant> variants(1);
    variants[0].name = "gtao";
    variants[0].params.method = SsaoMethod::Gtao;
    variants[0].params.radius = 0.5f;
    AoEvalSettings settings = settingsFor(c, 256);
    auto find = [](const AoEvalResult& r, const std::string& name) {
        for (const auto& l : r.lighting)
            if (l.name == name) return l;
        ADD_FAILURE() << "no row " << name;
        return AoEvalLighting{};
    };
    settings.environment = std::make_shared<Image>(
        chiaro::testing::makeImage(64, 32, [](int, int) { return glm::vec3(100); }));
    AoEvalResult r = evaluateAo(s, {c}, variants, settings);
    ASSERT_EQ(r.lighting.size(), 5u); // none, ray-traced ×2, gtao ×2
    EXPECT_LT(find(r, "ray-traced AO").localRelativeRmse, 1e-3);
    EXPECT_GT(find(r, "no AO").localRelativeRmse, 0.05); // the crease is occluded
    EXPECT_GT(find(r, "no AO").localBias, 0.0);          // and without AO too bright
    // A sky whose radiance grows towards the zenith (1000 max(y, 0)² + 10).
    settings.environment =
        std::make_shared<Image>(chiaro::testing::makeImage(128, 64, [](int, int y) {
            const float up = std::max(std::cos(3.14159265f * (float(y) + 0.5f) / 64), 0.0f);
            return glm::vec3(1000 * up * up + 10);
        }));
    r = evaluateAo(s, {c}, variants, settings);
    const double none = find(r, "no AO").localRelativeRmse,
                 ao = find(r, "ray-traced AO").localRelativeRmse,
                 bent = find(r, "ray-traced AO + bent normal").localRelativeRmse;
    std::printf("crease under a zenith sky, relative RMSE within R: no AO %.4f, AO %.4f, AO + "
                "bent normal %.4f, gtao %.4f, gtao + bent %.4f\n",
                none, ao, bent, find(r, "gtao: AO").localRelativeRmse,
                find(r, "gtao: AO + bent normal").localRelativeRmse);
    EXPECT_LT(ao, 0.6 * none);
    EXPECT_LT(bent, 0.6 * none);
    EXPECT_LT(find(r, "gtao: AO").localRelativeRmse, 0.6 * none);
    // Shadowed by everything, the wall and floor being open otherwise, the two truths agree
    // within the extra reach: the far reference is never brighter than the local one.
    EXPECT_GE(find(r, "no AO").bias, find(r, "no AO").localBias - 1e-6);
}
