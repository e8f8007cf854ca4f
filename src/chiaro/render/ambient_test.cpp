// The ambient term's shared formulas (shaders/common/lighting.glsl, run here as C++):
// the sky/ground view factor, the environment BRDF fit, the spherical-cap overlap and the
// two specular occlusions; then the renderer's ambient specular against them, with and
// without GTAO.
#include "chiaro/core/glsl.h"
#include "chiaro/gpu/context.h"
#include "chiaro/render/renderer.h"
#include "chiaro/render/test_scenes.h"

#include <cmath>
#include <gtest/gtest.h>

namespace chiaro::glsl {
#include "common/lighting.glsl"
} // namespace chiaro::glsl

static_assert(int(chiaro::ShadingModel::Phong) == chiaro::glsl::kShadingPhong &&
              int(chiaro::ShadingModel::MetallicRoughness) ==
                  chiaro::glsl::kShadingMetallicRoughness);

using namespace chiaro;
using namespace chiaro::render;

TEST(Ambient, SphericalCapsOverlapAtItsExactLimits) {
    const float c30 = std::cos(0.5236f), c60 = std::cos(1.0472f);
    // One cap inside the other: the smaller one's area / 2π, 1 − cos.
    EXPECT_NEAR(glsl::sphericalCapsOverlap(c30, c60, 1.0f), 1.0f - c30, 1e-6f);
    EXPECT_NEAR(glsl::sphericalCapsOverlap(c60, c30, std::cos(0.3f)), 1.0f - c30, 1e-6f);
    // Disjoint: 30° + 60° < 100° apart.
    EXPECT_EQ(glsl::sphericalCapsOverlap(c30, c60, std::cos(1.75f)), 0.0f);
    // In between it falls monotonically with the distance.
    float last = 1.0f;
    for (float d = 0.5f; d < 1.6f; d += 0.1f) {
        const float o = glsl::sphericalCapsOverlap(c30, c60, std::cos(d));
        EXPECT_LE(o, last + 1e-6f) << d;
        last = o;
    }
}

TEST(Ambient, SpecularOcclusionIsOneWhenOpenAndFallsWithTheAo) {
    const glm::vec3 n(0, 0, 1);
    // A mirror (roughness 0) is occluded only when its direction leaves the open cone.
    EXPECT_NEAR(glsl::specularOcclusionCones(n, n, 0.5f, 0.0f), 1.0f, 1e-4f);
    EXPECT_NEAR(glsl::specularOcclusionCones(n, glm::normalize(glm::vec3(1, 0, 0.2f)), 0.5f, 0.0f),
                0.0f, 1e-4f);
    for (float r : {0.2f, 0.5f, 0.9f}) {
        // Open (visibility 1: the hemisphere) and the lobe around n: nothing occluded.
        EXPECT_NEAR(glsl::specularOcclusionCones(n, n, 1.0f, r), 1.0f, 1e-5f) << r;
        EXPECT_NEAR(glsl::specularOcclusionLagarde(1.0f, 1.0f, r), 1.0f, 1e-5f) << r;
        float last = 1.0f;
        for (float v = 0.9f; v > 0.0f; v -= 0.2f) {
            const float so = glsl::specularOcclusionCones(n, n, v, r);
            EXPECT_LE(so, last + 1e-6f);
            last = so;
        }
        // Nearly closed (visibility 0.1, an 18° cone) inside a wider lobe: exactly the
        // visibility cone's share of the lobe.
        const float cosS = std::pow(10.0f, -r * r), cosV = std::sqrt(0.9f);
        if (cosS < cosV) {
            EXPECT_NEAR(glsl::specularOcclusionCones(n, n, 0.1f, r), (1 - cosV) / (1 - cosS),
                        1e-4f);
        }
        EXPECT_LT(last, 0.6f) << r;
        // A lobe that points away from the open directions is more occluded.
        const glm::vec3 away = glm::normalize(glm::vec3(0.8f, 0, 0.6f));
        EXPECT_LT(glsl::specularOcclusionCones(n, away, 0.5f, r),
                  glsl::specularOcclusionCones(n, n, 0.5f, r));
    }
    EXPECT_EQ(glsl::specularOcclusionLagarde(0.5f, 0.0f, 0.5f), 0.0f);
}

