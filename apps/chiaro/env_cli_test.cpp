// chiaro env and the renderer's environment options, end to end: the irradiance JSON of a
// uniform map is pi L, the sky round-trips its units through whiteLuminance, a scene file
// without lights gets the default sky, and bad maps or options fail in one line with no
// output left.
#include "chiaro/io/image_io.h"
#include "chiaro/testing/test_util.h"
#include "cli_test_util.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

using namespace chiaro;
using namespace chiaro::clitest;
using json = nlohmann::json;

namespace {

constexpr double kPi = 3.14159265358979323846;

fs::path freshDir(const std::string& name) {
    const fs::path dir = fs::path(CHIARO_TEST_TMP) / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

void writeUniform(const fs::path& p, int w, int h, float v) {
    writeImage(p, chiaro::testing::makeImage(w, h, [&](int, int) { return glm::vec3(v); }));
}

json readJson(const fs::path& p) {
    std::ifstream in(p);
    return json::parse(in);
}

TEST(EnvCli, AUniformMapsIrradianceIsPiLAndEveryOutputIsWritten) {
    const fs::path dir = freshDir("env_uniform");
    writeUniform(dir / "white.hdr", 128, 64, 2.0f); // 2 W/sr/m² x 179 = 358 cd/m²
    const CliRun r =
        runChiaro("env " + q(dir / "white.hdr") + " -o " + q(dir / "ibl") +
                      " --size 16 --levels 4 --samples 32 --irradiance-json " + q(dir / "e.json"),
                  dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const json j = readJson(dir / "e.json");
    EXPECT_EQ(j["nits_source"], "default");
    for (const char* side : {"+y", "-y"})
        for (const char* kind : {"exact", "sh9"})
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(j["irradiance"][side][kind][c].get<double>() / (kPi * 358), 1.0,
                            1e-3) // texel-centre directions: 3e-4 at 128 x 64
                    << side << " " << kind;
    EXPECT_EQ(j["sh9"].size(), 9u);
    for (const char* f : {"cube.exr", "irradiance.exr", "specular_0.exr", "specular_3.exr",
                          "dfg.exr", "preview.png"})
        EXPECT_TRUE(fs::exists(dir / "ibl" / f)) << f;
    EXPECT_FALSE(fs::exists(dir / "ibl" / "specular_4.exr"));
    const ImageInfo cube = readImageInfo(dir / "ibl" / "cube.exr");
    EXPECT_EQ(cube.width, 64); // a horizontal cross of 16² faces
    EXPECT_EQ(cube.height, 48);
    // The cross reads back as an environment of the same radiance, in cd/m² by its
    // whiteLuminance (no flag).
    const CliRun again =
        runChiaro("env " + q(dir / "ibl" / "cube.exr") + " -o " + q(dir / "again") +
                      " --size 8 --levels 2 --samples 8 "
                      "--environment-nits-per-unit 1 --irradiance-json " +
                      q(dir / "again.json"),
                  dir);
    ASSERT_EQ(again.code, 0) << again.err;
    EXPECT_NEAR(readJson(dir / "again.json")["irradiance"]["+y"]["exact"][0].get<double>() /
                    (kPi * 358),
                1.0, 2e-3);
}

TEST(EnvCli, TheSkyKeepsItsUnitsThroughWhiteLuminance) {
    const fs::path dir = freshDir("env_sky");
    ASSERT_EQ(
        runChiaro("env sky --sun-elevation 30 --size 512x256 -o " + q(dir / "sky.exr"), dir).code,
        0);
    const ImageInfo info = readImageInfo(dir / "sky.exr");
    ASSERT_TRUE(info.whiteLuminance.has_value());
    EXPECT_EQ(*info.whiteLuminance, 1.0);
    EXPECT_EQ(info.width, 512);
    const CliRun r =
        runChiaro("env " + q(dir / "sky.exr") + " -o " + q(dir / "ibl") +
                      " --size 16 --levels 3 --samples 16 --irradiance-json " + q(dir / "sky.json"),
                  dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const json j = readJson(dir / "sky.json");
    EXPECT_EQ(j["nits_source"], "whiteLuminance");
    // Horizontal illuminance of a clear day with the sun 30° up: the sun's ~70 klx x sin 30°
    // plus the sky's 10-20 klx.
    const double up = j["irradiance"]["+y"]["exact"][1].get<double>();
    EXPECT_GT(up, 40000.0);
    EXPECT_LT(up, 70000.0);
}

TEST(EnvCli, BadMapsAndOptionsFailInOneLineLeavingNothing) {
    const fs::path dir = freshDir("env_bad");
    writeUniform(dir / "square.exr", 32, 32, 1.0f);
    writeUniform(dir / "ok.exr", 32, 16, 1.0f);
    expectFailure("env " + q(dir / "square.exr") + " -o " + q(dir / "out"), dir, 2, "square.exr",
                  "neither a 2:1 equirect");
    expectFailure("env " + q(dir / "missing.hdr") + " -o " + q(dir / "out"), dir, 2, "missing.hdr");
    expectFailure("env " + q(dir / "ok.exr") + " -o " + q(dir / "out") + " --size 12", dir, 1,
                  "--size");
    expectFailure("env " + q(dir / "ok.exr") + " -o " + q(dir / "out") + " --max-pixels 100", dir,
                  2, "ok.exr");
    expectFailure("env sky --turbidity 1 -o " + q(dir / "s.exr"), dir, 1, "--turbidity");
    expectFailure("env sky --size 100x100 -o " + q(dir / "s.exr"), dir, 1, "--size");
    expectFailure("env sky -o " + q(dir / "s.png"), dir, 1, "s.png");
}

TEST(RenderCli, EnvironmentsAndSkiesLightAScene) {
    const fs::path dir = freshDir("render_env");
    writeUniform(dir / "grey.exr", 64, 32, 1.0f);
    const std::string base = "render builtin --size 64x48 --no-bloom --no-adaptation ";
    CliRun r = runChiaro(base + "--environment " + q(dir / "grey.exr") +
                             " --environment-nits-per-unit 500 --background blur:0.5 -o " +
                             q(dir / "env.png") + " --hdr-out " + q(dir / "env.exr"),
                         dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const ImageInfo hdr = readImageInfo(dir / "env.exr");
    ASSERT_TRUE(hdr.whiteLuminance.has_value()); // --hdr-out is cd/m²
    EXPECT_EQ(*hdr.whiteLuminance, 1.0);
    r = runChiaro(base + "--sky preetham --sun-elevation 20 -o " + q(dir / "sky.png"), dir);
    ASSERT_EQ(r.code, 0) << r.err;
    expectFailure(base + "--sky 500 -o " + q(dir / "x.png"), dir, 1, "--sky",
                  "--background color:");
    expectFailure(base + "--sky hosek -o " + q(dir / "x.png"), dir, 1, "--sky", "Hosek");
    expectFailure(base + "--background blur:2 -o " + q(dir / "x.png"), dir, 1, "--background");
    expectFailure(base + "--background env -o " + q(dir / "x.png"), dir, 1, "--background");
    expectFailure(base + "--environment " + q(dir / "none.hdr") + " -o " + q(dir / "x.png"), dir, 2,
                  "none.hdr");
    expectFailure(base + "--sky preetham --sun 1000 -o " + q(dir / "x.png"), dir, 1, "--sun");
}

TEST(RenderCli, ASceneFileWithoutLightsGetsTheDefaultSky) {
    const fs::path dir = freshDir("render_default_sky");
    std::ofstream(dir / "box.obj") << "v -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\nv 0 1 0\n"
                                      "f 1 2 5\nf 2 3 5\nf 3 4 5\nf 4 1 5\nf 1 4 3 2\n";
    const CliRun r =
        runChiaro("render " + q(dir / "box.obj") + " --size 64x48 --no-bloom --no-adaptation -o " +
                      q(dir / "box.png") + " --hdr-out " + q(dir / "box.exr"),
                  dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("default sky"), std::string::npos) << r.err;
    const Image hdr = readImage(dir / "box.exr");
    // Lit: the pyramid's faces reflect the sky and the sun, thousands of cd/m².
    EXPECT_GT(hdr.rgb(32, 24).y, 500.0f);
}

} // namespace
