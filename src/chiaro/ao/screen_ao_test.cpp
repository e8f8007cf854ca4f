#include "chiaro/ao/screen_ao.h"
#include "chiaro/scene/procedural.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>

using namespace chiaro;

namespace {
constexpr float kHuge = 1e3f;
// An infinite wall on an infinite floor: every direction towards the wall hits it, so
// every point of the floor *and* of the wall has AO exactly 1/2, at any distance from the
// corner.
Mesh corner() {
    Mesh m = makeQuad({-kHuge, 0, kHuge}, {2 * kHuge, 0, 0}, {0, 0, -2 * kHuge});
    m.append(makeQuad({0, 0, kHuge}, {0, 0, -2 * kHuge}, {0, kHuge, 0}));
    return m;
}
} // namespace

TEST(ScreenAo, CornerIsHalfOccludedAndBuffersMatchTheCamera) {
    const Mesh scene = corner();
    EmbreeDevice device;
    EmbreeScene rt(device, scene);
    Camera cam;
    cam.eye = {3, 2, 3};
    cam.target = {0, 0.5f, 0};
    cam.width = 64;
    cam.height = 48;
    AoParams p;
    p.samples = 256;
    const ScreenAo s = renderScreenAo(rt, scene, cam, p, true);
    ASSERT_EQ(s.coveredPixels, std::size_t(64 * 48));
    double mean = 0;
    const glm::mat4 view = cam.view();
    for (int y = 0; y < cam.height; ++y)
        for (int x = 0; x < cam.width; ++x) {
            // Far from the corner the finite quads (1000 units) leak a little: ≤ 0.01.
            EXPECT_NEAR(s.ao.at(x, y), 0.5f, 0.06f) << x << "," << y;
            mean += s.ao.at(x, y);
            // Depth: the analytic hit of the pixel's ray with the floor or the wall.
            const Ray r = cam.primaryRay(float(x) + 0.5f, float(y) + 0.5f);
            const float tFloor = r.direction.y < 0 ? -r.origin.y / r.direction.y : INFINITY;
            const float tWall = r.direction.x < 0 ? -r.origin.x / r.direction.x : INFINITY;
            const bool onFloor = tFloor < tWall;
            const glm::vec3 hit = r.origin + std::min(tFloor, tWall) * r.direction;
            // The hit comes from barycentrics on 2000-unit quads: ~1e-4 of rounding.
            EXPECT_NEAR(s.depth.at(x, y), -(view * glm::vec4(hit, 1.0f)).z, 3e-4f);
            const glm::vec3 n =
                glm::mat3(view) * (onFloor ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0));
            EXPECT_NEAR(glm::dot(s.normal.rgb(x, y), n), 1.0f, 1e-5f);
        }
    EXPECT_NEAR(mean / (64 * 48), 0.5, 0.01);
    EXPECT_EQ(s.stats.rays, std::uint64_t(64 * 48) * 257u);
}

TEST(ScreenAo, EmptyViewIsOpenWithNoNaN) {
    const Mesh scene = makeSphere({0, 0, 0}, 1.0f, 16);
    EmbreeDevice device;
    EmbreeScene rt(device, scene);
    Camera cam;
    cam.eye = {0, 0, 5};
    cam.target = {0, 0, 10}; // looking away
    cam.width = 32;
    cam.height = 32;
    const ScreenAo s = renderScreenAo(rt, scene, cam, AoParams());
    EXPECT_EQ(s.coveredPixels, 0u);
    for (std::size_t i = 0; i < s.ao.pixelCount(); ++i) {
        EXPECT_EQ(s.ao.data()[i], 1.0f);
        EXPECT_EQ(s.depth.data()[i], 0.0f);
    }
}

TEST(ScreenAo, CameraInsideGeometrySeesTheInside) {
    const Mesh box = makeBox({-1, -1, -1}, {1, 1, 1});
    EmbreeDevice device;
    EmbreeScene rt(device, box);
    Camera cam;
    cam.eye = {0, 0, 0.5f};
    cam.target = {0, 0, -1};
    cam.width = 16;
    cam.height = 16;
    const ScreenAo s = renderScreenAo(rt, box, cam, AoParams());
    EXPECT_EQ(s.coveredPixels, 256u);
    for (std::size_t i = 0; i < s.ao.pixelCount(); ++i) EXPECT_EQ(s.ao.data()[i], 0.0f);
}
