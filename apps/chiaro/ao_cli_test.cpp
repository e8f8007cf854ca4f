// End-to-end tests of `chiaro ao bake` and `chiaro ao render`: outputs, statistics, and
// every bad input of the issue (clear one-line error, non-zero exit, no partial output).
#include "chiaro/io/image_io.h"
#include "chiaro/io/png_chunks.h"
#include "chiaro/testing/test_util.h"
#include "cli_test_util.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

using namespace chiaro;
using namespace chiaro::clitest;

namespace {

/// How far two pictures of the same size are apart, in codes of `codes` per unit: the
/// mean and the 99th percentile of |a - b| over every channel of every pixel.
struct CodeDifference {
    double mean;
    float p99;
};
CodeDifference codeDifference(const Image& a, const Image& b, float codes) {
    std::vector<float> diff(a.pixelCount() * std::size_t(a.channels()));
    double mean = 0;
    for (std::size_t i = 0; i < diff.size(); ++i) {
        diff[i] = std::abs(a.data()[i] - b.data()[i]) * codes;
        mean += diff[i];
    }
    const auto k = std::ptrdiff_t(diff.size() * 99 / 100);
    std::nth_element(diff.begin(), diff.begin() + k, diff.end());
    return {mean / double(diff.size()), diff[std::size_t(k)]};
}

// A 4×4 floor with a unit cube standing on it, with UVs (floor: left half of the atlas,
// cube faces: small squares on the right).
std::string cubeOnFloorObj() {
    std::string s = "v -2 0 2\nv 2 0 2\nv 2 0 -2\nv -2 0 -2\nvt 0.01 0.01\nvt 0.49 0.01\nvt 0.49 "
                    "0.49\nvt 0.01 0.49\nf 1/1 2/2 3/3 4/4\n";
    const char* corners[] = {"-0.5 0 0.5", "0.5 0 0.5", "0.5 0 -0.5", "-0.5 0 -0.5",
                             "-0.5 1 0.5", "0.5 1 0.5", "0.5 1 -0.5", "-0.5 1 -0.5"};
    for (const char* c : corners) s += fmt::format("v {}\n", c);
    const int faces[6][4] = {{5, 6, 7, 8}, {1, 2, 6, 5}, {2, 3, 7, 6},
                             {3, 4, 8, 7}, {4, 1, 5, 8}, {4, 3, 2, 1}};
    for (int f = 0; f < 6; ++f) {
        const float u0 = 0.51f + 0.16f * float(f % 3), v0 = 0.01f + 0.16f * float(f / 3);
        s += fmt::format("vt {} {}\nvt {} {}\nvt {} {}\nvt {} {}\n", u0, v0, u0 + 0.15f, v0,
                         u0 + 0.15f, v0 + 0.15f, u0, v0 + 0.15f);
        const int t = 5 + 4 * f;
        s += fmt::format("f {}/{} {}/{} {}/{} {}/{}\n", faces[f][0] + 4, t, faces[f][1] + 4, t + 1,
                         faces[f][2] + 4, t + 2, faces[f][3] + 4, t + 3);
    }
    return s;
}

void write(const fs::path& p, const std::string& text) {
    std::ofstream(p, std::ios::binary) << text;
}

} // namespace

TEST(AoCli, HelpExplainsTheOptions) {
    const auto dir = chiaro::testing::tempDir("ao_cli_help");
    CliRun r = runChiaro("ao bake --help", dir);
    EXPECT_EQ(r.code, 0);
    for (const char* w : {"--samples", "--max-distance", "--resolution", "--padding",
                          "--bent-normals", "--gltf", "vertex", "texel"})
        EXPECT_NE(r.out.find(w), std::string::npos) << w;
    r = runChiaro("ao render --help", dir);
    EXPECT_EQ(r.code, 0);
    EXPECT_NE(r.out.find("--eye"), std::string::npos);
    EXPECT_NE(runChiaro("--help", dir).out.find("ao"), std::string::npos);
}

