// The environment module against closed forms: a uniform environment, a single bright
// texel, exact solid angles, the layouts' round trips, the DFG table's furnace, the
// prefiltered chain's furnace, and bad files.
#include "chiaro/core/error.h"
#include "chiaro/core/glsl.h"
#include "chiaro/env/cube_map.h"
#include "chiaro/env/environment.h"
#include "chiaro/env/prefilter.h"
#include "chiaro/env/sh9.h"
#include "chiaro/io/image_io.h"
#include "chiaro/testing/test_util.h"

#include <cmath>
#include <filesystem>
#include <functional>
#include <gtest/gtest.h>

namespace chiaro::glsl {
#include "common/ibl.glsl"
#include "common/lighting.glsl"
} // namespace chiaro::glsl

namespace chiaro::env {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

glm::vec3 texelDir(int x, int y, int W, int H) {
    return equirectTexelDirection(x, y, W, H);
}

/// A W x W/2 equirect whose texels hold `radiance` of their centre's direction.
Image equirectOf(int W, const std::function<glm::vec3(glm::vec3)>& radiance) {
    return chiaro::testing::makeImage(
        W, W / 2, [&](int x, int y) { return radiance(texelDir(x, y, W, W / 2)); });
}

Image uniform(int W, float L) {
    return equirectOf(W, [&](glm::vec3) { return glm::vec3(L); });
}

const glm::vec3 kDirections[] = {{0, 1, 0},  {0, -1, 0},         {1, 0, 0},           {0, 0, -1},
                                 {-1, 0, 0}, {0.3f, 0.5f, 0.8f}, {-0.7f, -0.2f, 0.4f}};

TEST(Environment, TexelSolidAnglesSumToTheSphere) {
    double equirect = 0;
    for (int y = 0; y < 37; ++y) equirect += 74 * equirectTexelSolidAngle(y, 74, 37);
    EXPECT_NEAR(equirect, 4 * kPi, 1e-12);
    CubeMap cube(13);
    double sphere = 0;
    for (int y = 0; y < 13; ++y)
        for (int x = 0; x < 13; ++x) sphere += 6 * cube.texelSolidAngle(x, y);
    EXPECT_NEAR(sphere, 4 * kPi, 1e-5);
}

TEST(Environment, LayoutsFollowTheirDirections) {
    // The equirect's top row is the zenith and its centre looks along -Z, +X to the right.
    EXPECT_GT(texelDir(8, 0, 16, 8).y, 0.98f);
    EXPECT_NEAR(glm::dot(texelDir(8, 4, 16, 8), glm::vec3(0, 0, -1)), 1.0f, 0.05f);
    EXPECT_GT(texelDir(12, 4, 16, 8).x, 0.95f);
    for (const glm::vec3 d : kDirections) {
        const glm::vec3 back = glsl::equirectDirection(glsl::equirectUv(glm::normalize(d)));
        EXPECT_NEAR(glm::distance(back, glm::normalize(d)), 0.0f, 1e-5f);
    }
    // Cube faces: a map whose radiance is (x, y, z) + 1 reads +1 on its own axis's face.
    const Image e = equirectOf(256, [](glm::vec3 d) { return d + 1.0f; });
    const CubeMap cube = equirectToCube(e, 32);
    const glm::vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (int f = 0; f < 6; ++f) {
        const glm::vec3 centre = 0.25f * (cube.face(f).rgb(15, 15) + cube.face(f).rgb(16, 15) +
                                          cube.face(f).rgb(15, 16) + cube.face(f).rgb(16, 16));
        EXPECT_NEAR(glm::distance(centre, axes[f] + 1.0f), 0.0f, 0.02f) << "face " << f;
        EXPECT_NEAR(glm::distance(cube.sample(axes[f]), axes[f] + 1.0f), 0.0f, 0.02f);
    }
}

TEST(Environment, EquirectCubeEquirectRoundTripKeepsASmoothMap) {
    const Image e = equirectOf(
        256, [](glm::vec3 d) { return glm::vec3(2 + d.x + d.y * d.z, 1.5f + d.y, 2 - d.z * d.x); });
    const Image back = cubeToEquirect(equirectToCube(e, 64), 256, 128);
    double err = 0, sum = 0;
    for (int y = 0; y < 128; ++y)
        for (int x = 0; x < 256; ++x) {
            const glm::vec3 a = e.rgb(x, y), b = back.rgb(x, y);
            err += glm::dot(a - b, a - b);
            sum += glm::dot(a, a);
        }
    // Bilinear twice over 64² faces: relative RMS error 0.1% (stated in docs/rendering.md).
    EXPECT_LT(std::sqrt(err / sum), 2e-3);
}

TEST(Sh9, AUniformEnvironmentGivesPiLEverywhere) {
    // Texel-centre directions with exact solid angles: the error falls as the texel² (2e-6
    // at 1024 x 512, 5e-4 at 64 x 32).
    const float L = 250;
    const Image e = uniform(1024, L);
    const Sh9 sh = projectSh9(e);
    for (const glm::vec3 n : kDirections) {
        const glm::vec3 E = sh.irradiance(glm::normalize(n));
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(E[c] / (kPi * L), 1.0, 1e-4);
        const glm::dvec3 exact = exactIrradiance(e, n);
        EXPECT_NEAR(exact.x / (kPi * L), 1.0, 1e-4);
    }
}

TEST(Sh9, ASingleBrightTexelGivesTheCosineLobe) {
    const int W = 64, H = 32;
    Image e(W, H, 3);
    const int tx = 40, ty = 11;
    e.setRgb(tx, ty, glm::vec3(1000));
    const glm::vec3 w0 = texelDir(tx, ty, W, H);
    const double power = 1000 * equirectTexelSolidAngle(ty, W, H);
    const Sh9 sh = projectSh9(e);
    for (const glm::vec3 n0 : kDirections) {
        const glm::vec3 n = glm::normalize(n0);
        const double c = glm::dot(n, w0);
        // Exact: the texel's power times the cosine.
        EXPECT_NEAR(exactIrradiance(e, n).x, power * std::max(c, 0.0), 1e-9 * power);
        // SH9: the clamped cosine's l <= 2 part, sum_l A_l (2l+1)/(4 pi) P_l(cos):
        // 1/4 + cos/2 + 5/32 (3 cos² - 1); clamped at 0 as the shader clamps.
        const double lobe = std::max(0.25 + 0.5 * c + 5.0 / 32.0 * (3 * c * c - 1), 0.0);
        EXPECT_NEAR(sh.irradiance(n).x, power * lobe, 2e-6 * power + 1e-4 * power * lobe);
    }
}

TEST(Sh9, TheIrradianceMapIsTheBruteForceIntegral) {
    const Image e = chiaro::testing::makeImage(64, 32, [](int x, int y) {
        return glm::vec3(float((x * 7 + y * 3) % 11), float(y), float(x % 5));
    });
    const Image map = irradianceMap(e, 16);
    for (int y = 0; y < 8; y += 3)
        for (int x = 0; x < 16; x += 5) {
            const glm::dvec3 ref = exactIrradiance(e, texelDir(x, y, 16, 8));
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(map.at(x, y, c), ref[c], 1e-4 * ref[c] + 1e-3);
        }
}

TEST(Dfg, TheTableIsTheBrdfsIntegralAndCompensationMakesAWhiteFurnace) {
    const Image t = dfgTable(16, 2048);
    for (int j = 0; j < 16; ++j)
        for (int i = 0; i < 16; ++i) {
            const float nv = (float(i) + 0.5f) / 16;
            const glm::vec2 dfg(t.at(i, j, 0), t.at(i, j, 1));
            // Directional albedo of a white single-scattering GGX: at most 1, falling with
            // the roughness (the energy multiple scattering would return).
            EXPECT_LE(dfg.x + dfg.y, 1.0f + 2e-3f);
            EXPECT_GT(dfg.x + dfg.y, 0.3f); // Kulla & Conty's figure: ~0.35 rough and grazing
            // Nearly smooth: a mirror, whose albedo is Schlick's Fresnel at n.v.
            if (j == 0) {
                const float fc = std::pow(1 - nv, 5.0f);
                EXPECT_NEAR(dfg.x, 1 - fc, 0.02f) << nv;
                EXPECT_NEAR(dfg.y, fc, 0.02f) << nv;
            }
            // A white furnace: f0 = f90 = 1 with compensation reflects exactly 1.
            const glm::vec3 white = glsl::environmentSpecular(glm::vec3(1), 1.0f, dfg) *
                                    glsl::multiScatterCompensation(glm::vec3(1), dfg);
            EXPECT_NEAR(white.x, 1.0f, 1e-4f);
        }
    // Against a plain quadrature of the BRDF the direct lights use (lighting.glsl's
    // ggxSpecular) over the hemisphere: the importance-sampled weights are right.
    for (const auto& [i, j] : {std::pair{8, 8}, std::pair{14, 4}, std::pair{3, 12},
                               std::pair{15, 15}, std::pair{7, 15}}) {
        const float nv = (float(i) + 0.5f) / 16, r = (float(j) + 0.5f) / 16;
        const glm::vec3 n(0, 0, 1), v(std::sqrt(1 - nv * nv), 0, nv);
        double a = 0, ab = 0;
        const int T = 1024, P = 1024;
        for (int ti = 0; ti < T; ++ti) {
            const double th = (ti + 0.5) * kPi / 2 / T;
            const double dw = std::sin(th) * (kPi / 2 / T) * (2 * kPi / P);
            for (int pi = 0; pi < P; ++pi) {
                const double ph = (pi + 0.5) * 2 * kPi / P;
                const glm::vec3 l(float(std::sin(th) * std::cos(ph)),
                                  float(std::sin(th) * std::sin(ph)), float(std::cos(th)));
                a += glsl::ggxSpecular(n, v, l, r, glm::vec3(1), 0.0f).x * l.z * dw;
                ab += glsl::ggxSpecular(n, v, l, r, glm::vec3(1), 1.0f).x * l.z * dw;
            }
        }
        EXPECT_NEAR(t.at(i, j, 0), a, 0.01) << "nv " << nv << " roughness " << r;
        EXPECT_NEAR(t.at(i, j, 0) + t.at(i, j, 1), ab, 0.01) << "nv " << nv << " roughness " << r;
    }
    // Without the compensation a white rough metal loses energy: what the white furnace would
    // show (docs/rendering.md quotes these).
    float lowest = 1;
    for (int i = 0; i < 16; ++i) lowest = std::min(lowest, t.at(i, 15, 0) + t.at(i, 15, 1));
    const float headOn = t.at(15, 15, 0) + t.at(15, 15, 1), half = t.at(7, 15, 0) + t.at(7, 15, 1);
    std::printf("single-scattering GGX albedo at roughness 0.97: n.v 0.97 %.3f, n.v 0.47 %.3f, "
                "lowest %.3f\n",
                headOn, half, lowest);
    EXPECT_LT(headOn, 0.85f);
    EXPECT_LT(lowest, 0.6f);
    // Smooth and head-on: a mirror reflects f0 (B, the Fresnel rise, is ~0).
    EXPECT_NEAR(t.at(15, 0, 0), 1.0f, 0.01f);
    EXPECT_LT(t.at(15, 0, 1), 0.01f);
}

TEST(Prefilter, AUniformEnvironmentStaysUniformAtEveryRoughness) {
    const CubeMap src = equirectToCube(uniform(128, 40), 32);
    PrefilterParams p;
    p.size = 16;
    p.levels = 5;
    p.samples = 64;
    const std::vector<CubeMap> chain = prefilterGgx(src, p);
    ASSERT_EQ(chain.size(), 5u);
    for (std::size_t l = 0; l < chain.size(); ++l) {
        EXPECT_EQ(chain[l].size(), 16 >> l);
        for (int f = 0; f < 6; ++f)
            EXPECT_NEAR(chain[l].face(f).at(0, chain[l].size() - 1, 1), 40.0f, 4e-3f)
                << "level " << l;
    }
}

TEST(Prefilter, RoughLevelsSpreadAHotSpotAndKeepItsEnergy) {
    // A bright patch around +X: the rough level's mean over the sphere keeps the source's.
    const Image e = equirectOf(128, [](glm::vec3 d) {
        return glm::vec3(glm::dot(d, {1, 0, 0}) > 0.9f ? 100.0f : 1.0f);
    });
    const CubeMap src = equirectToCube(e, 32);
    PrefilterParams p;
    p.size = 32;
    p.levels = 6;
    p.samples = 256;
    const std::vector<CubeMap> chain = prefilterGgx(src, p);
    auto mean = [](const CubeMap& c) {
        double s = 0, w = 0;
        for (int f = 0; f < 6; ++f)
            for (int y = 0; y < c.size(); ++y)
                for (int x = 0; x < c.size(); ++x) {
                    s += c.texelSolidAngle(x, y) * c.face(f).at(x, y, 0);
                    w += c.texelSolidAngle(x, y);
                }
        return s / w;
    };
    const double m0 = mean(chain[0]);
    EXPECT_NEAR(mean(chain[3]) / m0, 1.0, 0.05);
    // The peak falls and the far side rises as the lobe widens.
    EXPECT_LT(chain[4].sample({1, 0, 0}).x, 0.8f * chain[0].sample({1, 0, 0}).x);
    EXPECT_GT(chain[5].sample({0, 1, 0}).x, chain[0].sample({0, 1, 0}).x);
}

class EnvironmentFiles : public ::testing::Test {
  protected:
    fs::path dir;
    void SetUp() override {
        // One folder per test: CTest runs the tests of this fixture in parallel processes, and
        // one test's set-up emptied a shared folder under another's feet (seen in CI).
        dir = fs::path(CHIARO_TEST_TMP) /
              (std::string("env_files_") +
               ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    fs::path write(const std::string& name, Image img) {
        const fs::path p = dir / name;
        writeImage(p, img);
        return p;
    }
    static std::string failure(const fs::path& p, const EnvironmentOptions& o = {}) {
        try {
            loadEnvironment(p, o);
        } catch (const IoError& e) {
            return e.what();
        }
        return "";
    }
};

TEST_F(EnvironmentFiles, UnitsComeFromTheFlagTheFileOrRadiancesConvention) {
    const fs::path plain = write("plain.exr", uniform(16, 2));
    EnvironmentReport r;
    Image a = loadEnvironment(plain, {}, &r);
    EXPECT_EQ(r.nitsSource, "default");
    EXPECT_FLOAT_EQ(a.at(3, 3), 2 * 179.0f);
    WriteOptions wo;
    wo.whiteLuminance = 1.0f;
    writeImage(dir / "nits.exr", uniform(16, 2), wo);
    Image b = loadEnvironment(dir / "nits.exr", {}, &r);
    EXPECT_EQ(r.nitsSource, "whiteLuminance");
    EXPECT_FLOAT_EQ(b.at(3, 3), 2.0f);
    EnvironmentOptions o;
    o.nitsPerUnit = 10;
    Image c = loadEnvironment(dir / "nits.exr", o, &r);
    EXPECT_FLOAT_EQ(c.at(3, 3), 20.0f);
}

TEST_F(EnvironmentFiles, NanAndNegativeTexelsAreCountedAndZeroed) {
    Image e = uniform(16, 1);
    e.at(1, 1, 0) = std::nanf("");
    e.at(2, 2, 1) = -5;
    e.at(3, 3, 2) = INFINITY;
    EnvironmentReport r;
    EnvironmentOptions o;
    o.nitsPerUnit = 1;
    const Image got = loadEnvironment(write("bad.exr", std::move(e)), o, &r);
    EXPECT_EQ(r.nonFinite, 2u);
    EXPECT_EQ(r.negative, 1u);
    EXPECT_EQ(got.at(1, 1, 0), 0.0f);
    EXPECT_EQ(got.at(2, 2, 1), 0.0f);
}

TEST_F(EnvironmentFiles, BadMapsAreRefusedNamingTheFile) {
    EXPECT_NE(failure(write("square.exr", Image(32, 32, 3))).find("neither a 2:1 equirect"),
              std::string::npos);
    EXPECT_NE(failure(write("tiny.exr", Image(1, 1, 3))).find("1x1"), std::string::npos);
    EXPECT_NE(failure(write("small.exr", Image(4, 2, 3))).find("too small"), std::string::npos);
    EXPECT_NE(failure(dir / "missing.hdr").find("missing.hdr"), std::string::npos);
    EnvironmentOptions o;
    o.maxPixels = 100;
    EXPECT_NE(failure(write("big.exr", Image(64, 32, 3)), o).find("big.exr"), std::string::npos);
}

TEST_F(EnvironmentFiles, ACubeCrossBecomesTheSameEquirect) {
    // Build a horizontal cross from a known cube, read it, compare with the cube's equirect.
    const Image e = equirectOf(128, [](glm::vec3 d) { return d + 1.0f; });
    const CubeMap cube = equirectToCube(e, 16);
    // Each cell as seen from inside, right-handed: in the middle cell (looking along +Z, up
    // +Y) the right is -X and the left +X; the top cell is up, the bottom down, and the
    // cell right of the middle looks along -X.
    Image cross = cubeToCross(cube);
    ASSERT_EQ(cross.width(), 64);
    auto dir = [&](int x, int y) { return cross.rgb(x, y) - 1.0f; };
    EXPECT_GT(dir(24, 24).z, 0.9f);
    EXPECT_LT(dir(30, 24).x, -0.3f);
    EXPECT_GT(dir(17, 24).x, 0.3f);
    EXPECT_GT(dir(24, 8).y, 0.9f);
    EXPECT_LT(dir(24, 40).y, -0.9f);
    EXPECT_LT(dir(40, 24).x, -0.9f);
    EXPECT_GT(dir(24, 18).y, 0.1f); // up is up inside the middle cell too
    EnvironmentOptions o;
    o.nitsPerUnit = 1;
    EnvironmentReport r;
    const Image got = loadEnvironment(write("cross.exr", std::move(cross)), o, &r);
    EXPECT_EQ(r.layout, EnvironmentLayout::HorizontalCross);
    ASSERT_EQ(got.width(), 64);
    for (const glm::vec3 d : kDirections)
        EXPECT_NEAR(glm::distance(sampleEquirect(got, d), glm::normalize(d) + 1.0f), 0.0f, 0.08f);
}

} // namespace
} // namespace chiaro::env
