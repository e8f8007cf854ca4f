// The deferred passes against photometry: a Lambertian plane under a point light has
// luminance rho/pi · I cosθ / r², under a directional light rho E cosθ / pi. Also the
// depth → position reconstruction, and tiled light culling against brute force.
#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/gpu/context.h"
#include "chiaro/gpu/transfer.h"
#include "chiaro/render/passes/lighting/lighting_pass.h"
#include "chiaro/render/passes/shadow/shadow_mask_pass.h"
#include "chiaro/scene/camera.h"
#include "chiaro/scene/procedural.h"

#include <cmath>
#include <cstddef>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <gtest/gtest.h>
#include <random>

using namespace chiaro;
using namespace chiaro::render;

namespace {

constexpr float kNear = 0.1f, kFar = 100.0f;

struct Fixture {
    gpu::EglContext context;
    Camera camera;
    GBufferPass gbufferPass;
    DeferredLightingPass lighting;
    gpu::Texture2D ao = whiteAoTexture();
    Fixture() {
        camera.eye = {0.0f, 6.0f, 6.0f};
        camera.target = {0.0f, 0.0f, 0.0f};
        camera.width = 96;
        camera.height = 64;
        camera.fovYDegrees = 50.0f;
    }
    // Renders `items` with `lights`; returns the HDR frame with row 0 at the top.
    Image render(std::span<const DrawItem> items, std::span<const Light> lights, bool culling,
                 GBuffer* keep = nullptr) {
        GBuffer g(camera.width, camera.height);
        const gpu::Texture2D out(GL_RGBA16F, camera.width, camera.height);
        const glm::mat4 view = camera.view(), proj = camera.projection(kNear, kFar);
        gbufferPass.run(g, items, view, proj);
        DeferredLightingPass::Params params;
        params.tiledCulling = culling;
        lighting.run(g, ao, lights, view, proj, out, params);
        context.check("deferred frame");
        Image img = gpu::readImage(out, /*flipRows=*/true);
        if (keep) *keep = std::move(g);
        return img;
    }
    // Where the ray of image pixel (x, y) meets the plane y = 0.
    glm::vec3 floorHit(int x, int y) const {
        const Ray r = camera.primaryRay(float(x) + 0.5f, float(y) + 0.5f);
        return r.origin + (-r.origin.y / r.direction.y) * r.direction;
    }
};

Mesh floorMesh() {
    return makeQuad({-20, 0, 20}, {40, 0, 0}, {0, 0, -40}, 8);
}

Material lambert(float rho) {
    Material m;
    m.baseColor = glm::vec3(rho);
    m.specular = 0.0f; // no specular lobe: a pure Lambertian surface
    m.roughness = 1.0f;
    return m;
}

} // namespace

TEST(Deferred, PointLightOnALambertianPlaneIsPhotometric) {
    Fixture f;
    const GpuMesh floor(floorMesh());
    const float rho = 0.5f, I = 1000.0f;
    const glm::vec3 lightPos(0.3f, 2.0f, -0.5f);
    const DrawItem items[] = {{&floor, lambert(rho), glm::mat4(1.0f)}};
    Light light;
    light.position = lightPos;
    light.intensity = I;
    const Image img = f.render(items, {&light, 1}, true);
    int checked = 0;
    for (int y = 8; y < f.camera.height; y += 9)
        for (int x = 5; x < f.camera.width; x += 13) {
            const glm::vec3 p = f.floorHit(x, y);
            const glm::vec3 toLight = lightPos - p;
            const float r2 = glm::dot(toLight, toLight);
            const float expected = rho / 3.14159265f * I * (toLight.y / std::sqrt(r2)) / r2;
            EXPECT_NEAR(luminance(img.rgb(x, y)) / expected, 1.0f, 0.01f) << x << "," << y;
            ++checked;
        }
    EXPECT_GT(checked, 30);
}

