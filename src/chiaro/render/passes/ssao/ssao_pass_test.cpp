// Screen-space AO against the ray-traced reference on analytic scenes, the machinery
// (bilateral blur, guard band, half resolution, temporal), the CPU execution of the shared
// estimators, and bad input.
#include "chiaro/ao/screen_ao.h"
#include "chiaro/core/error.h"
#include "chiaro/gpu/context.h"
#include "chiaro/gpu/transfer.h"
#include "chiaro/render/ao_frame.h"
#include "chiaro/render/passes/ssao/ssao_cpu.h"
#include "chiaro/render/test_scenes.h"
#include "chiaro/scene/procedural.h"

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <glm/trigonometric.hpp>
#include <gtest/gtest.h>
#include <span>

using namespace chiaro;
using namespace chiaro::render;

namespace {

RenderScene sceneOf(std::vector<Mesh> meshes) {
    RenderScene s;
    s.name = "test";
    for (auto& m : meshes) s.objects.push_back({std::move(m), Material{}, glm::mat4(1.0f)});
    return s;
}

// A unit sphere resting on the floor at the origin.
RenderScene sphereOnPlane() {
    return sceneOf(
        {makeQuad({-6, 0, 6}, {12, 0, 0}, {0, 0, -12}, 8), makeSphere({0, 1, 0}, 1, 96)});
}

Camera camera(glm::vec3 eye, glm::vec3 target, int w = 160, int h = 120) {
    Camera c;
    c.eye = eye;
    c.target = target;
    c.width = w;
    c.height = h;
    c.fovYDegrees = 50;
    return c;
}

// Pixel (row 0 at the top) where a world point projects.
glm::ivec2 pixelOf(const Camera& c, glm::vec3 p) {
    return glm::ivec2(glm::floor(c.project(p)));
}

float patchMean(const Image& img, glm::ivec2 p, int r = 2) {
    double s = 0;
    int n = 0;
    for (int y = p.y - r; y <= p.y + r; ++y)
        for (int x = p.x - r; x <= p.x + r; ++x) {
            s += img.at(x, y);
            ++n;
        }
    return float(s / n);
}

ScreenAo reference(const RenderScene& scene, const Camera& c, float radius, int samples = 512) {
    const Mesh mesh = scene.worldMesh();
    EmbreeDevice device;
    EmbreeScene rt(device, mesh);
    AoParams p;
    p.samples = samples;
    p.maxDistance = radius;
    return renderScreenAo(rt, mesh, c, p);
}

SsaoParams methodParams(SsaoMethod m, float radius) {
    SsaoParams p;
    p.method = m;
    p.radius = radius;
    p.iterations = 8; // converged: compare the estimator, not one noise pattern
    return p;
}

constexpr SsaoMethod kMethods[4] = {SsaoMethod::Crytek, SsaoMethod::Hemisphere, SsaoMethod::Hbao,
                                    SsaoMethod::Gtao};

// GTAO with many steps and a hard distance cut-off estimates exactly the reference's
// integral: what is left is screen-space visibility and sampling.
SsaoParams convergedGtao(float radius) {
    SsaoParams p = methodParams(SsaoMethod::Gtao, radius);
    p.gtao.slices = 8;
    p.gtao.steps = 16;
    p.gtao.falloff = 0.01f;
    p.blur = false;
    return p;
}

struct Probe {
    glm::vec3 point;
    const char* what;
};

// Compares 5×5 patch means of `ao` and the reference at the probes.
void expectNear(const Image& ao, const ScreenAo& gt, const Camera& c, std::span<const Probe> probes,
                float tolerance, const char* method) {
    for (const Probe& pr : probes) {
        const glm::ivec2 px = pixelOf(c, pr.point);
        EXPECT_NEAR(patchMean(ao, px), patchMean(gt.ao, px), tolerance)
            << method << " at " << pr.what << " (pixel " << px.x << "," << px.y << ")";
    }
}

// Tolerances (5×5 patch means, High preset, 8 noise patterns averaged): measured errors
// were crytek 0.34, hemisphere 0.16, hbao 0.14, gtao 0.11; all methods over-estimate
// accessibility near the crease because a few samples miss the highest horizon.
constexpr float kTolerance[4] = {0.40f, 0.20f, 0.20f, 0.13f};

const Probe kWallProbes[] = {
    {{0, 0, 0.05f}, "floor 0.05 from the wall"}, {{0, 0, 0.15f}, "floor 0.15 from the wall"},
    {{0, 0, 0.3f}, "floor 0.3 from the wall"},   {{0, 0, 0.8f}, "floor beyond R"},
    {{0, 0.1f, 0}, "wall 0.1 above the floor"},  {{0, 0.3f, 0}, "wall 0.3 above the floor"}};
const Probe kSphereProbes[] = {{{0, 0, 1.05f}, "floor in front of the contact"},
                               {{0, 0, 1.3f}, "floor 0.3 in front"},
                               {{1.2f, 0, 0.3f}, "floor beside the sphere"},
                               {{0, 1, 1}, "sphere's front"}};
const Probe kContactProbe[] = {{{0, 0.2f, 0.6f}, "sphere 0.2 above the floor"}};

} // namespace

