// The OpenVDB reader against files written here by OpenVDB itself: values and background at
// known voxels, the transform against OpenVDB's own indexToWorld, a level-set sphere's
// isosurface against 4πr², the grid choice, and one-line refusals of what is not read.
#include "chiaro/core/error.h"
#include "chiaro/volume/isosurface.h"
#include "chiaro/volume/openvdb_io.h"
#include "chiaro/volume/volume_io.h"

#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <map>
#include <numbers>
#include <openvdb/io/File.h>
#include <openvdb/math/Maps.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetSphere.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace chiaro;

namespace {

class OpenVdb : public ::testing::Test {
  protected:
    void SetUp() override {
        openvdb::initialize();
        dir = fs::temp_directory_path() / fmt::format("chiaro-vdb-{}", ::getpid());
        fs::create_directories(dir);
    }
    void TearDown() override { fs::remove_all(dir); }
    fs::path write(const std::string& name, openvdb::GridPtrVec grids) {
        const fs::path p = dir / name;
        openvdb::io::File f(p.string());
        f.write(grids);
        f.close();
        return p;
    }
    fs::path dir;
};

/// The problem readVolume reports for `path` (and that it is one line naming the file).
std::string problemOf(const fs::path& path, const VolumeReadOptions& o = {}) {
    try {
        readVolume(path, o);
    } catch (const IoError& e) {
        EXPECT_EQ(e.path(), path.string());
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
        return e.problem();
    }
    ADD_FAILURE() << path << " was read";
    return {};
}

} // namespace

TEST_F(OpenVdb, FogVolumeValuesBackgroundAndTransform) {
    auto g = openvdb::FloatGrid::create(/*background=*/0.25f);
    g->setName("density");
    g->setGridClass(openvdb::GRID_FOG_VOLUME);
    // A rotation, a scale of 0.5 and a translation: an affine map OpenVDB composes itself.
    openvdb::math::Transform::Ptr xf = openvdb::math::Transform::createLinearTransform(0.5);
    xf->postRotate(0.3, openvdb::math::Z_AXIS);
    xf->postTranslate(openvdb::Vec3d(10, -2, 3));
    g->setTransform(xf);
    const std::map<std::array<int, 3>, float> set = {
        {{-3, 4, 7}, 1.0f}, {{5, 4, 7}, 2.0f}, {{-3, 9, 7}, 3.0f}, {{0, 6, 12}, 4.0f}};
    auto acc = g->getAccessor();
    for (const auto& [c, value] : set) acc.setValue(openvdb::Coord(c[0], c[1], c[2]), value);
    const fs::path p = write("fog.vdb", {g});

    ASSERT_TRUE(isVdbFile(p));
    const Volume v = readVolume(p);
    EXPECT_EQ(v.name, "density");
    EXPECT_EQ(v.storedType, VoxelType::Float32);
    // Active box [-3, 4, 7] .. [5, 9, 12], one voxel more each side.
    EXPECT_EQ(v.size, glm::ivec3(9 + 2, 6 + 2, 6 + 2));
    const glm::ivec3 lo(-3 - 1, 4 - 1, 7 - 1);
    for (const auto& [c, value] : set)
        EXPECT_EQ(v.at(c[0] - lo.x, c[1] - lo.y, c[2] - lo.z), value);
    std::size_t background = 0;
    for (float s : v.values) background += s == 0.25f;
    EXPECT_EQ(background, v.voxelCount() - set.size());
    // Index (i, j, k) of ours is OpenVDB's lo + (i, j, k), through the grid's transform.
    for (const glm::dvec3 ijk : {glm::dvec3(0), glm::dvec3(3, 1, 2), glm::dvec3(10, 7, 7)}) {
        const openvdb::Vec3d w =
            xf->indexToWorld(openvdb::Vec3d(lo.x + ijk.x, lo.y + ijk.y, lo.z + ijk.z));
        const glm::dvec3 ours = v.toWorld.apply(ijk);
        EXPECT_NEAR(ours.x, w.x(), 1e-12);
        EXPECT_NEAR(ours.y, w.y(), 1e-12);
        EXPECT_NEAR(ours.z, w.z(), 1e-12);
    }
    EXPECT_NEAR(v.toWorld.spacing().x, 0.5, 1e-12);

    const auto grids = listVdbGrids(p);
    ASSERT_EQ(grids.size(), 1u);
    std::vector<VdbGridInfo> fromRead; // the same list, from readVolume's one read
    readVolume(p, {.grid = {}, .vdbGrids = &fromRead});
    ASSERT_EQ(fromRead.size(), 1u);
    EXPECT_EQ(fromRead[0].name, grids[0].name);
    EXPECT_EQ(fromRead[0].activeVoxels, grids[0].activeVoxels);
    EXPECT_EQ(grids[0].gridClass, "fog volume");
    EXPECT_EQ(grids[0].activeVoxels, 4u);
    EXPECT_EQ(grids[0].activeMin, glm::ivec3(-3, 4, 7));
    EXPECT_EQ(grids[0].activeMax, glm::ivec3(5, 9, 12));
}

