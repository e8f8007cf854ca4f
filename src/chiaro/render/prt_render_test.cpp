// The PRT pass on the GPU against its CPU reference (the same prtIrradiance of
// common/sh.glsl): a screen-filling quad with one transfer vector gives that vertex's
// radiance at every pixel; with four different vectors the centre pixel is their bilinear
// Gouraud blend; the background is uncovered.
#include "chiaro/ao/embree.h"
#include "chiaro/core/error.h"
#include "chiaro/env/environment.h"
#include "chiaro/env/sh9.h"
#include "chiaro/gpu/context.h"
#include "chiaro/render/prt_eval.h"
#include "chiaro/render/prt_render.h"
#include "chiaro/scene/procedural.h"

#include <cmath>
#include <glm/trigonometric.hpp>
#include <gtest/gtest.h>
#include <random>

namespace chiaro::render {
namespace {

Camera frontCamera(int w, int h) {
    Camera c;
    c.eye = {0, 0, 3};
    c.target = {0, 0, 0};
    c.fovYDegrees = 60;
    c.width = w;
    c.height = h;
    return c;
}

std::vector<glm::vec3> randomLight(int order, std::mt19937& rng) {
    std::uniform_real_distribution<float> u(-1, 1);
    std::vector<glm::vec3> l(std::size_t(order * order));
    for (auto& x : l) x = glm::vec3(u(rng), u(rng), u(rng)) * 100.0f;
    l[0] = glm::vec3(900, 800, 700); // keep the sum positive (no clamp)
    return l;
}

} // namespace

TEST(PrtRender, GpuEqualsTheCpuReference) {
    gpu::EglContext context;
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-0.3f, 0.3f);
    for (int order : {3, 4}) {
        const std::size_t n = std::size_t(order * order);
        // A quad larger than the view, facing the camera: every pixel covered.
        const Mesh quad = makeQuad({-4, -4, 0}, {8, 0, 0}, {0, 8, 0});
        std::vector<float> one(n);
        for (auto& t : one) t = u(rng);
        one[0] = 1.5f;
        std::vector<float> transfer;
        for (std::size_t v = 0; v < quad.vertexCount(); ++v)
            transfer.insert(transfer.end(), one.begin(), one.end());
        const std::vector<glm::vec3> light = randomLight(order, rng);
        const glm::vec3 albedo(0.8f, 0.5f, 0.25f);
        const PrtRenderer prt(quad, transfer, order);
        const Image img = prt.render(frontCamera(32, 24), light, albedo, 1);
        const glm::vec3 want = prtVertexRadiance(one, order, light, albedo)[0];
        ASSERT_GT(want.z, 1.0f);
        for (int y = 0; y < img.height(); ++y)
            for (int x = 0; x < img.width(); ++x) {
                const float* p = img.row(y) + 4 * x;
                for (int c = 0; c < 3; ++c)
                    ASSERT_NEAR(p[c], want[c], 1e-5f * want[c]) << x << "," << y;
                ASSERT_EQ(p[3], 1.0f);
            }
    }
}

