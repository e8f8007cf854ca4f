// The froxel fog against closed forms, through the whole renderer (HDR frame in cd/m²):
// absorbing fog dims a wall of radiance Le to Le·exp(−σ d); purely scattering fog lit by a
// directional light adds σ_s p(θ) E (1 − exp(−σ d)) / σ; height fog converges to its closed
// form as the slices get finer; bad settings are refused.
#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/gpu/context.h"
#include "chiaro/render/passes/fog/fog_pass.h"
#include "chiaro/render/renderer.h"
#include "chiaro/render/test_scenes.h"
#include "chiaro/scene/procedural.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>

using namespace chiaro;
using namespace chiaro::render;

namespace {

constexpr float kPi = 3.14159265f;

// A wall of radiance `le` (emissive; black otherwise) facing the camera `distance` ahead.
RenderScene wallScene(float le, float distance) {
    RenderScene s;
    s.name = "wall";
    Material m;
    m.baseColor = glm::vec3(0.0f);
    m.specular = 0;
    m.emissive = glm::vec3(le);
    s.objects.push_back({makeBox({-40, -40, -distance - 1}, {40, 40, -distance}), m, glm::mat4(1)});
    Camera c;
    c.eye = {0, 1.0f, 0};
    c.target = {0, 1.0f, -1};
    c.fovYDegrees = 40;
    c.width = 64;
    c.height = 36;
    s.camera = c;
    return s;
}

RenderOptions fogOptions(const FogSettings& fog, int w = 64, int h = 36) {
    RenderOptions o = test_scenes::measuredFrame(w, h);
    o.fog = fog;
    return o;
}

// Height fog seen looking a little down a wall's way, so that rays cross heights; every
// ray stays above y0, where the closed form holds (the bottom one meets the wall at
// y ≈ −25). One froxel per pixel across, so only the depth slicing is being refined.
struct HeightFogCase {
    float le = 1000, d = 30, sigma = 0.5f, k = 0.15f, y0 = -30;
    RenderScene scene() const {
        RenderScene s = wallScene(le, d);
        s.camera->target = {0, 0.7f, -1};
        s.camera->fovYDegrees = 60;
        return s;
    }
    FogSettings fog(int slices) const {
        FogSettings f;
        f.density = sigma;
        f.albedo = 0;
        f.heightY0 = y0;
        f.heightFalloff = k;
        f.gridX = 64;
        f.gridY = 36;
        f.gridZ = slices;
        f.far = 60;
        return f;
    }
    // The frame's relative RMSE against the transmittance's closed form along each ray,
    // τ = σ e^(−k (y_o − y0)) (1 − e^(−k u_y D)) / (k u_y), to the wall's face z = −d.
    double rmse(const Image& hdr, const Camera& c) const {
        double se = 0;
        int n = 0;
        for (int y = 0; y < hdr.height(); ++y)
            for (int x = 0; x < hdr.width(); x += 3) {
                const Ray r = c.primaryRay(float(x) + 0.5f, float(y) + 0.5f);
                const float D = (d + r.origin.z) / -r.direction.z;
                const float uy = r.direction.y;
                const float tau = std::abs(uy) < 1e-6f
                                      ? sigma * std::exp(-k * (r.origin.y - y0)) * D
                                      : sigma * std::exp(-k * (r.origin.y - y0)) *
                                            (1 - std::exp(-k * uy * D)) / (k * uy);
                const double e = luminance(hdr.rgb(x, y)) / (le * std::exp(-tau)) - 1;
                se += e * e;
                ++n;
            }
        return std::sqrt(se / n);
    }
};

Image renderHdr(const RenderScene& scene, const RenderOptions& o) {
    Renderer r(scene, o);
    Camera c = *scene.camera;
    c.width = o.width;
    c.height = o.height;
    r.render(c, 0, true);
    return r.readHdr();
}

// The ray distance from the eye to the wall through pixel (x, y).
float wallDistance(const Camera& c, int x, int y, float distance) {
    const Ray r = c.primaryRay(float(x) + 0.5f, float(y) + 0.5f);
    return distance / -r.direction.z;
}

} // namespace

TEST(Fog, AbsorbingFogDimsAWallByBeersLaw) {
    gpu::EglContext context;
    const float le = 1000, d = 12;
    const RenderScene scene = wallScene(le, d);
    for (float sigma : {0.02f, 0.1f, 0.3f}) {
        FogSettings fog;
        fog.density = sigma;
        fog.albedo = 0;
        const Image hdr = renderHdr(scene, fogOptions(fog));
        context.check("fog frame");
        Camera c = *scene.camera;
        double worst = 0;
        for (int y = 0; y < hdr.height(); y += 5)
            for (int x = 0; x < hdr.width(); x += 7) {
                const float expected = le * std::exp(-sigma * wallDistance(c, x, y, d));
                worst = std::max(worst, double(std::abs(luminance(hdr.rgb(x, y)) / expected - 1)));
            }
        EXPECT_LT(worst, 0.02) << "sigma " << sigma;
    }
}

