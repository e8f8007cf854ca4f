// Preetham's sky against its own published formulas and values, and the sun's disc against
// the directional light it stands for.
#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/env/environment.h"
#include "chiaro/env/sky.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <gtest/gtest.h>

namespace chiaro::env {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(Sky, ZenithLuminanceIsPreethamsFormula) {
    for (const float T : {2.0f, 2.5f, 4.0f, 8.0f})
        for (const float elevation : {10.0f, 35.0f, 60.0f, 85.0f}) {
            SkyParams p;
            p.turbidity = T;
            p.sunElevationDegrees = elevation;
            const double ts = (90.0 - elevation) * kPi / 180.0;
            const double chi = (4.0 / 9.0 - T / 120.0) * (kPi - 2 * ts);
            const double Yz = 1000 * ((4.0453 * T - 4.9710) * std::tan(chi) - 0.2155 * T + 2.4192);
            EXPECT_NEAR(preethamZenithLuminance(T, float(ts)), Yz, 1e-3 * Yz);
            // The distribution is normalised to it: the zenith texel's luminance is Yz.
            EXPECT_NEAR(luminance(skyRadiance(p, {0, 1, 0})), Yz, 5e-3 * Yz)
                << "T " << T << " elevation " << elevation;
        }
}

TEST(Sky, AClearSkyIsBlueAndBrightestNearTheSun) {
    SkyParams p;
    p.turbidity = 2.5f;
    p.sunElevationDegrees = 30;
    const glm::vec3 zenith = skyRadiance(p, {0, 1, 0});
    EXPECT_GT(zenith.z, zenith.x * 1.2f);
    const glm::vec3 s = p.sunDirection();
    const glm::vec3 nearSun = skyRadiance(p, glm::normalize(s + glm::vec3(0, 0.05f, 0)));
    const glm::vec3 opposite = skyRadiance(p, glm::normalize(glm::vec3(-s.x, s.y, -s.z)));
    EXPECT_GT(luminance(nearSun), 3 * luminance(opposite));
    // Preetham's figure 5 range for a clear day: a zenith of a few kcd/m².
    EXPECT_GT(luminance(zenith), 2000.0f);
    EXPECT_LT(luminance(zenith), 12000.0f);
}

TEST(Sky, TheSunsIlluminanceFollowsTheAirMass) {
    SkyParams p;
    p.turbidity = 2.0f;
    p.sunElevationDegrees = 90;
    const float overhead = sunIlluminance(p);
    // Clear-sky direct normal illuminance with the sun overhead: about 100 klx (Darula &
    // Kittler's extraterrestrial 133 klx less the clear atmosphere's ~20-25%).
    EXPECT_GT(overhead, 95000.0f);
    EXPECT_LT(overhead, 115000.0f);
    p.sunElevationDegrees = 10;
    const float low = sunIlluminance(p);
    EXPECT_LT(low, 0.7f * overhead); // air mass 5.6
    p.turbidity = 6;
    EXPECT_LT(sunIlluminance(p), low);
    EXPECT_NEAR(sunSolidAngle(), 6.72e-5, 0.05e-5);
}

TEST(Sky, TheSunDiscCarriesTheDirectionalLightsIlluminance) {
    for (const int width : {64, 512, 4096}) {
        SkyParams p;
        p.sunElevationDegrees = 40;
        p.sunAzimuthDegrees = 25;
        const Image with = skyEquirect(p, width, true);
        const Image without = skyEquirect(p, width, false);
        // The disc's texels, less the sky they replace, integrate to the light's lux.
        const glm::vec3 s = p.sunDirection();
        double E = 0;
        for (int y = 0; y < with.height(); ++y)
            for (int x = 0; x < width; ++x) {
                const double d = luminance(with.rgb(x, y)) - luminance(without.rgb(x, y));
                if (d != 0)
                    E += luminance(with.rgb(x, y)) * equirectTexelSolidAngle(y, width, width / 2);
            }
        const Light sun = sunLight(p);
        EXPECT_NEAR(E, sun.intensity, 1e-3 * sun.intensity) << width;
        EXPECT_NEAR(glm::dot(-sun.direction, s), 1.0f, 1e-6f);
    }
    // At 4096 texels the disc's radiance is the physical one, about 1.5e9 cd/m².
    SkyParams p;
    p.sunElevationDegrees = 60;
    EXPECT_NEAR(sunIlluminance(p) / sunSolidAngle(), 1.45e9, 0.2e9);
}

TEST(Sky, TheGroundReflectsTheSkyAndTheSun) {
    SkyParams p;
    p.groundAlbedo = 0.3f;
    const glm::vec3 g = skyRadiance(p, {0, -1, 0});
    const double sunOnGround = sunIlluminance(p) * std::sin(p.sunElevationDegrees * kPi / 180);
    EXPECT_GT(luminance(g), 0.3 * sunOnGround / kPi); // plus the sky's share
    EXPECT_LT(luminance(g), 0.3 * 1.6 * sunOnGround / kPi);
    p.groundAlbedo = 0;
    EXPECT_EQ(luminance(skyRadiance(p, {0, -1, 0})), 0.0f);
}

// The renderer's view of the sky: the map without its disc, the disc and the light from one
// sun, and a rotation that turns the sun with the sky (+90° takes the -Z azimuth to -X).
TEST(Sky, SkyLightingTurnsItsSunWithTheSky) {
    SkyParams p;
    p.sunElevationDegrees = 30;
    p.sunAzimuthDegrees = 0; // towards -Z
    const SkyLighting still = skyLighting(p, 0, 64), turned = skyLighting(p, 90, 64);
    EXPECT_NEAR(glm::distance(still.environment.sunDirection, p.sunDirection()), 0.0f, 1e-6f);
    EXPECT_NEAR(glm::dot(-still.sun.direction, still.environment.sunDirection), 1.0f, 1e-6f);
    const glm::vec3 d = turned.environment.sunDirection;
    EXPECT_NEAR(d.x, -std::cos(glm::radians(30.0f)), 1e-5f);
    EXPECT_NEAR(d.z, 0.0f, 1e-5f);
    EXPECT_NEAR(glm::dot(-turned.sun.direction, d), 1.0f, 1e-6f);
    EXPECT_EQ(turned.environment.rotationDegrees, 90.0f);
    // The disc's luminance times its solid angle is the light's illuminance, and the map
    // lighting the scene has no disc (its brightest texel is far below the disc's).
    EXPECT_NEAR(still.environment.sunLuminance * sunSolidAngle(), still.sun.intensity,
                1e-3 * still.sun.intensity);
    float brightest = 0;
    const Image& map = *still.environment.radiance;
    for (int y = 0; y < map.height(); ++y)
        for (int x = 0; x < map.width(); ++x)
            brightest = std::max(brightest, luminance(map.rgb(x, y)));
    EXPECT_LT(brightest, 1e-3f * still.environment.sunLuminance);
}

TEST(Sky, ParametersOutsideTheModelAreRefused) {
    SkyParams p;
    p.turbidity = 1;
    EXPECT_THROW(p.validate(), ParameterError);
    p = {};
    p.sunElevationDegrees = -5;
    EXPECT_THROW(p.validate(), ParameterError);
    p = {};
    p.groundAlbedo = 2;
    EXPECT_THROW(p.validate(), ParameterError);
    EXPECT_THROW(skyEquirect({}, 7, true), ParameterError);
}

// The sun's colour follows its air mass: nearly white and a little warm overhead, orange near
// the horizon, redder in hazier air; always of luminance 1 (the light's lux stays the
// illuminance).
TEST(Sky, TheSunReddensTowardsTheHorizon) {
    SkyParams p;
    p.sunElevationDegrees = 90;
    const glm::vec3 noon = sunColour(p);
    EXPECT_NEAR(luminance(noon), 1.0f, 1e-5f);
    EXPECT_GT(noon.x, noon.y);
    EXPECT_GT(noon.y, noon.z);
    EXPECT_GT(noon.z / noon.x, 0.7f); // about 5000 K: white on a D65 display, a little warm
    p.sunElevationDegrees = 3;
    const glm::vec3 low = sunColour(p);
    EXPECT_NEAR(luminance(low), 1.0f, 1e-5f);
    EXPECT_LT(low.z / low.x, 0.1f);
    p.turbidity = 6;
    EXPECT_LT(sunColour(p).z / sunColour(p).x, low.z / low.x);
    EXPECT_EQ(sunLight(p).colour, sunColour(p));
}

} // namespace
} // namespace chiaro::env
