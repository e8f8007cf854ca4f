// End-to-end tests of the object-space AO commands: `chiaro prt bake`, `prt render` and
// `prt eval` (the PLY layout and its header, band 0 = pi AO Y0 of `ao bake` with the same
// rays, the white furnace through the whole path: an unshadowed white bake under a uniform
// environment renders as the environment's radiance everywhere; a turning environment; bad
// inputs), `ao eval --vertex` and `ao bake --method hemicube`.
#include "chiaro/io/image_io.h"
#include "chiaro/testing/test_util.h"
#include "cli_test_util.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

using namespace chiaro;
using namespace chiaro::clitest;

namespace {

void write(const fs::path& p, const std::string& s) {
    std::ofstream(p, std::ios::binary) << s;
}

/// An ASCII PLY's vertex property names, header comments and vertex rows.
struct AsciiPly {
    std::vector<std::string> properties, comments;
    std::vector<std::vector<double>> rows;
    int column(const std::string& name) const {
        for (std::size_t i = 0; i < properties.size(); ++i)
            if (properties[i] == name) return int(i);
        return -1;
    }
};
AsciiPly readAsciiPly(const fs::path& p) {
    std::istringstream in(slurp(p));
    AsciiPly ply;
    std::string line;
    std::size_t vertices = 0;
    bool inVertex = false;
    while (std::getline(in, line) && line != "end_header") {
        std::istringstream w(line);
        std::string key;
        w >> key;
        if (key == "comment") ply.comments.push_back(line.substr(8));
        if (key == "element") {
            std::string name;
            w >> name;
            inVertex = name == "vertex";
            if (inVertex) w >> vertices;
        }
        if (key == "property" && inVertex) {
            std::string type, name;
            w >> type >> name;
            ply.properties.push_back(name);
        }
    }
    for (std::size_t v = 0; v < vertices; ++v) {
        std::vector<double> row(ply.properties.size());
        for (double& x : row) in >> x;
        ply.rows.push_back(row);
    }
    return ply;
}

} // namespace

TEST(ObjectAoCli, HelpExplainsTheOptions) {
    const auto dir = chiaro::testing::tempDir("prt_cli_help");
    const CliRun bake = runChiaro("prt bake --help", dir);
    EXPECT_EQ(bake.code, 0);
    for (const char* word : {"--order", "--bounces", "--unshadowed", "--albedo", "t0..t8", "basis"})
        EXPECT_NE(bake.out.find(word), std::string::npos) << word;
    const CliRun render = runChiaro("prt render --help", dir);
    EXPECT_EQ(render.code, 0);
    for (const char* word : {"--environment", "--rotate", "--frames", "sky", "--hdr-out"})
        EXPECT_NE(render.out.find(word), std::string::npos) << word;
}

TEST(ObjectAoCli, BakeWritesTheTransferWithItsBasisAndBandZeroIsPiAo) {
    const auto dir = chiaro::testing::tempDir("prt_cli_bake");
    const CliRun prt = runChiaro("-q prt bake builtin:demo -o " + q(dir / "prt.ply") +
                                     " --samples 64 --ascii --stats-json " + q(dir / "prt.json"),
                                 dir);
    ASSERT_EQ(prt.code, 0) << prt.err;
    const CliRun ao =
        runChiaro("-q ao bake builtin:demo -o " + q(dir / "ao.ply") + " --samples 64 --ascii", dir);
    ASSERT_EQ(ao.code, 0) << ao.err;
    const AsciiPly p = readAsciiPly(dir / "prt.ply"), a = readAsciiPly(dir / "ao.ply");
    const std::vector<std::string> want = {"x",  "y",  "z",  "nx", "ny", "nz", "t0", "t1",
                                           "t2", "t3", "t4", "t5", "t6", "t7", "t8"};
    EXPECT_EQ(p.properties, want);
    ASSERT_FALSE(p.comments.empty());
    EXPECT_EQ(p.comments[0].rfind("chiaro prt order=3 kind=shadowed samples=64", 0), 0u)
        << p.comments[0];
    ASSERT_EQ(p.rows.size(), a.rows.size());
    const int t0 = p.column("t0"), aoColumn = a.column("ao");
    double lowest = 1;
    for (std::size_t v = 0; v < p.rows.size(); ++v) {
        const double piAoY0 = 3.14159265 * 0.282095 * a.rows[v][std::size_t(aoColumn)];
        ASSERT_NEAR(p.rows[v][std::size_t(t0)], piAoY0, 2e-6) << "vertex " << v;
        lowest = std::min(lowest, a.rows[v][std::size_t(aoColumn)]);
    }
    EXPECT_LT(lowest, 0.5);
    const auto j = nlohmann::json::parse(slurp(dir / "prt.json"));
    EXPECT_EQ(j["order"], 3);
    EXPECT_EQ(j["kind"], "shadowed");
    EXPECT_EQ(j["rays"].get<std::uint64_t>(), 64u * j["vertices"].get<std::uint64_t>());

    const CliRun four = runChiaro("-q prt bake builtin:demo -o " + q(dir / "four.ply") +
                                      " --order 4 --samples 16 --bounces 1 --ascii",
                                  dir);
    ASSERT_EQ(four.code, 0) << four.err;
    const AsciiPly f = readAsciiPly(dir / "four.ply");
    EXPECT_EQ(f.properties.size(), 6u + 16u);
    EXPECT_EQ(f.properties.back(), "t15");
    EXPECT_NE(f.comments[0].find("kind=interreflected"), std::string::npos);
}

