#include "chiaro/core/error.h"
#include "chiaro/io/mesh_export.h"
#include "chiaro/scene/mesh.h"
#include "chiaro/scene/mesh_import.h"
#include "chiaro/scene/procedural.h"
#include "chiaro/scene/scene_loader.h"
#include "chiaro/testing/test_util.h"

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/scene.h>
#include <fstream>
#include <glm/common.hpp>
#include <glm/geometric.hpp>

using namespace chiaro;

namespace {
void writeFile(const std::filesystem::path& p, const std::string& text) {
    std::ofstream(p, std::ios::binary) << text;
}
} // namespace

TEST(Mesh, CleanDropsNonFiniteAndDegenerateTriangles) {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}, {NAN, 0, 0}};
    m.triangles = {{0, 1, 2},
                   {0, 1, 3} /* collinear */,
                   {0, 0, 2} /* repeated */,
                   {0, 1, 4} /* NaN */,
                   {0, 1, 9} /* out of range */};
    MeshReport r;
    cleanMesh(m, r, "m");
    EXPECT_EQ(m.triangleCount(), 1u);
    EXPECT_EQ(r.degenerate, 2u);
    EXPECT_EQ(r.nonFinite, 1u);
    EXPECT_EQ(r.badIndex, 1u);
    EXPECT_EQ(r.warnings().size(), 3u);
}

TEST(Mesh, CleanRefusesMeshesWithNothingLeft) {
    Mesh empty;
    MeshReport r;
    EXPECT_THROW(cleanMesh(empty, r, "e"), IoError);
    Mesh flat;
    flat.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    flat.triangles = {{0, 1, 2}, {0, 2, 1}};
    try {
        cleanMesh(flat, r, "flat.obj");
        FAIL();
    } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find("all 2 triangles are degenerate"), std::string::npos)
            << e.what();
    }
}

TEST(Mesh, AreaWeightedNormalsAndCreaseSplitting) {
    // A cube: smooth normals at a corner point into the corner's octant; with a 60°
    // crease every corner splits into three copies with the face normals.
    Mesh smooth = makeBox({-1, -1, -1}, {1, 1, 1});
    computeNormals(smooth, 180.0f);
    for (std::size_t v = 0; v < smooth.vertexCount(); ++v) {
        const glm::vec3 p = smooth.positions[v];
        if (std::abs(std::abs(p.x) - 1) < 1e-6f && std::abs(std::abs(p.y) - 1) < 1e-6f &&
            std::abs(std::abs(p.z) - 1) < 1e-6f) {
            const glm::vec3 n = smooth.normals[v];
            EXPECT_TRUE(n.x * p.x > 0.1f && n.y * p.y > 0.1f && n.z * p.z > 0.1f);
        }
    }
    Mesh creased = makeBox({-1, -1, -1}, {1, 1, 1});
    computeNormals(creased, 60.0f);
    for (std::size_t t = 0; t < creased.triangleCount(); ++t)
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(glm::dot(creased.normals[creased.triangles[t][k]], faceNormal(creased, t)),
                        1.0f, 1e-5f);
    // Area weighting: a big and a small triangle sharing a vertex at a 90° fold.
    Mesh fold;
    fold.positions = {{0, 0, 0}, {10, 0, 0}, {0, 0, -10}, {0, 1, 0}, {0, 0, -1}};
    fold.triangles = {{0, 1, 2} /* +y, area 50 */, {0, 4, 3} /* +x... area 0.5 */};
    computeNormals(fold);
    const glm::vec3 n0 = fold.normals[fold.triangles[0].x];
    EXPECT_NEAR(n0.y, 50.0f / std::sqrt(50.0f * 50.0f + 0.25f), 1e-5f);
}

TEST(Mesh, ProceduralSphereIsClosedWithOutwardNormals) {
    const Mesh s = makeSphere({1, 2, 3}, 2.0f, 32);
    ASSERT_GT(s.triangleCount(), 900u);
    for (std::size_t t = 0; t < s.triangleCount(); ++t) {
        const glm::uvec3 tri = s.triangles[t];
        const glm::vec3 c = (s.positions[tri.x] + s.positions[tri.y] + s.positions[tri.z]) / 3.0f;
        EXPECT_GT(glm::dot(faceNormal(s, t), c - glm::vec3(1, 2, 3)), 0.0f);
    }
    EXPECT_TRUE(s.hasUvs());
    EXPECT_GT(makeBumpySphereOnPlane(1 << 20).triangleCount(), 1000000u);
}

TEST(MeshImport, ObjWithTransformsUvsAndComputedNormals) {
    const auto dir = chiaro::testing::tempDir("mesh_import_obj");
    writeFile(dir / "quad.obj",
              "v 0 0 0\nv 1 0 0\nv 1 0 -1\nv 0 0 -1\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
              "f 1/1 2/2 3/3 4/4\n");
    MeshReport r;
    const Mesh m = importMesh(dir / "quad.obj", {}, &r);
    EXPECT_EQ(m.triangleCount(), 2u);
    EXPECT_TRUE(m.hasUvs());
    EXPECT_TRUE(r.normalsComputed);
    for (const auto& n : m.normals) EXPECT_NEAR(n.y, 1.0f, 1e-6f);
}

