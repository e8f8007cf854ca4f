// End-to-end tests of the HDR-samples commands: `chiaro formats`.
#include "chiaro/core/color.h"
#include "chiaro/hdr/encodings.h"
#include "chiaro/io/image_io.h"
#include "chiaro/testing/test_util.h"

#include <cmath>
#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace chiaro;
namespace fs = std::filesystem;

#include "cli_test_util.h"

using namespace chiaro::clitest;

namespace {

Image smallHdr() {
    return chiaro::testing::makeImage(16, 8, [](int x, int y) {
        const float l = std::exp2(float(x) - 6.0f + 0.37f * float(y));
        return glm::vec3(l, 0.5f * l, 0.1f * l * float(y + 1));
    });
}

} // namespace

// The JSON's figures are those computed here from the encodings' decode(encode(c)).
TEST(HdrCli, FormatsFiguresEqualADirectComputation) {
    const auto dir = chiaro::testing::tempDir("cli_formats");
    const Image img = smallHdr();
    writeImage(dir / "in.exr", img); // float EXR: the values as they are
    const CliRun r = runChiaro("formats " + q(dir / "in.exr") + " --json " + q(dir / "f.json") +
                                   " -o " + q(dir / "sheet.png"),
                               dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("logluv24"), std::string::npos) << r.out;
    const auto j = nlohmann::json::parse(slurp(dir / "f.json"));
    EXPECT_EQ(j["formats"].size(), 10u);
    EXPECT_EQ(j["formats"]["fp16"]["bits_per_pixel"], 48);
    EXPECT_EQ(j["pixels"], 128);
    float largest = 0;
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x)
            for (int c = 0; c < 3; ++c) largest = std::max(largest, img.at(x, y, c));
    for (const auto& info : hdr::hdrFormats()) {
        const auto& f = j["formats"][std::string(info.name)];
        const float pre = hdr::preExposureFor(info.format, largest);
        const float scale = info.format == hdr::HdrFormat::Rgb16 ? largest : 1.0f;
        double sum = 0, worst = 0;
        for (int y = 0; y < img.height(); ++y)
            for (int x = 0; x < img.width(); ++x) {
                const glm::vec3 c = img.rgb(x, y);
                const glm::vec3 d =
                    hdr::decode(info.format, hdr::encode(info.format, c * pre, scale), scale) / pre;
                const double l = 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z;
                const double e = std::abs(0.2126 * d.x + 0.7152 * d.y + 0.0722 * d.z - l) / l;
                sum += e, worst = std::max(worst, e);
            }
        EXPECT_NEAR(f["luminance_rel_error"]["mean"].get<double>(), sum / 128,
                    1e-6 + 1e-4 * sum / 128)
            << info.name;
        EXPECT_NEAR(f["luminance_rel_error"]["max"].get<double>(), worst, 1e-6 + 1e-4 * worst)
            << info.name;
        EXPECT_FLOAT_EQ(f["pre_exposure"].get<float>(), pre) << info.name;
    }
    const ImageInfo sheet = readImageInfo(dir / "sheet.png");
    EXPECT_GT(sheet.width, 4 * 320);
}

