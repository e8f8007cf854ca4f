// Direct volume rendering against closed forms and its CPU reference: a homogeneous slab's
// transmittance exp(−σ L) at any step (the opacity correction), the GPU march = the CPU's
// (with one- and two-dimensional transfer functions), a gradient opacity's selection of a
// ramp by its gradient, the march stopped by geometry inside the volume, and the volume in cd/m²
// through the renderer (background × T + scattered).
#include "chiaro/env/sky.h"
#include "chiaro/gpu/context.h"
#include "chiaro/gpu/transfer.h"
#include "chiaro/render/passes/volume/volume_pass.h"
#include "chiaro/render/renderer.h"
#include "chiaro/render/test_scenes.h"
#include "chiaro/scene/procedural.h"
#include "chiaro/volume/dvr_reference.h"

#include <cmath>
#include <cstddef>
#include <functional>
#include <gtest/gtest.h>
#include <memory>

using namespace chiaro;
using namespace chiaro::render;

namespace {

/// n³ samples of `value` over [−h, h]³ (spacing 2h/(n−1)); the transfer function of one
/// albedo and opacity `alpha` per unit length everywhere.
std::shared_ptr<VolumeScene> slab(int n, float h, float alpha, glm::vec3 albedo,
                                  const std::function<float(glm::vec3)>& field = {}) {
    auto s = std::make_shared<VolumeScene>();
    Volume& v = s->volume;
    v.size = glm::ivec3(n);
    const double step = 2.0 * h / (n - 1);
    v.toWorld.axes = glm::dmat3(step);
    v.toWorld.origin = glm::dvec3(-h);
    v.values.resize(v.voxelCount());
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
                v.values[v.index(i, j, k)] =
                    field ? field(glm::vec3(v.toWorld.apply({i, j, k}))) : 1.0f;
    s->transfer.points = {{0.0f, albedo, alpha}, {2.0f, albedo, alpha}};
    return s;
}

/// The light volume's (T_sun, LAO) samples, x fastest.
std::vector<glm::vec2> readLight(const gpu::Texture3D& t) {
    std::vector<glm::vec2> out(std::size_t(t.width()) * t.height() * t.depth());
    glGetTextureImage(t.id(), 0, GL_RG, GL_FLOAT, GLsizei(out.size() * sizeof(glm::vec2)),
                      out.data());
    return out;
}

Camera frontCamera(int w, int h, float distance) {
    Camera c;
    c.eye = {0, 0, distance};
    c.target = {0, 0, 0};
    c.fovYDegrees = 30;
    c.width = w;
    c.height = h;
    return c;
}

/// The worst relative error of the transmittance `t` (RGBA of the pass' result) against
/// `expected(chord)` over the pixels whose ray from the camera on the z axis crosses the
/// slab [−h, h]³ through its front and back faces and stays within `margin`·h of the axis in
/// x (0.95 in y): the chord is 2h / |d.z|. `checked` counts them.
double worstChordError(const std::vector<float>& t, const glsl::VolumeParams& p, const Camera& cam,
                       float h, float margin, const std::function<double(double)>& expected,
                       int& checked) {
    double worst = 0;
    checked = 0;
    for (int y = 0; y < cam.height; ++y)
        for (int x = 0; x < cam.width; ++x) {
            const glm::vec2 ndc =
                (glm::vec2(x, y) + 0.5f) / glm::vec2(cam.width, cam.height) * 2.0f - 1.0f;
            const glm::vec3 d = glm::normalize(
                glm::vec3(ndc * glm::vec2(p.invProjection[0][0], p.invProjection[1][1]), -1.0f));
            // The ray from (0, 0, eye) leaves the back face at eye + h over |d.z|.
            const float far = (cam.eye.z + h) / -d.z;
            if (std::abs(d.x * far) > margin * h || std::abs(d.y * far) > 0.95f * h) continue;
            const double want = expected(2.0 * h / -d.z);
            const double got = t[std::size_t(y * cam.width + x) * 4 + 3];
            worst = std::max(worst, std::abs(got / want - 1));
            ++checked;
        }
    return worst;
}

/// A scene of `vs` lit by a sun and a sky, for the GPU = CPU comparisons.
RenderScene litScene(const std::shared_ptr<VolumeScene>& vs) {
    RenderScene scene;
    scene.name = "blob";
    scene.ambient = glm::vec3(300.0f);
    Light sun;
    sun.type = Light::Type::Directional;
    sun.direction = glm::normalize(glm::vec3(-1, -2, -1));
    sun.intensity = 50000;
    scene.lights.push_back(sun);
    scene.volume = vs;
    return scene;
}

/// A Gaussian blob with a gradient: 2 exp(−2|p|²) + 0.3 x over [−1, 1]³ at 24³.
std::shared_ptr<VolumeScene> blob() {
    auto vs = slab(24, 1.0f, 0.0f, glm::vec3(0.0f), [](glm::vec3 p) {
        return 2.0f * std::exp(-2.0f * glm::dot(p, p)) + 0.3f * p.x;
    });
    vs->transfer.points = {{0.0f, glm::vec3(0.2f, 0.4f, 0.9f), 0.0f},
                           {0.8f, glm::vec3(0.9f, 0.5f, 0.2f), 0.3f},
                           {2.0f, glm::vec3(1.0f), 0.6f}};
    vs->settings.step = 0.07f;
    return vs;
}

/// Renders `scene` and compares the GPU's march with dvrReference() of the same block and
/// tables: prints and checks the worst differences (T absolute, L relative to the brightest
/// pixel) and that the blob is bright and absorbs.
void expectGpuEqualsCpu(const RenderScene& scene, const std::string& label) {
    const Camera cam = frontCamera(48, 40, 5.0f);
    RenderOptions o = test_scenes::measuredFrame(cam.width, cam.height);
    o.shadows.enabled = false;
    Renderer r(scene, o);
    r.render(cam, 0, true);
    const std::vector<float> gpu = gpu::readFloats(r.volume()->result(), GL_RGBA, 4);
    const auto cpu = dvrReference(scene.volume->volume, r.volume()->transferTable(),
                                  r.volume()->integralTable(), r.volume()->lastParams(), cam.width,
                                  cam.height, readLight(r.volume()->lightVolume()));
    double worstL = 0, worstT = 0, maxL = 0, minT = 1;
    for (std::size_t i = 0; i < cpu.size(); ++i) {
        maxL = std::max(maxL, double(cpu[i].y));
        minT = std::min(minT, double(cpu[i].w));
        worstT = std::max(worstT, double(std::abs(gpu[i * 4 + 3] - cpu[i].w)));
    }
    for (std::size_t i = 0; i < cpu.size(); ++i)
        for (int c = 0; c < 3; ++c)
            worstL = std::max(worstL, double(std::abs(gpu[i * 4 + c] - cpu[i][c])) / maxL);
    std::printf("GPU vs CPU march (%s): worst |dT| %.2e, worst |dL| %.2e of the brightest pixel "
                "(%.0f cd/m2), least T %.3f\n",
                label.c_str(), worstT, worstL, maxL, minT);
    EXPECT_GT(maxL, 10.0) << label;
    EXPECT_LT(minT, 0.5) << label;
    EXPECT_LT(worstT, 2e-3) << label;
    EXPECT_LT(worstL, 5e-3) << label;
}

} // namespace