TEST(AoCli, BakesVertexTexelAndRendersWithStatistics) {
    const auto dir = chiaro::testing::tempDir("ao_cli_ok");
    const fs::path mesh = dir / "cube.obj";
    write(mesh, cubeOnFloorObj());
    const std::string before = slurp(mesh);

    CliRun r = runChiaro("ao bake " + q(mesh) + " -o " + q(dir / "v.ply") +
                             " --samples 32 --stats-json " + q(dir / "v.json"),
                         dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("Mrays/s"), std::string::npos) << r.err; // the final statistics line
    const std::string ply = slurp(dir / "v.ply");
    EXPECT_NE(ply.find("property float ao\nproperty float bnx"), std::string::npos);
    // One thread gives the same bytes as all of them.
    r = runChiaro("ao bake " + q(mesh) + " -o " + q(dir / "v1.ply") + " --samples 32 --threads 1",
                  dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(slurp(dir / "v1.ply"), ply);
    const auto j = nlohmann::json::parse(slurp(dir / "v.json"));
    for (const char* k : {"rays", "seconds", "mrays_per_s", "bvh_build_seconds"})
        EXPECT_TRUE(j.contains(k)) << k;
    EXPECT_GT(j["rays"].get<double>(), 0);

    r = runChiaro("ao bake " + q(mesh) + " -o " + q(dir / "t.png") + " --resolution 64 " +
                      "--samples 16 --bent-normals --gltf " + q(dir / "t.glb") +
                      " --max-distance local",
                  dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const Image map = readImage(dir / "t.png");
    EXPECT_EQ(map.width(), 64);
    EXPECT_TRUE(fs::exists(dir / "t_bent.png"));
    EXPECT_GT(fs::file_size(dir / "t.glb"), 1000u);
    // The floor's chart is darker next to the cube than at its rim.
    float lo = 1, hi = 0;
    for (int x = 2; x < 31; ++x) {
        lo = std::min(lo, map.at(x, 48, 0));
        hi = std::max(hi, map.at(x, 48, 0));
    }
    EXPECT_LT(lo, hi);

    r = runChiaro("ao render " + q(mesh) + " -o " + q(dir / "r.png") +
                      " --size 64x48 --samples 16 --exr --eye 3,3,3 --target 0,0.5,0",
                  dir);
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* f : {"r.png", "r.exr", "r_normal.exr", "r_depth.exr"})
        EXPECT_TRUE(fs::exists(dir / f)) << f;
    const Image depth = readImage(dir / "r_depth.exr");
    EXPECT_GT(depth.at(32, 24, 0), 3.0f); // the eye is 4.9 from the target
    EXPECT_EQ(slurp(mesh), before);       // the input is never touched
}

TEST(AoCli, BadMeshesAreClearErrors) {
    const auto dir = chiaro::testing::tempDir("ao_cli_bad");
    const fs::path out = dir / "out.ply";
    expectFailure("ao bake " + q(dir / "missing.obj") + " -o " + q(out), dir, 2, "missing.obj",
                  "no such file");
    write(dir / "empty.obj", "");
    expectFailure("ao bake " + q(dir / "empty.obj") + " -o " + q(out), dir, 2, "empty.obj");
    write(dir / "corrupt.glb", std::string("glTF\x02\0\0\0\x40\0\0\0garbage", 19));
    expectFailure("ao bake " + q(dir / "corrupt.glb") + " -o " + q(out), dir, 2, "corrupt.glb");
    write(dir / "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
    expectFailure("ao bake " + q(dir / "points.obj") + " -o " + q(out), dir, 2, "points.obj",
                  "no triangles");
    write(dir / "nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 3 4\n");
    expectFailure("ao bake " + q(dir / "nan.obj") + " -o " + q(out), dir, 2, "nan.obj", "NaN");
    write(dir / "flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nf 1 2 3\nf 2 3 4\n");
    expectFailure("ao bake " + q(dir / "flat.obj") + " -o " + q(out), dir, 2, "flat.obj",
                  "degenerate");
    // Truncated: the first third of a valid mesh file.
    const std::string full = cubeOnFloorObj();
    write(dir / "cut.obj", full.substr(0, 30));
    expectFailure("ao bake " + q(dir / "cut.obj") + " -o " + q(out), dir, 2, "cut.obj");
}

// `--method disks` writes the PLY the ray-traced bake writes: the same header (x y z nx ny
// nz ao bnx bny bnz), vertices and normals, AO in [0, 1] and unit bent normals. (Its
// accuracy is the library's tests': this mesh is too coarse for disks.)
TEST(AoCli, DiskBakeWritesWhatTheRayTracedBakeWrites) {
    const auto dir = chiaro::testing::tempDir("ao_cli_disks");
    write(dir / "cube.obj", cubeOnFloorObj());
    for (const char* method : {"raytraced", "disks"}) {
        const CliRun r = runChiaro(std::string("ao bake ") + q(dir / "cube.obj") + " --method " +
                                       method + " -o " + q(dir / (std::string(method) + ".ply")) +
                                       " --stats-json " + q(dir / (std::string(method) + ".json")),
                                   dir);
        ASSERT_EQ(r.code, 0) << r.err;
    }
    const std::string a = slurp(dir / "raytraced.ply"), b = slurp(dir / "disks.ply");
    const std::size_t end = a.find("end_header\n") + 11;
    ASSERT_EQ(a.substr(0, end), b.substr(0, end)) << "the same header";
    ASSERT_EQ(a.size(), b.size());
    const auto j = nlohmann::json::parse(slurp(dir / "disks.json"));
    EXPECT_EQ(j["method"], "disks");
    EXPECT_EQ(j["passes"], 1); // the default (disks.h says why)
    EXPECT_EQ(j["term"], "form-factor");
    const std::size_t faceStart = a.find("element face");
    ASSERT_NE(faceStart, std::string::npos);
    const std::size_t vertices = std::stoul(a.substr(a.find("element vertex") + 15));
    auto vertex = [&](const std::string& file, std::size_t i) {
        std::array<float, 10> v{};
        std::memcpy(v.data(), file.data() + end + i * 40, 40);
        return v;
    };
    for (std::size_t i = 0; i < vertices; ++i) {
        const auto rt = vertex(a, i), disk = vertex(b, i);
        for (int k = 0; k < 6; ++k) ASSERT_EQ(rt[k], disk[k]) << "positions and normals";
        ASSERT_GE(disk[6], 0.0f);
        ASSERT_LE(disk[6], 1.0f);
        ASSERT_NEAR(std::sqrt(disk[7] * disk[7] + disk[8] * disk[8] + disk[9] * disk[9]), 1.0f,
                    1e-4f);
    }
}

// The triangle leaves (the high-quality preset) are exact near contact, where vertex disks
// are not: a sphere resting over a floor, against the ray tracer.
TEST(AoCli, TriangleLeavesBakeCloserToTheRayTracer) {
    const auto dir = chiaro::testing::tempDir("ao_cli_triangles");
    const char* bakes[][2] = {{"raytraced", "--samples 256"},
                              {"disks", "--method disks"},
                              {"triangles", "--method disks --triangle-leaves"}};
    std::vector<std::vector<float>> ao;
    for (const auto& [name, options] : bakes) {
        const fs::path ply = dir / (std::string(name) + ".ply");
        const CliRun r = runChiaro("-q ao bake builtin:sphere-on-plane " + std::string(options) +
                                       " --ascii -o " + q(ply) + " --stats-json " +
                                       q(dir / (std::string(name) + ".json")),
                                   dir);
        ASSERT_EQ(r.code, 0) << r.err;
        std::istringstream in(slurp(ply));
        std::string line;
        std::size_t vertices = 0;
        while (std::getline(in, line) && line != "end_header")
            if (line.rfind("element vertex ", 0) == 0) vertices = std::stoul(line.substr(15));
        std::vector<float> v(vertices);
        for (float& a : v) {
            float x[10];
            for (float& f : x) in >> f;
            a = x[6];
        }
        ao.push_back(std::move(v));
    }
    EXPECT_EQ(nlohmann::json::parse(slurp(dir / "triangles.json"))["triangle_leaves"], true);
    auto rmse = [&](const std::vector<float>& a) {
        double e = 0;
        for (std::size_t i = 0; i < a.size(); ++i) e += std::pow(a[i] - ao[0][i], 2);
        return std::sqrt(e / double(a.size()));
    };
    EXPECT_LT(rmse(ao[2]), 0.03) << "triangle leaves";
    EXPECT_GT(rmse(ao[1]), 0.1) << "vertex disks";
}

TEST(AoCli, BadOptionsAreUsageErrors) {
    const auto dir = chiaro::testing::tempDir("ao_cli_usage");
    const fs::path mesh = dir / "cube.obj";
    write(mesh, cubeOnFloorObj());
    write(dir / "nouv.obj", "v 0 0 0\nv 1 0 0\nv 0 0 -1\nf 1 2 3\n");
    const std::string m = q(mesh);
    expectFailure("ao bake " + q(dir / "nouv.obj") + " -o " + q(dir / "m.png"), dir, 1, "nouv.obj",
                  "no texture coordinates");
    expectFailure("ao bake " + m + " -o " + q(dir / "m.png") + " --resolution 0", dir, 1,
                  "--resolution");
    expectFailure("ao bake " + m + " -o " + q(dir / "m.png") + " --resolution 100000", dir, 1,
                  "--resolution", "8192");
    expectFailure("ao bake " + m + " -o " + q(dir / "m.ply") + " --samples 0", dir, 1, "--samples");
    expectFailure("ao bake " + m + " -o " + q(dir / "m.ply") + " --samples 10000000", dir, 1,
                  "--samples");
    expectFailure("ao bake " + m + " -o " + q(dir / "m.ply") + " --max-distance -1", dir, 1,
                  "--max-distance");
    expectFailure("ao bake " + m + " -o " + q(dir / "m.ply") + " --falloff smooth", dir, 1,
                  "falloff");
    expectFailure("ao bake " + m + " -o " + q(dir / "m.png") + " --mode vertex", dir, 1, "m.png");
    expectFailure("ao bake " + m + " -o " + q(dir / "m.xyz"), dir, 1, "m.xyz");
    expectFailure("ao bake " + m + " -o " + q(dir / "missing/m.ply"), dir, 2, "m.ply", "folder");
    expectFailure("ao bake " + m + " -o " + m + " --mode vertex", dir, 1, "cube.obj");
    expectFailure("ao bake " + m + " -o " + q(dir / "m.png") + " --method disks", dir, 1, "m.png",
                  "per vertex");
    expectFailure("ao bake " + m + " -o " + q(dir / "m.ply") + " --method disks --falloff linear",
                  dir, 1, "--falloff");
    expectFailure("ao bake " + m + " -o " + q(dir / "m.ply") + " --method disks --passes 0", dir, 1,
                  "passes");
    expectFailure("ao bake " + m + " -o " + q(dir / "m.ply") + " --passes 3", dir, 1, "--passes",
                  "--method disks");
    expectFailure("ao bake " + m + " -o " + q(dir / "m.ply") + " --method disks --epsilon 0", dir,
                  1, "epsilon");
    expectFailure("ao bake " + m + " -o " + q(dir / "m.ply") + " --triangle-leaves", dir, 1,
                  "--triangle-leaves", "--method disks");
    expectFailure("ao bake " + m + " -o " + q(dir / "m.ply") +
                      " --method disks --triangle-leaves --brute-force",
                  dir, 1, "--triangle-leaves");
    expectFailure("-q ao bake builtin:bumpy-sphere --method disks --brute-force -o " +
                      q(dir / "m.ply"),
                  dir, 1, "--brute-force", "200000");
    expectFailure("ao render " + m + " -o " + q(dir / "r.png") + " --size 0x10", dir, 1, "--size");
    expectFailure("ao render " + m + " -o " + q(dir / "r.png") + " --eye 1,2", dir, 1, "--eye");
    expectFailure("ao render " + m + " -o " + q(dir / "r.png") + " --eye 0,5,0 --target 0,0,0", dir,
                  1, "up vector");
}

TEST(RenderCli, RendersTheBuiltinSceneWithProfileAndHdr) {
    const auto dir = chiaro::testing::tempDir("render_cli");
    CliRun r =
        runChiaro("render -o " + q(dir / "f.png") + " --size 96x54 --frames 3 --profile " +
                      "--hdr-out " + q(dir / "last.exr") + " --stats-json " + q(dir / "s.json"),
                  dir);
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* f : {"f_0000.png", "f_0001.png", "f_0002.png", "last.exr", "s.json"})
        EXPECT_TRUE(fs::exists(dir / f)) << f;
    for (const char* pass : {"gbuffer", "lighting", "luminance", "adaptation", "tonemap", "frame"})
        EXPECT_NE(r.out.find(pass), std::string::npos) << pass;
    const Image hdr = readImage(dir / "last.exr");
    float peak = 0;
    for (std::size_t i = 0; i < hdr.pixelCount() * 3; ++i) peak = std::max(peak, hdr.data()[i]);
    EXPECT_GT(peak, 1000.0f); // cd/m²: the sky and the sunlit ground
    const auto j = nlohmann::json::parse(slurp(dir / "s.json"));
    EXPECT_EQ(j["frames"].size(), 3u);
    std::ofstream(dir / "path.json") << R"([{"eye": [1.5, 1.6, 2.5], "target": [1.5, 1.4, -3]},
                                            {"eye": [0, 1.6, 0], "target": [-3, 1.4, 0]}])";
    r = runChiaro("render -o " + q(dir / "p.png") + " --size 64x36 --frames 2 --shading phong " +
                      "--camera-path " + q(dir / "path.json"),
                  dir);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::exists(dir / "p_0001.png"));
    write(dir / "cube.obj", cubeOnFloorObj()); // a mesh file, lit by an explicit sun
    r = runChiaro("render " + q(dir / "cube.obj") + " -o " + q(dir / "m.png") +
                      " --size 64x36 --sun 10000",
                  dir);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::exists(dir / "m.png"));
}