TEST(Ssao, EveryMethodIsNearTheRayTracedReferenceAtAWallAndASphere) {
    gpu::EglContext context;
    const float R = 0.5f;
    const RenderScene wall = test_scenes::floorMeetingWall(), sphere = sphereOnPlane();
    const Camera cw = camera({0.3f, 1.6f, 2.6f}, {0, 0.35f, 0});
    const Camera cs = camera({0, 2.2f, 4.2f}, {0, 0.6f, 0});
    const ScreenAo gtWall = reference(wall, cw, R), gtSphere = reference(sphere, cs, R);
    AoFrame fw(wall), fs(sphere);
    fw.renderGBuffer(cw);
    fs.renderGBuffer(cs);
    for (int i = 0; i < 4; ++i) {
        const SsaoParams p = methodParams(kMethods[i], R);
        ScreenSpaceAoPass pass(cw.width, cw.height, p);
        expectNear(fw.runAo(pass), gtWall, cw, kWallProbes, kTolerance[i],
                   ssaoMethodName(kMethods[i]));
        expectNear(fs.runAo(pass), gtSphere, cs, kSphereProbes, kTolerance[i],
                   ssaoMethodName(kMethods[i]));
    }
    // GTAO with enough steps: within 0.03 everywhere, the contact shadow under the sphere
    // (reference 0.375; every method at its High preset reads 0.6-0.98 there) included.
    ScreenSpaceAoPass gtao(cw.width, cw.height, convergedGtao(R));
    expectNear(fw.runAo(gtao), gtWall, cw, kWallProbes, 0.03f, "converged gtao");
    const Image contact = fs.runAo(gtao);
    expectNear(contact, gtSphere, cs, kSphereProbes, 0.03f, "converged gtao");
    expectNear(contact, gtSphere, cs, kContactProbe, 0.03f, "converged gtao");
    EXPECT_LT(patchMean(gtSphere.ao, pixelOf(cs, kContactProbe[0].point)), 0.45f); // it is dark
}