TEST(Deferred, DirectionalLightGivesRhoECosThetaOverPi) {
    Fixture f;
    const GpuMesh floor(floorMesh());
    const float rho = 0.3f, E = 100000.0f; // sunlight
    const DrawItem items[] = {{&floor, lambert(rho), glm::mat4(1.0f)}};
    Light sun;
    sun.type = Light::Type::Directional;
    sun.direction = glm::normalize(glm::vec3(-0.3f, -1.0f, -0.2f));
    sun.intensity = E;
    const Image img = f.render(items, {&sun, 1}, true);
    const float expected = rho * E * -sun.direction.y / 3.14159265f;
    for (int y = 0; y < f.camera.height; y += 7)
        for (int x = 0; x < f.camera.width; x += 7)
            EXPECT_NEAR(luminance(img.rgb(x, y)) / expected, 1.0f, 0.01f) << x << "," << y;
}

// Depth → view position through the inverse projection, as the lighting pass does,
// against the analytic hit of each pixel's ray: error below 1e-4 of the distance.
TEST(Deferred, DepthReconstructsViewPositionsAcrossTheFrustum) {
    Fixture f;
    const GpuMesh floor(floorMesh());
    const DrawItem items[] = {{&floor, lambert(0.5f), glm::mat4(1.0f)}};
    GBuffer g(1, 1);
    f.render(items, {}, true, &g);
    const std::vector<float> depth = gpu::readFloats(g.depth, GL_DEPTH_COMPONENT, 1);
    const glm::mat4 inv = glm::inverse(f.camera.projection(kNear, kFar)), view = f.camera.view();
    double worst = 0;
    const int W = f.camera.width, H = f.camera.height;
    for (int row = 0; row < H; ++row) // texture rows: 0 = bottom
        for (int x = 0; x < W; ++x) {
            const float d = depth[std::size_t(row) * std::size_t(W) + std::size_t(x)];
            if (d >= 1.0f) continue;
            const glm::vec2 uv((float(x) + 0.5f) / float(W), (float(row) + 0.5f) / float(H));
            glm::vec4 p = inv * glm::vec4(uv * 2.0f - 1.0f, d * 2.0f - 1.0f, 1.0f);
            const glm::vec3 reconstructed = glm::vec3(p) / p.w;
            const glm::vec3 truth = glm::vec3(view * glm::vec4(f.floorHit(x, H - 1 - row), 1.0f));
            worst =
                std::max(worst, double(glm::length(reconstructed - truth) / glm::length(truth)));
        }
    std::cout << "depth reconstruction: worst relative error " << worst << "\n";
    EXPECT_LT(worst, 1e-4);
}

TEST(Deferred, TiledCullingEqualsBruteForceWith1024Lights) {
    Fixture f;
    f.camera.width = 160;
    f.camera.height = 96;
    const GpuMesh floor(floorMesh()), sphere(makeSphere({0, 1, 0}, 1.0f, 32)),
        box(makeBox({1.5f, 0, -2}, {3, 1.5f, -0.5f}));
    Material shiny;
    shiny.baseColor = {0.7f, 0.5f, 0.3f};
    shiny.roughness = 0.3f;
    const DrawItem items[] = {{&floor, lambert(0.5f), glm::mat4(1.0f)},
                              {&sphere, shiny, glm::mat4(1.0f)},
                              {&box, lambert(0.8f), glm::mat4(1.0f)}};
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<Light> lights(1024);
    for (auto& l : lights) {
        l.position = {-8 + 16 * u(rng), 0.1f + 2 * u(rng), -8 + 16 * u(rng)};
        l.colour = {u(rng), u(rng), u(rng)};
        l.colour += glm::vec3(0.05f);
        l.intensity = 5 + 50 * u(rng);
        l.range = 0.5f + 2.5f * u(rng);
    }
    const Image tiled = f.render(items, lights, true), brute = f.render(items, lights, false);
    float worst = 0, peak = 0;
    for (int y = 0; y < tiled.height(); ++y)
        for (int x = 0; x < tiled.width(); ++x) {
            const glm::vec3 a = tiled.rgb(x, y), b = brute.rgb(x, y);
            peak = std::max(peak, luminance(b));
            worst = std::max(worst, glm::length(a - b) / (1e-3f + luminance(b)));
        }
    std::cout << "tiled vs brute force: worst relative difference " << worst << ", peak " << peak
              << " cd/m2\n";
    EXPECT_GT(peak, 1.0f);
    EXPECT_LT(worst, 2e-3f); // half-float storage and summation order
}