// A white (albedo 1) unshadowed bake under a uniform environment of radiance L: every
// vertex gets E = pi L, radiates L, and the background is L: the HDR frame is L everywhere.
TEST(ObjectAoCli, WhiteFurnaceThroughBakeAndRender) {
    const auto dir = chiaro::testing::tempDir("prt_cli_furnace");
    Image env(256, 128, 3); // fine enough that the projection's quadrature error is < 1e-4
    for (std::size_t i = 0; i < env.pixelCount() * 3; ++i) env.data()[i] = 250.0f;
    writeImage(dir / "uniform.exr", env);
    ASSERT_EQ(runChiaro("-q prt bake builtin:demo -o " + q(dir / "u.ply") +
                            " --unshadowed --samples 8 --albedo 1",
                        dir)
                  .code,
              0);
    const CliRun r =
        runChiaro("-q prt render " + q(dir / "u.ply") + " -o " + q(dir / "u.png") +
                      " --environment " + q(dir / "uniform.exr") +
                      " --environment-nits-per-unit 1 --size 96x54 --hdr-out " + q(dir / "u.exr"),
                  dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const Image hdr = readImage(dir / "u.exr");
    float lo = 1e9f, hi = 0;
    for (std::size_t i = 0; i < hdr.pixelCount() * 3; ++i) {
        lo = std::min(lo, hdr.data()[i]);
        hi = std::max(hi, hdr.data()[i]);
    }
    EXPECT_NEAR(lo, 250.0f, 0.05f);
    EXPECT_NEAR(hi, 250.0f, 0.05f);
    // Shadowed, the same frame darkens where the scene occludes itself, never brightens.
    ASSERT_EQ(
        runChiaro("-q prt bake builtin:demo -o " + q(dir / "s.ply") + " --samples 32 --albedo 1",
                  dir)
            .code,
        0);
    ASSERT_EQ(runChiaro("-q prt render " + q(dir / "s.ply") + " -o " + q(dir / "s.png") +
                            " --environment " + q(dir / "uniform.exr") +
                            " --environment-nits-per-unit 1 --size 96x54 --hdr-out " +
                            q(dir / "s.exr"),
                        dir)
                  .code,
              0);
    const Image shadowed = readImage(dir / "s.exr");
    float darkest = 1e9f, brightest = 0;
    for (std::size_t i = 0; i < shadowed.pixelCount() * 3; ++i) {
        darkest = std::min(darkest, shadowed.data()[i]);
        brightest = std::max(brightest, shadowed.data()[i]);
    }
    EXPECT_LT(darkest, 200.0f);
    EXPECT_LT(brightest, 250.05f);
}

TEST(ObjectAoCli, RenderTurnsTheEnvironmentOverFrames) {
    const auto dir = chiaro::testing::tempDir("prt_cli_turn");
    ASSERT_EQ(
        runChiaro("-q prt bake builtin:demo -o " + q(dir / "b.ply") + " --samples 16", dir).code,
        0);
    const CliRun r = runChiaro("-q prt render " + q(dir / "b.ply") + " -o " + q(dir / "t.png") +
                                   " --frames 3 --size 80x45 --hdr-out " + q(dir / "t.exr") +
                                   " --stats-json " + q(dir / "t.json"),
                               dir);
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* f : {"t_0000.png", "t_0001.png", "t_0002.png", "t_0000.exr", "t_0002.exr"})
        EXPECT_TRUE(fs::exists(dir / f)) << f;
    EXPECT_FALSE(fs::exists(dir / "t.png"));
    const auto j = nlohmann::json::parse(slurp(dir / "t.json"));
    ASSERT_EQ(j["frames"].size(), 3u);
    EXPECT_EQ(j["frames"][1]["rotation_degrees"], 120.0);
    // The sky's bright side moves: the frames differ.
    const Image a = readImage(dir / "t_0000.exr"), b = readImage(dir / "t_0001.exr");
    double diff = 0;
    for (std::size_t i = 0; i < a.pixelCount() * 3; ++i)
        diff += std::abs(a.data()[i] - b.data()[i]);
    EXPECT_GT(diff / double(a.pixelCount() * 3), 1.0);
}