TEST(VolumePass, HomogeneousSlabTransmitsExpMinusSigmaLAtAnyStep) {
    gpu::EglContext context;
    const float h = 1.0f, alpha = 0.1f; // σ = −ln 0.9 per unit: 0.21 through the 2-unit slab
    const float sigma = -std::log(1.0f - alpha);
    const Camera cam = frontCamera(64, 48, 6.0f);
    double worstOverall = 0;
    for (const float step : {0.05f, 0.13f, 0.5f, 0.9f, 3.0f})
        for (const int mode : {0, 1, 2}) { // sampled, jittered, pre-integrated
            auto vs = slab(17, h, alpha, glm::vec3(0.0f));
            vs->settings.step = step;
            vs->settings.jitter = mode == 1;
            vs->settings.preintegrate = mode == 2;
            vs->settings.shading = false;
            RenderScene scene;
            scene.name = "slab";
            scene.background = glm::vec3(1000.0f);
            scene.volume = vs;
            Renderer r(scene, test_scenes::measuredFrame(cam.width, cam.height));
            r.render(cam, 0, true);
            const std::vector<float> t = gpu::readFloats(r.volume()->result(), GL_RGBA, 4);
            int checked = 0;
            const double worst = worstChordError(
                t, r.volume()->lastParams(), cam, h, 0.95f,
                [&](double chord) { return std::exp(-sigma * chord); }, checked);
            EXPECT_GT(checked, 100);
            EXPECT_LT(worst, 0.01) << "step " << step << " mode " << mode;
            worstOverall = std::max(worstOverall, worst);
            // Through the renderer: the background times T (a black volume scatters nothing).
            const Image hdr = r.readHdr();
            const int cx = cam.width / 2, cy = cam.height / 2;
            const double T = t[std::size_t(cy * cam.width + cx) * 4 + 3];
            EXPECT_NEAR(hdr.at(cx, cam.height - 1 - cy, 1) / (1000.0 * T), 1.0, 0.01);
        }
    std::printf("slab: worst relative error of T against exp(-sigma L) over 5 steps: %.2e\n",
                worstOverall);
}