TEST(Deferred, BadLightsAreRefused) {
    Fixture f;
    const GpuMesh floor(floorMesh());
    const DrawItem items[] = {{&floor, lambert(0.5f), glm::mat4(1.0f)}};
    Light l;
    l.intensity = -1;
    EXPECT_THROW(f.render(items, {&l, 1}, true), UsageError);
    l.intensity = NAN;
    EXPECT_THROW(f.render(items, {&l, 1}, true), UsageError);
}

// Sun straight down onto the floor with a box above it: the floor under the box is in
// shadow (0 cd/m²), the rest gets rho E / pi.
TEST(Deferred, DirectionalShadowMapShadowsTheFloorUnderABox) {
    Fixture f;
    f.camera.eye = {0.0f, 10.0f, 0.01f};
    f.camera.target = {0.0f, 0.0f, 0.0f};
    const GpuMesh floor(floorMesh()), box(makeBox({-1, 1, -1}, {1, 1.5f, 1}));
    const DrawItem items[] = {{&floor, lambert(0.5f), glm::mat4(1.0f)},
                              {&box, lambert(0.5f), glm::mat4(1.0f)}};
    Light sun;
    sun.type = Light::Type::Directional;
    sun.direction = {0.0f, -1.0f, 0.0f};
    sun.intensity = 1000.0f;
    ShadowSettings settings;
    settings.atlasSize = 2048;
    settings.cascades = 2;
    ShadowMapsPass maps(settings, items, {&sun, 1}, {0, 0, 0}, 20.0f);
    ShadowMaskPass maskPass(maps);
    GBuffer g(f.camera.width, f.camera.height);
    const gpu::Texture2D out(GL_RGBA16F, f.camera.width, f.camera.height);
    const gpu::Texture2D mask(GL_RGBA8, f.camera.width, f.camera.height);
    glm::mat4 view = f.camera.view();
    const glm::mat4 proj = f.camera.projection(kNear, kFar);
    // The maps for this camera (its cascades), then the mask of its G-buffer.
    const auto resolveShadows = [&] {
        FrameContext frame;
        frame.camera = frame.paddedCamera = f.camera;
        frame.view = view;
        frame.projection = proj;
        frame.zNear = kNear;
        frame.zFar = kFar;
        maps.run(frame);
        maskPass.run(g.depth, g.normal, view, proj, mask, nullptr);
    };
    f.gbufferPass.run(g, items, view, proj);
    resolveShadows();
    DeferredLightingPass::Params params;
    params.shadowMask[0] = &mask;
    params.shadowPlan = &maps.plan();
    f.lighting.run(g, f.ao, {&sun, 1}, view, proj, out, params);
    f.context.check("shadowed frame");
    const Image img = gpu::readImage(out, true);
    const float lit = 0.5f * 1000.0f / 3.14159265f;
    int shadowed = 0, open = 0;
    for (int y = 0; y < f.camera.height; ++y)
        for (int x = 0; x < f.camera.width; ++x) {
            const glm::vec3 p = f.floorHit(x, y);
            const float L = luminance(img.rgb(x, y));
            const float ax = std::abs(p.x), az = std::abs(p.z);
            if (ax < 0.85f && az < 0.85f) continue; // seen: the box's top, not the floor
            if (ax < 1.15f && az < 1.15f) continue; // the filter's penumbra
            EXPECT_NEAR(L / lit, 1.0f, 0.01f) << x << "," << y;
            ++open;
        }
    // The box top is lit; the floor right under it cannot be seen from above, so look at
    // the shadow from an oblique camera instead.
    f.camera.eye = {6.0f, 4.0f, 0.0f};
    view = f.camera.view();
    f.gbufferPass.run(g, items, view, proj);
    resolveShadows();
    f.lighting.run(g, f.ao, {&sun, 1}, view, proj, out, params);
    const Image side = gpu::readImage(out, true);
    for (int y = 0; y < f.camera.height; ++y)
        for (int x = 0; x < f.camera.width; ++x) {
            const glm::vec3 p = f.floorHit(x, y);
            const Ray r = f.camera.primaryRay(float(x) + 0.5f, float(y) + 0.5f);
            // Floor points under the box that the camera sees below the box's bottom.
            const float tBottom = (1.0f - r.origin.y) / r.direction.y;
            const glm::vec3 b = r.origin + tBottom * r.direction;
            const bool behindBox = tBottom > 0 && std::abs(b.x) < 1 && std::abs(b.z) < 1;
            if (!behindBox && std::abs(p.x) < 0.8f && std::abs(p.z) < 0.8f) {
                EXPECT_LT(luminance(side.rgb(x, y)), 0.02f * lit) << x << "," << y;
                ++shadowed;
            }
        }
    EXPECT_GT(open, 100);
    EXPECT_GT(shadowed, 20);
}