TEST(PrtRender, PixelsInterpolateTheVertexRadiance) {
    gpu::EglContext context;
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> u(0.2f, 1.0f);
    // A quad exactly filling a square view, its centre at the image centre; four different
    // transfer vectors (only band 0: radiance proportional to T0).
    const Mesh quad = makeQuad({-1, -1, 0}, {2, 0, 0}, {0, 2, 0});
    std::vector<float> transfer(quad.vertexCount() * 9, 0.0f);
    for (std::size_t v = 0; v < quad.vertexCount(); ++v) transfer[v * 9] = u(rng);
    std::vector<glm::vec3> light(9, glm::vec3(0.0f));
    light[0] = glm::vec3(100.0f);
    const std::vector<glm::vec3> radiance = prtVertexRadiance(transfer, 3, light, glm::vec3(1.0f));
    // Gouraud shading: the centre lies on the diagonal both triangles share, where the value
    // is the mean of that edge's two vertices.
    ASSERT_EQ(quad.triangleCount(), 2u);
    glm::vec3 mean(0.0f);
    for (std::uint32_t a : {quad.triangles[0].x, quad.triangles[0].y, quad.triangles[0].z})
        for (std::uint32_t b : {quad.triangles[1].x, quad.triangles[1].y, quad.triangles[1].z})
            if (a == b) mean += 0.5f * radiance[a];
    const PrtRenderer prt(quad, transfer, 3);
    Camera cam = frontCamera(64, 64);
    cam.eye = glm::vec3(0, 0, 1.0f / std::tan(glm::radians(30.0f))); // the quad fills the 60° view
    const Image img = prt.render(cam, light, glm::vec3(1.0f), 2);
    // The four pixels around the centre: their mean is the centre's value up to the
    // gradient across a sub-pixel.
    float centre = 0;
    for (int y : {31, 32})
        for (int x : {31, 32}) centre += 0.25f * img.row(y)[4 * x];
    EXPECT_NEAR(centre, mean.x, 0.02f * mean.x);
    // Outside the mesh: nothing. Pull the camera back so the border is background.
    cam.eye *= 3.0f;
    const Image far = prt.render(cam, light, glm::vec3(1.0f), 2);
    EXPECT_EQ(far.row(0)[3], 0.0f);
    EXPECT_EQ(far.row(0)[0], 0.0f);
    EXPECT_EQ(far.row(32)[4 * 32 + 3], 1.0f);
    EXPECT_THROW(PrtRenderer(quad, std::vector<float>(5), 3), Error);
    EXPECT_THROW(prt.render(cam, std::vector<glm::vec3>(16), glm::vec3(1.0f)), Error);
}

// evaluatePrt against environments whose SH projection loses nothing (uniform; linear in
// the direction: bands 0-1), where only the bake's and the reference's noise remain, and one
// it cannot hold (a small bright patch), where the band limit shows.
// Per texel: the same random transfer in every texel of the maps gives the CPU reference's
// radiance at every pixel (the maps sampled and dotted per pixel); a map whose band 0 rises
// along u gives pixels rising across the quad, as the per-vertex bake cannot with two
// triangles.
TEST(PrtRender, TransferMapsShadePerPixel) {
    gpu::EglContext context;
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-0.3f, 0.3f);
    const Mesh quad = makeQuad({-4, -4, 0}, {8, 0, 0}, {0, 8, 0});
    for (int order : {3, 4}) {
        const std::size_t n = std::size_t(order * order);
        std::vector<float> one(n);
        for (auto& t : one) t = u(rng);
        one[0] = 1.5f;
        PrtMaps maps;
        maps.order = order;
        for (std::size_t k = 0; k < n; ++k) {
            Image m(16, 16, 1);
            std::fill(m.data(), m.data() + m.pixelCount(), one[k]);
            maps.maps.push_back(std::move(m));
        }
        const std::vector<glm::vec3> light = randomLight(order, rng);
        const glm::vec3 albedo(0.8f, 0.5f, 0.25f);
        const PrtRenderer prt(quad, maps);
        const Image img = prt.render(frontCamera(32, 24), light, albedo, 1);
        const glm::vec3 want = prtVertexRadiance(one, order, light, albedo)[0];
        for (int y = 0; y < img.height(); ++y)
            for (int x = 0; x < img.width(); ++x)
                for (int c = 0; c < 3; ++c)
                    ASSERT_NEAR(img.row(y)[4 * x + c], want[c], 1e-5f * want[c]) << x << "," << y;
    }
    // A ramp along u in band 0: the image's columns follow it (the view spans the middle).
    PrtMaps ramp;
    ramp.order = 3;
    for (int k = 0; k < 9; ++k) {
        Image m(64, 64, 1);
        for (int y = 0; y < 64; ++y)
            for (int x = 0; x < 64; ++x) m.row(y)[x] = k == 0 ? (x + 0.5f) / 64.0f : 0.0f;
        ramp.maps.push_back(std::move(m));
    }
    std::vector<glm::vec3> light(9, glm::vec3(0.0f));
    light[0] = glm::vec3(100.0f);
    const Image img = PrtRenderer(quad, ramp).render(frontCamera(32, 24), light, glm::vec3(1), 1);
    float previous = -1;
    for (int x = 0; x < 32; x += 4) {
        const float v = img.row(12)[4 * x];
        EXPECT_GT(v, previous) << x;
        previous = v;
    }
    PrtMaps wrong; // order 3 with one map
    wrong.maps.emplace_back(64, 64, 1);
    EXPECT_THROW(PrtRenderer(quad, wrong), Error);
}

