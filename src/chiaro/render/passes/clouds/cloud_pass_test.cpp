// The clouds through the whole renderer (HDR frame in cd/m²): a white furnace (clouds that
// do not absorb, under a uniform environment, leave the sky exactly as bright); their
// shadows on the ground move with the sun as the layer's geometry says; the noise tiles;
// no clouds leave the frame as it was; bad settings are refused.
#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/gpu/context.h"
#include "chiaro/gpu/transfer.h"
#include "chiaro/render/passes/clouds/cloud_pass.h"
#include "chiaro/render/renderer.h"
#include "chiaro/render/test_scenes.h"
#include "chiaro/scene/procedural.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>

namespace chiaro::glsl {
#include "common/clouds.glsl"
} // namespace chiaro::glsl

using namespace chiaro;
using namespace chiaro::render;

namespace {

// A floor under a uniform environment of radiance `L`, the camera looking up at the sky.
RenderScene furnaceScene(float L) {
    RenderScene s;
    s.name = "furnace";
    Material m;
    m.baseColor = glm::vec3(0.5f);
    s.objects.push_back({makeBox({-20, -1, -20}, {20, 0, 20}), m, glm::mat4(1)});
    auto sky = std::make_shared<Image>(64, 32, 3);
    std::fill(sky->data(), sky->data() + sky->pixelCount() * 3, L);
    EnvironmentLight e;
    e.radiance = sky;
    s.environment = e;
    Camera c;
    c.eye = {0, 2, 0};
    c.target = {0, 4, -4};
    c.fovYDegrees = 70;
    c.width = 96;
    c.height = 54;
    s.camera = c;
    return s;
}

// The sky's worst relative deviation from L over the frame's upper half (all sky), and the
// clouds' mean transmittance there (so that the furnace is known to hold clouds).
struct Furnace {
    double worst = 0, meanT = 0;
};

RenderOptions cloudOptions(const CloudSettings& clouds, int w, int h) {
    RenderOptions o = test_scenes::measuredFrame(w, h);
    o.clouds = clouds;
    return o;
}

// A pass outside a renderer, without lights (its noise and its program are what is tested).
CloudPass standalonePass() {
    CloudSettings settings;
    settings.coverage = 0.5f;
    return CloudPass(settings, {}, nullptr, glm::vec3(1), glm::vec3(1), glm::vec3(0), 10);
}

Furnace furnace(float albedo, float powder) {
    const float L = 1000;
    const RenderScene scene = furnaceScene(L);
    CloudSettings clouds;
    clouds.coverage = 0.6f;
    clouds.albedo = albedo;
    clouds.powder = powder;
    Renderer r(scene, cloudOptions(clouds, 96, 54));
    r.render(*scene.camera, 0, true);
    const Image hdr = r.readHdr();
    Furnace f;
    for (int y = 0; y < hdr.height() / 2; ++y)
        for (int x = 0; x < hdr.width(); ++x)
            f.worst = std::max(f.worst, double(std::abs(luminance(hdr.rgb(x, y)) / L - 1)));
    const std::vector<float> rgba = gpu::readFloats(r.clouds()->result(), GL_RGBA, 4);
    const int W = r.clouds()->result().width(), H = r.clouds()->result().height();
    int n = 0;
    for (int y = H / 2; y < H; ++y) // texture rows bottom first: the frame's upper half
        for (int x = 0; x < W; ++x, ++n) f.meanT += rgba[std::size_t(y * W + x) * 4 + 3];
    f.meanT /= n;
    return f;
}

// Texels of a 2-D float map, row-major, and their mean and variance.
double correlation(const std::vector<float>& a, const std::vector<float>& b, int size,
                   glm::ivec2 shift, int margin) {
    double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
    int n = 0;
    for (int y = margin; y < size - margin; ++y)
        for (int x = margin; x < size - margin; ++x) {
            const double u = a[std::size_t((y + shift.y) * size + x + shift.x)];
            const double v = b[std::size_t(y * size + x)];
            sa += u, sb += v, saa += u * u, sbb += v * v, sab += u * v, ++n;
        }
    const double cov = sab / n - sa / n * sb / n;
    return cov /
           std::sqrt(std::max((saa / n - sa * sa / n / n) * (sbb / n - sb * sb / n / n), 1e-30));
}

} // namespace

