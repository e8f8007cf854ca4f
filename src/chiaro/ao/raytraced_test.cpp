// Analytic cases of ray-traced AO. Each tolerance is three standard deviations of the
// estimate with independent samples, sqrt(A(1 − A)/N) — a bound the stratified Sobol
// estimate stays well inside — plus the error of the tessellated geometry where there is
// one.
#include "chiaro/ao/raytraced.h"
#include "chiaro/core/error.h"
#include "chiaro/scene/procedural.h"

#include <cmath>
#include <cstring>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <gtest/gtest.h>
#include <numbers>
#include <tbb/task_arena.h>

using namespace chiaro;

namespace {

constexpr float kHuge = 1e4f; // "infinite" planes, as seen from points within a few units

Mesh floorPlane() {
    return makeQuad({-kHuge, 0, kHuge}, {2 * kHuge, 0, 0}, {0, 0, -2 * kHuge});
}
// The plane x = 0, facing +x, above the floor.
Mesh wall() {
    return makeQuad({0, 0, kHuge}, {0, 0, -2 * kHuge}, {0, kHuge, 0});
}

double sigma3(double a, int n) {
    return 3.0 * std::sqrt(std::max(a * (1 - a), 1e-4) / n);
}

struct Traced {
    std::vector<float> ao;
    std::vector<glm::vec3> bent;
};

Traced trace(const Mesh& mesh, const std::vector<SurfacePoint>& points, AoParams params) {
    EmbreeDevice device;
    EmbreeScene scene(device, mesh);
    Traced t;
    t.ao.resize(points.size());
    t.bent.resize(points.size());
    AoTracer(scene, params).trace(points, t.ao, t.bent);
    return t;
}

AoParams withSamples(int n) {
    AoParams p;
    p.samples = n;
    return p;
}

const glm::vec3 kUp(0, 1, 0);

} // namespace

TEST(RayTracedAo, OpenPlaneIsFullyAccessible) {
    const Traced t = trace(floorPlane(), {{{0.3f, 0, -0.7f}, kUp, kUp}, {{0, 0, 0}, kUp, kUp}},
                           withSamples(1024));
    for (std::size_t i = 0; i < t.ao.size(); ++i) {
        EXPECT_EQ(t.ao[i], 1.0f);
        // Bent normal of an open hemisphere: the normal itself (up to the sample mean).
        EXPECT_LT(std::acos(std::min(1.0f, glm::dot(t.bent[i], kUp))), glm::radians(1.0f));
    }
}

TEST(RayTracedAo, FootOfAWallIsHalfOccludedAndBentNormalLeans32Degrees) {
    Mesh scene = floorPlane();
    scene.append(wall());
    std::vector<SurfacePoint> points;
    for (int i = 0; i < 32; ++i) points.push_back({{1e-3f, 0, 0.1f * float(i)}, kUp, kUp});
    const int n = 4096;
    const Traced t = trace(scene, points, withSamples(n));
    double mean = 0, meanAngle = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
        EXPECT_NEAR(t.ao[i], 0.5, sigma3(0.5, n));
        mean += t.ao[i];
        meanAngle += std::acos(double(glm::dot(t.bent[i], kUp)));
        EXPECT_GT(t.bent[i].x, 0.0f); // away from the wall
    }
    mean /= double(points.size());
    meanAngle /= double(points.size());
    EXPECT_NEAR(mean, 0.5, sigma3(0.5, n * 32));
    // Cosine-weighted mean of the open quarter: atan((4/(3π)) / (2/3)) = atan(2/π).
    const double expected = std::atan(2.0 / std::numbers::pi);
    EXPECT_NEAR(meanAngle, expected, glm::radians(0.5))
        << "bent-normal angle (deg) " << meanAngle * 180 / std::numbers::pi;
}

TEST(RayTracedAo, PointUnderASphereMatchesOneMinusRadiusOverHeightSquared) {
    for (float h : {1.5f, 2.5f, 5.0f}) {
        const float r = 1.0f;
        Mesh scene = floorPlane();
        scene.append(makeSphere({0, h, 0}, r, 512));
        const int n = 4096;
        const Traced t = trace(scene, {{{0, 0, 0}, kUp, kUp}}, withSamples(n));
        const double expected = 1.0 - (r / h) * (r / h);
        // The 512-segment sphere is inscribed: its silhouette is up to 1 − cos(π/512)
        // ≈ 2e-5 smaller in radius.
        EXPECT_NEAR(t.ao[0], expected, sigma3(expected, n) + 1e-4) << "h = " << h;
    }
}