TEST(HdrCli, FormatsBadInputIsOneLineAndWritesNothing) {
    const auto dir = chiaro::testing::tempDir("cli_formats_bad");
    const std::string outs = " --json " + q(dir / "f.json") + " -o " + q(dir / "s.png");
    expectFailure("formats " + q(dir / "missing.exr") + outs, dir, 2, "missing.exr");
    std::ofstream(dir / "zero.hdr").close();
    expectFailure("formats " + q(dir / "zero.hdr") + outs, dir, 2, "zero.hdr");
    writeImage(dir / "full.exr", smallHdr());
    const std::string bytes = slurp(dir / "full.exr");
    std::ofstream(dir / "cut.exr", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    expectFailure("formats " + q(dir / "cut.exr") + outs, dir, 2, "cut.exr");
    writeImage(dir / "black.exr", Image(4, 4, 3));
    expectFailure("formats " + q(dir / "black.exr") + outs, dir, 2, "black.exr", "black");
    expectFailure("formats " + q(dir / "full.exr") + " --formats rgbe9", dir, 1, "rgbe9");
    expectFailure("formats " + q(dir / "full.exr") + " -o " + q(dir / "s.exr"), dir, 1, "s.exr");
    expectFailure("formats " + q(dir / "full.exr") + " --json " + q(dir / "full.exr"), dir, 1,
                  "full.exr");
}

TEST(HdrCli, GlareWritesHdrAndJson) {
    const auto dir = chiaro::testing::tempDir("cli_glare");
    Image img(256, 128, 3);
    img.setRgb(128, 64, glm::vec3(1e5f));
    writeImage(dir / "point.exr", img);
    const CliRun r = runChiaro("glare " + q(dir / "point.exr") + " " + q(dir / "out.exr") +
                                   " --fov 30 --vision scotopic --json " + q(dir / "g.json") +
                                   " --psf-csv " + q(dir / "psf.csv"),
                               dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(slurp(dir / "g.json"));
    EXPECT_EQ(j["rod_weight"], 1.0);
    EXPECT_NEAR(j["weights"][3].get<double>(), 0.033, 1e-9);
    const Image out = readImage(dir / "out.exr");
    EXPECT_GT(out.at(128 + 20, 64, 1), 0.0f); // glare around the point
    EXPECT_LT(out.at(128, 64, 1), 1e5f);      // taken from the point
    EXPECT_NE(slurp(dir / "psf.csv").find("theta_deg,psf_per_sr"), std::string::npos);
}

TEST(HdrCli, GlareBadInputIsOneLineAndWritesNothing) {
    const auto dir = chiaro::testing::tempDir("cli_glare_bad");
    writeImage(dir / "in.exr", smallHdr());
    const std::string in = q(dir / "in.exr"), out = q(dir / "out.exr");
    expectFailure("glare " + q(dir / "missing.exr") + " " + out, dir, 2, "missing.exr");
    std::ofstream(dir / "zero.exr").close();
    expectFailure("glare " + q(dir / "zero.exr") + " " + out, dir, 2, "zero.exr");
    expectFailure("glare " + in + " " + q(dir / "out.png"), dir, 1, "out.png", ".exr");
    expectFailure("glare " + in + " " + out + " --fov 0", dir, 1, "--fov");
    expectFailure("glare " + in + " " + out + " --fov 200", dir, 1, "--fov");
    expectFailure("glare " + in + " " + out + " --model ward", dir, 1, "ward");
    expectFailure("glare " + in + " " + out + " --vision blurry", dir, 1, "blurry");
    expectFailure("glare " + in + " " + out + " --rod-weight 0.5", dir, 1, "--rod-weight");
    expectFailure("glare " + in + " " + out + " --vision mesopic --rod-weight 2", dir, 1,
                  "--rod-weight");
    expectFailure("glare " + in + " " + in, dir, 1, "in.exr");
}

// `render --glare PRESET` and `--blue-shift` run; wrong names and contradictions are one line.
TEST(RenderCli, GlarePresetsAndBlueShift) {
    const auto dir = chiaro::testing::tempDir("cli_render_glare");
    CliRun r = runChiaro(
        "render builtin --size 160x90 --glare snow-cross --blue-shift -o " + q(dir / "g.png"), dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::exists(dir / "g.png"));
    r = runChiaro("render --help", dir);
    EXPECT_NE(r.out.find("spectral-sunny-cross"), std::string::npos);
    EXPECT_NE(r.out.find("--blue-shift"), std::string::npos);
    expectFailure("render builtin --size 160x90 --glare lens -o " + q(dir / "x.png"), dir, 1,
                  "lens");
    expectFailure("render builtin --size 160x90 --glare camera --no-bloom -o " + q(dir / "x.png"),
                  dir, 1, "--no-bloom");
}

// `render --dump DIR --dump-sheet FILE`: every stage as EXR + PNG; the luminance view holds
// the HDR frame's luminance; a bad sheet name fails before anything is made.
TEST(RenderCli, DumpWritesEveryStage) {
    const auto dir = chiaro::testing::tempDir("cli_render_dump");
    const CliRun r =
        runChiaro("render builtin --size 160x90 --glare camera --frames 3 -o " + q(dir / "f.png") +
                      " --hdr-out " + q(dir / "f.exr") + " --dump " + q(dir / "stages") +
                      " --dump-sheet " + q(dir / "sheet.png"),
                  dir);
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* stem : {"00-luminance", "01-hdr", "02-shadow-mask-0", "06-shadow-mask-4",
                             "07-glare-bright", "08-glare-star", "09-glare-ghosts",
                             "10-bloom-level-0", "histogram", "adaptation", "display"}) {
        bool found = false;
        for (const auto& e : fs::directory_iterator(dir / "stages"))
            found = found || (e.path().filename().string().find(stem) != std::string::npos &&
                              e.path().extension() == ".png");
        EXPECT_TRUE(found) << stem;
    }
    EXPECT_TRUE(fs::exists(dir / "sheet.png"));
    const Image lum = readImage(dir / "stages" / "00-luminance.exr");
    const Image hdr = readImage(dir / "f.exr");
    ASSERT_EQ(lum.width(), hdr.width());
    for (int y = 0; y < hdr.height(); y += 7)
        for (int x = 0; x < hdr.width(); x += 5) {
            const glm::vec3 c = hdr.rgb(x, y);
            const float l = 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z;
            ASSERT_NEAR(lum.at(x, y, 0), l, 2e-3f * l + 1e-3f) << x << "," << y;
        }
    expectFailure("render builtin --size 160x90 -o " + q(dir / "g.png") + " --dump " +
                      q(dir / "new-folder") + " --dump-sheet " + q(dir / "s.jpg"),
                  dir, 1, "s.jpg");
    // A failure after the folder was made (the scene does not load) leaves no folder.
    expectFailure("render " + q(dir / "missing.glb") + " --size 160x90 -o " + q(dir / "g.png") +
                      " --dump " + q(dir / "new-folder"),
                  dir, 2, "missing.glb");
    EXPECT_FALSE(fs::exists(dir / "new-folder"));
}

// `render --hdr-format ENCODING`: the frame stored packed, its traffic in --profile and the
// stats JSON; --hdr-out writes the decoded frame (cd/m²), close to the default's; the choices
// are listed; --no-pre-exposure where nothing is pre-exposed is a usage error.
TEST(RenderCli, PackedHdrTargetsAndTheirTraffic) {
    const auto dir = chiaro::testing::tempDir("cli_render_hdr_format");
    const std::string base = "render builtin --size 160x90 --ev100 7 ";
    CliRun r = runChiaro(base + "-o " + q(dir / "a.png") + " --hdr-out " + q(dir / "a.exr"), dir);
    ASSERT_EQ(r.code, 0) << r.err;
    r = runChiaro(base + "--hdr-format logluv32 --profile -o " + q(dir / "b.png") + " --hdr-out " +
                      q(dir / "b.exr") + " --stats-json " + q(dir / "b.json"),
                  dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("hdr target: logluv32, 32 bits a pixel, pre-exposed"), std::string::npos)
        << r.out;
    // luminance + bloom ×2 = 3 reads: 4 × 160 × 90 × 4 bytes = 0.23 MB, half of RGBA16F's.
    EXPECT_NE(r.out.find("1 write + 3 reads (luminance, bloom ×2) = 0.2 MB a frame; as "
                         "rgba16f 0.5 MB (-50%)"),
              std::string::npos)
        << r.out;
    const auto j = nlohmann::json::parse(slurp(dir / "b.json"));
    EXPECT_EQ(j["hdr_target"]["storage"], "logluv32");
    EXPECT_EQ(j["hdr_target"]["bytes_per_frame"].get<double>(), 4.0 * 160 * 90 * 4);
    const Image a = readImage(dir / "a.exr"), b = readImage(dir / "b.exr");
    double worst = 0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) {
            const double la = luminance(a.rgb(x, y)), lb = luminance(b.rgb(x, y));
            if (la > 1e-2) worst = std::max(worst, std::abs(lb - la) / la);
        }
    EXPECT_LT(worst, 3e-3); // LogLuv32's 0.14% steps against half floats' 0.05%
    r = runChiaro("render --help", dir);
    EXPECT_NE(r.out.find("logluv24"), std::string::npos);
    EXPECT_NE(r.out.find("--no-pre-exposure"), std::string::npos);
    expectFailure(base + "--no-pre-exposure -o " + q(dir / "x.png"), dir, 1, "never pre-exposed");
    expectFailure(base + "--hdr-format rgbm7 -o " + q(dir / "x.png"), dir, 1, "rgbm7");
    EXPECT_FALSE(fs::exists(dir / "x.png"));
}