// Clouds that scatter all they take out (albedo 1) under a uniform environment of radiance L
// send L back in every direction: L (1 − T) scattered + L T through, whatever their shape,
// the step count or the temporal blend. The powder term is left out (it removes energy by
// design). A mutation: albedo 0.8 must fail the 5% bound, so the test can fail.
TEST(Clouds, AWhiteFurnaceStaysWhite) {
    gpu::EglContext context;
    const Furnace white = furnace(1.0f, 0.0f);
    context.check("cloud frame");
    const Furnace grey = furnace(0.8f, 0.0f);
    std::printf("furnace: worst %.4f (albedo 1), %.4f (albedo 0.8); mean T %.3f\n", white.worst,
                grey.worst, white.meanT);
    EXPECT_LT(white.meanT, 0.6) << "the sky must be cloudy for the furnace to say anything";
    EXPECT_LT(white.worst, 0.05);
    EXPECT_GT(grey.worst, 0.05) << "absorbing clouds darken the furnace";
}

// The clouds' shadow on the ground is their transmittance along the ray towards the sun: a
// pattern that moves, as the sun does, by the layer's height times the change of the ray's
// horizontal run per unit height, h (d_B.xz / d_B.y − d_A.xz / d_A.y). A thin layer (2000 to
// 2100 m) over a ground 20 km across: the best-correlating shift between the two suns'
// maps lies within 1.5 texels of that. The lighting then multiplies the sun by the map: a
// floor pixel's luminance under clouds is its clear-sky luminance times the map's value
// there (2%).
TEST(Clouds, CloudShadowsMoveWithTheSun) {
    gpu::EglContext context;
    RenderScene scene;
    scene.name = "plain";
    Material m;
    m.baseColor = glm::vec3(0.5f);
    m.specular = 0;
    scene.objects.push_back({makeBox({-10000, -1, -10000}, {10000, 0, 10000}), m, glm::mat4(1)});
    Camera c;
    c.eye = {0, 300, 400};
    c.target = {0, 0, 0};
    c.fovYDegrees = 60;
    c.width = 64;
    c.height = 64;
    scene.camera = c;
    CloudSettings clouds;
    clouds.coverage = 0.5f;
    clouds.bottom = 2000;
    clouds.top = 2100;
    clouds.density = 0.03f;
    const glm::vec3 toSunA = glm::normalize(glm::vec3(-0.2f, 1.0f, 0.3f));
    const glm::vec3 toSunB = glm::normalize(glm::vec3(0.5f, 1.0f, -0.2f));
    std::vector<float> maps[2];
    float side = 0;
    Image lit[2], clear;
    for (int k = 0; k < 2; ++k) {
        RenderScene s = scene;
        Light sun;
        sun.type = Light::Type::Directional;
        sun.direction = -(k == 0 ? toSunA : toSunB);
        sun.intensity = 10000;
        s.lights.push_back(sun);
        RenderOptions o = cloudOptions(clouds, 64, 64);
        o.shadows.enabled = false;
        Renderer r(s, o);
        r.render(c, 0, true);
        context.check("cloud frame");
        maps[k] = gpu::readFloats(r.clouds()->shadowMap(), GL_RED, 1);
        side = 1.0f / r.clouds()->worldToShadowMap()[0][0];
        lit[k] = r.readHdr();
        if (k == 0) {
            RenderOptions none = o;
            none.clouds = CloudSettings{};
            Renderer plain(s, none);
            plain.render(c, 0, true);
            clear = plain.readHdr();
            // The matrix the lighting looks the map up with sends each texel's point (the
            // shader's layout, shadowFootprint()) to that texel's centre, and a point 40 m
            // higher on the same ray towards the sun to the same place.
            const glm::mat4 toMap = r.clouds()->worldToShadowMap();
            const CloudPass::ShadowFootprint fp = r.clouds()->shadowFootprint();
            const int mapSize = r.clouds()->shadowMap().width();
            for (const glm::ivec2 t :
                 {glm::ivec2(3, 200), glm::ivec2(128, 17), glm::ivec2(250, 250)}) {
                const glm::vec2 xz = fp.corner + (glm::vec2(t) + 0.5f) * fp.side / float(mapSize);
                const glm::vec3 p(xz.x, fp.height, xz.y);
                const glm::vec3 higher = p + toSunA * (40.0f / toSunA.y);
                for (const glm::vec3 q : {p, higher}) {
                    const glm::vec2 uv = glm::vec2(toMap * glm::vec4(q, 1.0f)) * float(mapSize);
                    EXPECT_NEAR(uv.x, float(t.x) + 0.5f, 1e-2f);
                    EXPECT_NEAR(uv.y, float(t.y) + 0.5f, 1e-2f);
                }
            }
            // The floor under clouds: its luminance over the clear sky's is the map's value
            // at the pixel's ground point.
            const int size = r.clouds()->shadowMap().width();
            double worst = 0;
            int checked = 0;
            for (int y = 20; y < 64; y += 3)
                for (int x = 0; x < 64; x += 3) {
                    const Ray ray = c.primaryRay(float(x) + 0.5f, float(y) + 0.5f);
                    if (ray.direction.y >= -0.05f) continue;
                    const glm::vec3 p =
                        ray.origin + ray.direction * (-ray.origin.y / ray.direction.y);
                    const glm::vec2 uv = glm::vec2(toMap * glm::vec4(p, 1.0f)) * float(size) - 0.5f;
                    const glm::ivec2 i = glm::ivec2(glm::floor(uv));
                    const glm::vec2 f = uv - glm::vec2(i);
                    const auto at = [&](int u, int v) {
                        return maps[0][std::size_t(std::clamp(v, 0, size - 1) * size +
                                                   std::clamp(u, 0, size - 1))];
                    };
                    const float T =
                        (at(i.x, i.y) * (1 - f.x) + at(i.x + 1, i.y) * f.x) * (1 - f.y) +
                        (at(i.x, i.y + 1) * (1 - f.x) + at(i.x + 1, i.y + 1) * f.x) * f.y;
                    const float expected = luminance(clear.rgb(x, y)) * T;
                    worst =
                        std::max(worst, double(std::abs(luminance(lit[0].rgb(x, y)) - expected) /
                                               std::max(luminance(clear.rgb(x, y)), 1e-3f)));
                    ++checked;
                }
            EXPECT_GT(checked, 100);
            EXPECT_LT(worst, 0.02);
        }
    }
    const int size = int(std::sqrt(double(maps[0].size())));
    const float texel = side / float(size);
    const float h = 2050;
    const glm::vec2 runA = glm::vec2(toSunA.x, toSunA.z) / toSunA.y;
    const glm::vec2 runB = glm::vec2(toSunB.x, toSunB.z) / toSunB.y;
    const glm::vec2 expected = h * (runB - runA) / texel; // texels, (x, z)
    ASSERT_LT(std::max(std::abs(expected.x), std::abs(expected.y)), 40.0f);
    double best = -2;
    glm::ivec2 bestShift(0);
    const int margin = 48;
    for (int dy = -44; dy <= 44; ++dy)
        for (int dx = -44; dx <= 44; ++dx) {
            const double r = correlation(maps[0], maps[1], size, {dx, dy}, margin);
            if (r > best) best = r, bestShift = {dx, dy};
        }
    EXPECT_GT(best, 0.9);
    EXPECT_LT(glm::length(glm::vec2(bestShift) - expected), 1.5f)
        << "shift " << bestShift.x << "," << bestShift.y << " expected " << expected.x << ","
        << expected.y;
    // The pattern has contrast (there is something to move).
    float lo = 1, hi = 0;
    for (float v : maps[0]) lo = std::min(lo, v), hi = std::max(hi, v);
    EXPECT_LT(lo, 0.5f);
    EXPECT_GT(hi, 0.9f);
}