TEST(ObjectAoCli, BadInputsAreClearErrors) {
    const auto dir = chiaro::testing::tempDir("prt_cli_bad");
    const fs::path out = dir / "out.ply";
    expectFailure("prt bake builtin:demo -o " + q(out) + " --order 5", dir, 1, "--order");
    expectFailure("prt bake builtin:demo -o " + q(out) + " --unshadowed --bounces 2", dir, 1,
                  "--bounces");
    expectFailure("prt bake builtin:demo -o " + q(out) + " --albedo 1.5", dir, 1, "--albedo");
    expectFailure("prt bake builtin:demo -o " + q(out) + " --samples 0", dir, 1, "--samples");
    expectFailure("prt bake builtin:demo -o " + q(dir / "out.png"), dir, 1, "out.png");
    expectFailure("prt bake " + q(dir / "missing.obj") + " -o " + q(out), dir, 2, "missing.obj");
    write(dir / "cut.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                           "property float y\nproperty float z\nelement face 1\nproperty list "
                           "uchar int vertex_indices\nend_header\n0 0 0\n1 0");
    expectFailure("prt bake " + q(dir / "cut.ply") + " -o " + q(out), dir, 2, "cut.ply");
    // A bake without transfer vectors (ao bake's), a bake that is not PLY, a missing
    // environment, a truncated bake.
    ASSERT_EQ(
        runChiaro("-q ao bake builtin:demo -o " + q(dir / "ao.ply") + " --samples 4", dir).code, 0);
    expectFailure("prt render " + q(dir / "ao.ply") + " -o " + q(dir / "r.png"), dir, 2, "ao.ply",
                  "no PRT transfer");
    expectFailure("prt render " + q(dir / "x.glb") + " -o " + q(dir / "r.png"), dir, 1, "x.glb");
    ASSERT_EQ(
        runChiaro("-q prt bake builtin:demo -o " + q(dir / "b.ply") + " --samples 4", dir).code, 0);
    const std::string b = q(dir / "b.ply");
    expectFailure("prt render " + b + " -o " + q(dir / "r.png") + " --environment " +
                      q(dir / "none.hdr"),
                  dir, 2, "none.hdr");
    expectFailure("prt render " + b + " -o " + q(dir / "r.png") + " --frames 0", dir, 1,
                  "--frames");
    expectFailure("prt render " + b + " -o " + q(dir / "r.png") + " --albedo 2", dir, 1,
                  "--albedo");
    expectFailure("prt render " + b + " -o " + q(dir / "r.png") + " --size 0x10", dir, 1, "--size");
    expectFailure("prt render " + b + " -o " + q(dir / "r.xyz"), dir, 1, "r.xyz");
    const std::string full = slurp(dir / "b.ply");
    write(dir / "cutbake.ply", full.substr(0, full.size() / 2));
    std::string badAlbedo = full;
    badAlbedo.replace(badAlbedo.find("albedo=0.8"), 10, "albedo=abc");
    write(dir / "albedo.ply", badAlbedo);
    expectFailure("prt render " + q(dir / "albedo.ply") + " -o " + q(dir / "r.png"), dir, 2,
                  "albedo.ply", "albedo 'abc'");
    expectFailure("prt render " + q(dir / "cutbake.ply") + " -o " + q(dir / "r.png"), dir, 2,
                  "cutbake.ply");
}