TEST(Fog, ScatteringFogUnderASunAddsTheSingleScatteringClosedForm) {
    gpu::EglContext context;
    const float d = 20, E = 10000;
    RenderScene scene = wallScene(0, d);
    Light sun;
    sun.type = Light::Type::Directional;
    sun.direction = glm::normalize(glm::vec3(0.3f, -0.4f, -1.0f)); // away from the camera
    sun.intensity = E;
    scene.lights.push_back(sun);
    for (float g : {0.0f, 0.6f}) {
        FogSettings fog;
        fog.density = 0.05f;
        fog.albedo = 1;
        fog.anisotropy = g;
        fog.shadows = false;
        // Froxels of about 2°: the phase of g = 0.6 changes by a few % across one, where the
        // default grid's froxels at 1080p span 0.2°; the 64 × 36 test frame's default grid
        // would be 8 × 5 froxels of 9°.
        fog.gridX = 32;
        fog.gridY = 18;
        RenderOptions o = fogOptions(fog);
        o.shadows.enabled = false;
        const Image hdr = renderHdr(scene, o);
        context.check("fog frame");
        Camera c = *scene.camera;
        double worst = 0;
        for (int y = 2; y < hdr.height(); y += 5)
            for (int x = 3; x < hdr.width(); x += 7) {
                const Ray r = c.primaryRay(float(x) + 0.5f, float(y) + 0.5f);
                const float dist = wallDistance(c, x, y, d);
                // Light travels along the sun's direction; the scattered light towards the eye
                // along −r.
                const float cosTheta = glm::dot(sun.direction, -r.direction);
                const float phase =
                    (1 - g * g) / (4 * kPi * std::pow(1 + g * g - 2 * g * cosTheta, 1.5f));
                const float expected =
                    fog.density * phase * E * (1 - std::exp(-fog.density * dist)) / fog.density;
                worst = std::max(worst, double(std::abs(luminance(hdr.rgb(x, y)) / expected - 1)));
            }
        EXPECT_LT(worst, 0.03) << "g " << g;
    }
}

// Fog lit through the shadow maps: a roof over the left half of the world under a sun straight
// down. Below it the fog scatters nothing (no ambient); in the open it scatters the closed
// form along each ray, to the black floor or the black wall, whichever comes first.
TEST(Fog, ShadowedFogScattersNothingUnderARoof) {
    gpu::EglContext context;
    RenderScene scene = wallScene(0, 30);
    Material black;
    black.baseColor = glm::vec3(0.0f);
    black.specular = 0;
    scene.objects.push_back({makeBox({-60, -0.2f, -40}, {60, 0, 40}), black, glm::mat4(1)});
    scene.objects.push_back({makeBox({-60, 3, -40}, {0, 3.2f, 40}), black, glm::mat4(1)});
    scene.camera->eye = {0, 1.5f, 0};
    scene.camera->target = {0, 1.2f, -1};
    Light sun;
    sun.type = Light::Type::Directional;
    sun.direction = {0, -1, 0};
    sun.intensity = 10000;
    scene.lights.push_back(sun);
    FogSettings fog;
    fog.density = 0.05f;
    fog.albedo = 1;
    fog.anisotropy = 0;
    fog.gridX = 32;
    fog.gridY = 18;
    const Image hdr = renderHdr(scene, fogOptions(fog));
    context.check("fog frame");
    const Camera c = *scene.camera;
    double litError = 0, darkest = 0, litMean = 0;
    int lit = 0, dark = 0;
    for (int y = 0; y < hdr.height(); ++y)
        for (int x = 0; x < hdr.width(); ++x) {
            const Ray r = c.primaryRay(float(x) + 0.5f, float(y) + 0.5f);
            if (r.direction.y > -0.02f || std::abs(r.direction.x) < 0.1f) continue;
            const float tFloor = -1.5f / r.direction.y, tWall = 30.0f / -r.direction.z;
            const float dist = std::min(tFloor, tWall);
            const float L = luminance(hdr.rgb(x, y));
            if (r.direction.x < 0) { // under the roof all the way
                darkest = std::max(darkest, double(L));
                ++dark;
                continue;
            }
            const float phase = 1.0f / (4 * kPi);
            const float expected = phase * sun.intensity * (1 - std::exp(-fog.density * dist));
            litError = std::max(litError, double(std::abs(L / expected - 1)));
            litMean += expected;
            ++lit;
        }
    ASSERT_GT(lit, 100);
    ASSERT_GT(dark, 100);
    litMean /= lit;
    EXPECT_LT(litError, 0.05);
    EXPECT_LT(darkest, 0.03 * litMean) << "light under the roof";
}