TEST(VolumePass, GpuMarchEqualsTheCpuReference) {
    gpu::EglContext context;
    // A lit, shaded blob through a two-colour transfer function.
    auto vs = blob();
    const RenderScene scene = litScene(vs);
    for (const int mode : {0, 1, 2}) { // sampled, sampled with jitter, pre-integrated
        vs->settings.jitter = mode == 1;
        vs->settings.preintegrate = mode == 2;
        expectGpuEqualsCpu(scene, mode == 0   ? "sampled"
                                  : mode == 1 ? "jittered"
                                              : "pre-integrated");
    }
}

TEST(VolumePass, TwoDimensionalTransferFunctionSelectsByGradient) {
    gpu::EglContext context;
    // v = 1 + a x: |∇v| = a everywhere (the central differences of a linear field are exact
    // away from the box's x faces). Gradient opacity 0 below |∇v| = 0.5, 1 above 0.6: a slab
    // of a = 0.25 vanishes, one of a = 0.8 absorbs as the one-dimensional function does,
    // exp(−σ 2h / |d.z|). Also placed at twice its size in the scene (worldScale 2, as the CLI
    // puts millimetres in metres): gradients and opacities stay per volume unit, so the same
    // slab vanishes or absorbs the same, σ/2 per scene unit over a chord twice as long.
    const float h = 1.0f, alpha = 0.1f, sigma = -std::log(1.0f - alpha);
    for (const float scale : {1.0f, 2.0f})
        for (const float a : {0.25f, 0.8f})
            for (const bool pre : {false, true}) {
                const Camera cam = frontCamera(64, 48, 6.0f * scale);
                auto vs = slab(17, h, alpha, glm::vec3(0.0f),
                               [a](glm::vec3 p) { return 1.0f + a * p.x; });
                vs->transfer.gradientOpacity = {{0.5f, 0.0f}, {0.6f, 1.0f}};
                vs->worldScale = scale;
                vs->settings.step = 0.1f * scale;
                vs->settings.preintegrate = pre;
                vs->settings.shading = false;
                RenderScene scene;
                scene.name = "ramp";
                scene.volume = vs;
                Renderer r(scene, test_scenes::measuredFrame(cam.width, cam.height));
                r.render(cam, 0, true);
                EXPECT_EQ(r.volume()->lastParams().transferRows, float(kGradientRows));
                // Two voxels (0.25) clear of the x faces, where the gradient's stencil is
                // clamped.
                int checked = 0;
                const double worst = worstChordError(
                    gpu::readFloats(r.volume()->result(), GL_RGBA, 4), r.volume()->lastParams(),
                    cam, h * scale, 0.7f,
                    [&](double chord) { return a < 0.5f ? 1.0 : std::exp(-sigma / scale * chord); },
                    checked);
                EXPECT_GT(checked, 100);
                EXPECT_LT(worst, 0.01)
                    << "scale " << scale << " a " << a << (pre ? " pre-integrated" : " sampled");
            }
}