TEST(ObjectAoCli, EvalWritesTheErrorTable) {
    const auto dir = chiaro::testing::tempDir("prt_cli_eval");
    const CliRun r = runChiaro("prt eval builtin:demo --samples 16 --reference-samples 64 "
                               "--stats-json " +
                                   q(dir / "e.json"),
                               dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("rel. RMSE"), std::string::npos) << r.out;
    const auto j = nlohmann::json::parse(slurp(dir / "e.json"));
    ASSERT_EQ(j["orders"].size(), 2u);
    EXPECT_EQ(j["orders"][1]["order"], 4);
    EXPECT_GT(j["orders"][0]["rmse"].get<double>(), 0.0);
    EXPECT_LT(j["orders"][0]["rmse"].get<double>(), 1.0);
    EXPECT_GT(j["mean_irradiance_lux"].get<double>(), 1000.0); // the sky: kilolux
    expectFailure("prt eval builtin:demo --orders 5", dir, 1, "--orders");
    // Options that mean nothing for a command are refused, not ignored.
    expectFailure("ao eval --vertex builtin:demo --max-distance 1 -o " + q(dir / "v"), dir, 1,
                  "--max-distance is for the screen-space evaluation");
    expectFailure("ao eval --vertex builtin:demo --samples 0 -o " + q(dir / "v"), dir, 1,
                  "--samples must");
    expectFailure("prt bake builtin:demo --unshadowed --max-distance 1 -o " + q(dir / "u.ply"), dir,
                  1, "--max-distance");
    expectFailure("prt render " + q(dir / "nothing.ply") + " -o " + q(dir / "r.png") + " --fov 0",
                  dir, 1, "--fov");
    expectFailure("ao bake builtin:demo --method hemicube --samples 8 -o " + q(dir / "h.ply"), dir,
                  1, "--samples is for ray tracing");
    expectFailure("ao bake builtin:demo --method hemicube -o " + q(dir / "h.txt"), dir, 1, "h.txt");
    expectFailure("prt eval builtin:demo --reference-samples 1", dir, 1, "--reference-samples");
}

