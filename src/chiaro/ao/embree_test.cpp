#include "chiaro/ao/embree.h"
#include "chiaro/core/error.h"
#include "chiaro/scene/procedural.h"

#include <gtest/gtest.h>

using namespace chiaro;

// Embree reports errors through the device's callback; `check` turns them into
// exceptions that name the call and carry Embree's message.
TEST(Embree, ErrorsBecomeExceptionsWithEmbreesMessage) {
    EmbreeDevice device;
    EXPECT_NO_THROW(device.check("nothing"));
    RTCGeometry geom = rtcNewGeometry(device.get(), RTCGeometryType(12345)); // no such type
    try {
        device.check("making a geometry of an unknown type");
        ADD_FAILURE() << "no exception";
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("making a geometry of an unknown type"), std::string::npos) << m;
        EXPECT_NE(m.find("invalid"), std::string::npos) << m;
        EXPECT_NE(m.find("Embree"), std::string::npos) << m;
    }
    if (geom) rtcReleaseGeometry(geom);
    EXPECT_NO_THROW(device.check("after the error was reported")); // errors are consumed
}

TEST(Embree, SceneBuildsAndReportsItsBuildTime) {
    EmbreeDevice device;
    const Mesh sphere = makeSphere({0, 0, 0}, 1.0f, 32);
    EmbreeScene scene(device, sphere);
    EXPECT_NE(scene.get(), nullptr);
    EXPECT_GT(scene.buildSeconds(), 0.0);
    RTCRayHit rh{};
    rh.ray = {0, 0, 5, 0, 0, 0, -1, 0, 100, 0xFFFFFFFFu, 0, 0};
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    rtcIntersect1(scene.get(), &context, &rh);
    ASSERT_NE(rh.hit.geomID, RTC_INVALID_GEOMETRY_ID);
    EXPECT_NEAR(rh.ray.tfar, 4.0f, 1e-3f); // hits the unit sphere's pole
}