TEST_F(OpenVdb, LevelSetSphereIsosurfaceArea) {
    // A narrow band of ±3 voxels; inside it OpenVDB keeps tiles of −background, which the
    // dense copy must carry (else the sphere's interior would read as outside).
    const float radius = 10, voxel = 0.2f;
    auto ls = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(
        radius, openvdb::Vec3f(1, 2, 3), voxel, /*halfWidth=*/3);
    ls->setName("surface");
    const fs::path p = write("sphere.vdb", {ls});
    const Volume v = readVolume(p);
    EXPECT_EQ(v.name, "surface");
    const glm::ivec3 c = v.size / 2;
    EXPECT_LT(v.at(c.x, c.y, c.z), 0.0f) << "the interior's tiles";
    EXPECT_GT(v.at(0, 0, 0), 0.0f);

    EXPECT_TRUE(v.signedDistance);
    const Mesh m = extractIsosurface(v, {.value = 0.0f, .insideBelow = true});
    const double area = meshArea(m);
    const double exact = 4 * std::numbers::pi * radius * radius;
    EXPECT_NEAR(area / exact, 1.0, 0.005) << area << " vs " << exact;
    // The surface is around the sphere's centre in world space.
    glm::dvec3 mean(0);
    for (const auto& q : m.positions) mean += glm::dvec3(q);
    mean /= double(m.positions.size());
    EXPECT_NEAR(mean.x, 1, 0.01);
    EXPECT_NEAR(mean.y, 2, 0.01);
    EXPECT_NEAR(mean.z, 3, 0.01);
    // Inside below zero: wound counter-clockwise from outside (the enclosed volume, by the
    // divergence theorem, is positive and 4/3 πr³) and the normals point out.
    double enclosed = 0;
    for (const auto& t : m.triangles)
        enclosed +=
            glm::dot(glm::dvec3(m.positions[t.x]),
                     glm::cross(glm::dvec3(m.positions[t.y]), glm::dvec3(m.positions[t.z]))) /
            6;
    EXPECT_NEAR(enclosed / (4.0 / 3 * std::numbers::pi * radius * radius * radius), 1.0, 0.005);
    std::size_t outward = 0;
    for (std::size_t i = 0; i < m.positions.size(); ++i)
        outward += glm::dot(glm::dvec3(m.normals[i]),
                            glm::dvec3(m.positions[i]) - glm::dvec3(1, 2, 3)) > 0;
    EXPECT_EQ(outward, m.positions.size());
}

