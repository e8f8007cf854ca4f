// `chiaro volume`: info, iso and phantom end to end, and bad input refused in one line
// with nothing written.
#include "cli_test_util.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

using namespace chiaro::clitest;
using json = nlohmann::json;

namespace {

fs::path freshDir(const std::string& name) {
    const fs::path d = fs::path(CHIARO_TEST_TMP) / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

} // namespace

TEST(VolumeCli, PhantomInfoAndIsoWithAo) {
    const fs::path dir = freshDir("volume_cli");
    const fs::path head = dir / "head.nrrd";
    ASSERT_EQ(runChiaro(fmt::format("volume phantom --size 48 -o {}", q(head)), dir).code, 0);
    CliRun r = runChiaro(fmt::format("volume info --json {}", q(head)), dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const json info = json::parse(r.out);
    EXPECT_EQ(info["sizes"], json::array({48, 48, 48}));
    EXPECT_EQ(info["units"], "mm");
    EXPECT_DOUBLE_EQ(info["transform"]["spacing"][0].get<double>(), 5.0); // 240 mm / 48
    EXPECT_EQ(info["values"]["min"], -1024.0);                            // air, clamped as int16
    EXPECT_GT(info["values"]["max"].get<double>(), 1000.0);               // bone
    r = runChiaro(fmt::format("volume info {}", q(head)), dir);
    EXPECT_NE(r.out.find("48 × 48 × 48 samples of int16"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("spacing 5 × 5 × 5 mm"), std::string::npos) << r.out;

    const fs::path ply = dir / "bone.ply", stats = dir / "bone.json";
    r = runChiaro(fmt::format("volume iso {} --value 300 --ao 16 -o {} --stats-json {}", q(head),
                              q(ply), q(stats)),
                  dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const json s = json::parse(slurp(stats));
    EXPECT_GT(s["triangles"].get<int>(), 1000);
    EXPECT_GT(s["ao"]["mean"].get<double>(), 0.3);
    EXPECT_LT(s["ao"]["mean"].get<double>(), 1.0);
    const std::string plyText = slurp(ply);
    EXPECT_NE(plyText.find("property float ao"), std::string::npos);
    EXPECT_NE(plyText.find(fmt::format("element face {}", s["triangles"].get<int>())),
              std::string::npos);
    // Direct volume rendering of it, and a transfer function from a file.
    const fs::path tf = dir / "tf.json";
    {
        std::ofstream f(tf);
        f << R"({"unit distance": 1, "points": [{"value": 0, "color": [1, 1, 1], "opacity": 0},
                 {"value": 400, "color": [1, 0.9, 0.8], "opacity": 0.3},
                 {"value": 2000, "color": [1, 1, 1], "opacity": 0.6}]})";
    }
    const fs::path img = dir / "dvr.png", rs = dir / "dvr.json";
    r = runChiaro(fmt::format("volume render {} --transfer {} --size 64x48 -o {} --stats-json {}",
                              q(head), q(tf), q(img), q(rs)),
                  dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::exists(img));
    const json rj = json::parse(slurp(rs));
    EXPECT_EQ(rj["width"], 64);
    EXPECT_GT(rj["volume_ms"].get<double>(), 0.0);
    // Surfels of the isosurface beside its mesh.
    const fs::path sj = dir / "splat.json";
    r = runChiaro(fmt::format("volume splat {} --value 300 --size 96x96 -o {} --mesh-out {} "
                              "--stats-json {}",
                              q(head), q(dir / "splat.png"), q(dir / "mesh.png"), q(sj)),
                  dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const json sp = json::parse(slurp(sj));
    EXPECT_GT(sp["surfels"].get<int>(), 100);
    EXPECT_EQ(sp["mesh_only_pixels"], 0);
    EXPECT_LT(sp["mean_abs_error"].get<double>(), 0.1);
    // A percentile as the value.
    r = runChiaro(fmt::format("volume iso {} --value p99 -o {} -f", q(head), q(dir / "p99.glb")),
                  dir);
    EXPECT_EQ(r.code, 0) << r.err;
}

TEST(VolumeCli, SplatsPlyMeshesAndPointClouds) {
    const fs::path dir = freshDir("volume_cli_ply");
    const fs::path head = dir / "head.nrrd", ply = dir / "bone.ply";
    ASSERT_EQ(runChiaro(fmt::format("volume phantom --size 40 -o {}", q(head)), dir).code, 0);
    ASSERT_EQ(runChiaro(fmt::format("volume iso {} --value 300 -o {}", q(head), q(ply)), dir).code,
              0);
    // A PLY mesh: its vertices as surfels, compared with it.
    const fs::path mj = dir / "mesh.json";
    CliRun r = runChiaro(fmt::format("volume splat {} --up 0,0,1 --size 96x96 -o {} --mesh-out {} "
                                     "--stats-json {}",
                                     q(ply), q(dir / "a.png"), q(dir / "b.png"), q(mj)),
                         dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const json m = json::parse(slurp(mj));
    EXPECT_EQ(m["source"], "mesh");
    EXPECT_EQ(m["mesh_only_pixels"], 0);
    // A point cloud: a Fibonacci sphere with normals and sRGB colours, no radii.
    const fs::path cloud = dir / "cloud.ply";
    {
        std::ofstream f(cloud);
        const int n = 3000;
        f << "ply\nformat ascii 1.0\nelement vertex " << n
          << "\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\n"
             "property float ny\nproperty float nz\nproperty uchar red\nproperty uchar green\n"
             "property uchar blue\nend_header\n";
        for (int i = 0; i < n; ++i) {
            const double z = 1 - (2.0 * i + 1) / n, phi = i * 2.39996323, rr = std::sqrt(1 - z * z);
            const double x = rr * std::cos(phi), y = rr * std::sin(phi);
            f << fmt::format("{} {} {} {} {} {} 200 120 40\n", 50 * x, 50 * y, 50 * z, x, y, z);
        }
    }
    const fs::path cj = dir / "cloud.json", img = dir / "cloud.png";
    r = runChiaro(
        fmt::format("volume splat {} --size 96x96 -o {} --stats-json {}", q(cloud), q(img), q(cj)),
        dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const json c = json::parse(slurp(cj));
    EXPECT_EQ(c["source"], "point cloud");
    EXPECT_EQ(c["surfels"], 3000);
    EXPECT_EQ(c["radii_from_file"], false);
    EXPECT_EQ(c["colours_from_file"], true);
    // Refused: a cloud with --mesh-out or --value, and a cloud without normals.
    expectFailure(fmt::format("volume splat {} -o {} --mesh-out {}", q(cloud), q(dir / "x.png"),
                              q(dir / "y.png")),
                  dir, 1, "--mesh-out", "point cloud");
    expectFailure(fmt::format("volume splat {} --value 3 -o {}", q(cloud), q(dir / "x.png")), dir,
                  1, "--value");
    const fs::path bare = dir / "bare.ply";
    std::ofstream(bare) << "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                           "property float y\nproperty float z\nend_header\n0 0 0\n1 0 0\n";
    expectFailure(fmt::format("volume splat {} -o {}", q(bare), q(dir / "x.png")), dir, 2,
                  "bare.ply", "needs normals");
    expectFailure(fmt::format("volume splat {} -o {}", q(head), q(dir / "x.png")), dir, 1,
                  "--value");
    EXPECT_FALSE(fs::exists(dir / "x.png"));
}

TEST(VolumeCli, BadInputIsOneLineAndWritesNothing) {
    const fs::path dir = freshDir("volume_cli_bad");
    const fs::path head = dir / "head.nrrd";
    ASSERT_EQ(runChiaro(fmt::format("volume phantom --size 24 --raw -o {}", q(head)), dir).code, 0);
    // A truncated file: the data cut in half.
    const std::string bytes = slurp(head);
    const fs::path cut = dir / "cut.nrrd";
    {
        std::ofstream f(cut, std::ios::binary);
        f.write(bytes.data(), std::streamsize(bytes.size() / 2));
    }
    const fs::path out = dir / "out.ply";
    expectFailure(fmt::format("volume iso {} --value 300 -o {}", q(cut), q(out)), dir, 2,
                  cut.string(), "data is");
    expectFailure(fmt::format("volume info {}", q(cut)), dir, 2, cut.string(), "data is");
    expectFailure(fmt::format("volume iso {} --value 300 -o {}", q(dir / "none.nrrd"), q(out)), dir,
                  2, "none.nrrd", "no such file");
    expectFailure(fmt::format("volume iso {} --value 9000 -o {}", q(head), q(out)), dir, 1,
                  "--value", "no isosurface");
    expectFailure(fmt::format("volume iso {} --value nan -o {}", q(head), q(out)), dir, 1,
                  "--value");
    expectFailure(fmt::format("volume iso {} --value p42 -o {}", q(head), q(out)), dir, 1,
                  "--value");
    expectFailure(fmt::format("volume iso {} --value 300 -o {}", q(head), q(dir / "x.obj")), dir, 1,
                  "x.obj", ".ply, .gltf or .glb");
    expectFailure(fmt::format("volume iso {} --value 300 --topology mc99 -o {}", q(head), q(out)),
                  dir, 1, "--topology");
    expectFailure(
        fmt::format("volume iso {} --value 300 -o {} --stats-json {}", q(head), q(out), q(head)),
        dir, 1, "head.nrrd", "would overwrite the input");
    expectFailure(fmt::format("volume phantom --size 8 -o {}", q(dir / "p.nrrd")), dir, 1,
                  "--size");
    expectFailure(
        fmt::format("volume render {} --transfer ct-liver -o {}", q(head), q(dir / "x.png")), dir,
        1, "--transfer", "ct-bone");
    const fs::path badTf = dir / "bad.json";
    {
        std::ofstream f(badTf);
        f << R"({"points": [{"value": 5, "color": [1, 1, 1], "opacity": 0.1},
                            {"value": 1, "color": [1, 1, 1], "opacity": 1.5}]})";
    }
    expectFailure(
        fmt::format("volume render {} --transfer {} -o {}", q(head), q(badTf), q(dir / "x.png")),
        dir, 2, "bad.json", "must ascend");
    expectFailure(fmt::format("volume render {} --step -1 -o {}", q(head), q(dir / "x.png")), dir,
                  1, "--step");
    // The input is untouched by all of that.
    EXPECT_EQ(slurp(head), bytes);
}