// The environment's shadowed irradiance through the same rays: under a uniform sky of
// radiance L the point under the sphere receives pi L (1 - (r/h)²), and a sky bright only
// straight up (L = max(y, 0)^8 L0) gives the open floor its closed form, 2 pi L0 / 10.
TEST(RayTracedAo, EnvironmentIrradianceIsTheShadowedIntegral) {
    const float r = 1.0f, h = 2.5f, L = 300.0f;
    Mesh scene = floorPlane();
    scene.append(makeSphere({0, h, 0}, r, 512));
    EmbreeDevice device;
    EmbreeScene rt(device, scene);
    const int n = 4096;
    const std::vector<SurfacePoint> points = {{{0, 0, 0}, kUp, kUp}, {{30, 0, 30}, kUp, kUp}};
    std::vector<float> ao(2);
    std::vector<glm::vec3> light(2);
    AoIrradiance uniform{[&](glm::vec3) { return glm::vec3(L); }, light};
    AoTracer(rt, withSamples(n)).trace(points, ao, {}, {}, nullptr, &uniform);
    const double expected = 3.14159265 * L * (1.0 - (r / h) * (r / h));
    EXPECT_NEAR(light[0].x, expected, 3.14159265 * L * (sigma3(1 - (r / h) * (r / h), n) + 1e-4));
    EXPECT_NEAR(light[0].x / (3.14159265 * L), ao[0], 1e-5); // uniform: E = pi L A exactly
    // Far from the sphere: open, pi L up to the sphere's own sliver of sky.
    EXPECT_NEAR(light[1].x, 3.14159265 * L, 3.14159265 * L * 2e-3);
    AoIrradiance lobe{
        [&](glm::vec3 d) { return glm::vec3(L * std::pow(std::max(d.y, 0.0f), 8.0f)); }, light};
    AoTracer(rt, withSamples(n)).trace(points, ao, {}, {}, nullptr, &lobe);
    // ∫ cos^8 · cos dω over the hemisphere = 2 pi / 10.
    EXPECT_NEAR(light[1].x, 2 * 3.14159265 * L / 10, 0.02 * 2 * 3.14159265 * L / 10);
}

TEST(RayTracedAo, InsideAClosedBoxDependsOnTheMaxDistance) {
    const Mesh box = makeBox({-1, -1, -1}, {1, 1, 1});
    const std::vector<SurfacePoint> points = {
        {{0, 0, 0}, kUp, kUp}, {{0.2f, -0.3f, 0.1f}, glm::vec3(1, 0, 0), glm::vec3(1, 0, 0)}};
    AoParams p = withSamples(256);
    for (float a : trace(box, points, p).ao) EXPECT_EQ(a, 0.0f);
    p.maxDistance = 0.5f; // every wall is at least 0.6 away
    for (float a : trace(box, points, p).ao) EXPECT_EQ(a, 1.0f);
}

// No acne: on a convex solid, no ray from the surface can hit the solid again, so AO is
// exactly 1 at every vertex however coarse the tessellation, with the origin offset of
// Wächter & Binder. And no leak: a point on the floor under a box resting on it sees
// only the box's inside.
TEST(RayTracedAo, NoSelfIntersectionOnConvexSolidsAndNoLeakAtContact) {
    const Mesh sphere = makeSphere({3, -2, 100}, 0.5f, 12); // coarse, away from the origin
    EmbreeDevice device;
    {
        EmbreeScene scene(device, sphere);
        const VertexAo v = bakeVertexAo(scene, sphere, withSamples(256), false);
        for (float a : v.ao) ASSERT_EQ(a, 1.0f);
    }
    Mesh scene = floorPlane();
    scene.append(makeBox({-1, 0, -1}, {1, 1, 1}));
    const Traced t =
        trace(scene, {{{0.5f, 0, 0.5f}, kUp, kUp}, {{0.999f, 0, 0}, kUp, kUp}}, withSamples(1024));
    EXPECT_EQ(t.ao[0], 0.0f);
    EXPECT_EQ(t.ao[1], 0.0f);
}

