// SH of order 3 and 4: the basis is orthonormal (its projection of each basis function is a
// unit vector), order 3 is projectSh9, and ShRotation turns functions: point values of the
// rotated coefficients equal the function at the turned-back point (1e-5), and turning an
// equirect by whole texel columns equals turning its coefficients.
#include "chiaro/core/error.h"
#include "chiaro/env/environment.h"
#include "chiaro/env/sh.h"
#include "chiaro/env/sh9.h"
#include "chiaro/testing/test_util.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <random>

namespace chiaro::env {
namespace {

Image equirectOf(int W, const std::function<glm::vec3(glm::vec3)>& radiance) {
    return chiaro::testing::makeImage(
        W, W / 2, [&](int x, int y) { return radiance(equirectTexelDirection(x, y, W, W / 2)); });
}

glm::mat3 axisAngle(glm::vec3 axis, float radians) {
    axis = glm::normalize(axis);
    const float c = std::cos(radians), s = std::sin(radians);
    const glm::mat3 K(glm::vec3(0, axis.z, -axis.y), glm::vec3(-axis.z, 0, axis.x),
                      glm::vec3(axis.y, -axis.x, 0));
    return glm::mat3(1.0f) + s * K + (1 - c) * K * K;
}

} // namespace

TEST(Sh, TheBasisIsOrthonormal) {
    for (int j = 0; j < 16; ++j) {
        const Image e =
            equirectOf(512, [&](glm::vec3 d) { return glm::vec3(shBasis(d)[std::size_t(j)]); });
        const std::vector<glm::vec3> c = projectSh(e, 4);
        for (int i = 0; i < 16; ++i)
            EXPECT_NEAR(c[std::size_t(i)].x, i == j ? 1.0f : 0.0f, 2e-4f)
                << "<Y" << i << ", Y" << j << ">";
    }
}

TEST(Sh, OrderThreeIsTheIrradianceProjection) {
    const Image e = equirectOf(256, [](glm::vec3 d) {
        return glm::vec3(1 + d.x, 2 + d.y * d.z, std::exp(4 * (d.y - 1)) * 50);
    });
    const Sh9 nine = projectSh9(e);
    const std::vector<glm::vec3> c = projectSh(e, 3);
    ASSERT_EQ(c.size(), 9u);
    for (std::size_t i = 0; i < 9; ++i)
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(c[i][k], nine.radiance[i][k], 1e-4f * 50);
    EXPECT_EQ(projectSh(e, 1).size(), 1u);
    EXPECT_THROW(projectSh(e, 5), Error);
    EXPECT_THROW(projectSh(Image(8, 4, 1), 3), Error);
}

TEST(Sh, RotatedCoefficientsDescribeTheTurnedFunction) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1, 1);
    for (int trial = 0; trial < 8; ++trial) {
        const glm::mat3 R = axisAngle({u(rng), u(rng), u(rng)}, 3.0f * u(rng));
        for (int order : {1, 2, 3, 4}) {
            std::vector<glm::vec3> c(std::size_t(order * order));
            for (auto& x : c) x = {u(rng), u(rng), u(rng)};
            const std::vector<glm::vec3> turned = ShRotation(R, order).apply(c);
            for (int k = 0; k < 50; ++k) {
                const glm::vec3 d = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)));
                const glm::vec3 want = evaluateSh(c, glm::transpose(R) * d);
                const glm::vec3 got = evaluateSh(turned, d);
                for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(got[ch], want[ch], 1e-5f);
            }
        }
    }
    // Band 0 is invariant, and the identity maps every coefficient to itself.
    const ShRotation id(glm::mat3(1.0f), 4);
    for (int i = 0; i < 16; ++i)
        for (int j = 0; j < 16; ++j) EXPECT_NEAR(id.at(i, j), i == j ? 1.0f : 0.0f, 1e-6f);
    EXPECT_THROW(ShRotation(glm::mat3(2.0f), 3), Error);
    glm::mat3 shear(1.0f);
    shear[1][0] = 0.5f; // determinant 1, not orthonormal
    EXPECT_THROW(ShRotation(shear, 3), Error);
    EXPECT_THROW(ShRotation(glm::mat3(1.0f), 3).apply(std::vector<glm::vec3>(16)), Error);
}

// Turning an equirect about +Y by whole texel columns moves texels without resampling, so
// its projection must equal the rotated projection of the original to float precision.
TEST(Sh, TurningTheEnvironmentEqualsTurningItsCoefficients) {
    const int W = 128;
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0, 1);
    Image e(W, W / 2, 3);
    for (int y = 0; y < W / 2; ++y)
        for (int x = 0; x < W; ++x) e.setRgb(x, y, {u(rng), u(rng) * 4, u(rng) * u(rng)});
    for (int shift : {1, 16, 45}) {
        const float degrees = 360.0f * float(shift) / float(W);
        const Image turned = rotateEquirect(e, degrees);
        const std::vector<glm::vec3> want = projectSh(turned, 4);
        const std::vector<glm::vec3> got =
            ShRotation(rotationAboutY(degrees), 4).apply(projectSh(e, 4));
        const float scale = want[0].y; // the largest coefficient
        for (std::size_t i = 0; i < 16; ++i)
            for (int ch = 0; ch < 3; ++ch)
                EXPECT_NEAR(got[i][ch], want[i][ch], 1e-5f * scale) << shift << " columns, L" << i;
    }
}

} // namespace chiaro::env
