#include "chiaro/core/color.h"

#include <gtest/gtest.h>

using namespace chiaro;

TEST(Color, Rec709LuminanceWeightsSumToOne) {
    EXPECT_NEAR(luminance(glm::vec3(1)), 1.0f, 1e-6f);
    EXPECT_FLOAT_EQ(luminance(glm::vec3(0, 1, 0)), 0.7152f);
}

TEST(Color, SrgbKnownValues) {
    EXPECT_FLOAT_EQ(srgbOetf(0.0f), 0.0f);
    EXPECT_NEAR(srgbOetf(1.0f), 1.0f, 1e-6f);
    EXPECT_NEAR(srgbOetf(0.18f), 0.4614f, 1e-4f);   // mid grey encodes to ~118/255
    EXPECT_NEAR(srgbOetf(0.002f), 0.02584f, 1e-6f); // linear toe: 12.92 x
    for (float v = 0; v <= 1.0f; v += 0.01f) EXPECT_NEAR(srgbEotf(srgbOetf(v)), v, 2e-6f);
}

TEST(Color, XyzRoundTripAndWhite) {
    const glm::vec3 xyz = rec709ToXyz(glm::vec3(1));
    EXPECT_NEAR(xyz.x, 0.95047f, 1e-4f); // D65 white
    EXPECT_NEAR(xyz.y, 1.0f, 1e-4f);
    EXPECT_NEAR(xyz.z, 1.08883f, 1e-4f);
    const glm::vec3 c(0.3f, 0.5f, 0.9f);
    const glm::vec3 back = xyzToRec709(rec709ToXyz(c));
    EXPECT_NEAR(back.x, c.x, 1e-5f);
    EXPECT_NEAR(back.z, c.z, 1e-5f);
    EXPECT_NEAR(rec709ToXyz(c).y, luminance(c), 1e-4f);
}