// The whole floor out to its horizon, seen from two heights: no self-occlusion from depth
// precision or from the pixel snapping of the samples (which, before the tangent-plane test
// of the three normal-aware estimators, put a slanted open floor at 0.97 on average and as
// low as 0.76).
TEST(Ssao, FlatFloorIsOpenForNormalAwareMethodsAndCrytekHasItsKnownBias) {
    gpu::EglContext context;
    const RenderScene floor = sceneOf({makeQuad({-50, 0, 50}, {100, 0, 0}, {0, 0, -100}, 4)});
    for (const Camera& c :
         {camera({0, 1.0f, 4}, {0, 0, -6}), camera({0, 1.6f, 4}, {0, 0.6f, -2})}) {
        AoFrame frame(floor);
        frame.renderGBuffer(c);
        const Image depth = frame.readCropped(*frame.gbuffer().viewDepth);
        auto stats = [&](const Image& ao, double& mean, float& lo) {
            double s = 0;
            lo = 1;
            int n = 0;
            for (int y = 0; y < c.height; ++y)
                for (int x = 0; x < c.width; ++x) {
                    if (depth.at(x, y) <= 0) continue; // the sky
                    s += ao.at(x, y);
                    lo = std::min(lo, ao.at(x, y));
                    ++n;
                }
            ASSERT_GT(n, c.width * c.height / 3);
            mean = s / n;
        };
        for (SsaoMethod m : {SsaoMethod::Hemisphere, SsaoMethod::Hbao, SsaoMethod::Gtao}) {
            SsaoParams p = methodParams(m, 0.5f);
            p.iterations = 1;
            ScreenSpaceAoPass pass(c.width, c.height, p);
            double mean;
            float lo;
            stats(frame.runAo(pass), mean, lo);
            EXPECT_GT(mean, 0.998) << ssaoMethodName(m);
            EXPECT_GT(lo, 0.995f) << ssaoMethodName(m);
        }
        // Crytek's sphere is half under the floor: the raw estimate is about 1/2 (a little
        // more, as A(dz) < 1), which min(1, 2 A) maps to 1.
        SsaoParams raw = methodParams(SsaoMethod::Crytek, 0.5f);
        raw.crytek.normalise = false;
        ScreenSpaceAoPass rawPass(c.width, c.height, raw);
        double mean;
        float lo;
        stats(frame.runAo(rawPass), mean, lo);
        EXPECT_GT(mean, 0.45);
        EXPECT_LT(mean, 0.75);
        ScreenSpaceAoPass normalised(c.width, c.height, methodParams(SsaoMethod::Crytek, 0.5f));
        stats(frame.runAo(normalised), mean, lo);
        EXPECT_GT(mean, 0.97);
    }
}

TEST(Ssao, BilateralBlurDoesNotCrossADepthStep) {
    gpu::EglContext context;
    const int W = 64, H = 16;
    // Left half: a near plane (depth 2) with AO 0; right: a far plane (depth 3) with AO 1;
    // plus a checkerboard of ±0.2 noise on the far plane that the blur must smooth.
    Image ao(W, H, 3), depth(W, H, 3);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const bool near = x < W / 2;
            const float noise = ((x + y) & 1) ? 0.2f : -0.2f;
            ao.setRgb(x, y, glm::vec3(near ? 0.0f : 0.8f + noise));
            depth.setRgb(x, y, glm::vec3(near ? 2.0f : 3.0f));
        }
    const gpu::Texture2D aoTex = gpu::uploadImage(ao), depthTex = gpu::uploadImage(depth);
    const gpu::Texture2D tmp(GL_R16F, W, H), out(GL_R16F, W, H);
    BilateralBlurPass blur;
    blur.run(aoTex, depthTex, tmp, out, 4, 0.05f);
    const std::vector<float> v = gpu::readFloats(out, GL_RED, 1);
    for (int y = 0; y < H; ++y) {
        EXPECT_NEAR(v[std::size_t(y * W + W / 2 - 1)], 0.0f, 1e-3f) << "near side, row " << y;
        // The far side next to the step keeps its mean (0.8) and loses the noise.
        EXPECT_NEAR(v[std::size_t(y * W + W / 2)], 0.8f, 0.05f) << "far side, row " << y;
        EXPECT_NEAR(v[std::size_t(y * W + W - 8)], 0.8f, 0.05f) << "far side, row " << y;
    }
}