// The noise tiles: across each face of the base and detail volumes the step from the last
// texel to the first (the wrap) is no larger than a step inside; a volume that did not
// repeat would show a seam several times larger. The weather map's coverage field is
// equalised: each quarter of 0..1 holds a quarter of its texels.
TEST(Clouds, TheNoiseTilesAndTheCoverageIsEqualised) {
    gpu::EglContext context;
    const CloudPass pass = standalonePass();
    for (const gpu::Texture3D* volume : {&pass.baseNoise(), &pass.detailNoise()}) {
        const int n = volume->width();
        std::vector<std::uint8_t> v(std::size_t(n) * n * n * 4);
        glGetTextureImage(volume->id(), 0, GL_RGBA, GL_UNSIGNED_BYTE, GLsizei(v.size()), v.data());
        context.check("noise read-back");
        const auto at = [&](int x, int y, int z, int c) {
            return double(v[((std::size_t(z) * n + y) * n + x) * 4 + std::size_t(c)]);
        };
        for (int c = 0; c < 3; ++c)
            for (int axis = 0; axis < 3; ++axis) {
                double inside = 0, seam = 0;
                int ni = 0, ns = 0;
                for (int a = 0; a < n; a += 3)
                    for (int b = 0; b < n; b += 3)
                        for (int t = 0; t < n; ++t) {
                            const int u = (t + 1) % n;
                            const double d = axis == 0 ? std::abs(at(t, a, b, c) - at(u, a, b, c))
                                             : axis == 1
                                                 ? std::abs(at(a, t, b, c) - at(a, u, b, c))
                                                 : std::abs(at(a, b, t, c) - at(a, b, u, c));
                            (u == 0 ? seam : inside) += d;
                            ++(u == 0 ? ns : ni);
                        }
                inside /= ni;
                seam /= ns;
                EXPECT_GT(inside, 0.5) << "channel " << c << ": the noise must vary";
                EXPECT_LT(seam, 1.5 * inside) << "channel " << c << " axis " << axis;
            }
    }
    const gpu::Texture2D& weather = pass.weatherMap();
    std::vector<std::uint8_t> w(std::size_t(weather.width()) * weather.height() * 4);
    glGetTextureImage(weather.id(), 0, GL_RGBA, GL_UNSIGNED_BYTE, GLsizei(w.size()), w.data());
    int quarters[4] = {0, 0, 0, 0};
    for (std::size_t i = 0; i < w.size(); i += 4) ++quarters[w[i] / 64];
    for (int q : quarters) EXPECT_NEAR(double(q) / double(w.size() / 4), 0.25, 0.005);
}

