// The shadow plan's geometry on the CPU: the split scheme, the slices' spheres, texel
// snapping, the atlas's allocator and the plan's degradation when the atlas is full.
#include "chiaro/core/error.h"
#include "chiaro/render/shadows.h"

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <gtest/gtest.h>
#include <random>

using namespace chiaro;
using namespace chiaro::render;

// λ = 1 is the logarithmic scheme z_i = n (f/n)^(i/N), λ = 0 the uniform one; the ends are
// the range's.
TEST(Shadows, PracticalSplitsBlendTheLogarithmicAndUniformSchemes) {
    const auto log = cascadeSplits(0.1f, 100.0f, 4, 1.0f);
    const auto uni = cascadeSplits(0.1f, 100.0f, 4, 0.0f);
    const auto mid = cascadeSplits(0.1f, 100.0f, 4, 0.75f);
    ASSERT_EQ(log.size(), 5u);
    for (int i = 0; i <= 4; ++i) {
        EXPECT_NEAR(log[std::size_t(i)], 0.1f * std::pow(1000.0f, float(i) / 4),
                    1e-3f * log[std::size_t(i)]);
        EXPECT_NEAR(uni[std::size_t(i)], 0.1f + 99.9f * float(i) / 4, 1e-4f);
        EXPECT_NEAR(mid[std::size_t(i)], 0.75f * log[std::size_t(i)] + 0.25f * uni[std::size_t(i)],
                    1e-3f);
    }
    EXPECT_EQ(mid.front(), 0.1f);
    EXPECT_EQ(mid.back(), 100.0f);
}

// Every corner of a slice lies in its sphere, and the sphere is no larger than it must be:
// its farthest corner is on it.
TEST(Shadows, SliceSphereHoldsTheSlicesCornersTightly) {
    Camera cam;
    cam.eye = {1, 2, 3};
    cam.target = {0, 1, -4};
    cam.fovYDegrees = 60;
    cam.width = 1920;
    cam.height = 1080;
    const glm::vec3 f = glm::normalize(cam.target - cam.eye);
    const glm::vec3 r = glm::normalize(glm::cross(f, cam.up)), u = glm::cross(r, f);
    const float ty = std::tan(glm::radians(30.0f)), tx = ty * cam.aspect();
    for (auto [z0, z1] : {std::pair{0.1f, 2.0f}, std::pair{2.0f, 6.0f}, std::pair{30.0f, 31.0f}}) {
        const auto [c, radius] = frustumSliceSphere(cam, z0, z1);
        float farthest = 0;
        for (float z : {z0, z1})
            for (float sx : {-1.0f, 1.0f})
                for (float sy : {-1.0f, 1.0f}) {
                    const glm::vec3 p = cam.eye + z * (f + sx * tx * r + sy * ty * u);
                    farthest = std::max(farthest, glm::length(p - c));
                }
        EXPECT_LE(farthest, radius * (1 + 1e-5f)) << z0;
        EXPECT_GE(farthest, radius * (1 - 1e-4f)) << z0;
    }
}

// A cascade moves only in whole texels: a fixed world point lands on the same place within
// its texel whatever the camera's slice centre, so a static edge does not shimmer.
TEST(Shadows, CascadesSnapToWholeTexels) {
    const glm::vec3 dir = glm::normalize(glm::vec3(0.3f, -1.0f, 0.2f));
    const glm::vec3 point(0.37f, 0.0f, -1.21f);
    const int size = 1024;
    float fraction = -1;
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> jitter(-0.3f, 0.3f);
    for (int i = 0; i < 20; ++i) {
        const glm::vec3 centre(jitter(rng), jitter(rng), jitter(rng));
        const ShadowView v = cascadeView(dir, centre, 4.0f, size, glm::vec3(0), 20.0f);
        const glm::vec4 c = v.worldToClip * glm::vec4(point, 1);
        const float texel = (c.x * 0.5f + 0.5f) * float(size);
        const float f = texel - std::floor(texel);
        if (fraction < 0) fraction = f;
        EXPECT_NEAR(f, fraction, 2e-3f) << i;
        // The depth range holds every caster of the scene's sphere.
        EXPECT_GE(v.zFar - v.zNear, 40.0f - 1e-3f);
    }
}