TEST(Ambient, EnvironmentBrdfFitIsBoundedAndFresnelRisesAtGrazing) {
    const glm::vec3 f0(0.04f);
    for (float r : {0.1f, 0.5f, 1.0f}) {
        const glm::vec3 head = glsl::envBrdfApprox(f0, 1.0f, r, 1.0f);
        const glm::vec3 grazing = glsl::envBrdfApprox(f0, 1.0f, r, 0.05f);
        EXPECT_GT(head.x, 0.0f);
        EXPECT_LT(head.x, 0.1f) << r;      // ≈ f0 facing the eye
        EXPECT_GE(grazing.x, head.x) << r; // Fresnel
        // A white metal reflects nearly all of a uniform environment when smooth.
        EXPECT_LE(glsl::envBrdfApprox(glm::vec3(1.0f), 1.0f, r, 0.7f).x, 1.01f);
    }
    EXPECT_GT(glsl::envBrdfApprox(glm::vec3(1.0f), 1.0f, 0.1f, 0.7f).x, 0.93f);
    // f0 = f90 = 0 (KHR_materials_specular 0): no specular at all.
    EXPECT_EQ(glsl::envBrdfApprox(glm::vec3(0.0f), 0.0f, 0.5f, 0.5f).x, 0.0f);
}

namespace {
// A metal floor (base 0.8, roughness 0.4) meeting a wall, a uniform ambient of 1000 cd/m²
// and nothing else.
RenderScene metalCrease() {
    Material metal;
    metal.baseColor = glm::vec3(0.8f);
    metal.metallic = 1.0f;
    metal.roughness = 0.4f;
    RenderScene s = test_scenes::floorMeetingWall(metal, 4);
    s.ambient = glm::vec3(1000.0f);
    s.camera = test_scenes::creaseCamera(160, 120);
    return s;
}
} // namespace

// The renderer's ambient specular is the shared fit at each pixel's n·v (a metal has no
// diffuse), and GTAO's cones occlude it at the crease but not on the open floor.
TEST(Ambient, RendererAmbientSpecularIsTheFitAndTheConesOccludeIt) {
    gpu::EglContext context;
    const RenderScene scene = metalCrease();
    const Camera c = *scene.camera;
    auto render = [&](bool ao) {
        RenderOptions o = test_scenes::measuredFrame(c.width, c.height);
        o.ambientSpecular = true;
        if (ao) {
            o.ssao = SsaoParams{};
            o.ssao->radius = 0.5f;
            o.ssao->iterations = 8;
        }
        Renderer r(scene, o);
        r.render(c, 0.0f, true);
        context.check("frame");
        return r.readHdr();
    };
    const Image open = render(false), occluded = render(true);
    Material metal = scene.objects[0].material;
    for (float z : {0.3f, 0.9f}) {
        const glm::vec3 p(0.2f, 0.0f, z);
        const glm::ivec2 px(glm::floor(c.project(p)));
        ASSERT_TRUE(px.x >= 0 && px.y >= 0 && px.x < c.width && px.y < c.height);
        // n·v at the pixel's centre, where the floor is hit.
        const Ray ray = c.primaryRay(float(px.x) + 0.5f, float(px.y) + 0.5f);
        const float nv = -ray.direction.y;
        const float expected =
            glsl::envBrdfApprox(metal.baseColor, 1.0f, metal.roughness, nv).y * 1000.0f;
        EXPECT_NEAR(open.at(px.x, px.y, 1), expected, 0.01f * expected) << "z = " << z;
    }
    // Open floor half a metre and more from the wall: the cones leave the lobe alone.
    const glm::ivec2 far(glm::floor(c.project({0.2f, 0.0f, 0.9f})));
    EXPECT_GT(occluded.at(far.x, far.y, 1), 0.97f * open.at(far.x, far.y, 1));
    // At the wall's foot the AO's visibility cone narrows and leans away: less specular.
    const glm::ivec2 foot(glm::floor(c.project({0.2f, 0.0f, 0.03f})));
    EXPECT_LT(occluded.at(foot.x, foot.y, 1), 0.9f * open.at(foot.x, foot.y, 1));
}