// The clouds change only the background and the sun's light: with their shadows off, every
// pixel that sees geometry is what it was without clouds.
TEST(Clouds, GeometryIsLeftAloneWithoutTheirShadows) {
    gpu::EglContext context;
    const RenderScene scene = furnaceScene(1000);
    Camera c = *scene.camera;
    c.target = {0, 2.5f, -4}; // the floor and the sky
    CloudSettings clouds;
    clouds.coverage = 0.6f;
    clouds.albedo = 0.9f; // grey clouds: visible in the furnace
    clouds.shadows = false;
    Renderer with(scene, cloudOptions(clouds, 96, 54));
    with.render(c, 0, true);
    Renderer without(scene, cloudOptions(CloudSettings{}, 96, 54));
    without.render(c, 0, true);
    const Image a = with.readHdr(), b = without.readHdr();
    int floor = 0, sky = 0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) {
            const Ray ray = c.primaryRay(float(x) + 0.5f, float(y) + 0.5f);
            if (ray.direction.y < -0.05f) {
                EXPECT_EQ(luminance(a.rgb(x, y)), luminance(b.rgb(x, y))) << x << "," << y;
                ++floor;
            } else if (ray.direction.y > 0.2f) {
                sky += luminance(a.rgb(x, y)) != luminance(b.rgb(x, y));
            }
        }
    EXPECT_GT(floor, 500);
    EXPECT_GT(sky, 0) << "the clouds must show in the sky";
}

// Temporal reconstruction: each frame marches once from a new jittered start and blends into
// the history. From a single-march first frame, ten still frames come closer to a 16-march
// reference than the first frame was (the jitter's noise averages out), and their mean
// transmittance does not drift from it (the blend and the clamp add no bias).
TEST(Clouds, TemporalReconstructionConverges) {
    gpu::EglContext context;
    RenderScene scene = furnaceScene(1000);
    Light sun;
    sun.type = Light::Type::Directional;
    sun.direction = glm::normalize(glm::vec3(0.3f, -0.6f, -1.0f));
    sun.intensity = 50000;
    scene.lights.push_back(sun);
    CloudSettings clouds;
    clouds.coverage = 0.5f;
    clouds.steps = 16; // coarse steps: the jitter's noise is large
    const auto transmittance = [](const Renderer& r) {
        std::vector<float> rgba = gpu::readFloats(r.clouds()->result(), GL_RGBA, 4);
        std::vector<float> t(rgba.size() / 4);
        for (std::size_t i = 0; i < t.size(); ++i) t[i] = rgba[i * 4 + 3];
        return t;
    };
    CloudSettings reference = clouds;
    reference.firstFrameMarches = 16;
    Renderer ref(scene, cloudOptions(reference, 96, 54));
    ref.render(*scene.camera, 0, true);
    const std::vector<float> truth = transmittance(ref);
    clouds.firstFrameMarches = 1;
    Renderer r(scene, cloudOptions(clouds, 96, 54));
    const auto rmse = [&](const std::vector<float>& t) {
        double e = 0, mean = 0;
        for (std::size_t i = 0; i < t.size(); ++i) {
            e += (t[i] - truth[i]) * (t[i] - truth[i]);
            mean += t[i] - truth[i];
        }
        return std::pair(std::sqrt(e / double(t.size())), mean / double(t.size()));
    };
    r.render(*scene.camera, 0, true);
    const auto first = rmse(transmittance(r));
    for (int k = 0; k < 10; ++k) r.render(*scene.camera, 0, false);
    const auto later = rmse(transmittance(r));
    context.check("cloud frames");
    std::printf("RMSE of T: first frame %.4f, after ten %.4f; bias %.4f\n", first.first,
                later.first, later.second);
    EXPECT_GT(first.first, 0.005) << "a single coarse march must be noisy";
    EXPECT_LT(later.first, 0.6 * first.first);
    EXPECT_LT(std::abs(later.second), 0.01);
}