TEST_F(OpenVdb, ChoosesTheGridAndReadsDoubleAndInt) {
    auto temperature = openvdb::FloatGrid::create(0);
    temperature->setName("temperature");
    temperature->tree().setValue(openvdb::Coord(0, 0, 0), 300);
    auto density = openvdb::DoubleGrid::create(0);
    density->setName("density");
    density->tree().setValue(openvdb::Coord(1, 1, 1), 0.125);
    auto labels = openvdb::Int32Grid::create(-1);
    labels->setName("labels");
    labels->tree().setValue(openvdb::Coord(2, 0, 0), 7);
    auto velocity = openvdb::Vec3SGrid::create();
    velocity->setName("vel");
    velocity->tree().setValue(openvdb::Coord(0, 0, 0), openvdb::Vec3s(1, 0, 0));
    const fs::path p = write("many.vdb", {velocity, temperature, density, labels});

    const Volume d = readVolume(p); // "density" before the first scalar grid
    EXPECT_EQ(d.name, "density");
    EXPECT_EQ(d.storedType, VoxelType::Float64);
    EXPECT_EQ(d.at(1, 1, 1), 0.125f);
    const Volume t = readVolume(p, {.grid = "temperature"});
    EXPECT_EQ(t.at(1, 1, 1), 300.0f);
    const Volume l = readVolume(p, {.grid = "labels"});
    EXPECT_EQ(l.storedType, VoxelType::Int32);
    EXPECT_EQ(l.at(1, 1, 1), 7.0f);
    EXPECT_EQ(l.at(0, 0, 0), -1.0f);

    EXPECT_EQ(problemOf(p, {.grid = "smoke"}),
              "has no grid 'smoke'; its grids: 'vel' (vec3s), 'temperature' (float), "
              "'density' (double), 'labels' (int32)");
    EXPECT_NE(problemOf(p, {.grid = "vel"}).find("grid 'vel' holds vec3s values"),
              std::string::npos);
    const fs::path onlyVectors = write("vel.vdb", {velocity});
    EXPECT_NE(problemOf(onlyVectors).find("has no scalar grid"), std::string::npos);
}

TEST_F(OpenVdb, RefusesInOneLine) {
    auto empty = openvdb::FloatGrid::create(0);
    empty->setName("density");
    EXPECT_EQ(problemOf(write("empty.vdb", {empty})), "grid 'density' has no active voxels");

    // A frustum map (a camera's view volume) is not affine.
    auto frustum = openvdb::FloatGrid::create(0);
    frustum->setName("density");
    frustum->tree().setValue(openvdb::Coord(0, 0, 0), 1);
    frustum->setTransform(openvdb::math::Transform::Ptr(new openvdb::math::Transform(
        openvdb::math::MapBase::Ptr(new openvdb::math::NonlinearFrustumMap(
            openvdb::BBoxd(openvdb::Vec3d(0), openvdb::Vec3d(10)), 0.5, 1)))));
    EXPECT_NE(problemOf(write("frustum.vdb", {frustum})).find("chiaro reads linear"),
              std::string::npos);

    // Cut files: every length from the header on is refused, never read half.
    auto ls = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(4, openvdb::Vec3f(0), 0.5f);
    ls->setName("density");
    const fs::path whole = write("whole.vdb", {ls});
    std::vector<char> bytes(fs::file_size(whole));
    std::ifstream(whole, std::ios::binary).read(bytes.data(), std::streamsize(bytes.size()));
    for (const double share : {0.002, 0.05, 0.3, 0.6, 0.95, 0.999}) {
        const fs::path cut = dir / "cut.vdb";
        std::ofstream(cut, std::ios::binary)
            .write(bytes.data(), std::streamsize(double(bytes.size()) * share));
        EXPECT_EQ(problemOf(cut), "is cut short or corrupt (OpenVDB read past its end)") << share;
    }

    // Not a VDB file, and a grid named for a format that has none.
    const fs::path text = dir / "notes.vdb";
    std::ofstream(text) << "not a volume\n";
    EXPECT_NE(problemOf(text).find("is not a volume chiaro reads"), std::string::npos);
    EXPECT_EQ(problemOf(text, {.grid = "density"}),
              "is not an OpenVDB file, so it has no grid 'density' to choose");
}