TEST(VolumePass, TwoDimensionalGpuMarchEqualsTheCpuReference) {
    gpu::EglContext context;
    // The blob through a function of both value and |∇v|: a gradient opacity and a triangle
    // widget, lit, with the light volume (whose extinction reads the rows too).
    auto vs = blob();
    vs->transfer.gradientOpacity = {{0.0f, 0.2f}, {1.5f, 1.0f}};
    vs->transfer.widgets = {{.value = 1.2f,
                             .width = 0.8f,
                             .gradientLo = 0.5f,
                             .gradientHi = 2.5f,
                             .color = glm::vec3(0.9f, 0.1f, 0.1f),
                             .opacity = 0.5f}};
    const RenderScene scene = litScene(vs);
    for (const bool pre : {false, true}) {
        vs->settings.preintegrate = pre;
        expectGpuEqualsCpu(scene, pre ? "2-D, pre-integrated" : "2-D, sampled");
    }
}

TEST(VolumePass, MovingTheSunEqualsBuildingWithIt) {
    gpu::EglContext context;
    // A time-of-day step (Renderer::updateSky) turns the volume's sun too: its shadows in the
    // light volume are recomputed, and the march then gives what a renderer made for the new
    // sky gives.
    auto vs = blob();
    const auto skyScene = [&](float elevation) {
        env::SkyParams sp;
        sp.sunElevationDegrees = elevation;
        sp.sunAzimuthDegrees = 120;
        const env::SkyLighting sky = env::skyLighting(sp, 0, 64);
        RenderScene s = litScene(vs);
        s.lights = {sky.sun};
        s.environment = sky.environment;
        return s;
    };
    const Camera cam = frontCamera(48, 40, 5.0f);
    RenderOptions o = test_scenes::measuredFrame(cam.width, cam.height);
    o.shadows.enabled = false;
    o.environmentParams.size = 16;
    o.environmentParams.levels = 5;
    o.environmentParams.samples = 16;
    const RenderScene low = skyScene(10), high = skyScene(60);
    Renderer moved(low, o);
    moved.render(cam, 0, true);
    const std::vector<glm::vec2> before = readLight(moved.volume()->lightVolume());
    moved.updateSky(*high.environment, high.lights[0]);
    moved.render(cam, 0, true);
    Renderer fresh(high, o);
    fresh.render(cam, 0, true);
    const std::vector<glm::vec2> after = readLight(moved.volume()->lightVolume()),
                                 expected = readLight(fresh.volume()->lightVolume());
    ASSERT_EQ(after.size(), expected.size());
    double changed = 0, worstLight = 0;
    for (std::size_t i = 0; i < after.size(); ++i) {
        changed = std::max(changed, double(std::abs(before[i].x - expected[i].x)));
        worstLight = std::max(worstLight, double(std::abs(after[i].x - expected[i].x)));
    }
    EXPECT_GT(changed, 0.05) << "the sun's move must change the shadows";
    EXPECT_EQ(worstLight, 0.0);
    const std::vector<float> a = gpu::readFloats(moved.volume()->result(), GL_RGBA, 4),
                             b = gpu::readFloats(fresh.volume()->result(), GL_RGBA, 4);
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;
}