// The GPU estimate pass and the same shared estimator run on the CPU on the pass's inputs
// read back: equal up to R16F storage (2^-11 relative) for nearly every pixel; a few may
// differ where a sample position rounds to another texel.
TEST(Ssao, CpuExecutionOfTheSharedEstimatorsEqualsTheGpu) {
    gpu::EglContext context;
    const RenderScene scene = sphereOnPlane();
    const Camera c = camera({0.4f, 2.2f, 4.2f}, {0, 0.6f, 0}, 96, 72);
    AoFrame frame(scene);
    frame.renderGBuffer(c);
    struct Variant {
        SsaoMethod method;
        SsaoNoise noise;
        bool halo;
    };
    const Variant variants[] = {{SsaoMethod::Crytek, SsaoNoise::Tile4x4, false},
                                {SsaoMethod::Crytek, SsaoNoise::BlueNoise, true},
                                {SsaoMethod::Hemisphere, SsaoNoise::InterleavedGradient, false},
                                {SsaoMethod::Hbao, SsaoNoise::BlueNoise, false},
                                {SsaoMethod::Gtao, SsaoNoise::Tile4x4, false},
                                {SsaoMethod::Gtao, SsaoNoise::InterleavedGradient, false}};
    for (const Variant& var : variants) {
        SsaoParams p = methodParams(var.method, 1.0f);
        p.iterations = 2;
        p.noise = var.noise;
        p.haloFix = var.halo;
        ScreenSpaceAoPass pass(c.width, c.height, p);
        frame.runAo(pass);
        const std::vector<float> gpuAo = gpu::readFloats(pass.rawAo(), GL_RED, 1);
        const std::vector<glm::vec4> cpu =
            estimateSsaoOnCpu(readSsaoInputs(pass, frame.gbuffer()), p, frame.projection());
        std::size_t off = 0, occluded = 0;
        double worst = 0;
        for (std::size_t i = 0; i < gpuAo.size(); ++i) {
            const double d = std::abs(double(gpuAo[i]) - double(cpu[i].x));
            worst = std::max(worst, d);
            off += d > 2e-3;
            occluded += cpu[i].x < 0.98f;
        }
        EXPECT_LE(off, gpuAo.size() / 200) << ssaoMethodName(var.method) << " worst " << worst;
        EXPECT_GT(occluded, gpuAo.size() / 50) << "the view must contain occlusion";
    }
}

TEST(Ssao, GuardBandCameraKeepsThePixelsAndWidensTheView) {
    const Camera c = camera({1, 2, 3}, {0, 0, 0}, 160, 90);
    const Camera g = guardBandCamera(c, 16);
    EXPECT_EQ(g.width, 192);
    EXPECT_EQ(g.height, 122);
    for (glm::vec2 p : {glm::vec2(0.5f), glm::vec2(159.5f, 89.5f), glm::vec2(80, 45)}) {
        const Ray a = c.primaryRay(p.x, p.y), b = g.primaryRay(p.x + 16, p.y + 16);
        EXPECT_LT(glm::length(a.direction - b.direction), 1e-5f);
    }
}

// The guard band's purpose: at the screen edge the samples leave the image and clamp to
// the edge texel. With 32 extra pixels per side the edge strip's error drops by half.
TEST(Ssao, GuardBandHalvesTheErrorAtTheScreenEdge) {
    gpu::EglContext context;
    const float R = 0.5f;
    const RenderScene wall = test_scenes::floorMeetingWall();
    // Looking down at 65°: the top edge of the image is the floor 0.05 in front of the wall,
    // so the wall that shadows the top rows is outside the image (inside the guard band).
    const Camera c = camera({0.0f, 1.5f, 1.84f}, {0, 0.594f, 1.417f});
    const ScreenAo gt = reference(wall, c, R, 256);
    AoFrame frame(wall);
    auto edgeRmse = [&](const Image& ao) {
        double s = 0;
        int n = 0;
        for (int y = 0; y < c.height; ++y)
            for (int x = 0; x < c.width; ++x) {
                if (x >= 12 && x < c.width - 12 && y >= 12 && y < c.height - 12) continue;
                const double d = ao.at(x, y) - gt.ao.at(x, y);
                s += d * d;
                ++n;
            }
        return std::sqrt(s / n);
    };
    SsaoParams p = convergedGtao(R);
    frame.renderGBuffer(c, 0);
    ScreenSpaceAoPass plain(c.width, c.height, p);
    const double without = edgeRmse(frame.runAo(plain));
    frame.renderGBuffer(c, 32);
    ScreenSpaceAoPass banded(c.width + 64, c.height + 64, p);
    const double with = edgeRmse(frame.runAo(banded));
    EXPECT_LT(with, 0.5 * without) << "edge RMSE " << without << " -> " << with;
}