// A frame exposed for itself (--no-adaptation) is the picture `chiaro tonemap` makes of the
// renderer's --hdr-out with the same operator: the renderer measures the frame as the CPU
// statistics do and both resolve the curve with the shared exposureScale(). Goal: mean
// |difference| <= 1/255 and 99th percentile <= 3/255 (the ordered dither alone moves codes
// by one). Before the two shared one exposure function: 11/255 mean for Reinhard.
namespace {
/// `render --op OP --no-adaptation --hdr-out h.exr` against `tonemap h.exr --op OP
/// --nits-per-unit 1`: the 8-bit codes' difference (fails the test where a command fails).
std::optional<CodeDifference> renderAgainstTonemap(const std::filesystem::path& dir,
                                                   const std::string& op) {
    CliRun r = runChiaro("render -o " + q(dir / "r.png") +
                             " --size 160x90 --no-adaptation --no-bloom --force --op " + op +
                             " --hdr-out " + q(dir / "h.exr"),
                         dir);
    EXPECT_EQ(r.code, 0) << r.err;
    if (r.code != 0) return std::nullopt;
    r = runChiaro("tonemap " + q(dir / "h.exr") + " " + q(dir / "t.png") +
                      " --nits-per-unit 1 --force --op " + op,
                  dir);
    EXPECT_EQ(r.code, 0) << r.err;
    if (r.code != 0) return std::nullopt;
    const Image a = readImage(dir / "r.png"), b = readImage(dir / "t.png");
    EXPECT_EQ(a.pixelCount(), b.pixelCount());
    if (a.pixelCount() != b.pixelCount()) return std::nullopt;
    return codeDifference(a, b, 255.0f);
}
} // namespace