TEST(VolumePass, PreintegrationRemovesTheSlabsOfAThinPeak) {
    gpu::EglContext context;
    // v = |p|: a thin peak of the transfer function at v = 0.6 (0.012 wide) is a shell much
    // thinner than the coarse step: one sample a step hits or misses it by the ray's phase
    // (rings, slab artefacts); pre-integration crosses it on every segment.
    auto vs = slab(33, 1.0f, 0.0f, glm::vec3(1.0f), [](glm::vec3 p) { return glm::length(p); });
    vs->transfer.points = {{0.0f, glm::vec3(1.0f), 0.0f},
                           {0.594f, glm::vec3(1.0f), 0.0f},
                           {0.6f, glm::vec3(1.0f), 0.995f},
                           {0.606f, glm::vec3(1.0f), 0.0f},
                           {2.0f, glm::vec3(1.0f), 0.0f}};
    vs->settings.shading = false;
    vs->settings.transferEntries = 8192; // the peak over ~50 texels
    RenderScene scene;
    scene.name = "shell";
    scene.ambient = glm::vec3(100.0f);
    scene.volume = vs;
    const Camera cam = frontCamera(96, 96, 4.0f);
    const float coarse = 0.08f;
    const auto transmittance = [&](float step, bool pre, bool jitter) {
        vs->settings.step = step;
        vs->settings.preintegrate = pre;
        vs->settings.jitter = jitter;
        Renderer r(scene, test_scenes::measuredFrame(cam.width, cam.height));
        r.render(cam, 0, true);
        const std::vector<float> rgba = gpu::readFloats(r.volume()->result(), GL_RGBA, 4);
        std::vector<float> t;
        for (std::size_t i = 3; i < rgba.size(); i += 4) t.push_back(rgba[i]);
        return t;
    };
    const auto reference = transmittance(coarse / 16, true, false);
    const auto rmse = [&](const std::vector<float>& t) {
        double e = 0;
        for (std::size_t i = 0; i < t.size(); ++i) e += std::pow(double(t[i] - reference[i]), 2);
        return std::sqrt(e / double(t.size()));
    };
    const double sampled = rmse(transmittance(coarse, false, false));
    const double jittered = rmse(transmittance(coarse, false, true));
    const double pre = rmse(transmittance(coarse, true, false));
    const double fineSampled = rmse(transmittance(coarse / 16, false, false));
    std::printf("thin peak, step %.3f: RMSE of T against pre-integration at step/16: sampled "
                "%.4f, jittered %.4f, pre-integrated %.4f (sampled at step/16: %.4f)\n",
                coarse, sampled, jittered, pre, fineSampled);
    EXPECT_GT(sampled, 0.02); // the artefact is there to remove
    EXPECT_LT(pre, 0.2 * sampled);
    EXPECT_LT(pre, 0.5 * jittered);
}

TEST(VolumePass, EmptySpaceSkippingChangesNothingButTheWork) {
    gpu::EglContext context;
    // A ball of extinction in the middle of a transparent volume: most bricks are empty.
    auto vs =
        slab(64, 1.0f, 0.0f, glm::vec3(0.0f), [](glm::vec3 p) { return 1.0f - glm::length(p); });
    vs->transfer.points = {{-1.0f, glm::vec3(0.8f), 0.0f},
                           {0.55f, glm::vec3(0.8f), 0.0f},
                           {0.7f, glm::vec3(0.9f, 0.6f, 0.4f), 0.6f},
                           {1.0f, glm::vec3(1.0f), 0.9f}};
    RenderScene scene;
    scene.name = "ball";
    scene.ambient = glm::vec3(500.0f);
    Light sun;
    sun.type = Light::Type::Directional;
    sun.direction = glm::normalize(glm::vec3(1, -1, -1));
    sun.intensity = 40000;
    scene.lights.push_back(sun);
    scene.volume = vs;
    const Camera cam = frontCamera(64, 64, 5.0f);
    for (const bool pre : {false, true}) {
        std::vector<float> frames[2];
        float empty = 0;
        for (const int brick : {0, 8}) {
            vs->settings.brickSize = brick;
            vs->settings.preintegrate = pre;
            vs->settings.step = 0.01f;
            RenderOptions o = test_scenes::measuredFrame(cam.width, cam.height);
            o.shadows.enabled = false;
            Renderer r(scene, o);
            r.render(cam, 0, true);
            frames[brick ? 1 : 0] = gpu::readFloats(r.volume()->result(), GL_RGBA, 4);
            if (brick) empty = r.volume()->emptyBrickShare();
        }
        double worst = 0;
        for (std::size_t i = 0; i < frames[0].size(); ++i)
            worst = std::max(worst, double(std::abs(frames[0][i] - frames[1][i])) /
                                        (i % 4 == 3 ? 1.0 : 500.0));
        std::printf("skipping (%s): %.0f%% of the bricks empty, worst difference %.1e\n",
                    pre ? "pre-integrated" : "sampled", 100.0 * empty, worst);
        EXPECT_GT(empty, 0.5f);
        EXPECT_LT(worst, 1e-4);
    }
}