// `ao eval --vertex`: the object-space methods against the oracle; PRT's band 0 is the
// ray-traced AO of the same rays, so their rows agree exactly.
TEST(ObjectAoCli, VertexAoEvalScoresTheObjectSpaceMethods) {
    const auto dir = chiaro::testing::tempDir("prt_cli_vertex_eval");
    const CliRun r = runChiaro(
        "-q ao eval --vertex builtin:sphere-on-plane --methods raytraced,disks,disks-hier,"
        "disks-gpu,hemicube,prt "
        "--samples 16 --gt-samples 128 --tile 160 -o " +
            q(dir / "ev"),
        dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(slurp(dir / "ev" / "results.json"));
    const auto& m = j["methods"];
    ASSERT_EQ(m.size(), 6u);
    EXPECT_NEAR(m["disks-gpu"]["rmse"].get<double>(), m["disks"]["rmse"].get<double>(), 1e-5);
    EXPECT_LT(m["hemicube"]["rmse"].get<double>(), 0.1);
    EXPECT_NEAR(m["prt"]["rmse"].get<double>(), m["raytraced"]["rmse"].get<double>(), 1e-6);
    EXPECT_GT(m["raytraced"]["rmse"].get<double>(), 0.005); // 16 rays against 128: noise
    EXPECT_LT(m["raytraced"]["rmse"].get<double>(), 0.08);
    EXPECT_GT(m["disks-hier"]["rmse"].get<double>(), m["raytraced"]["rmse"].get<double>());
    const Image sheet = readImage(dir / "ev" / "sheet.png");
    EXPECT_EQ(sheet.width(), 7 * (160 + 4) + 4);
    expectFailure(
        "ao eval --vertex builtin:demo --methods raytraced,hemicubes -o " + q(dir / "bad"), dir, 1,
        "hemicubes",
        "known: raytraced, disks, disks-hier, disks-tri, disks-gpu, disks-gpu-hier, hemicube, "
        "hemicube-jitter, prt");
    EXPECT_FALSE(fs::exists(dir / "bad"));
}

// `ao bake --method hemicube` writes the ray-traced bake's PLY layout, with AO close to it,
// and per texel a map.
TEST(ObjectAoCli, HemicubeBakeWritesWhatTheRayTracedBakeWrites) {
    const auto dir = chiaro::testing::tempDir("prt_cli_hemicube");
    for (const char* method : {"raytraced", "hemicube"}) {
        const CliRun r =
            runChiaro(std::string("-q ao bake builtin:sphere-on-plane --ascii --method ") + method +
                          (std::string(method) == "raytraced" ? " --samples 256" : "") + " -o " +
                          q(dir / (std::string(method) + ".ply")) + " --stats-json " +
                          q(dir / (std::string(method) + ".json")),
                      dir);
        ASSERT_EQ(r.code, 0) << r.err;
    }
    const AsciiPly a = readAsciiPly(dir / "raytraced.ply"), h = readAsciiPly(dir / "hemicube.ply");
    EXPECT_EQ(a.properties, h.properties);
    ASSERT_EQ(a.rows.size(), h.rows.size());
    const int ao = a.column("ao"), bnx = a.column("bnx");
    double se = 0, bentError = 0;
    for (std::size_t v = 0; v < a.rows.size(); ++v) {
        const double d = a.rows[v][std::size_t(ao)] - h.rows[v][std::size_t(ao)];
        se += d * d;
        double dot = 0;
        for (int c = 0; c < 3; ++c)
            dot += a.rows[v][std::size_t(bnx + c)] * h.rows[v][std::size_t(bnx + c)];
        bentError += std::acos(std::min(1.0, dot)) / double(a.rows.size());
    }
    EXPECT_LT(std::sqrt(se / double(a.rows.size())), 0.03); // 256 rays' noise, mostly
    EXPECT_LT(bentError, 0.1);                              // radians, on average
    const auto j = nlohmann::json::parse(slurp(dir / "hemicube.json"));
    EXPECT_EQ(j["method"], "hemicube");
    EXPECT_EQ(j["resolution"], 64);
    // Per texel: the map, its stats with the validity mask's count; at most 256².
    const CliRun t = runChiaro("-q ao bake builtin:demo --method hemicube --resolution 16 "
                               "--hemicube-resolution 16 -o " +
                                   q(dir / "map.png") + " --stats-json " + q(dir / "map.json"),
                               dir);
    ASSERT_EQ(t.code, 0) << t.err;
    const auto m = nlohmann::json::parse(slurp(dir / "map.json"));
    EXPECT_EQ(m["mode"], "texel");
    EXPECT_GT(m["points"].get<int>(), 50);
    EXPECT_GE(m["invalid_texels"].get<int>(), 0);
    EXPECT_EQ(readImage(dir / "map.png").width(), 16);
    expectFailure("ao bake builtin:demo -o " + q(dir / "h.png") + " --method hemicube", dir, 1,
                  "--resolution 1024", "at most 256");
    expectFailure("ao bake builtin:demo -o " + q(dir / "h.ply") +
                      " --method hemicube --hemicube-resolution 100",
                  dir, 1, "--hemicube-resolution");
    expectFailure("ao bake builtin:demo -o " + q(dir / "h.ply") + " --hemicube-resolution 32", dir,
                  1, "--hemicube-resolution is for --method hemicube");
}

// `ao animate`: the deforming bar's disk AO recomputed per frame; the GPU brute force gives
// the CPU's values frame by frame, and the bar's own AO changes as it bends.
TEST(ObjectAoCli, AnimateRecomputesTheDiskAoEveryFrame) {
    const auto dir = chiaro::testing::tempDir("prt_cli_animate");
    for (const char* method : {"disks", "disks-gpu", "disks-hier", "disks-gpu-hier"}) {
        const CliRun r =
            runChiaro(std::string("-q ao animate -o ") + q(dir / (std::string(method) + ".png")) +
                          " --frames 3 --size 96x54 --method " + method + " --stats-json " +
                          q(dir / (std::string(method) + ".json")),
                      dir);
        ASSERT_EQ(r.code, 0) << r.err;
    }
    for (const char* f : {"disks_0000.png", "disks_0002.png", "disks-gpu_0001.png"})
        EXPECT_TRUE(fs::exists(dir / f)) << f;
    const auto cpu = nlohmann::json::parse(slurp(dir / "disks.json"));
    const auto gpu = nlohmann::json::parse(slurp(dir / "disks-gpu.json"));
    ASSERT_EQ(cpu["frames"].size(), 3u);
    for (int f = 0; f < 3; ++f)
        EXPECT_NEAR(cpu["frames"][f]["mean_ao"].get<double>(),
                    gpu["frames"][f]["mean_ao"].get<double>(), 1e-6);
    EXPECT_NE(cpu["frames"][0]["mean_ao"].get<double>(), cpu["frames"][2]["mean_ao"].get<double>());
    // The tree walked on the GPU gives the CPU tree's values frame by frame.
    const auto tree = nlohmann::json::parse(slurp(dir / "disks-hier.json"));
    const auto gpuTree = nlohmann::json::parse(slurp(dir / "disks-gpu-hier.json"));
    for (int f = 0; f < 3; ++f)
        EXPECT_NEAR(tree["frames"][f]["mean_ao"].get<double>(),
                    gpuTree["frames"][f]["mean_ao"].get<double>(), 1e-6);
    expectFailure("ao animate -o " + q(dir / "x.png") + " --frames 1", dir, 1, "--frames");
    expectFailure("ao animate builtin:demo -o " + q(dir / "x.png"), dir, 1, "builtin:demo");
}

TEST(ObjectAoCli, RenderDrawsTheDiskAoOfADeformingMeshEveryFrame) {
    const auto dir = chiaro::testing::tempDir("render_disks");
    const CliRun r =
        runChiaro("-q render builtin:deforming --ao disks --frames 3 --size 96x54 --sky none "
                  "--ambient 1000 -o " +
                      q(dir / "bar.png") + " --ao-out " + q(dir / "ao.png") + " --stats-json " +
                      q(dir / "s.json"),
                  dir);
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* f : {"bar_0000.png", "bar_0002.png", "ao.png"})
        EXPECT_TRUE(fs::exists(dir / f)) << f;
    const auto j = nlohmann::json::parse(slurp(dir / "s.json"));
    EXPECT_EQ(j["vertex_ao"]["method"], "disks");
    EXPECT_EQ(j["vertex_ao"]["computations"], 3); // the mesh moved every frame
    EXPECT_GT(j["vertex_ao"]["vertices"].get<int>(), 3000);
    EXPECT_GT(j["frames"][2]["vertex_ao_ms"].get<double>(), 0.0);
    // The AO picture is the interpolated per-vertex AO: the arch darkens the floor it stands on.
    const Image ao = readImage(dir / "ao.png");
    float lowest = 1;
    for (std::size_t i = 0; i < ao.pixelCount(); ++i)
        lowest = std::min(lowest, ao.data()[i * ao.channels()]);
    EXPECT_LT(lowest, 0.5f);

    const std::string out = " --size 32x32 -o " + q(dir / "x.png");
    expectFailure("render builtin:deforming --disk-passes 2" + out, dir, 1, "--disk-passes");
    expectFailure("render builtin:deforming --ao disks --disk-passes 9" + out, dir, 1,
                  "--disk-passes");
    expectFailure("render builtin:deforming --ao disks --ao-guard-band 8" + out, dir, 1,
                  "--ao-guard-band");
    expectFailure("render builtin:deforming --triangle-leaves" + out, dir, 1, "--triangle-leaves");
    expectFailure("render builtin:cornell --indirect-bounces 2" + out, dir, 1,
                  "--indirect-bounces");
    expectFailure("render builtin:cornell --indirect disks --indirect-bounces 9" + out, dir, 1,
                  "--indirect-bounces");
    expectFailure("render builtin:cornell --indirect disks --indirect-samples 8" + out, dir, 1,
                  "--indirect-samples", "--indirect rays");
    expectFailure("render builtin:cornell --indirect rays --indirect-samples 0" + out, dir, 1,
                  "--indirect-samples");
    expectFailure("render builtin:deforming --ao gtao --triangle-leaves" + out, dir, 1,
                  "--triangle-leaves is for --ao disks");
    expectFailure("render builtin:deforming --ao disks-gpu --triangle-leaves" + out, dir, 1,
                  "--triangle-leaves");
}