TEST(RenderCli, StillFrameToneMapsLikeChiaroTonemapOfItsHdr) {
    const auto dir = chiaro::testing::tempDir("render_vs_tonemap");
    for (const char* op : {"reinhard", "linear", "ward-contrast", "drago", "aces", "aces-hill",
                           "hable", "pbr-neutral", "agx"}) {
        const std::optional<CodeDifference> diff = renderAgainstTonemap(dir, op);
        ASSERT_TRUE(diff) << op;
        const CodeDifference& d = *diff;
        std::cout << op << ": mean " << d.mean << "/255, p99 " << d.p99 << "/255\n";
        EXPECT_LE(d.mean, 1.0) << op;
        EXPECT_LE(d.p99, 3.0f) << op;
    }
}

// `render --display pq|hlg`: the GPU pass encodes the HDR display's signal itself
// (shaders/common/hdr_display.glsl, the CPU encoder's formulas) into a 16-bit PNG marked
// with its cICP chunk, and it equals `chiaro tonemap --display` of the frame's HDR.
TEST(RenderCli, HdrDisplaySignalMatchesTonemapOfItsHdr) {
    const auto dir = chiaro::testing::tempDir("render_hdr_display");
    for (const char* signal : {"pq", "hlg"}) {
        CliRun r = runChiaro(std::string("render -o ") + q(dir / "r.png") +
                                 " --size 160x90 --no-adaptation --no-bloom --force --display " +
                                 signal + " --peak-nits 1000 --hdr-out " + q(dir / "h.exr"),
                             dir);
        ASSERT_EQ(r.code, 0) << r.err;
        r = runChiaro("tonemap " + q(dir / "h.exr") + " " + q(dir / "t.png") +
                          " --nits-per-unit 1 --force --dither ordered --display " + signal,
                      dir);
        ASSERT_EQ(r.code, 0) << r.err;
        std::ifstream in(dir / "r.png", std::ios::binary);
        const std::vector<unsigned char> bytes{std::istreambuf_iterator<char>(in), {}};
        EXPECT_EQ(pngCicp(bytes), std::string(signal) == "pq" ? kCicpBt2020Pq : kCicpBt2020Hlg);
        ImageInfo info;
        const Image a = readImage(dir / "r.png", {}, &info), b = readImage(dir / "t.png");
        EXPECT_EQ(info.pixelType, "uint16");
        ASSERT_EQ(a.pixelCount(), b.pixelCount());
        const CodeDifference d = codeDifference(a, b, 65535.0f);
        std::cout << signal << ": mean " << d.mean << "/65535, p99 " << d.p99 << "/65535\n";
        // The two measure the frame's exposure each their own way (GPU histogram in half
        // floats, CPU in floats): about 1e-4 of the signal apart on the built-in room with
        // its shadows, mostly where it slopes steeply (HLG's knee).
        EXPECT_LE(d.mean, 12.0) << signal;
        EXPECT_LE(d.p99, 20.0f) << signal;
    }
}