// Phong: with ks = 0 the same photometry as Lambert; with ks > 0 a highlight where the
// light's mirror image is, and nothing added far from it.
TEST(Deferred, PhongModelIsLambertPlusAMirrorLobe) {
    Fixture f;
    const GpuMesh floor(floorMesh());
    const glm::vec3 lightPos(0.0f, 2.0f, 0.0f);
    Light light;
    light.position = lightPos;
    light.intensity = 1000.0f;
    Material phong = lambert(0.5f);
    phong.shadingModel = ShadingModel::Phong;
    phong.specular = 0.0f;
    const DrawItem plain[] = {{&floor, phong, glm::mat4(1.0f)}};
    const Image a = f.render(plain, {&light, 1}, true);
    phong.specular = 0.5f;
    phong.roughness = 0.4f;
    const DrawItem shiny[] = {{&floor, phong, glm::mat4(1.0f)}};
    const Image b = f.render(shiny, {&light, 1}, true);
    // The mirror point of the light for the eye on the plane y = 0.
    const glm::vec3 e = f.camera.eye;
    const float t = e.y / (e.y + lightPos.y);
    const glm::vec3 mirror = e + t * (glm::vec3(lightPos.x, -lightPos.y, lightPos.z) - e);
    int mx = -1, my = -1;
    float best = 1e9f;
    for (int y = 0; y < f.camera.height; ++y)
        for (int x = 0; x < f.camera.width; ++x) {
            const glm::vec3 p = f.floorHit(x, y);
            const glm::vec3 toLight = lightPos - p;
            const float r2 = glm::dot(toLight, toLight);
            const float expected = 0.5f / 3.14159265f * 1000.0f * (toLight.y / std::sqrt(r2)) / r2;
            EXPECT_NEAR(luminance(a.rgb(x, y)) / expected, 1.0f, 0.01f);
            const float d = glm::length(p - mirror);
            if (d < best) best = d, mx = x, my = y;
        }
    ASSERT_GE(mx, 0);
    EXPECT_GT(luminance(b.rgb(mx, my)), 2.0f * luminance(a.rgb(mx, my)))
        << "highlight at the mirror point";
    EXPECT_NEAR(luminance(b.rgb(2, 2)) / luminance(a.rgb(2, 2)), 1.0f, 0.02f)
        << "far from it, Lambert";
}

TEST(Lights, LumensToCandelaAndValidation) {
    EXPECT_NEAR(candelaFromLumens(4.0f * 3.14159265f * 150.0f), 150.0f, 1e-3f); // Φ = 4π I
    Light spot;
    spot.type = Light::Type::Spot;
    spot.innerConeDegrees = 30;
    spot.outerConeDegrees = 20; // inner > outer
    EXPECT_THROW(spot.validate("spot"), UsageError);
    Light sun;
    sun.type = Light::Type::Directional;
    sun.direction = glm::vec3(0.0f);
    EXPECT_THROW(sun.validate("sun"), UsageError);
    Light ok;
    EXPECT_NO_THROW(ok.validate("ok"));
}