TEST(RayTracedAo, FalloffWeighsHitsByDistance) {
    // Under a wide ceiling at height 1 with R = 2: every ray hits at t = 1/cos θ.
    // Linear falloff: occlusion (1 − t/R) where t < R, i.e. cos θ > 1/2.
    // E over cos-weighted ω of (1 − 1/(2c)) · [c > 1/2] = ∫_{1/2}^1 (1 − 1/(2c)) 2c dc = 1/4.
    Mesh scene = floorPlane();
    scene.append(makeQuad({-kHuge, 1, -kHuge}, {2 * kHuge, 0, 0}, {0, 0, 2 * kHuge}));
    AoParams p = withSamples(4096);
    p.maxDistance = 2.0f;
    p.falloff = AoFalloff::Linear;
    EXPECT_NEAR(trace(scene, {{{0, 0, 0}, kUp, kUp}}, p).ao[0], 0.75, 0.01);
    // Binary: occluded where cos θ > 1/2: 1 − ∫_{1/2}^1 2c dc = 1 − 3/4.
    p.falloff = AoFalloff::None;
    EXPECT_NEAR(trace(scene, {{{0, 0, 0}, kUp, kUp}}, p).ao[0], 0.25, 0.01);
}

namespace {
// RMSE of N-sample AO against a 4096-sample reference over points on the floor around a
// sphere, where AO varies from ~0.6 to ~1.
double convergenceRmse(AoSampler sampler, int n, const std::vector<float>& reference,
                       const Mesh& scene, const std::vector<SurfacePoint>& points) {
    AoParams p = withSamples(n);
    p.sampler = sampler;
    const Traced t = trace(scene, points, p);
    double sum = 0;
    for (std::size_t i = 0; i < points.size(); ++i) sum += std::pow(t.ao[i] - reference[i], 2);
    return std::sqrt(sum / double(points.size()));
}
} // namespace

TEST(RayTracedAo, ErrorFallsAtLeastAsFastAsOneOverSqrtN) {
    Mesh scene = floorPlane();
    scene.append(makeSphere({0, 1.2f, 0}, 1.0f, 128));
    std::vector<SurfacePoint> points;
    for (int i = 0; i < 400; ++i)
        points.push_back(
            {{-2.0f + 0.2f * float(i % 20), 0, -2.0f + 0.2f * float(i / 20)}, kUp, kUp});
    const std::vector<float> reference = trace(scene, points, withSamples(4096)).ao;
    for (AoSampler s : {AoSampler::Sobol, AoSampler::Random}) {
        const double e16 = convergenceRmse(s, 16, reference, scene, points);
        const double e256 = convergenceRmse(s, 256, reference, scene, points);
        const double slope = std::log(e256 / e16) / std::log(16.0);
        std::cout << (s == AoSampler::Sobol ? "owen-scrambled sobol" : "independent random")
                  << ": RMSE " << e16 << " (16 spp) -> " << e256 << " (256 spp), log-log slope "
                  << slope << "\n";
        EXPECT_LE(slope, -0.4);
        if (s == AoSampler::Sobol) {
            EXPECT_LT(slope, -0.6); // stratification pays
        }
    }
}

TEST(RayTracedAo, SameResultOnOneAndTwoThreads) {
    const Mesh scene = makeDemoScene();
    EmbreeDevice device;
    EmbreeScene rt(device, scene);
    auto bake = [&](int threads) {
        tbb::task_arena arena(threads);
        VertexAo v;
        arena.execute([&] { v = bakeVertexAo(rt, scene, withSamples(32), true); });
        return v;
    };
    const VertexAo a = bake(1), b = bake(2);
    ASSERT_EQ(a.ao.size(), b.ao.size());
    EXPECT_EQ(0, std::memcmp(a.ao.data(), b.ao.data(), a.ao.size() * sizeof(float)));
    EXPECT_EQ(0, std::memcmp(a.bent.data(), b.bent.data(), a.bent.size() * sizeof(glm::vec3)));
}

TEST(RayTracedAo, ParamsAreValidated) {
    AoParams p;
    p.samples = 0;
    EXPECT_THROW(p.validate(), UsageError);
    p.samples = 100000;
    EXPECT_THROW(p.validate(), UsageError);
    p = AoParams();
    p.maxDistance = -1;
    EXPECT_THROW(p.validate(), UsageError);
    p = AoParams();
    p.falloff = AoFalloff::Smooth; // with an infinite distance
    EXPECT_THROW(p.validate(), UsageError);
}