TEST(Ssao, HalfResolutionAndTemporalAccumulationStayCloseToFullResolution) {
    gpu::EglContext context;
    const float R = 0.5f;
    const RenderScene scene = sphereOnPlane();
    const Camera c = camera({0.3f, 2.2f, 4.2f}, {0, 0.6f, 0});
    AoFrame frame(scene);
    frame.renderGBuffer(c);
    SsaoParams full = methodParams(SsaoMethod::Gtao, R);
    full.iterations = 16;
    full.blur = false;
    ScreenSpaceAoPass fullPass(c.width, c.height, full);
    const Image converged = frame.runAo(fullPass);
    auto rms = [&](const Image& a) {
        double s = 0;
        for (int y = 0; y < c.height; ++y)
            for (int x = 0; x < c.width; ++x) s += std::pow(a.at(x, y) - converged.at(x, y), 2.0);
        return std::sqrt(s / double(c.width * c.height));
    };
    SsaoParams half = full;
    half.halfResolution = true;
    ScreenSpaceAoPass halfPass(c.width, c.height, half);
    EXPECT_LT(rms(frame.runAo(halfPass)), 0.03);

    SsaoParams temporal = full;
    temporal.iterations = 1;
    temporal.temporal = true;
    ScreenSpaceAoPass temporalPass(c.width, c.height, temporal);
    const double single = rms(frame.runAo(temporalPass, true));
    Image last;
    for (int f = 1; f < 16; ++f) last = frame.runAo(temporalPass, false);
    EXPECT_LT(rms(last), 0.5 * single) << "one frame " << single;
}

TEST(Ssao, BadInputIsRefusedOrClampedAndEmptyViewsAreOpen) {
    SsaoParams p;
    p.radius = 0;
    EXPECT_THROW(p.validate(), UsageError);
    p.radius = -1;
    EXPECT_THROW(p.validate(), UsageError);
    p.radius = std::nanf("");
    EXPECT_THROW(p.validate(), UsageError);
    p = SsaoParams();
    p.gtao.slices = 100000;
    p.crytek.samples = 0;
    const auto warnings = p.clampCounts();
    EXPECT_EQ(warnings.size(), 2u);
    EXPECT_EQ(p.gtao.slices, 64);
    EXPECT_EQ(p.crytek.samples, 1);
    EXPECT_THROW(parseSsaoMethod("ssdo"), UsageError);

    gpu::EglContext context;
    const RenderScene scene = sphereOnPlane();
    AoFrame frame(scene);
    for (SsaoMethod m : kMethods) {
        // Looking away from everything: AO 1, no NaN.
        const Camera away = camera({0, 3, 0}, {0, 10, 0.1f}, 32, 24);
        frame.renderGBuffer(away);
        ScreenSpaceAoPass pass(32, 24, methodParams(m, 0.5f));
        const Image sky = frame.runAo(pass);
        for (std::size_t i = 0; i < sky.pixelCount(); ++i) EXPECT_EQ(sky.data()[i], 1.0f);
        // Inside the sphere: finite, within [0, 1].
        frame.renderGBuffer(camera({0, 1, 0}, {0, 1, -1}, 32, 24));
        const Image inside = frame.runAo(pass);
        for (std::size_t i = 0; i < inside.pixelCount(); ++i) {
            EXPECT_TRUE(std::isfinite(inside.data()[i]));
            EXPECT_GE(inside.data()[i], 0.0f);
            EXPECT_LE(inside.data()[i], 1.0f);
        }
    }
}