// Height fog looking up and down a slope: the transmittance's closed form along a ray,
// σ e^(−k (y_o − y0)) (1 − e^(−k u_y D)) / (k u_y); the error falls as the slices get finer
// (one froxel per pixel across, so only the depth slicing is being refined).
TEST(Fog, HeightFogConvergesToItsClosedFormWithFinerSlices) {
    gpu::EglContext context;
    const HeightFogCase hf;
    const RenderScene scene = hf.scene();
    double previous = 1e9;
    for (int slices : {8, 32, 128}) {
        const Image hdr = renderHdr(scene, fogOptions(hf.fog(slices)));
        context.check("fog frame");
        const double rmse = hf.rmse(hdr, *scene.camera);
        std::cout << slices << " slices: relative RMSE " << rmse << "\n";
        EXPECT_LT(rmse, previous * 0.8) << slices;
        previous = rmse;
        // Each froxel samples the part of its slice in front of the wall (fog_inject.comp):
        // with the slice's centre instead, 8 slices were 0.41 off and 128 slices 0.004.
        if (slices == 8) {
            EXPECT_LT(rmse, 0.15);
        }
        if (slices == 128) {
            EXPECT_LT(rmse, 0.002);
        }
    }
}

// Temporal reprojection: with a history, each frame samples its froxels at points shifted
// through them, so a froxel's extinction becomes its slice's mean along the ray rather than
// its middle's. Height fog on 8 slices comes 5 times closer to its closed form after 32
// still frames; a camera that rises 8 m through the fog meanwhile ends no worse than a first
// frame there (the history is looked up where each froxel was: reusing each froxel's own
// texel instead, a mutation, ends 5 times worse); without temporal, every frame is the first.
TEST(Fog, TemporalReprojectionAveragesTheFroxelsAndFollowsTheCamera) {
    gpu::EglContext context;
    const HeightFogCase hf;
    const RenderScene scene = hf.scene();
    const FogSettings fog = hf.fog(8);
    const auto rmse = [&](const Image& hdr, const Camera& c) { return hf.rmse(hdr, c); };
    const RenderOptions o = fogOptions(fog);
    Camera c = *scene.camera;
    c.width = o.width;
    c.height = o.height;
    Renderer still(scene, o);
    still.render(c, 0, true);
    const double first = rmse(still.readHdr(), c);
    for (int f = 0; f < 32; ++f) still.render(c, 1.0f / 30, false);
    const double later = rmse(still.readHdr(), c);
    Renderer moving(scene, o);
    Camera m = c;
    moving.render(m, 0, true);
    for (int f = 0; f < 32; ++f) {
        m.eye.y += 0.25f; // 8 m up through the fog's gradient in all
        m.target.y += 0.25f;
        moving.render(m, 1.0f / 30, false);
    }
    const double followed = rmse(moving.readHdr(), m);
    Renderer fresh(scene, o);
    fresh.render(m, 0, true);
    const double freshFirst = rmse(fresh.readHdr(), m);
    context.check("fog frames");
    std::cout << "8 slices: relative RMSE " << first << " (first frame), " << later
              << " (32 still frames); risen 8 m: " << followed << " (32 frames), " << freshFirst
              << " (a first frame there)\n";
    EXPECT_LT(later, 0.6 * first);
    EXPECT_LT(followed, freshFirst);
    FogSettings off = fog;
    off.temporal = false;
    Renderer plain(scene, fogOptions(off));
    plain.render(c, 0, true);
    for (int f = 0; f < 3; ++f) plain.render(c, 1.0f / 30, false);
    EXPECT_NEAR(rmse(plain.readHdr(), c), first, 1e-6) << "without temporal: the middles";
}

TEST(Fog, BadSettingsAreRefused) {
    FogSettings f;
    f.density = -1;
    EXPECT_THROW(f.validate(), ParameterError);
    f.density = NAN;
    EXPECT_THROW(f.validate(), ParameterError);
    f = {};
    f.albedo = 1.5f;
    EXPECT_THROW(f.validate(), ParameterError);
    f = {};
    f.anisotropy = 1;
    EXPECT_THROW(f.validate(), ParameterError);
    f = {};
    f.gridX = 100000;
    EXPECT_THROW(f.validate(), ParameterError);
    f = {};
    f.gridX = f.gridY = 512;
    f.gridZ = 256; // 2^26 froxels: 1 GiB of volumes
    EXPECT_THROW(f.validate(), ParameterError);
    f = {};
    f.near = 10;
    f.far = 5;
    EXPECT_THROW(f.validate(), ParameterError);
    f = {};
    EXPECT_NO_THROW(f.validate());
}