// The march uploads the bytes of CloudBlock: every member's offset as the driver reports it.
TEST(Clouds, TheBlockMatchesItsCppMirror) {
    gpu::EglContext context;
    const CloudPass pass = standalonePass();
#define CHIARO_EXPECT_MEMBER(member)                                                               \
    EXPECT_EQ(pass.marchProgram().blockMemberOffset("uClouds." #member),                           \
              int(offsetof(CloudBlock, params.member)))                                            \
        << #member
    CHIARO_EXPECT_MEMBER(invViewProjection);
    CHIARO_EXPECT_MEMBER(previousViewProjection);
    CHIARO_EXPECT_MEMBER(eye);
    CHIARO_EXPECT_MEMBER(layer);
    CHIARO_EXPECT_MEMBER(medium);
    CHIARO_EXPECT_MEMBER(scales);
    CHIARO_EXPECT_MEMBER(wind);
    CHIARO_EXPECT_MEMBER(sunDirection);
    CHIARO_EXPECT_MEMBER(sunIlluminance);
    CHIARO_EXPECT_MEMBER(ambientTop);
    CHIARO_EXPECT_MEMBER(ambientBottom);
    CHIARO_EXPECT_MEMBER(shadowMap);
    CHIARO_EXPECT_MEMBER(steps);
    CHIARO_EXPECT_MEMBER(frame);
    CHIARO_EXPECT_MEMBER(jitter);
#undef CHIARO_EXPECT_MEMBER
}

TEST(Clouds, BadSettingsAreRefused) {
    const auto refused = [](auto change) {
        CloudSettings s;
        s.coverage = 0.5f;
        change(s);
        EXPECT_THROW(s.validate(), ParameterError);
    };
    refused([](CloudSettings& s) { s.coverage = 1.5f; });
    refused([](CloudSettings& s) { s.coverage = std::nanf(""); });
    refused([](CloudSettings& s) { s.density = -1; });
    refused([](CloudSettings& s) { s.density = INFINITY; });
    refused([](CloudSettings& s) { s.albedo = 1.1f; });
    refused([](CloudSettings& s) { s.bottom = 5000; });
    refused([](CloudSettings& s) { s.top = 30000; });
    refused([](CloudSettings& s) { s.steps = 1000; });
    refused([](CloudSettings& s) { s.downsample = 3; });
    refused([](CloudSettings& s) { s.wind.x = NAN; });
    refused([](CloudSettings& s) { s.baseTile = 0; });
    CloudSettings fine;
    fine.coverage = 0.5f;
    EXPECT_NO_THROW(fine.validate());
}

// The shared formulas against closed forms (double precision where they are exact).
TEST(Clouds, TheLayersGeometryAndThePhaseHaveTheirClosedForms) {
    using namespace chiaro::glsl;
    const double R = kCloudPlanetRadius;
    // Straight up from the ground: the layer from its bottom to its top.
    glm::vec2 span = cloudLayerSpan(0.0f, 1.0f, 1500, 4000, 1e6f);
    EXPECT_NEAR(span.x, 1500, 0.5);
    EXPECT_NEAR(span.y, 4000, 0.5);
    // Along the horizon: the tangent's length to each shell, sqrt((R + h)² − R²).
    span = cloudLayerSpan(0.0f, 0.0f, 1500, 4000, 1e6f);
    EXPECT_NEAR(span.x, std::sqrt((R + 1500) * (R + 1500) - R * R), 5);
    EXPECT_NEAR(span.y, std::sqrt((R + 4000) * (R + 4000) - R * R), 5);
    // Below the horizon the ground is in the way; the far end is cut at maxDistance.
    span = cloudLayerSpan(2.0f, -0.1f, 1500, 4000, 1e6f);
    EXPECT_LE(span.y - span.x, 0.0f);
    span = cloudLayerSpan(0.0f, 0.0f, 1500, 4000, 30000);
    EXPECT_EQ(span.x, 30000); // the inner shell is 138 km away: nothing within 30 km
    EXPECT_EQ(span.y, 30000);
    // Inside the layer looking up: from here to the top.
    span = cloudLayerSpan(2000.0f, 1.0f, 1500, 4000, 1e6f);
    EXPECT_EQ(span.x, 0);
    EXPECT_NEAR(span.y, 2000, 0.5);
    // Above it looking down: from the top to the bottom.
    span = cloudLayerSpan(5000.0f, -1.0f, 1500, 4000, 1e6f);
    EXPECT_NEAR(span.x, 1000, 0.5);
    EXPECT_NEAR(span.y, 3500, 0.5);
    // The altitude of a point 20 km away at 3 km: exact in double, kept to 1 cm in float.
    const glm::vec3 rel(12000, 3000, -16000);
    const double exact = std::sqrt((R + 3000) * (R + 3000) + 12000.0 * 12000 + 16000.0 * 16000) - R;
    EXPECT_NEAR(cloudAltitude(rel), exact, 0.01);
    // The phase integrates to 1 over the sphere at every octave's asymmetry; one octave is
    // the phase times e^(−τ); more octaves add less and less.
    for (float g : {1.0f, 0.5f, 0.25f}) {
        double sum = 0;
        const int n = 20000;
        for (int i = 0; i < n; ++i) {
            const double mu = -1 + (i + 0.5) * 2.0 / n;
            sum += cloudPhase(float(mu), g) * 2 * 3.14159265358979 * (2.0 / n);
        }
        EXPECT_NEAR(sum, 1.0, 2e-3) << g;
    }
    EXPECT_NEAR(cloudSunScattering(0.3f, 2.0f, 1), cloudPhase(0.3f, 1.0f) * std::exp(-2.0f), 1e-6);
    // Unshadowed (τ = 0), N octaves scatter Σ a^i = 1 + 1/2 + 1/4 of the light over the sphere.
    double octaves = 0;
    for (int i = 0; i < 20000; ++i) {
        const double mu = -1 + (i + 0.5) * 2.0 / 20000;
        octaves += cloudSunScattering(float(mu), 0.0f, 3) * 2 * 3.14159265358979 * (2.0 / 20000);
    }
    EXPECT_NEAR(octaves, 1.75, 4e-3);
    EXPECT_GT(cloudSunScattering(0.3f, 2.0f, 3), cloudSunScattering(0.3f, 2.0f, 1));
    // The coverage: 0 clears the sky, 1 covers three quarters of the field fully; the shape
    // is 0 without coverage and the height profiles vanish outside the layer.
    EXPECT_EQ(cloudCoverage(0.99f, 0.0f), 0.0f);
    EXPECT_EQ(cloudCoverage(0.25f, 1.0f), 1.0f);
    EXPECT_EQ(cloudBaseShape(0.9f, 0.5f, 1.0f, 0.0f), 0.0f);
    for (float type : {0.0f, 0.5f, 1.0f}) {
        EXPECT_EQ(cloudHeightGradient(type, 0.0f), 0.0f);
        EXPECT_EQ(cloudHeightGradient(type, 1.0f), 0.0f);
    }
    EXPECT_GT(cloudHeightGradient(1.0f, 0.5f), 0.9f); // a cumulus tower fills the middle
    EXPECT_EQ(cloudHeightGradient(0.0f, 0.5f), 0.0f); // a stratus sheet stays low
    // The powder term takes energy only looking away from the sun, never adds it.
    EXPECT_EQ(cloudPowder(0.1f, 1.0f, 1.0f), 1.0f);
    EXPECT_LT(cloudPowder(0.1f, -1.0f, 1.0f), 0.5f);
    EXPECT_EQ(cloudPowder(0.1f, -1.0f, 0.0f), 1.0f);
}