// GTAO's bent normal (the cosine-weighted mean open direction, from the same horizons) on
// the floor in front of the wall: it leans away from the wall as the ray-traced one does
// (32.5° at the wall's foot for unbounded rays; less farther out and with R).
TEST(Ssao, GtaoBentNormalLeansAwayFromTheWallAsTheReference) {
    gpu::EglContext context;
    const float R = 0.5f;
    const RenderScene wall = test_scenes::floorMeetingWall();
    const Camera c = camera({0.3f, 1.6f, 2.6f}, {0, 0.35f, 0});
    const Mesh mesh = wall.worldMesh();
    EmbreeDevice device;
    EmbreeScene rt(device, mesh);
    AoParams ap;
    ap.samples = 1024;
    ap.maxDistance = R;
    const ScreenAo gt = renderScreenAo(rt, mesh, c, ap, true);
    AoFrame frame(wall);
    frame.renderGBuffer(c);
    SsaoParams p = convergedGtao(R);
    ScreenSpaceAoPass pass(c.width, c.height, p);
    frame.runAo(pass);
    const std::vector<float> bent = gpu::readFloats(pass.bentNormals(), GL_RGBA, 4);
    const glm::mat3 toView(c.view());
    for (float x : {0.05f, 0.15f, 0.3f}) {
        const glm::ivec2 px = pixelOf(c, {0, 0, x});
        const std::size_t i = std::size_t(c.height - 1 - px.y) * std::size_t(c.width) + px.x;
        const glm::vec3 b =
            glm::normalize(glm::vec3(bent[4 * i], bent[4 * i + 1], bent[4 * i + 2]));
        const glm::vec3 ref = glm::normalize(gt.bent.rgb(px.x, px.y));
        const glm::vec3 n = toView * glm::vec3(0, 1, 0);
        const float lean = glm::degrees(std::acos(std::clamp(glm::dot(b, n), -1.0f, 1.0f)));
        const float refLean = glm::degrees(std::acos(std::clamp(glm::dot(ref, n), -1.0f, 1.0f)));
        const float apart = glm::degrees(std::acos(std::clamp(glm::dot(b, ref), -1.0f, 1.0f)));
        EXPECT_GT(refLean, 3.0f) << x;                   // there is a lean to find
        EXPECT_NEAR(lean, refLean, 2.0f) << "x = " << x; // measured: 0.4, 0.9, 1.6
        EXPECT_LT(apart, 2.5f) << "x = " << x;
        // Away from the wall (+z), not towards it.
        EXPECT_GT(glm::dot(b, toView * glm::vec3(0, 0, 1)), 0.0f) << x;
    }
}

// The bent normals' blur (blurBentNormals: the AO's bilateral filter on four channels):
// one noisy frame's bent normals on the floor before the wall become smooth and keep the
// converged lean.
TEST(Ssao, BlurredBentNormalsAreSmoothAndKeepTheirLean) {
    gpu::EglContext context;
    const RenderScene wall = test_scenes::floorMeetingWall();
    const Camera c = camera({0.3f, 1.6f, 2.6f}, {0, 0.35f, 0});
    AoFrame frame(wall);
    frame.renderGBuffer(c);
    auto bentOf = [&](const SsaoParams& p) {
        ScreenSpaceAoPass pass(c.width, c.height, p);
        frame.runAo(pass);
        const std::vector<float> v = gpu::readFloats(pass.bentNormals(), GL_RGBA, 4);
        std::vector<glm::vec3> out(v.size() / 4);
        for (std::size_t i = 0; i < out.size(); ++i)
            out[i] = glm::normalize(glm::vec3(v[4 * i], v[4 * i + 1], v[4 * i + 2]));
        return out;
    };
    SsaoParams noisy = methodParams(SsaoMethod::Gtao, 0.5f);
    noisy.iterations = 1;
    SsaoParams smooth = noisy;
    smooth.blurBentNormals = true;
    const auto raw = bentOf(noisy), blurred = bentOf(smooth),
               converged = bentOf(convergedGtao(0.5f));
    auto index = [&](glm::ivec2 px) {
        return std::size_t(c.height - 1 - px.y) * std::size_t(c.width) + std::size_t(px.x);
    };
    // Neighbour-to-neighbour angle over the floor in front of the wall.
    auto roughness = [&](const std::vector<glm::vec3>& b) {
        double sum = 0;
        int n = 0;
        for (float z = 0.02f; z < 0.4f; z += 0.02f)
            for (float x = -0.5f; x <= 0.5f; x += 0.1f) {
                const std::size_t i = index(pixelOf(c, {x, 0, z}));
                sum += std::acos(std::clamp(glm::dot(b[i], b[i + 1]), -1.0f, 1.0f));
                ++n;
            }
        return glm::degrees(sum / n);
    };
    const double before = roughness(raw), after = roughness(blurred);
    EXPECT_GT(before, 1.0); // there is noise to remove
    EXPECT_LT(after, 0.5 * before) << before;
    for (float z : {0.05f, 0.15f}) {
        glm::vec3 mean(0.0f), ref(0.0f);
        const glm::ivec2 centre = pixelOf(c, {0, 0, z});
        for (int dy = -2; dy <= 2; ++dy)
            for (int dx = -2; dx <= 2; ++dx) {
                mean += blurred[index(centre + glm::ivec2(dx, dy))];
                ref += converged[index(centre + glm::ivec2(dx, dy))];
            }
        const float apart = glm::degrees(std::acos(
            std::clamp(glm::dot(glm::normalize(mean), glm::normalize(ref)), -1.0f, 1.0f)));
        EXPECT_LT(apart, 3.0f) << "z = " << z;
    }
    // Half resolution at an odd size: the half-size bent normals are blurred with the depth
    // chain's level 1, a texel narrower; still finite everywhere.
    const Camera odd = camera({0.3f, 1.6f, 2.6f}, {0, 0.35f, 0}, 161, 121);
    AoFrame oddFrame(wall);
    oddFrame.renderGBuffer(odd);
    SsaoParams half = smooth;
    half.halfResolution = true;
    ScreenSpaceAoPass pass(odd.width, odd.height, half);
    oddFrame.runAo(pass);
    ASSERT_EQ(pass.bentNormals().width(), 81);
    for (float v : gpu::readFloats(pass.bentNormals(), GL_RGBA, 4)) ASSERT_TRUE(std::isfinite(v));
}