// The renderer's local operators (their own GPU passes) against the CPU operators on the
// frame it renders: with --no-adaptation, render --op OP --hdr-out h.exr and tonemap h.exr
// --op OP --nits-per-unit 1 give the same picture (8-bit codes: mean at most 1, 99th
// percentile at most 4), for reinhard-local and durand02.
TEST(RenderCli, LocalOperatorsOnTheGpuMatchTonemapOfTheirHdr) {
    const auto dir = chiaro::testing::tempDir("render_local_operators");
    for (const std::string op : {"reinhard-local", "durand02"}) {
        const std::optional<CodeDifference> diff = renderAgainstTonemap(dir, op);
        ASSERT_TRUE(diff) << op;
        const CodeDifference& d = *diff;
        std::cout << op << ": render vs tonemap mean " << d.mean << "/255, p99 " << d.p99
                  << "/255\n";
        EXPECT_LE(d.mean, 1.0) << op;
        EXPECT_LE(d.p99, 4.0f) << op;
    }
}

// Scale-aware defaults: the same scene stored in millimetres gets an AO radius relative to
// its bounds (OBJ has no unit), so the reference is not open everywhere; forcing half a
// "metre" (0.5 mm here) makes it so, and ao eval says the comparison is weak. (A RenderCli
// test: it uses the GPU, whose driver's leak the ASan build does not check.)
TEST(RenderCli, AoEvalRadiusFollowsTheBoundsWhereUnitsAreUnknown) {
    const auto dir = chiaro::testing::tempDir("ao_eval_units");
    std::string obj;
    std::istringstream in(cubeOnFloorObj());
    for (std::string line; std::getline(in, line);) {
        float x, y, z;
        if (std::sscanf(line.c_str(), "v %f %f %f", &x, &y, &z) == 3)
            line = fmt::format("v {} {} {}", 1000 * x, 1000 * y, 1000 * z);
        obj += line + "\n";
    }
    write(dir / "mm.obj", obj);
    const std::string base =
        "ao eval " + q(dir / "mm.obj") +
        " --views 1 --size 96x72 --edge 8 --gt-samples 16 --methods gtao --no-timing ";
    CliRun r = runChiaro(base + "-o " + q(dir / "auto"), dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err.find("small for this scene"), std::string::npos) << r.err;
    const auto j = nlohmann::json::parse(slurp(dir / "auto" / "results.json"));
    EXPECT_GT(j["radius"].get<double>(), 10.0); // mm: 10% of the bounding radius, not 0.5
    EXPECT_LT(j["reference_open_fraction"].get<double>(), 0.95);
    r = runChiaro(base + "--max-distance 0.5 -o " + q(dir / "tiny"), dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("small for this scene"), std::string::npos) << r.err;
}