// The point-light face a direction picks sees it inside its own tile, with the border.
TEST(Shadows, PointFacesHoldTheDirectionsTheyAreChosenFor) {
    Light l;
    l.position = {1, 2, 3};
    const auto views = pointViews(l, 512, 4, glm::vec3(0), 10.0f);
    std::mt19937 rng(5);
    std::normal_distribution<float> g;
    for (int i = 0; i < 2000; ++i) {
        const glm::vec3 d = glm::normalize(glm::vec3(g(rng), g(rng), g(rng)));
        const glm::vec4 c =
            views[std::size_t(pointFace(d))].worldToClip * glm::vec4(l.position + 2.0f * d, 1);
        ASSERT_GT(c.w, 0) << i;
        // Within the face's 90° (the tile less its 4-texel border on each side).
        const float inner = 1.0f - 8.0f / 512.0f + 1e-4f;
        EXPECT_LE(std::abs(c.x / c.w), inner) << i;
        EXPECT_LE(std::abs(c.y / c.w), inner) << i;
    }
}

TEST(Shadows, AtlasAllocatorPacksSquaresWithoutOverlap) {
    AtlasAllocator a(1024);
    std::vector<std::array<int, 3>> tiles;
    for (int size : {512, 256, 256, 128, 64, 64, 256, 128})
        if (auto t = a.allocate(size)) tiles.push_back({(*t)[0], (*t)[1], size});
    ASSERT_EQ(tiles.size(), 8u);
    long area = 0;
    for (std::size_t i = 0; i < tiles.size(); ++i) {
        const auto [x, y, s] = tiles[i];
        EXPECT_EQ(x % s, 0);
        EXPECT_EQ(y % s, 0);
        EXPECT_LE(x + s, 1024);
        EXPECT_LE(y + s, 1024);
        area += long(s) * s;
        for (std::size_t j = 0; j < i; ++j) {
            const auto [x2, y2, s2] = tiles[j];
            const bool apart = x + s <= x2 || x2 + s2 <= x || y + s <= y2 || y2 + s2 <= y;
            EXPECT_TRUE(apart) << i << " overlaps " << j;
        }
    }
    // What is left takes exactly the rest, then nothing.
    int left = int((1024L * 1024 - area) / (64 * 64));
    for (int k = 0; k < left; ++k) EXPECT_TRUE(a.allocate(64)) << k;
    EXPECT_FALSE(a.allocate(64));
    EXPECT_FALSE(a.allocate(100)); // not a power of two
}

// More lights than the atlas or the mask holds: smaller tiles first, then no shadow, each
// with a warning that names the light; never a failure.
TEST(Shadows, PlanDegradesWhenTheAtlasOrTheMaskIsFull) {
    std::vector<Light> lights(12);
    for (std::size_t i = 0; i < lights.size(); ++i) lights[i].position = {float(i), 2, 0};
    Light sun;
    sun.type = Light::Type::Directional;
    lights.push_back(sun);
    ShadowSettings s;
    s.atlasSize = 256;
    // The sun's 4 cascades take 64² each (a quarter), a point light's 6 faces 64² each (the
    // least tile): two fit in the rest, the other ten find the atlas full.
    ShadowPlan plan = planShadows(lights, s);
    ASSERT_EQ(plan.lights.size(), 3u);
    EXPECT_EQ(plan.lights[0].light, 12); // the directional light first, with its cascades
    EXPECT_EQ(plan.lights[0].viewCount, 4);
    EXPECT_EQ(plan.lights[0].tileSize, 64);
    EXPECT_EQ(plan.lights[1].viewCount, 6);
    EXPECT_EQ(plan.lights[1].tileSize, 64);
    ASSERT_EQ(plan.warnings.size(), 10u);
    for (const std::string& w : plan.warnings)
        EXPECT_NE(w.find("atlas is full"), std::string::npos) << w;
    EXPECT_EQ(plan.warnings[0].rfind("light 2 (point)", 0), 0u) << plan.warnings[0];
    // A large atlas: the mask's 8 channels are the limit.
    s.atlasSize = 4096;
    plan = planShadows(lights, s);
    ASSERT_EQ(plan.lights.size(), 8u);
    for (std::size_t k = 0; k < plan.lights.size(); ++k) EXPECT_EQ(plan.lights[k].channel, int(k));
    ASSERT_EQ(plan.warnings.size(), 5u);
    EXPECT_NE(plan.warnings[0].find("past the 8 shadowed lights"), std::string::npos);
    EXPECT_EQ(plan.channelOf(12), 0);
    EXPECT_EQ(plan.channelOf(11), -1);
    ShadowSettings bad;
    bad.atlasSize = 1000;
    EXPECT_THROW(bad.validate(), ParameterError);
    bad = {};
    bad.maxLights = 9;
    EXPECT_THROW(bad.validate(), ParameterError);
    bad = {};
    bad.pcfRadius = NAN;
    EXPECT_THROW(bad.validate(), ParameterError);
}