// The estimate's parameter block is uploaded as the bytes of SsaoEstimateBlock: every
// member's std140 offset, as the driver reports it, must be the C++ offset.
TEST(Ssao, EstimateParameterBlockLayoutMatchesItsCppMirror) {
    gpu::EglContext context;
    const ScreenSpaceAoPass pass(16, 16, SsaoParams{});
#define CHIARO_EXPECT_OFFSET(glslName, member)                                                     \
    EXPECT_EQ(pass.estimateProgram().blockMemberOffset(glslName),                                  \
              int(offsetof(SsaoEstimateBlock, member)))                                            \
        << glslName
    CHIARO_EXPECT_OFFSET("uSettings.radius", settings.radius);
    CHIARO_EXPECT_OFFSET("uSettings.samples", settings.samples);
    CHIARO_EXPECT_OFFSET("uSettings.steps", settings.steps);
    CHIARO_EXPECT_OFFSET("uSettings.bias", settings.bias);
    CHIARO_EXPECT_OFFSET("uSettings.falloff", settings.falloff);
    CHIARO_EXPECT_OFFSET("uSettings.thickness", settings.thickness);
    CHIARO_EXPECT_OFFSET("uSettings.normalise", settings.normalise);
    CHIARO_EXPECT_OFFSET("uSettings.halo", settings.halo);
    CHIARO_EXPECT_OFFSET("uSettings.depthMips", settings.depthMips);
    CHIARO_EXPECT_OFFSET("uSettings.maxPixelRadius", settings.maxPixelRadius);
    CHIARO_EXPECT_OFFSET("uCamera.size", camera.size);
    CHIARO_EXPECT_OFFSET("uCamera.ndcToView", camera.ndcToView);
    CHIARO_EXPECT_OFFSET("uFrameParams.backgroundDepth", frame.backgroundDepth);
    CHIARO_EXPECT_OFFSET("uFrameParams.scale", frame.scale);
    CHIARO_EXPECT_OFFSET("uFrameParams.noiseKind", frame.noiseKind);
    CHIARO_EXPECT_OFFSET("uFrameParams.frame", frame.frame);
    CHIARO_EXPECT_OFFSET("uFrameParams.iterations", frame.iterations);
    CHIARO_EXPECT_OFFSET("uFrameParams.writeBent", frame.writeBent);
#undef CHIARO_EXPECT_OFFSET
}