// The lighting pass's parameter block is uploaded as the bytes of LightingBlock: every
// member's std140 offset, as the driver reports it, must be the C++ offset.
TEST(Deferred, LightingParameterBlockLayoutMatchesItsCppMirror) {
    gpu::EglContext context;
    const DeferredLightingPass pass;
#define CHIARO_EXPECT_OFFSET(member)                                                               \
    EXPECT_EQ(pass.program().blockMemberOffset("uLighting." #member),                              \
              int(offsetof(LightingBlock, params.member)))                                         \
        << #member
    CHIARO_EXPECT_OFFSET(invProjection);
    CHIARO_EXPECT_OFFSET(ambient);
    CHIARO_EXPECT_OFFSET(ambientGround);
    CHIARO_EXPECT_OFFSET(upView);
    CHIARO_EXPECT_OFFSET(background);
    CHIARO_EXPECT_OFFSET(lightCount);
    CHIARO_EXPECT_OFFSET(culling);
    CHIARO_EXPECT_OFFSET(bentScale);
    CHIARO_EXPECT_OFFSET(ambientSpecular);
    CHIARO_EXPECT_OFFSET(shadowMasks);
    CHIARO_EXPECT_OFFSET(multiBounce);
    CHIARO_EXPECT_OFFSET(guard);
    CHIARO_EXPECT_OFFSET(viewToEnv);
    CHIARO_EXPECT_OFFSET(sunDisc);
    CHIARO_EXPECT_OFFSET(sunLuminance);
    CHIARO_EXPECT_OFFSET(environment);
    CHIARO_EXPECT_OFFSET(backgroundMode);
    CHIARO_EXPECT_OFFSET(backgroundLevel);
    CHIARO_EXPECT_OFFSET(envLevels);
    CHIARO_EXPECT_OFFSET(fog);
    CHIARO_EXPECT_OFFSET(fogSlices);
    CHIARO_EXPECT_OFFSET(fogNear);
    CHIARO_EXPECT_OFFSET(fogFar);
    CHIARO_EXPECT_OFFSET(fogGrid);
    CHIARO_EXPECT_OFFSET(cloudShadowFromView);
    CHIARO_EXPECT_OFFSET(clouds);
    CHIARO_EXPECT_OFFSET(cloudSun);
    CHIARO_EXPECT_OFFSET(volume);
    EXPECT_EQ(pass.program().blockMemberOffset("uLighting.sh[0]"),
              int(offsetof(LightingBlock, params.sh)));
#undef CHIARO_EXPECT_OFFSET
}

// The G-buffer pass's per-draw block is uploaded as the bytes of GBufferDrawBlock: every
// member's std140 offset, as the driver reports it, must be the C++ offset.
TEST(Deferred, GBufferDrawBlockLayoutMatchesItsCppMirror) {
    gpu::EglContext context;
    const GBufferPass pass;
#define CHIARO_EXPECT_OFFSET(member)                                                               \
    EXPECT_EQ(pass.program().blockMemberOffset("uDraw." #member),                                  \
              int(offsetof(GBufferDrawBlock, draw.member)))                                        \
        << #member
    CHIARO_EXPECT_OFFSET(modelView);
    CHIARO_EXPECT_OFFSET(projection);
    CHIARO_EXPECT_OFFSET(normalToView);
    CHIARO_EXPECT_OFFSET(baseColor);
    CHIARO_EXPECT_OFFSET(emissive);
    CHIARO_EXPECT_OFFSET(metallic);
    CHIARO_EXPECT_OFFSET(roughness);
    CHIARO_EXPECT_OFFSET(specular);
    CHIARO_EXPECT_OFFSET(normalScale);
    CHIARO_EXPECT_OFFSET(occlusionStrength);
    CHIARO_EXPECT_OFFSET(shadingModel);
    CHIARO_EXPECT_OFFSET(textureMask);
#undef CHIARO_EXPECT_OFFSET
}
