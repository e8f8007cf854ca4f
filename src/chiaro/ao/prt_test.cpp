// PRT transfer vectors against closed forms: the unshadowed transfer is the clamped cosine's
// zonal expansion A_l Y_lm(n) (Ramamoorthi & Hanrahan 2001: A = pi, 2pi/3, pi/4, 0); the
// shadowed band 0 is pi AO Y_0 of the ray-traced AO baker; interreflection inside a
// hemispherical bowl under a uniform sky follows its closed form to the furnace value pi L.
#include "chiaro/ao/prt.h"
#include "chiaro/ao/raytraced.h"
#include "chiaro/ao/texel_bake.h"
#include "chiaro/core/error.h"
#include "chiaro/core/glsl.h"
#include "chiaro/scene/procedural.h"

#include <cmath>
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

namespace chiaro::glsl {
#include "common/sh.glsl"
} // namespace chiaro::glsl

namespace chiaro {
namespace {

constexpr float kPi = 3.14159265f;
constexpr float kY0 = 0.282095f;
// The clamped cosine's zonal factor per coefficient index (bands 0..3).
float zonal(int i) {
    return i == 0 ? kPi : i < 4 ? 2 * kPi / 3 : i < 9 ? kPi / 4 : 0.0f;
}
float basis(int i, glm::vec3 d) {
    const glsl::Sh16Basis y = glsl::sh16Basis(d);
    const glm::vec4 v = i < 4 ? y.a : i < 8 ? y.b : i < 12 ? y.c : y.d;
    return v[i % 4];
}

PrtParams params(int order, int samples, bool shadowed = true, int bounces = 0) {
    PrtParams p;
    p.order = order;
    p.samples = samples;
    p.shadowed = shadowed;
    p.bounces = bounces;
    return p;
}

/// The lower half of the unit sphere seen from inside (normals towards the centre): a bowl.
/// From any point on the inside of a sphere, the form factor to a region of the sphere is
/// its area over 4 pi r² (the sphere's well-known property), so every point of the bowl sees
/// the missing upper half, the sky, with a cosine-weighted fraction of exactly 1/2.
Mesh bowl(int segments) {
    Mesh m = makeParametric(segments, segments / 4, [](float s, float t) {
        const float theta = kPi / 2 + t * kPi / 2, phi = 2 * kPi * s;
        return glm::vec3(std::sin(theta) * std::cos(phi), std::cos(theta),
                         std::sin(theta) * std::sin(phi));
    });
    const std::size_t k = m.vertexCount() / 2;
    if (glm::dot(faceNormal(m, k), m.positions[m.triangles[k].x]) > 0) // facing out: turn in
        for (auto& t : m.triangles) std::swap(t.y, t.z);
    for (std::size_t v = 0; v < m.vertexCount(); ++v) // the sphere's exact normals
        m.normals[v] = -glm::normalize(m.positions[v]);
    return m;
}

} // namespace

TEST(Prt, UnshadowedTransferIsTheClampedCosinesZonalExpansion) {
    const Mesh sphere = makeSphere({0, 0, 0}, 1.0f, 24);
    EmbreeDevice device("threads=1");
    const EmbreeScene scene(device, sphere);
    const PrtBake b = bakePrt(scene, sphere, params(4, 1024, /*shadowed=*/false));
    ASSERT_EQ(b.transfer.size(), sphere.vertexCount() * 16);
    EXPECT_EQ(b.stats.rays, 0u); // nothing traced
    double worst = 0;
    for (std::size_t v = 0; v < sphere.vertexCount(); ++v)
        for (int i = 0; i < 16; ++i) {
            const double want = zonal(i) * basis(i, sphere.normals[v]);
            worst = std::max(worst, std::abs(b.transfer[v * 16 + std::size_t(i)] - want));
        }
    // 1024 Sobol directions integrate a polynomial of degree <= 4 to ~1e-3 of pi.
    EXPECT_LT(worst, 4e-3);
}

TEST(Prt, ShadowedBandZeroIsPiTimesTheRayTracedAo) {
    Mesh scene = makeQuad({-3, 0, -3}, {0, 0, 6}, {6, 0, 0}, 12);
    scene.append(makeSphere({0, 1.2f, 0}, 1.0f, 32));
    EmbreeDevice device;
    const EmbreeScene rt(device, scene);
    AoParams ao;
    ao.samples = 128;
    const VertexAo reference = bakeVertexAo(rt, scene, ao, false);
    const PrtBake b = bakePrt(rt, scene, params(3, 128));
    float lowest = 1;
    for (std::size_t v = 0; v < scene.vertexCount(); ++v) {
        // Under a uniform sky of radiance L: L_0 = sqrt(4 pi) L, so E = L_0 T_0 = pi L AO.
        const float E = std::sqrt(4 * kPi) * b.transfer[v * 9];
        EXPECT_NEAR(E, kPi * reference.ao[v], 2e-5f) << "vertex " << v;
        lowest = std::min(lowest, reference.ao[v]);
    }
    EXPECT_LT(lowest, 0.5f); // the floor under the sphere is shadowed: the test has teeth
    EXPECT_EQ(b.stats.rays, std::uint64_t(scene.vertexCount()) * 128u);
}

TEST(Prt, OrderFourExtendsOrderThreeWithTheSameRays) {
    Mesh scene = makeQuad({-2, 0, -2}, {0, 0, 4}, {4, 0, 0}, 6);
    scene.append(makeBox({-0.5f, 0, -0.5f}, {0.5f, 1, 0.5f}));
    EmbreeDevice device;
    const EmbreeScene rt(device, scene);
    const PrtBake three = bakePrt(rt, scene, params(3, 64));
    const PrtBake four = bakePrt(rt, scene, params(4, 64));
    for (std::size_t v = 0; v < scene.vertexCount(); ++v)
        for (std::size_t i = 0; i < 9; ++i)
            EXPECT_NEAR(four.transfer[v * 16 + i], three.transfer[v * 9 + i], 1e-6f);
}

// Inside the bowl under a uniform sky of radiance L, every point sees the sky through half
// its cosine lobe: E_0 = pi L / 2; the other half sees the bowl, so each bounce gives
// E_b = (rho / 2) E_{b-1}, and B bounces sum to E = (pi L / 2) sum_{b<=B} (rho/2)^b, which
// for rho = 1 tends to the furnace value pi L.
TEST(Prt, InterreflectionInABowlFollowsTheClosedFormToTheFurnace) {
    const Mesh m = bowl(64);
    EmbreeDevice device;
    const EmbreeScene rt(device, m);
    for (float albedo : {1.0f, 0.5f}) {
        PrtParams p = params(3, 256);
        p.albedo = albedo;
        for (int bounces : {0, 1, 3, 10}) {
            p.bounces = bounces;
            const PrtBake b = bakePrt(rt, m, p);
            double want = 0;
            for (int k = 0; k <= bounces; ++k) want += 0.5 * std::pow(albedo / 2.0, k);
            double mean = 0, worst = 0;
            for (std::size_t v = 0; v < m.vertexCount(); ++v) {
                const double E = std::sqrt(4 * kPi) * b.transfer[v * 9] / kPi; // units of pi L
                mean += E / double(m.vertexCount());
                worst = std::max(worst, std::abs(E - want));
            }
            EXPECT_NEAR(mean, want, 0.01) << bounces << " bounces, albedo " << albedo;
            EXPECT_LT(worst, 0.06) << bounces << " bounces, albedo " << albedo;
            EXPECT_EQ(b.direct.size(), bounces > 0 ? b.transfer.size() : 0u);
        }
    }
}

TEST(Prt, SameResultOnOneAndTwoThreads) {
    const Mesh m = bowl(16);
    EmbreeDevice device;
    const EmbreeScene rt(device, m);
    auto bake = [&](int threads) {
        tbb::task_arena arena(threads);
        PrtBake b;
        arena.execute([&] { b = bakePrt(rt, m, params(4, 32, true, 2)); });
        return b;
    };
    EXPECT_EQ(bake(1).transfer, bake(2).transfer);
}

TEST(Prt, ParamsAreValidated) {
    EXPECT_THROW(params(2, 64).validate(), ParameterError);
    EXPECT_THROW(params(5, 64).validate(), ParameterError);
    EXPECT_THROW(params(3, 0).validate(), ParameterError);
    EXPECT_THROW(params(3, 64, true, 17).validate(), ParameterError);
    EXPECT_THROW(params(3, 64, false, 1).validate(), ParameterError);
    PrtParams p = params(3, 64);
    p.albedo = 1.5f;
    EXPECT_THROW(p.validate(), ParameterError);
    p.albedo = NAN;
    EXPECT_THROW(p.validate(), ParameterError);
    p = params(3, 64);
    p.maxDistance = 0;
    EXPECT_THROW(p.validate(), ParameterError);
    EXPECT_NO_THROW(params(4, 65536, true, 16).validate());
}

// Per texel: band 0 of a shadowed map is π · AO · Y0 of the ray-traced AO map (the same
// rays, seeds and padding), texel by texel; beyond the islands the transfer is 0.
TEST(Prt, ShadowedMapsBandZeroIsPiTimesTheAoMaps) {
    Mesh scene = makeQuad({-3, 0, -3}, {0, 0, 6}, {6, 0, 0}, 12, {0.0f, 0.0f, 0.45f, 1.0f});
    scene.append(makeSphere({0, 1.2f, 0}, 1.0f, 32, {0.55f, 0.0f, 1.0f, 1.0f}));
    EmbreeDevice device;
    const EmbreeScene rt(device, scene);
    TexelBakeParams texel;
    texel.resolution = 32;
    texel.padding = 0; // the column between the charts stays empty
    AoParams ao;
    ao.samples = 64;
    const AoMaps reference = bakeAoMaps(rt, scene, ao, texel);
    const PrtMaps maps = bakePrtMaps(rt, scene, params(3, 64), texel);
    ASSERT_EQ(maps.maps.size(), 9u);
    EXPECT_EQ(maps.coveredTexels, reference.coveredTexels);
    const TexelPoints tp = rasteriseUvAtlas(scene, texel.resolution);
    float lowest = 1;
    for (std::uint32_t t : tp.texels) {
        EXPECT_NEAR(std::sqrt(4 * kPi) * maps.maps[0].data()[t], kPi * reference.ao.data()[t],
                    2e-5f);
        lowest = std::min(lowest, reference.ao.data()[t]);
    }
    EXPECT_LT(lowest, 0.5f);                  // the floor under the sphere
    EXPECT_EQ(maps.maps[0].data()[15], 0.0f); // between the charts: in no island
    EXPECT_EQ(reference.ao.data()[15], 1.0f);
}

// The maps' bounces (the last per texel, the ones before per vertex) follow the bowl's closed
// form as the vertices' do.
TEST(Prt, MapBouncesInABowlFollowTheClosedForm) {
    const Mesh m = bowl(48);
    EmbreeDevice device;
    const EmbreeScene rt(device, m);
    TexelBakeParams texel;
    texel.resolution = 32;
    texel.padding = 0;
    PrtParams p = params(3, 256);
    p.albedo = 1.0f;
    for (int bounces : {0, 1, 2}) {
        p.bounces = bounces;
        const PrtMaps maps = bakePrtMaps(rt, m, p, texel);
        const TexelPoints tp = rasteriseUvAtlas(m, texel.resolution);
        double want = 0, mean = 0;
        for (int k = 0; k <= bounces; ++k) want += 0.5 * std::pow(0.5, k);
        for (std::uint32_t t : tp.texels)
            mean += std::sqrt(4 * kPi) * maps.maps[0].data()[t] / kPi / double(tp.texels.size());
        EXPECT_NEAR(mean, want, 0.015) << bounces << " bounces";
    }
}

} // namespace chiaro