// `render --ao disks-pixel`: in the built-in room the auto max distance is the AO radius (the
// camera is inside: unlimited, the room would be all occluded), the stats say where it ran,
// and its options are checked; `ao bake --method disks` takes a max distance too.
TEST(ObjectAoCli, RenderDrawsPerPixelDiskAoWithALocalDistanceIndoors) {
    const auto dir = chiaro::testing::tempDir("render_disks_pixel");
    const CliRun r =
        runChiaro("render builtin --ao disks-pixel --size 96x54 -o " + q(dir / "room.png") +
                      " --ao-out " + q(dir / "ao.png") + " --stats-json " + q(dir / "s.json"),
                  dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("occluders within 0.5 (auto: the camera is inside the scene)"),
              std::string::npos)
        << r.err;
    const auto j = nlohmann::json::parse(slurp(dir / "s.json"));
    EXPECT_EQ(j["pixel_ao"]["method"], "disks-pixel");
    EXPECT_NEAR(j["pixel_ao"]["max_distance"].get<double>(), 0.5, 1e-6);
    EXPECT_EQ(j["pixel_ao"]["on"], "cpu"); // llvmpipe here; a GPU would say gpu
    EXPECT_EQ(j["pixel_ao"]["trees"], 1);
    const Image ao = readImage(dir / "ao.png");
    double mean = 0;
    float lowest = 1;
    for (std::size_t i = 0; i < ao.pixelCount(); ++i) {
        mean += ao.data()[i * ao.channels()];
        lowest = std::min(lowest, ao.data()[i * ao.channels()]);
    }
    mean /= double(ao.pixelCount());
    EXPECT_GT(mean, 0.8);    // open away from the corners, not the black of an unlimited distance
    EXPECT_LT(lowest, 0.5f); // the corners are dark

    const std::string out = " --size 32x32 -o " + q(dir / "x.png");
    expectFailure("render builtin --ao disks-pixel --disk-max-distance -1" + out, dir, 1,
                  "--disk-max-distance");
    expectFailure("render builtin --ao gtao --disk-max-distance 2" + out, dir, 1,
                  "--disk-max-distance is for");
    expectFailure("render builtin --ao disks --disk-execution gpu" + out, dir, 1,
                  "--disk-execution is for --ao disks-pixel");
    expectFailure("render builtin --ao disks-pixel --disk-execution tpu" + out, dir, 1,
                  "--disk-execution");

    // The bake: a max distance leaves the floor far from the sphere open.
    ASSERT_EQ(runChiaro("-q ao bake builtin:sphere-on-plane --method disks --ascii -o " +
                            q(dir / "inf.ply") + " --stats-json " + q(dir / "inf.json"),
                        dir)
                  .code,
              0);
    ASSERT_EQ(runChiaro("-q ao bake builtin:sphere-on-plane --method disks --ascii "
                        "--max-distance 0.2 -o " +
                            q(dir / "near.ply") + " --stats-json " + q(dir / "near.json"),
                        dir)
                  .code,
              0);
    EXPECT_EQ(nlohmann::json::parse(slurp(dir / "inf.json"))["max_distance"], "inf");
    EXPECT_NEAR(nlohmann::json::parse(slurp(dir / "near.json"))["max_distance"].get<double>(), 0.2,
                1e-6);
    const AsciiPly inf = readAsciiPly(dir / "inf.ply"), near = readAsciiPly(dir / "near.ply");
    ASSERT_EQ(inf.rows.size(), near.rows.size());
    const std::size_t a = std::size_t(
        std::find(inf.properties.begin(), inf.properties.end(), "ao") - inf.properties.begin());
    ASSERT_LT(a, inf.properties.size());
    double sumInf = 0, sumNear = 0, worst = 0;
    for (std::size_t i = 0; i < inf.rows.size(); ++i) {
        sumInf += inf.rows[i][a];
        sumNear += near.rows[i][a];
        worst = std::max(worst, inf.rows[i][a] - near.rows[i][a]);
    }
    EXPECT_GT(sumNear, sumInf + 10); // the far occluders no longer count
    EXPECT_LE(worst, 1e-6);          // and nothing gets darker
    expectFailure("ao bake builtin:sphere-on-plane --method disks --falloff linear "
                  "--max-distance 1 -o " +
                      q(dir / "y.ply"),
                  dir, 1, "--falloff");
}

