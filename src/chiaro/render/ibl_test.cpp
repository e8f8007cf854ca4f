// Image-based lighting in the renderer against closed forms and the CPU reference: a white
// Lambertian sphere under a uniform environment has the environment's radiance, a white
// furnace stays white for metals and dielectrics at every roughness, the GPU's prefiltered
// chain is chiaro::env's, and the background is the environment.
#include "chiaro/core/color.h"
#include "chiaro/env/cube_map.h"
#include "chiaro/env/environment.h"
#include "chiaro/env/prefilter.h"
#include "chiaro/env/sky.h"
#include "chiaro/gpu/context.h"
#include "chiaro/render/passes/environment/environment_pass.h"
#include "chiaro/render/renderer.h"
#include "chiaro/render/test_scenes.h"
#include "chiaro/scene/builtin_scene.h"
#include "chiaro/testing/test_util.h"

#include <cmath>
#include <functional>
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

using namespace chiaro;
using namespace chiaro::render;

namespace {

/// A W x H environment whose texel (x, y) holds f(x, y).
std::shared_ptr<const Image> environmentOf(int W, int H,
                                           const std::function<glm::vec3(int, int)>& f) {
    return std::make_shared<Image>(chiaro::testing::makeImage(W, H, f));
}

std::shared_ptr<const Image> uniformEnvironment(float L, int width = 64) {
    return environmentOf(width, width / 2, [&](int, int) { return glm::vec3(L); });
}

/// A sphere of radius 1 at the origin seen from +Z, filling the middle of the frame.
RenderScene sphereScene(const Material& m, std::shared_ptr<const Image> environment) {
    RenderScene s;
    s.name = "sphere";
    s.objects.push_back({makeSphere({0, 0, 0}, 1.0f, 96), m, glm::mat4(1.0f)});
    EnvironmentLight env;
    env.radiance = std::move(environment);
    s.environment = env;
    Camera c;
    c.eye = {0, 0, 4};
    c.target = {0, 0, 0};
    c.fovYDegrees = 40;
    c.width = 96;
    c.height = 96;
    s.camera = c;
    return s;
}

/// The HDR luminance over the sphere's inner disc (pixels within 80% of its radius), min
/// and max.
std::pair<float, float> sphereRange(const Image& hdr) {
    float lo = 1e30f, hi = 0;
    const float r = 0.8f * 96 / 2 / std::tan(0.349066f) / std::sqrt(15.0f);
    for (int y = 0; y < hdr.height(); ++y)
        for (int x = 0; x < hdr.width(); ++x) {
            const float dx = float(x) + 0.5f - 48, dy = float(y) + 0.5f - 48;
            if (dx * dx + dy * dy > r * r) continue;
            const float l = luminance(hdr.rgb(x, y));
            lo = std::min(lo, l);
            hi = std::max(hi, l);
        }
    return {lo, hi};
}

Image renderHdr(const RenderScene& s) {
    RenderOptions o = test_scenes::measuredFrame(s.camera->width, s.camera->height);
    o.hdrStorage = HdrStorage::Rgba32f;
    o.environmentParams.size = 32;
    o.environmentParams.levels = 6;
    o.environmentParams.samples = 64;
    Renderer r(s, o);
    r.render(*s.camera, 0.0f, true);
    return r.readHdr();
}

TEST(Ibl, AWhiteLambertianSphereUnderAUniformEnvironmentHasItsRadiance) {
    gpu::EglContext context;
    Material m;
    m.baseColor = glm::vec3(1);
    m.specular = 0; // pure Lambert
    const Image hdr = renderHdr(sphereScene(m, uniformEnvironment(100)));
    const auto [lo, hi] = sphereRange(hdr);
    EXPECT_NEAR(lo, 100.0f, 1.0f);
    EXPECT_NEAR(hi, 100.0f, 1.0f);
    // The background is the environment.
    EXPECT_NEAR(luminance(hdr.rgb(2, 2)), 100.0f, 0.5f);
}

TEST(Ibl, AWhiteFurnaceStaysWhiteForMetalsAndDielectricsAtEveryRoughness) {
    gpu::EglContext context;
    for (const float metallic : {0.0f, 1.0f})
        for (const float roughness : {0.0f, 0.25f, 0.5f, 0.75f, 1.0f}) {
            Material m;
            m.baseColor = glm::vec3(1);
            m.metallic = metallic;
            m.roughness = roughness;
            const Image hdr = renderHdr(sphereScene(m, uniformEnvironment(100)));
            const auto [lo, hi] = sphereRange(hdr);
            std::printf("furnace: metallic %g roughness %.2f: %.2f..%.2f of 100\n", metallic,
                        roughness, lo, hi);
            EXPECT_GE(lo, 97.0f) << "metallic " << metallic << " roughness " << roughness;
            EXPECT_LE(hi, 101.0f) << "metallic " << metallic << " roughness " << roughness;
        }
}

// Environment-only refraction: a transmissive sphere of IOR 1 (index-matched) and white
// base colour, thin or thick, shows exactly what is behind it; glass (IOR 1.5) in a uniform
// environment reflects and transmits it all, so it too stays L.
TEST(Ibl, AnIndexMatchedSphereIsInvisibleAndGlassKeepsAUniformEnvironment) {
    gpu::EglContext context;
    const auto e = environmentOf(128, 64, [](int x, int y) {
        return glm::vec3(20.0f + float(x), 5.0f + 3.0f * float(y), 50.0f + float((x * 7 + y) % 40));
    });
    RenderScene empty = sphereScene(Material{}, e);
    empty.objects[0].model = glm::translate(glm::mat4(1.0f), glm::vec3(0, 100, 0)); // out of view
    const Image behind = renderHdr(empty);
    for (const bool thick : {false, true}) {
        Material m;
        m.baseColor = glm::vec3(1);
        m.roughness = 0;
        m.transmission = 1;
        m.ior = 1.0f;
        m.thick = thick;
        const Image hdr = renderHdr(sphereScene(m, e));
        double worst = 0;
        for (int y = 24; y < 72; ++y)
            for (int x = 24; x < 72; ++x) {
                const glm::vec3 a = hdr.rgb(x, y), b = behind.rgb(x, y);
                worst = std::max(worst, double(glm::length(a - b) / glm::length(b)));
            }
        EXPECT_LT(worst, 1e-3) << (thick ? "thick" : "thin");
        m.ior = 1.5f;
        const auto [lo, hi] = sphereRange(renderHdr(sphereScene(m, uniformEnvironment(100))));
        EXPECT_GE(lo, 99.0f) << (thick ? "thick" : "thin");
        EXPECT_LE(hi, 101.0f) << (thick ? "thick" : "thin");
    }
}

// A time-of-day step (updateSky: the new sky re-prefiltered, the sun light turned and its
// shadow map re-rendered) gives the frame a renderer made for that sky gives.
TEST(Ibl, UpdatingTheSkyEqualsRenderingTheNewSkyFromScratch) {
    gpu::EglContext context;
    auto skyScene = [](float elevation) {
        env::SkyParams p;
        p.sunElevationDegrees = elevation;
        p.sunAzimuthDegrees = 120;
        RenderScene s = builtinSpheres();
        const env::SkyLighting sky = env::skyLighting(p, 0, 128);
        s.environment = sky.environment;
        s.lights.push_back(sky.sun);
        s.camera->width = 96;
        s.camera->height = 54;
        return s;
    };
    RenderOptions o = test_scenes::measuredFrame(96, 54);
    o.hdrStorage = HdrStorage::Rgba32f;
    o.environmentParams.size = 32;
    o.environmentParams.levels = 6;
    o.environmentParams.samples = 32;
    const RenderScene low = skyScene(10), high = skyScene(60);
    Renderer moved(low, o);
    moved.render(*low.camera, 0.0f, true);
    const Image before = moved.readHdr();
    moved.updateSky(*high.environment, high.lights[0]);
    moved.render(*low.camera, 0.0f, true);
    const Image after = moved.readHdr();
    Renderer fresh(high, o);
    fresh.render(*high.camera, 0.0f, true);
    const Image expected = fresh.readHdr();
    double worst = 0, changed = 0;
    for (int y = 0; y < 54; ++y)
        for (int x = 0; x < 96; ++x) {
            const float e = luminance(expected.rgb(x, y));
            worst = std::max(worst,
                             double(std::abs(luminance(after.rgb(x, y)) - e) / std::max(e, 1.0f)));
            changed = std::max(
                changed, double(std::abs(luminance(before.rgb(x, y)) - e) / std::max(e, 1.0f)));
        }
    EXPECT_LT(worst, 1e-3);
    EXPECT_GT(changed, 0.2); // and the sun's move did change the frame
}

TEST(Ibl, TheGpuPrefilteredChainIsTheCpuReference) {
    gpu::EglContext context;
    // A map with a hot band and a gradient: every level has structure.
    const auto e = environmentOf(128, 64, [](int x, int y) {
        return glm::vec3(y < 12 && x > 30 && x < 50 ? 500.0f : 10.0f + float(x) * 0.1f,
                         5.0f + float(y), 20.0f);
    });
    EnvironmentPass::Params p;
    p.size = 32;
    p.levels = 6;
    p.samples = 128;
    EnvironmentPass pass(*e, p);
    pass.prefilter();
    const env::CubeMap src = env::equirectToCube(*e, 32);
    env::PrefilterParams cp;
    cp.size = 32;
    cp.levels = 6;
    cp.samples = 128;
    const std::vector<env::CubeMap> ref = env::prefilterGgx(src, cp);
    for (int level = 0; level < 6; ++level) {
        const int n = 32 >> level;
        double err = 0, sum = 0;
        for (int f = 0; f < 6; ++f) {
            std::vector<float> texels(std::size_t(n * n * 4));
            glGetTextureSubImage(pass.specular().id(), level, 0, 0, f, n, n, 1, GL_RGBA, GL_FLOAT,
                                 GLsizei(texels.size() * sizeof(float)), texels.data());
            for (int y = 0; y < n; ++y)
                for (int x = 0; x < n; ++x) {
                    const float* t = &texels[std::size_t((y * n + x) * 4)];
                    const glm::vec3 gpu(t[0], t[1], t[2]),
                        cpu = ref[std::size_t(level)].face(f).rgb(x, y);
                    err += glm::dot(gpu - cpu, gpu - cpu);
                    sum += glm::dot(cpu, cpu);
                }
        }
        // Both filter across face edges, but differ at the corners and in how the source's
        // MIPs are made (the CPU weights by solid angle): measured 0.03% at level 0,
        // 0.4-1.6% at levels 1-3, 3-5% on the 2x2 and 1x1 faces of the last two.
        std::printf("level %d: relative RMS GPU vs CPU %.4f\n", level, std::sqrt(err / sum));
        EXPECT_LT(std::sqrt(err / sum), level < 4 ? 0.025 : 0.08) << "level " << level;
    }
    // The irradiance SH is the CPU's projection of the same map.
    const env::Sh9 sh = env::projectSh9(*e);
    for (int i = 0; i < 9; ++i)
        EXPECT_NEAR(glm::distance(pass.sh9().radiance[std::size_t(i)], sh.radiance[std::size_t(i)]),
                    0.0f, 1e-3f);
}

TEST(Ibl, TheBackgroundIsTheEnvironmentTurnedByItsRotation) {
    gpu::EglContext context;
    // Bright around +X only: a camera looking along -Z sees 1 cd/m²; turned by +90° about
    // +Y (right-handed, +X goes to -Z) the bright cap is in front of it.
    const auto e = environmentOf(64, 32, [](int x, int y) {
        return glm::vec3(env::equirectTexelDirection(x, y, 64, 32).x > 0.5f ? 1000.0f : 1.0f);
    });
    RenderScene s;
    s.name = "empty";
    s.objects.push_back(
        {makeQuad({-1, -50, -1}, {2, 0, 0}, {0, 0, 2}), Material{}, glm::mat4(1.0f)});
    EnvironmentLight env;
    env.radiance = e;
    Camera c;
    c.eye = {0, 0, 0};
    c.target = {0, 0, -1};
    c.fovYDegrees = 30;
    c.width = c.height = 16;
    s.camera = c;
    for (const float rotation : {0.0f, 90.0f}) {
        env.rotationDegrees = rotation;
        s.environment = env;
        const Image hdr = renderHdr(s);
        const float centre = luminance(hdr.rgb(8, 8));
        if (rotation == 0)
            EXPECT_NEAR(centre, 1.0f, 0.05f);
        else
            EXPECT_NEAR(centre, 1000.0f, 20.0f);
    }
}

} // namespace
