#include "chiaro/ao/sampling.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <set>

using namespace chiaro;

TEST(Sampling, SobolFirstPointsAreTheKnownSequence) {
    const float d0[] = {0.0f, 0.5f, 0.25f, 0.75f, 0.125f, 0.625f, 0.375f, 0.875f};
    const float d1[] = {0.0f, 0.5f, 0.75f, 0.25f, 0.625f, 0.125f, 0.375f, 0.875f}; // natural order
    for (std::uint32_t i = 0; i < 8; ++i) {
        EXPECT_EQ(glsl::sobolDim0(i) * (1.0 / 4294967296.0), d0[i]) << i;
        EXPECT_EQ(glsl::sobolDim1(i) * (1.0 / 4294967296.0), d1[i]) << i;
    }
}

// Owen scrambling keeps the (0,m,2)-net property: the first 2^m points put exactly one
// point in each elementary interval of area 2^-m, for every aspect ratio.
TEST(Sampling, ScrambledSobolPrefixesAreNets) {
    for (std::uint32_t seed : {0u, 1u, 12345u, 0xdeadbeefu})
        for (int m : {2, 4, 6, 8}) {
            const std::uint32_t n = 1u << m;
            for (int k = 0; k <= m; ++k) {
                const std::uint32_t nx = 1u << k, ny = n >> k;
                std::set<std::uint32_t> cells;
                for (std::uint32_t i = 0; i < n; ++i) {
                    const glm::vec2 u = scrambledSobol2(i, glsl::sobolSeeds(seed));
                    ASSERT_GE(u.x, 0.0f);
                    ASSERT_LT(u.x, 1.0f);
                    cells.insert(std::uint32_t(u.x * float(nx)) * ny +
                                 std::uint32_t(u.y * float(ny)));
                }
                EXPECT_EQ(cells.size(), n) << "seed " << seed << " m " << m << " k " << k;
            }
        }
    // Different seeds give different point sets.
    EXPECT_NE(scrambledSobol2(1, glsl::sobolSeeds(1)).x, scrambledSobol2(1, glsl::sobolSeeds(2)).x);
}

TEST(Sampling, CosineHemisphereHasTheCosineDensity) {
    // E[cos θ] = 2/3 and E[cos² θ] = 1/2 under p(ω) = cos θ / π.
    double m1 = 0, m2 = 0;
    const int n = 1 << 14;
    for (int i = 0; i < n; ++i) {
        const glm::vec3 d =
            cosineHemisphere(scrambledSobol2(std::uint32_t(i), glsl::sobolSeeds(7u)));
        ASSERT_NEAR(glm::length(d), 1.0f, 1e-5f);
        ASSERT_GE(d.z, 0.0f);
        m1 += d.z;
        m2 += d.z * d.z;
    }
    EXPECT_NEAR(m1 / n, 2.0 / 3.0, 1e-3);
    EXPECT_NEAR(m2 / n, 0.5, 1e-3);
}

TEST(Sampling, FrameAroundIsOrthonormal) {
    for (glm::vec3 n :
         {glm::vec3(0, 0, 1), glm::vec3(0, 0, -1), glm::vec3(1, 0, 0),
          glm::normalize(glm::vec3(0.3f, -0.5f, -0.8f)), glm::normalize(glm::vec3(1e-4f, 0, -1))}) {
        const glm::mat3 f = frameAround(n);
        EXPECT_NEAR(glm::dot(f[0], f[1]), 0.0f, 1e-5f);
        EXPECT_NEAR(glm::dot(f[0], n), 0.0f, 1e-5f);
        EXPECT_NEAR(glm::dot(f[1], n), 0.0f, 1e-5f);
        EXPECT_NEAR(glm::length(f[0]), 1.0f, 1e-5f);
        EXPECT_NEAR(glm::length(f[1]), 1.0f, 1e-5f);
        EXPECT_NEAR(glm::dot(glm::cross(f[0], f[1]), n), 1.0f, 1e-5f); // right-handed
    }
}