TEST(VolumePass, LightVolumeHasTheSlabsShadowAndLocalOcclusionInClosedForm) {
    gpu::EglContext context;
    // A homogeneous cube [−1, 1]³ of extinction σ, the sun straight above (+y): at height y
    // the sun's transmittance is exp(−σ (1 − y)); deep inside, every AO ray of radius R stays
    // in the medium: LAO = exp(−σ R).
    const float alpha = 0.3f, sigma = -std::log(1.0f - alpha);
    auto vs = slab(33, 1.0f, alpha, glm::vec3(0.8f));
    vs->settings.lightResolution = 33;
    vs->settings.aoRadius = 0.5f;
    Light sun;
    sun.type = Light::Type::Directional;
    sun.direction = glm::vec3(0, -1, 0);
    sun.intensity = 10000;
    const VolumePass pass(*vs, std::span<const Light>(&sun, 1), glm::vec3(100.0f));
    const auto light = readLight(pass.lightVolume());
    const auto& t = pass.lightVolume();
    ASSERT_EQ(t.width(), 33);
    double worstSun = 0, worstAo = 0;
    for (int k = 0; k < 33; ++k)
        for (int j = 0; j < 33; ++j)
            for (int i = 0; i < 33; ++i) {
                const glm::vec3 p = glm::vec3(i, j, k) / 32.0f * 2.0f - 1.0f;
                const glm::vec2 l = light[(std::size_t(k) * 33 + j) * 33 + i];
                worstSun =
                    std::max(worstSun, std::abs(double(l.x) - std::exp(-sigma * (1.0 - p.y))));
                if (std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}) < 0.49f)
                    worstAo = std::max(worstAo, std::abs(double(l.y) - std::exp(-sigma * 0.5)));
            }
    std::printf(
        "light volume: worst |T_sun - exp(-sigma (1 - y))| %.1e, worst |LAO - exp(-sigma R)| "
        "%.1e inside\n",
        worstSun, worstAo);
    EXPECT_LT(worstSun, 1e-3);
    EXPECT_LT(worstAo, 1e-3);
}

TEST(VolumePass, GeometryInsideTheVolumeStopsTheMarch) {
    gpu::EglContext context;
    // A wall at z = 0 through the slab's middle: the rays see half the slab in front of it.
    const float alpha = 0.2f, sigma = -std::log(1.0f - alpha);
    auto vs = slab(17, 1.0f, alpha, glm::vec3(0.0f));
    vs->settings.shading = false;
    RenderScene scene;
    scene.name = "wall";
    scene.volume = vs;
    scene.objects.push_back(
        {makeQuad({-3, -3, 0}, {6, 0, 0}, {0, 6, 0}, 1), Material{}, glm::mat4(1.0f)});
    const Camera cam = frontCamera(32, 32, 6.0f);
    Renderer r(scene, test_scenes::measuredFrame(cam.width, cam.height));
    r.render(cam, 0, true);
    const std::vector<float> t = gpu::readFloats(r.volume()->result(), GL_RGBA, 4);
    const int c = 16;
    // The centre pixel's ray: almost along −z; from z = 1 to the wall at z = 0.
    EXPECT_NEAR(t[std::size_t(c * 32 + c) * 4 + 3], std::exp(-sigma * 1.0), 0.01);
}