// A camera path is checked when it is read, by the library: a key point whose eye is its
// target, or a field that is not [x, y, z], is a one-line error naming the file and the key
// point, before any frame is written.
TEST(RenderCli, CameraPathErrorsNameTheFileAndTheKeyPoint) {
    const auto dir = chiaro::testing::tempDir("render_path");
    write(dir / "same.json", R"([{"eye": [0, 1, 2], "target": [0, 1, 0]},
                                 {"eye": [1, 1, 1], "target": [1, 1, 1]}])");
    expectFailure("render -o " + q(dir / "f.png") + " --frames 2 --camera-path " +
                      q(dir / "same.json"),
                  dir, 2, "key point 1: the eye is the target");
    write(dir / "bad.json", R"([{"eye": [0, 1], "target": [0, 1, 0]}, {"eye": [1, 1, 1]}])");
    expectFailure("render -o " + q(dir / "f.png") + " --frames 2 --camera-path " +
                      q(dir / "bad.json"),
                  dir, 2, "bad.json");
    for (const char* f : {"f_0000.png", "f_0001.png"}) EXPECT_FALSE(fs::exists(dir / f)) << f;
}

// `--graph` draws the frame graph the render ran: every pass and resource, in order, with the
// bloom target sharing the G-buffer's albedo memory (their lifetimes do not overlap).
TEST(RenderCli, DrawsItsFrameGraph) {
    const auto dir = chiaro::testing::tempDir("render_graph");
    CliRun r = runChiaro("render -o " + q(dir / "f.png") + " --size 64x36 --ao gtao --graph " +
                             q(dir / "g.dot"),
                         dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string dot = slurp(dir / "g.dot");
    for (const char* node :
         {"1. gbuffer", "2. shadow", "3. shadowMask", "4. ao", "5. lighting", "9. tonemap",
          "gbuffer.normal", "ao.bentNormals", "shadow.atlas", "shadow.mask", "shadow.mask1",
          "RGBA8 64x36", "shares gbuffer.baseColor"})
        EXPECT_NE(dot.find(node), std::string::npos) << node << "\n" << dot;
    expectFailure("render -o " + q(dir / "f.png") + " --graph " + q(dir / "g.txt"), dir, 1,
                  "--graph");
    EXPECT_FALSE(fs::exists(dir / "g.txt"));
}

TEST(RenderCli, BadOptionsAreUsageErrors) {
    const auto dir = chiaro::testing::tempDir("render_cli_bad");
    const std::string o = " -o " + q(dir / "f.png");
    expectFailure("render" + o + " --size 0x10", dir, 1, "--size");
    expectFailure("render" + o + " --size 20000x20000", dir, 1, "--size", "16384");
    expectFailure("render" + o + " --op ward-histogram", dir, 1, "ward-histogram");
    expectFailure("render" + o + " --frames 0", dir, 1, "--frames");
    expectFailure("render " + q(dir / "scene.glb") + o, dir, 2, "scene.glb", "no such file");
    expectFailure("render " + q(dir / "scene.obj") + o, dir, 2, "scene.obj", "no such file");
    expectFailure("render" + o + " --sky -1", dir, 1, "--background color:");
    expectFailure("render" + o + " --hdr-format rgb8", dir, 1, "rgb8");
    expectFailure("render" + o + " --shading toon", dir, 1, "toon");
    std::ofstream(dir / "path.json") << "[{\"eye\": [0, 1, 2]}]";
    expectFailure("render" + o + " --frames 2 --camera-path " + q(dir / "path.json"), dir, 2,
                  "path.json");
    expectFailure("render -o " + q(dir / "f.jpg"), dir, 1, "f.jpg");
    expectFailure("render -o " + q(dir / "missing/f.png"), dir, 2, "f.png", "folder");
    expectFailure("render" + o + " --camera 1,2,3", dir, 1, "--camera");
    // Shadows and fog: every value out of range names its option; nothing is written.
    expectFailure("render" + o + " --shadow-atlas 1000", dir, 1, "--shadow-atlas", "power of two");
    expectFailure("render" + o + " --shadow-cascades 9", dir, 1, "--shadow-cascades");
    expectFailure("render" + o + " --shadowed-lights 9", dir, 1, "--shadowed-lights");
    expectFailure("render" + o + " --shadow-filter soft", dir, 1, "--shadow-filter");
    expectFailure("render" + o + " --pcf-radius nan", dir, 1, "--pcf-radius");
    expectFailure("render" + o + " --fog-density -1", dir, 1, "--fog-density");
    expectFailure("render" + o + " --fog-density nan", dir, 1, "--fog-density");
    expectFailure("render" + o + " --fog-density 0.1 --fog-albedo 2", dir, 1, "--fog-albedo");
    expectFailure("render" + o + " --fog-density 0.1 --fog-anisotropy 1", dir, 1,
                  "--fog-anisotropy");
    expectFailure("render" + o + " --fog-density 0.1 --fog-grid 10x10", dir, 1, "--fog-grid");
    expectFailure("render" + o + " --fog-density 0.1 --fog-grid 4096x4096x256", dir, 1,
                  "--fog-grid");
    // Clouds likewise.
    expectFailure("render" + o + " --clouds 1.5", dir, 1, "--clouds");
    expectFailure("render" + o + " --clouds nan", dir, 1, "--clouds");
    expectFailure("render" + o + " --clouds 0.4 --cloud-density -1", dir, 1, "--cloud-density");
    expectFailure("render" + o + " --clouds 0.4 --cloud-layer 5000,1000", dir, 1, "--cloud-layer");
    expectFailure("render" + o + " --clouds 0.4 --cloud-layer 1000", dir, 1, "--cloud-layer");
    expectFailure("render" + o + " --clouds 0.4 --cloud-downsample 3", dir, 1,
                  "--cloud-downsample");
    expectFailure("render" + o + " --clouds 0.4 --cloud-steps 2", dir, 1, "--cloud-steps");
    expectFailure("render" + o + " --clouds 0.4 --cloud-wind 1,inf", dir, 1, "--cloud-wind");
    EXPECT_FALSE(fs::exists(dir / "f.png"));
}

// More shadowed lights than the atlas holds: a warning per light left unshadowed, the frame
// still rendered; fog through the shadows and clouds render too.
TEST(RenderCli, ShadowsDegradeWithAWarningAndFogRenders) {
    const auto dir = chiaro::testing::tempDir("render_shadow_fog");
    CliRun r = runChiaro("render -o " + q(dir / "f.png") +
                             " --size 96x54 --shadow-atlas 256 --fog-density 0.05 --fog-grid "
                             "16x9x16 --clouds 0.5",
                         dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("atlas is full"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::exists(dir / "f.png"));
}

// `shadow eval`: results.json has every light type's mismatch against the rays, the sheet is
// written, bad values are refused before any work.
TEST(RenderCli, ShadowEvalWritesResultsForEveryLightType) {
    const auto dir = chiaro::testing::tempDir("shadow_eval_cli");
    CliRun r = runChiaro("shadow eval builtin -o " + q(dir / "eval") +
                             " --size 320x180 --views 2 --time-size 160x90",
                         dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(slurp(dir / "eval" / "results.json"));
    for (const char* type : {"directional", "spot", "point"}) {
        ASSERT_TRUE(j["lights"].contains(type)) << type;
        EXPECT_LE(j["lights"][type]["mismatch"].get<double>(), 0.01) << type;
        EXPECT_GT(j["lights"][type]["pixels"].get<int>(), 50) << type;
        EXPECT_EQ(j["lights"][type]["penumbra_band_px"].get<int>(), 3);
    }
    EXPECT_GT(j["gpu_ms"]["shadow_mask"].get<double>(), 0);
    EXPECT_TRUE(fs::exists(dir / "eval" / "sheet.png"));
    expectFailure("shadow eval builtin -o " + q(dir / "bad") + " --penumbra-band 100", dir, 1,
                  "--penumbra-band");
    expectFailure("shadow eval " + q(dir / "none.glb") + " -o " + q(dir / "bad"), dir, 2,
                  "none.glb");
    EXPECT_FALSE(fs::exists(dir / "bad"));
}

TEST(RenderCli, ScreenSpaceAoInTheRendererAndItsAoImage) {
    const auto dir = chiaro::testing::tempDir("render_cli_ssao");
    CliRun r = runChiaro("render -o " + q(dir / "f.png") + " --size 96x54 --ao gtao " +
                             "--ao-guard-band 8 --ao-out " + q(dir / "ao.png") + " --profile",
                         dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("ao.estimate"), std::string::npos) << r.out;
    const Image ao = readImage(dir / "ao.png");
    ASSERT_EQ(ao.width(), 96);
    float lo = 1, hi = 0;
    for (int y = 0; y < ao.height(); ++y)
        for (int x = 0; x < ao.width(); ++x) {
            lo = std::min(lo, ao.at(x, y, 0));
            hi = std::max(hi, ao.at(x, y, 0));
        }
    EXPECT_LT(lo, 0.8f);  // the room's corners
    EXPECT_GT(hi, 0.99f); // open floor and sky
    for (const char* method : {"crytek", "hemisphere", "hbao"}) {
        r = runChiaro("render -o " + q(dir / "m.png") + " --size 64x36 --ambient-specular " +
                          "--ambient-ground 50 --ao " + method,
                      dir);
        EXPECT_EQ(r.code, 0) << method << r.err;
    }
    const std::string o = " -o " + q(dir / "bad.png") + " --size 64x36";
    expectFailure("render" + o + " --ao ssdo", dir, 1, "ssdo");
    expectFailure("render" + o + " --ao gtao --ao-radius 0", dir, 1, "--ao-radius");
    expectFailure("render" + o + " --ao gtao --ao-radius -2", dir, 1, "--ao-radius");
    expectFailure("render" + o + " --ao gtao --ao-quality extreme", dir, 1, "extreme");
    expectFailure("render" + o + " --ao gtao --ao-noise white", dir, 1, "white");
    expectFailure("render" + o + " --ao-out " + q(dir / "a.png"), dir, 1, "--ao-out");
    expectFailure("render" + o + " --ambient-ground -1", dir, 1, "--ambient-ground");
    // Absurd counts are clamped with a warning, not refused.
    r = runChiaro("render" + o + " --ao gtao --ao-samples 100000 --ao-steps 1000", dir);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("clamped to 64"), std::string::npos) << r.err;
}

TEST(RenderCli, AoEvalWritesTheTableTheSheetAndJson) {
    const auto dir = chiaro::testing::tempDir("ao_eval_cli");
    const fs::path out = dir / "eval";
    CliRun r = runChiaro("ao eval builtin -o " + q(out) +
                             " --views 2 --size 128x72 --gt-samples 32 --max-distance 0.5 " +
                             "--methods crytek,hemisphere,hbao,gtao,gtao+guardband+noblur " +
                             "--edge 8 --guard-band 12 --time-size 96x54",
                         dir);
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* f : {"results.json", "results.md", "sheet.png"})
        EXPECT_TRUE(fs::exists(out / f)) << f;
    const auto j = nlohmann::json::parse(slurp(out / "results.json"));
    EXPECT_EQ(j["views"].get<int>(), 2);
    EXPECT_DOUBLE_EQ(j["radius"].get<double>(), 0.5);
    for (const char* m : {"crytek", "hemisphere", "hbao", "gtao", "gtao+guardband+noblur"}) {
        ASSERT_TRUE(j["methods"].contains(m)) << m;
        const auto& e = j["methods"][m];
        for (const char* k :
             {"rmse", "bias", "edge_rmse", "interior_rmse", "edge_excess", "noise", "ms"})
            EXPECT_TRUE(e[k].is_number()) << m << " " << k;
        EXPECT_GT(e["rmse"].get<double>(), 0.0) << m;
        EXPECT_LT(e["rmse"].get<double>(), 0.3) << m;
        EXPECT_GT(e["ms"].get<double>(), 0.0) << m;
    }
    EXPECT_EQ(j["methods"]["gtao+guardband+noblur"]["guard_band"].get<int>(), 12);
    EXPECT_FALSE(j["methods"]["gtao+guardband+noblur"]["blur"].get<bool>());
    EXPECT_LT(j["methods"]["gtao"]["rmse"].get<double>(),
              j["methods"]["crytek"]["rmse"].get<double>());
    EXPECT_NE(slurp(out / "results.md").find("| gtao |"), std::string::npos);
    EXPECT_NE(r.out.find("| hbao |"), std::string::npos); // the table on stdout too

    const std::string base = "ao eval builtin -o " + q(dir / "bad") + " --size 128x72 --edge 8 ";
    expectFailure(base + "--methods gtao,ssdo", dir, 1, "ssdo");
    expectFailure(base + "--methods gtao+sharp", dir, 1, "+sharp");
    expectFailure(base + "--methods ,", dir, 1, "--methods");
    expectFailure(base + "--max-distance 0", dir, 1, "--max-distance");
    expectFailure(base + "--max-distance far", dir, 1, "--max-distance");
    expectFailure(base + "--views 0", dir, 1, "--views");
    expectFailure(base + "--gt-samples 0", dir, 1, "--gt-samples");
    expectFailure("ao eval builtin -o " + q(dir / "bad") + " --size 64x36", dir, 1, "--edge");
    expectFailure(base + "--ao-radius -1", dir, 1, "--ao-radius");
    expectFailure("ao eval " + q(dir / "none.obj") + " -o " + q(dir / "bad"), dir, 2, "none.obj",
                  "no such file");
    write(dir / "empty.obj", "# no faces\n");
    expectFailure("ao eval " + q(dir / "empty.obj") + " -o " + q(dir / "bad"), dir, 2, "empty.obj");
    EXPECT_FALSE(fs::exists(dir / "bad")); // no partial output
}

// Sizes a file or an option sets are refused before the allocation or the work: a face of
// more than 10 000 corners (assimp's triangulation is quadratic in them: minutes), a contact
// sheet tile 20 000 pixels wide.
TEST(AoCli, AbsurdSizesAreRefusedBeforeTheWork) {
    const auto dir = chiaro::testing::tempDir("ao_sizes");
    std::string obj;
    for (int i = 0; i < 10001; ++i) obj += fmt::format("v {} {} 0\n", i % 100, i / 100);
    obj += "f";
    for (int i = 0; i < 10001; ++i) obj += fmt::format(" {}", i + 1);
    write(dir / "huge_face.obj", obj + "\n");
    expectFailure("ao bake " + q(dir / "huge_face.obj") + " -o " + q(dir / "o.ply"), dir, 2,
                  "huge_face.obj", "line 10002: a face of more than 10000 vertices");
    writeImage(dir / "in.exr",
               chiaro::testing::makeImage(8, 8, [](int, int) { return glm::vec3(1.0f); }));
    expectFailure("compare --tile-width 20000 -o " + q(dir / "s.png") + " " + q(dir / "in.exr"),
                  dir, 1, "--tile-width must be within 16..4096 pixels");
}