TEST(ObjectAoCli, RenderMetersTheExposureOnTheMesh) {
    // A studio: a bright cap overhead lights the mesh, the rest is near black. Metered on the
    // whole frame (mostly dark background) the lit mesh burns out; metered on the mesh it
    // does not.
    const auto dir = chiaro::testing::tempDir("prt_cli_metering");
    Image env(64, 32, 3);
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 64; ++x) env.setRgb(x, y, glm::vec3(y < 6 ? 20.0f : 0.002f));
    writeImage(dir / "studio.exr", env);
    ASSERT_EQ(
        runChiaro("-q prt bake builtin:sphere-on-plane -o " + q(dir / "b.ply") + " --samples 16",
                  dir)
            .code,
        0);
    auto clipped = [&](const std::string& metering) {
        const std::string png = metering + ".png";
        const CliRun r =
            runChiaro("-q prt render " + q(dir / "b.ply") + " -o " + q(dir / png) +
                          " --size 160x90 --environment " + q(dir / "studio.exr") + " --metering " +
                          metering + " --hdr-out " + q(dir / (metering + ".exr")),
                      dir);
        EXPECT_EQ(r.code, 0) << r.err;
        const Image display = readImage(dir / png), hdr = readImage(dir / (metering + ".exr"));
        int mesh = 0, white = 0; // the mesh's pixels: brighter than the dark environment
        for (int y = 0; y < 90; ++y)
            for (int x = 0; x < 160; ++x)
                if (hdr.rgb(x, y).y > 1.0f) {
                    ++mesh;
                    white += display.rgb(x, y).y > 0.98f;
                }
        EXPECT_GT(mesh, 2000);
        return double(white) / std::max(mesh, 1);
    };
    const double frame = clipped("frame"), mesh = clipped("mesh");
    EXPECT_GT(frame, 0.5);
    EXPECT_LT(mesh, 0.05);
}