TEST(VolumePass, NonFiniteSamplesStayInTheirVoxelAndZeroLengthStepsAddNothing) {
    gpu::EglContext context;
    auto vs = slab(9, 1.0f, 0.2f, glm::vec3(0.5f));
    vs->volume.values[vs->volume.index(4, 4, 4)] = std::nanf("");
    vs->volume.values[vs->volume.index(4, 4, 5)] = INFINITY;
    RenderScene scene;
    scene.name = "nan";
    scene.ambient = glm::vec3(100.0f);
    scene.volume = vs;
    // A step that divides the slab's 2-unit chord along the axis exactly: the rounding of
    // the step count must not add a zero-length step.
    vs->settings.step = 0.25f;
    const Camera cam = frontCamera(32, 32, 6.0f);
    Renderer r(scene, test_scenes::measuredFrame(cam.width, cam.height));
    r.render(cam, 0, true);
    EXPECT_EQ(r.volume()->nonFiniteSamples(), 2u);
    const std::vector<float> t = gpu::readFloats(r.volume()->result(), GL_RGBA, 4);
    for (const float x : t) ASSERT_TRUE(std::isfinite(x));
    for (std::size_t i = 3; i < t.size(); i += 4) ASSERT_LE(t[i], 1.0f);
}

TEST(VolumePass, BadSettingsAreRefused) {
    gpu::EglContext context;
    auto vs = slab(4, 1.0f, 0.1f, glm::vec3(0.5f));
    RenderScene scene;
    scene.name = "bad";
    scene.volume = vs;
    vs->settings.step = -1;
    EXPECT_THROW(Renderer(scene, test_scenes::measuredFrame(16, 16)), ParameterError);
    vs->settings.step = 0;
    vs->transfer.points.pop_back(); // one point
    EXPECT_THROW(Renderer(scene, test_scenes::measuredFrame(16, 16)), ParameterError);
}

// The march uploads the bytes of VolumeBlock: every member's offset as the driver reports it.
TEST(VolumePass, TheBlockMatchesItsCppMirror) {
    gpu::EglContext context;
    const auto vs = slab(4, 1.0f, 0.1f, glm::vec3(0.5f));
    const VolumePass pass(*vs, {}, glm::vec3(1.0f));
#define CHIARO_EXPECT_MEMBER(member)                                                               \
    EXPECT_EQ(pass.marchProgram().blockMemberOffset("uVolume." #member),                           \
              int(offsetof(VolumeBlock, params.member)))                                           \
        << #member
    CHIARO_EXPECT_MEMBER(worldToIndex);
    CHIARO_EXPECT_MEMBER(gradientToWorld);
    CHIARO_EXPECT_MEMBER(viewToWorld);
    CHIARO_EXPECT_MEMBER(invProjection);
    CHIARO_EXPECT_MEMBER(toSun);
    CHIARO_EXPECT_MEMBER(sunIlluminance);
    CHIARO_EXPECT_MEMBER(ambient);
    CHIARO_EXPECT_MEMBER(size);
    CHIARO_EXPECT_MEMBER(step);
    CHIARO_EXPECT_MEMBER(transferLo);
    CHIARO_EXPECT_MEMBER(transferScale);
    CHIARO_EXPECT_MEMBER(transferEntries);
    CHIARO_EXPECT_MEMBER(surfaceGradient);
    CHIARO_EXPECT_MEMBER(terminate);
    CHIARO_EXPECT_MEMBER(maxSteps);
    CHIARO_EXPECT_MEMBER(jitter);
    CHIARO_EXPECT_MEMBER(frame);
    CHIARO_EXPECT_MEMBER(shading);
    CHIARO_EXPECT_MEMBER(bricks);
    CHIARO_EXPECT_MEMBER(preintegrate);
    CHIARO_EXPECT_MEMBER(transferRows);
    CHIARO_EXPECT_MEMBER(gradientScale);
    CHIARO_EXPECT_MEMBER(lightSize);
    CHIARO_EXPECT_MEMBER(lightVolume);
    CHIARO_EXPECT_MEMBER(shadowStep);
    CHIARO_EXPECT_MEMBER(aoRadius);
    CHIARO_EXPECT_MEMBER(aoSteps);
#undef CHIARO_EXPECT_MEMBER
}