TEST(MeshImport, BadFilesGiveClearErrors) {
    const auto dir = chiaro::testing::tempDir("mesh_import_bad");
    auto message = [](const std::filesystem::path& p) {
        try {
            importMesh(p, {});
        } catch (const IoError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message(dir / "missing.obj").find("no such file"), std::string::npos);
    writeFile(dir / "empty.obj", "");
    EXPECT_NE(message(dir / "empty.obj").find("empty file"), std::string::npos);
    writeFile(dir / "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
    EXPECT_NE(message(dir / "points.obj").find("points.obj"), std::string::npos);
    writeFile(dir / "garbage.glb", std::string("glTF\x02\0\0\0\xff\xff", 10));
    EXPECT_NE(message(dir / "garbage.glb").find("garbage.glb"), std::string::npos);
    writeFile(dir / "nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    EXPECT_NE(message(dir / "nan.obj").find("NaN"), std::string::npos) << message(dir / "nan.obj");
    writeFile(dir / "degenerate.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
    EXPECT_NE(message(dir / "degenerate.obj").find("degenerate"), std::string::npos)
        << message(dir / "degenerate.obj");
}

TEST(MeshImport, SponzaNeedsNormalsAndHasADegenerateTriangle) {
    const auto path = chiaro::testing::sharedData("mesh/sponza_decimated_187k.glb");
    CHIARO_SKIP_WITHOUT(path);
    MeshReport r;
    const Mesh m = importMesh(path, {}, &r);
    EXPECT_TRUE(r.normalsComputed);
    EXPECT_GE(r.degenerate, 1u);
    EXPECT_GT(m.triangleCount(), 187000u);
    std::cout << "sponza: " << m.triangleCount() << " triangles, " << r.degenerate
              << " degenerate dropped\n";
}

// The formats of the issue all come in through assimp: our own PLY and glTF writers make
// the files (so this is also a round trip of the exporters), and assimp's exporter makes
// the FBX (ASCII: assimp 5.2 cannot read back its own binary FBX export).
TEST(MeshImport, PlyGltfAndFbxRoundTrips) {
    const auto dir = chiaro::testing::tempDir("mesh_import_formats");
    const Mesh source = makeBox({0, 0, 0}, {1, 2, 3});
    const MeshExport view{
        source.positions, source.normals, source.uvs, source.triangles, {}, {}, nullptr, {}, {}};
    writePly(dir / "box.ply", view);
    writeGltf(dir / "box.glb", view);
    writeGltf(dir / "box.gltf", view);
    {
        Assimp::Importer importer;
        const aiScene* scene = importer.ReadFile((dir / "box.ply").string(), 0);
        ASSERT_TRUE(scene);
        Assimp::Exporter exporter;
        ASSERT_EQ(exporter.Export(scene, "fbxa", (dir / "box.fbx").string()), AI_SUCCESS)
            << exporter.GetErrorString();
    }
    for (const char* name : {"box.ply", "box.glb", "box.gltf", "box.fbx"}) {
        const Mesh m = importMesh(dir / name, {});
        EXPECT_EQ(m.triangleCount(), source.triangleCount()) << name;
        const Bounds b = m.bounds();
        EXPECT_NEAR(glm::length(b.hi - glm::vec3(1, 2, 3)), 0.0f, 1e-4f) << name;
        EXPECT_NEAR(glm::length(b.lo), 0.0f, 1e-4f) << name;
    }
    // glTF flips v on the way out and assimp flips it back on the way in.
    const Mesh g = importMesh(dir / "box.glb", {});
    ASSERT_TRUE(g.hasUvs());
    glm::vec2 lo(1), hi(0);
    for (const auto& uv : g.uvs) {
        lo = glm::min(lo, uv);
        hi = glm::max(hi, uv);
    }
    EXPECT_NEAR(lo.y, 0.01f, 1e-5f); // the box's charts span v in [0.01, 0.99]
    EXPECT_NEAR(hi.y, 0.99f, 1e-5f);
}

// One normal policy for every command: a glTF without NORMAL gets flat normals (as its
// specification asks) whether `ao bake` imports it as a mesh or `render`/`ao eval` load it
// as a scene; a PLY without normals gets smooth ones.
TEST(MeshImport, OneNormalPolicyForGltfAndPly) {
    const auto dir = chiaro::testing::tempDir("normal_policy");
    const Mesh sphere = makeSphere({0, 0, 0}, 1.0f, 16);
    MeshExport e;
    e.positions = sphere.positions;
    e.triangles = sphere.triangles;
    writeGltf(dir / "sphere.glb", e);
    writePly(dir / "sphere.ply", e);
    auto flatCorners = [](const Mesh& m) {
        std::size_t flat = 0;
        for (std::size_t t = 0; t < m.triangleCount(); ++t)
            for (int k = 0; k < 3; ++k)
                flat += glm::dot(m.normals[m.triangles[t][k]], faceNormal(m, t)) > 0.9999f;
        return double(flat) / double(3 * m.triangleCount());
    };
    MeshReport report;
    const Mesh glb = importMesh(dir / "sphere.glb", {}, &report);
    ASSERT_TRUE(glb.hasNormals());
    EXPECT_EQ(flatCorners(glb), 1.0);
    ASSERT_FALSE(report.warnings().empty());
    EXPECT_NE(report.warnings()[0].find("flat normals"), std::string::npos);
    const Mesh ply = importMesh(dir / "sphere.ply", {});
    EXPECT_LT(flatCorners(ply), 0.01); // smooth: no corner has its face's normal

    const RenderScene scene = loadScene((dir / "sphere.glb").string(), {});
    const Mesh world = scene.worldMesh();
    ASSERT_EQ(world.vertexCount(), glb.vertexCount());
    for (std::size_t v = 0; v < world.vertexCount(); ++v)
        ASSERT_EQ(world.normals[v], glb.normals[v]) << v;
}
