#include "chiaro/core/error.h"
#include "chiaro/scene/camera.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

using namespace chiaro;

// A ray through a pixel centre must land on that pixel when projected with the same
// view and projection matrices the GPU uses (OpenGL clip space, row 0 at the top).
TEST(Camera, PrimaryRaysMatchTheOpenGlProjection) {
    Camera c;
    c.eye = {1, 2, 3};
    c.target = {0, 0.5f, -1};
    c.fovYDegrees = 50;
    c.width = 64;
    c.height = 48;
    const glm::mat4 vp = c.projection(0.1f, 100.0f) * c.view();
    for (float py : {0.5f, 10.5f, 47.5f})
        for (float px : {0.5f, 31.5f, 63.5f}) {
            const Ray r = c.primaryRay(px, py);
            const glm::vec4 clip = vp * glm::vec4(r.origin + 7.0f * r.direction, 1.0f);
            const glm::vec3 ndc = glm::vec3(clip) / clip.w;
            EXPECT_NEAR((ndc.x * 0.5f + 0.5f) * c.width, px, 1e-3f);
            EXPECT_NEAR((0.5f - ndc.y * 0.5f) * c.height, py, 1e-3f);        // row 0 on top
            const glm::vec2 back = c.project(r.origin + 7.0f * r.direction); // the inverse
            EXPECT_NEAR(back.x, px, 1e-3f);
            EXPECT_NEAR(back.y, py, 1e-3f);
        }
    EXPECT_NEAR(glm::dot(c.primaryRay(32, 24).direction, glm::normalize(c.target - c.eye)), 1.0f,
                1e-6f);
}

TEST(Camera, ValidateRefusesBadCameras) {
    Camera c;
    c.up = glm::normalize(c.target - c.eye);
    EXPECT_THROW(c.validate(), UsageError);
    c = Camera();
    c.fovYDegrees = 180;
    EXPECT_THROW(c.validate(), UsageError);
    c = Camera();
    c.width = 0;
    EXPECT_THROW(c.validate(), UsageError);
    EXPECT_NO_THROW(Camera().validate());
}

TEST(Camera, FrameBoundsKeepsEveryCornerInView) {
    Bounds b;
    b.lo = {-3, 0, -1};
    b.hi = {3, 2, 5};
    const Camera c = frameBounds(b, 320, 180, 40.0f);
    const glm::mat4 vp = c.projection(0.01f, 1000.0f) * c.view();
    float extent = 0;
    for (int k = 0; k < 8; ++k) {
        const glm::vec4 clip = vp * glm::vec4(k & 1 ? b.hi.x : b.lo.x, k & 2 ? b.hi.y : b.lo.y,
                                              k & 4 ? b.hi.z : b.lo.z, 1.0f);
        const float nx = std::abs(clip.x / clip.w), ny = std::abs(clip.y / clip.w);
        EXPECT_LE(nx, 1.0f);
        EXPECT_LE(ny, 1.0f);
        extent = std::max({extent, nx, ny});
    }
    EXPECT_GT(extent, 0.9f); // and tight: some corner is near the border
}
