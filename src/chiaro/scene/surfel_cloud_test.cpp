// Surfels from PLY point clouds: radii estimated from the neighbours in closed form on a
// grid, radii and sRGB colours read from the file, and the refusals.
#include "chiaro/core/error.h"
#include "chiaro/scene/surfel.h"

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <gtest/gtest.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace chiaro;

namespace {

struct TempDir {
    fs::path path = fs::temp_directory_path() / fmt::format("chiaro-cloud-{}", ::getpid());
    TempDir() { fs::create_directories(path); }
    ~TempDir() { fs::remove_all(path); }
};

/// An ASCII PLY of `rows` (each "x y z nx ny nz [more]") with the vertex properties `props`.
fs::path writePly(const fs::path& p, const std::vector<std::string>& props,
                  const std::vector<std::string>& rows) {
    std::ofstream f(p);
    f << "ply\nformat ascii 1.0\nelement vertex " << rows.size() << "\n";
    for (const auto& prop : props) f << "property " << prop << "\n";
    f << "end_header\n";
    for (const auto& r : rows) f << r << "\n";
    return p;
}

} // namespace

TEST(SurfelCloud, RadiiFromTheNeighboursOnAGrid) {
    // A 20 × 20 grid of spacing s in the plane z = 0: away from its edges each point's 8th
    // nearest neighbour lies s√2 away, so overlap × s√2 / √8 = s for overlap 2.
    const float s = 0.25f;
    std::vector<Surfel> grid;
    for (int j = 0; j < 20; ++j)
        for (int i = 0; i < 20; ++i) {
            Surfel x;
            x.position = {i * s, j * s, 0.0f};
            grid.push_back(x);
        }
    estimateSurfelRadii(grid, 2.0f, 8);
    for (int j = 2; j < 18; ++j)
        for (int i = 2; i < 18; ++i)
            EXPECT_NEAR(grid[j * 20 + i].radius, s, 1e-6f) << i << " " << j;
    // Corners have their neighbours farther: larger disks, never smaller.
    EXPECT_GT(grid[0].radius, s);
    estimateSurfelRadii(grid, 1.0f, 4); // the 4 axis neighbours at s: s / 2
    EXPECT_NEAR(grid[10 * 20 + 10].radius, 0.5f * s, 1e-6f);
}

TEST(SurfelCloud, ReadsRadiiAndSrgbColoursAndEstimatesWhatIsMissing) {
    TempDir dir;
    // 8-bit sRGB 188 is linear 0.5029; 255 is 1; 0 is 0.
    const fs::path a =
        writePly(dir.path / "a.ply",
                 {"float x", "float y", "float z", "float nx", "float ny", "float nz",
                  "float radius", "uchar red", "uchar green", "uchar blue"},
                 {"0 0 0 0 0 2 0.5 188 255 0", "1 0 0 0 1 0 0.25 0 0 0", "2 0 0 0 0 0 0.25 0 0 0",
                  "3 0 0 1 0 0 0 9 9 9"});
    SurfelCloudReport r;
    const auto cloud = readSurfelCloud(a, glm::vec3(0.8f), 2.0f, &r);
    EXPECT_EQ(r.points, 4u);
    EXPECT_EQ(r.dropped, 2u); // a zero normal, a zero radius
    EXPECT_TRUE(r.radii);
    EXPECT_TRUE(r.colours);
    ASSERT_EQ(cloud.size(), 2u);
    EXPECT_EQ(cloud[0].radius, 0.5f);
    EXPECT_EQ(cloud[0].normal, glm::vec3(0, 0, 1)); // normalised
    EXPECT_NEAR(cloud[0].albedo.x, 0.5029f, 1e-4f);
    EXPECT_NEAR(cloud[0].albedo.y, 1.0f, 1e-6f);
    EXPECT_EQ(cloud[0].albedo.z, 0.0f);

    // No radius, no colour: estimated, and the default albedo.
    std::vector<std::string> rows;
    for (int j = 0; j < 10; ++j)
        for (int i = 0; i < 10; ++i) rows.push_back(fmt::format("{} {} 0 0 0 1", i * 0.5, j * 0.5));
    const fs::path b =
        writePly(dir.path / "b.ply",
                 {"float x", "float y", "float z", "float nx", "float ny", "float nz"}, rows);
    const auto est = readSurfelCloud(b, glm::vec3(0.3f), 2.0f, &r);
    EXPECT_FALSE(r.radii);
    EXPECT_FALSE(r.colours);
    ASSERT_EQ(est.size(), 100u);
    EXPECT_NEAR(est[5 * 10 + 5].radius, 0.5f, 1e-6f);
    EXPECT_EQ(est[0].albedo, glm::vec3(0.3f));
}

TEST(SurfelCloud, RefusesCloudsWithoutNormalsOrPoints) {
    TempDir dir;
    const auto problem = [](const fs::path& p) {
        try {
            readSurfelCloud(p);
        } catch (const IoError& e) {
            EXPECT_EQ(e.path(), p.string());
            return e.problem();
        }
        return std::string("read");
    };
    EXPECT_NE(
        problem(writePly(dir.path / "n.ply", {"float x", "float y", "float z"}, {"0 0 0", "1 0 0"}))
            .find("needs normals"),
        std::string::npos);
    EXPECT_NE(
        problem(writePly(dir.path / "z.ply",
                         {"float x", "float y", "float z", "float nx", "float ny", "float nz"},
                         {"0 0 0 0 0 0"}))
            .find("none of its 1 points"),
        std::string::npos);
    // The PLY reader's own refusals come through: a body cut short.
    EXPECT_NE(
        problem(writePly(dir.path / "cut.ply",
                         {"float x", "float y", "float z", "float nx", "float ny", "float nz"},
                         {"0 0 0 0 0 1", "1 0"})),
        "read");
}