TEST(ObjectAoCli, RenderBouncesLightInTheCornellBox) {
    const auto dir = chiaro::testing::tempDir("render_indirect");
    for (const char* indirect : {"none", "disks", "rays"}) {
        const CliRun r =
            runChiaro(std::string("-q render builtin:cornell --size 96x72 --ev100 6 "
                                  "--indirect-bounces 2 --indirect ") +
                          indirect + " -o " + q(dir / (std::string(indirect) + ".png")) +
                          " --hdr-out " + q(dir / (std::string(indirect) + ".exr")) +
                          " --stats-json " + q(dir / (std::string(indirect) + ".json")),
                      dir);
        if (std::string(indirect) == "none") {
            // --indirect-bounces without --indirect disks is refused; render without it.
            ASSERT_NE(r.code, 0);
            ASSERT_EQ(runChiaro("-q render builtin:cornell --size 96x72 --ev100 6 -o " +
                                    q(dir / "none.png") + " --hdr-out " + q(dir / "none.exr"),
                                dir)
                          .code,
                      0);
            continue;
        }
        ASSERT_EQ(r.code, 0) << r.err;
    }
    for (const char* method : {"disks", "rays"}) {
        const auto j = nlohmann::json::parse(slurp(dir / (std::string(method) + ".json")));
        EXPECT_EQ(j["vertex_ao"]["indirect_bounces"], 2);
        EXPECT_EQ(j["vertex_ao"]["indirect"], method);
        EXPECT_EQ(j["vertex_ao"]["method"], "none");
        // The block's front face, lit by nothing but the walls: black without, lit with.
        const Image a = readImage(dir / (std::string(method) + ".exr")),
                    b = readImage(dir / "none.exr");
        double added = 0;
        for (std::size_t i = 0; i < a.pixelCount() * 3; ++i) added += a.data()[i] - b.data()[i];
        EXPECT_GT(added / double(a.pixelCount() * 3), 0.5) << method; // cd/m² on average
    }
}

// Transfer maps per texel: the EXR holds T00..T08 and the bake's header; the white furnace
// holds through maps and render (the mesh's pixels are the environment's radiance, bar the
// few at UV seams where the MIP chain reaches past the padding); a shadowed map darkens.
TEST(ObjectAoCli, TransferMapsBakeAndRenderPerTexel) {
    const auto dir = chiaro::testing::tempDir("prt_cli_maps");
    Image env(256, 128, 3);
    for (std::size_t i = 0; i < env.pixelCount() * 3; ++i) env.data()[i] = 250.0f;
    writeImage(dir / "uniform.exr", env);
    for (const char* kind : {"unshadowed", "shadowed"}) {
        const std::string maps = std::string(kind) + ".exr";
        ASSERT_EQ(runChiaro(std::string("-q prt bake builtin:demo -o ") + q(dir / maps) +
                                " --resolution 64 --samples 16 --albedo 1 --stats-json " +
                                q(dir / (std::string(kind) + ".json")) +
                                (std::string(kind) == "unshadowed" ? " --unshadowed" : ""),
                            dir)
                      .code,
                  0);
        const CliRun r = runChiaro("-q prt render " + q(dir / maps) + " --mesh builtin:demo -o " +
                                       q(dir / (std::string(kind) + ".png")) + " --environment " +
                                       q(dir / "uniform.exr") +
                                       " --environment-nits-per-unit 1 --size 96x54 --hdr-out " +
                                       q(dir / (std::string(kind) + "_hdr.exr")),
                                   dir);
        ASSERT_EQ(r.code, 0) << r.err;
    }
    const auto j = nlohmann::json::parse(slurp(dir / "shadowed.json"));
    EXPECT_EQ(j["mode"], "texel");
    EXPECT_EQ(j["resolution"], 64);
    const Image u = readImage(dir / "unshadowed_hdr.exr"), s = readImage(dir / "shadowed_hdr.exr");
    int exact = 0, total = 0, darker = 0;
    for (std::size_t i = 0; i < u.pixelCount(); ++i) {
        ++total;
        exact += std::abs(u.data()[3 * i + 1] - 250.0f) < 1.0f;
        darker += s.data()[3 * i + 1] < 200.0f;
    }
    EXPECT_GT(exact, total * 97 / 100) << "the white furnace, per texel";
    EXPECT_GT(darker, total / 50) << "the shadowed maps darken the contacts";
    const std::string out = " -o " + q(dir / "x.png");
    expectFailure("prt render " + q(dir / "shadowed.exr") + out, dir, 1, "--mesh");
    expectFailure("prt bake builtin:demo -o " + q(dir / "v.ply") + " --resolution 64", dir, 1,
                  "--resolution");
    write(dir / "nouv.obj", "v 0 0 0\nv 1 0 0\nv 0 0 -1\nf 1 2 3\n");
    expectFailure("prt bake " + q(dir / "nouv.obj") + " -o " + q(dir / "m.exr"), dir, 2, "nouv.obj",
                  "no texture coordinates");
}