TEST(PrtEval, BandLimitedEnvironmentsAreExactAndASharpOneIsNot) {
    Mesh scene = makeQuad({-3, 0, -3}, {0, 0, 6}, {6, 0, 0}, 8);
    scene.append(makeSphere({0, 1.2f, 0}, 1.0f, 24));
    EmbreeDevice device;
    const EmbreeScene rt(device, scene);
    auto envOf = [](auto radiance) {
        Image e(256, 128, 3);
        for (int y = 0; y < 128; ++y)
            for (int x = 0; x < 256; ++x)
                e.setRgb(x, y, radiance(env::equirectTexelDirection(x, y, 256, 128)));
        return e;
    };
    // Enough rays that the bake's noise (and the reference's) stays under 1%.
    PrtParams p;
    p.samples = 1024;
    const int orders[] = {3, 4};
    constexpr int kReference = 16384;
    const auto uniform = evaluatePrt(rt, scene, envOf([](glm::vec3) { return glm::vec3(100.0f); }),
                                     p, orders, kReference);
    const auto linear = evaluatePrt(
        rt, scene, envOf([](glm::vec3 d) { return glm::vec3(100.0f + 60.0f * d.y + 30.0f * d.x); }),
        p, orders, kReference);
    const auto sharp = evaluatePrt(
        rt, scene, envOf([](glm::vec3 d) { return glm::vec3(d.y > 0.95f ? 5000.0f : 20.0f); }), p,
        orders, kReference);
    ASSERT_EQ(uniform.orders.size(), 2u);
    EXPECT_NEAR(uniform.meanIrradiance, 3.14159 * 100 * 0.8, 3.14159 * 100 * 0.2); // AO < 1
    for (int k = 0; k < 2; ++k) {
        EXPECT_LT(uniform.orders[std::size_t(k)].rmse, 0.01) << "order " << 3 + k;
        EXPECT_LT(std::abs(uniform.orders[std::size_t(k)].bias), 0.003) << "order " << 3 + k;
        EXPECT_LT(linear.orders[std::size_t(k)].rmse, 0.01) << "order " << 3 + k;
        EXPECT_GT(sharp.orders[std::size_t(k)].rmse, 0.05) << "order " << 3 + k;
    }
}

// The reference itself under a sharp light, where multiple importance sampling matters: an
// open plane facing up under a small bright cap (5°, 10^4 above a dim sky) receives the
// texel sum of L cos dω (env::exactIrradiance), which cosine-weighted rays alone would
// catch ~1 ray in 130 at this sample count.
TEST(PrtEval, TheReferenceConvergesUnderASmallBrightCap) {
    const Mesh plane = makeQuad({-1, 0, 1}, {2, 0, 0}, {0, 0, -2}, 4); // facing +Y
    EmbreeDevice device;
    const EmbreeScene rt(device, plane);
    Image env(512, 256, 3);
    const float cap = std::cos(glm::radians(5.0f));
    for (int y = 0; y < 256; ++y)
        for (int x = 0; x < 512; ++x)
            env.setRgb(
                x, y, glm::vec3(env::equirectTexelDirection(x, y, 512, 256).y > cap ? 1e4f : 1.0f));
    PrtParams p;
    p.samples = 16;
    const int orders[] = {3};
    const auto e = evaluatePrt(rt, plane, env, p, orders, 256);
    const double want = env::exactIrradiance(env, glm::vec3(0, 1, 0)).y;
    EXPECT_NEAR(e.meanIrradiance, want, 0.01 * want);
    EXPECT_GT(want, 1e4 * 3.14159 * 0.005); // the cap dominates: pi L sin²(5°) = 0.0076 pi L
}

} // namespace chiaro::render
