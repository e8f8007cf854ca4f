#include "orbit_camera.h"

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <gtest/gtest.h>

using namespace chiaro;
using namespace chiaro::viewer;

TEST(OrbitCamera, TakesACameraAndGivesItBack) {
    Camera c;
    c.eye = {3, 2, 5};
    c.target = {1, 0.5f, -1};
    c.fovYDegrees = 40;
    const Camera back = OrbitCamera(c).camera(c.width, c.height);
    EXPECT_NEAR(glm::distance(back.eye, c.eye), 0.0f, 1e-5f);
    EXPECT_NEAR(glm::distance(back.target, c.target), 0.0f, 1e-6f);
    EXPECT_EQ(back.fovYDegrees, 40);
}

TEST(OrbitCamera, ADragOfNPixelsTurnsNQuarterDegreesAboutTheCentre) {
    Camera c;
    c.eye = {0, 0, 4};
    c.target = {0, 0, 0};
    OrbitCamera o(c);
    o.drag(360.0f, 0.0f); // 90°: the eye swings from +Z to -X (the scene turns with the mouse)
    const Camera turned = o.camera(64, 64);
    EXPECT_NEAR(turned.eye.x, -4.0f, 1e-4f);
    EXPECT_NEAR(turned.eye.z, 0.0f, 1e-4f);
    EXPECT_NEAR(glm::length(turned.eye - turned.target), 4.0f, 1e-4f);
    o.drag(0.0f, 120.0f); // 30° down onto the centre: the eye rises
    EXPECT_NEAR(o.camera(64, 64).eye.y, 4.0f * std::sin(glm::radians(30.0f)), 1e-4f);
    o.drag(0.0f, 1e5f); // pitch stops short of the pole (the up vector stays valid)
    EXPECT_NEAR(o.pitchDegrees(), OrbitCamera::kMaxPitchDegrees, 1e-4f);
    EXPECT_NO_THROW(o.camera(64, 64).validate());
}

TEST(OrbitCamera, FlyTurnsTheViewAndKeepsTheEye) {
    Camera c;
    c.eye = {1, 1, 1};
    c.target = {1, 1, 0};
    OrbitCamera o(c);
    o.setFly(true);
    o.drag(100.0f, 40.0f);
    EXPECT_NEAR(glm::distance(o.camera(64, 64).eye, c.eye), 0.0f, 1e-5f);
    o.fly(2.0f, 0.0f, 0.0f);
    EXPECT_NEAR(glm::distance(o.camera(64, 64).eye, c.eye), 2.0f, 1e-4f);
}

TEST(OrbitCamera, FramesBoundsWholly) {
    Bounds b;
    b.lo = {-1, -1, -1};
    b.hi = {3, 1, 1};
    OrbitCamera o;
    o.frame(b, 45.0f);
    const Camera c = o.camera(100, 100);
    EXPECT_NEAR(glm::distance(c.target, glm::vec3(1, 0, 0)), 0.0f, 1e-5f);
    // The bounding sphere fits the vertical field of view.
    EXPECT_GE(glm::distance(c.eye, c.target) * std::sin(glm::radians(22.5f)), b.radius());
}

TEST(OrbitCamera, ACameraLookingStraightDownStaysValidAndResetKeepsTheMode) {
    Camera c;
    c.eye = {0, 5, 0};
    c.target = {0, 0, 0};
    c.up = {0, 0, -1}; // valid for the input, not for an orbit with +Y up
    OrbitCamera o(c);
    EXPECT_NEAR(o.pitchDegrees(), OrbitCamera::kMaxPitchDegrees, 1e-4f);
    EXPECT_NO_THROW(o.camera(64, 64).validate());
    o.setFly(true);
    o.speed = 7.0f;
    Camera d;
    d.eye = {1, 1, 1};
    d.target = {0, 1, 0};
    o.reset(d);
    EXPECT_TRUE(o.flying());
    EXPECT_EQ(o.speed, 7.0f);
    EXPECT_NEAR(glm::distance(o.camera(64, 64).eye, d.eye), 0.0f, 1e-5f);
}
