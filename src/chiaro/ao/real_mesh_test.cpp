// Bakes of real meshes from ../shared/data (skipped when absent).
#include "chiaro/ao/texel_bake.h"
#include "chiaro/io/image_io.h"
#include "chiaro/scene/mesh_import.h"
#include "chiaro/testing/test_util.h"

#include <cmath>
#include <glm/geometric.hpp>

using namespace chiaro;

namespace {
void expectValid(const float* ao, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
        ASSERT_TRUE(std::isfinite(ao[i])) << i;
        ASSERT_GE(ao[i], 0.0f);
        ASSERT_LE(ao[i], 1.0f);
    }
}
} // namespace

TEST(RealMeshes, SpotTexelBake) {
    const auto path = chiaro::testing::sharedData("mesh/spot/spot_triangulated.obj");
    CHIARO_SKIP_WITHOUT(path);
    const Mesh mesh = importMesh(path, {});
    EmbreeDevice device;
    EmbreeScene scene(device, mesh);
    AoParams p;
    p.samples = 16;
    TexelBakeParams t;
    t.resolution = 256;
    const AoMaps maps = bakeAoMaps(scene, mesh, p, t);
    expectValid(maps.ao.data(), maps.ao.pixelCount());
    EXPECT_GT(maps.coveredTexels, 10000u);
    double mean = 0;
    for (std::size_t i = 0; i < maps.ao.pixelCount(); ++i) mean += maps.ao.data()[i];
    EXPECT_LT(mean / double(maps.ao.pixelCount()), 0.99); // something is occluded
}

TEST(RealMeshes, BunnyVertexBake) {
    const auto path = chiaro::testing::sharedData("mesh/stanford_bunny.obj");
    CHIARO_SKIP_WITHOUT(path);
    MeshReport report;
    const Mesh mesh = importMesh(path, {}, &report);
    EXPECT_TRUE(report.normalsComputed);
    EmbreeDevice device;
    EmbreeScene scene(device, mesh);
    AoParams p;
    p.samples = 16;
    const VertexAo v = bakeVertexAo(scene, mesh, p, true);
    expectValid(v.ao.data(), v.ao.size());
    for (const auto& b : v.bent) ASSERT_NEAR(glm::length(b), 1.0f, 1e-4f);
    EXPECT_EQ(v.stats.rays, 16u * mesh.vertexCount());
}

// The helmet ships an AO map baked by its artist with an unknown tool and distance. Ours
// should agree in where it is dark: Pearson correlation over the texels both cover.
TEST(RealMeshes, DamagedHelmetCorrelatesWithItsShippedAoMap) {
    const auto path = chiaro::testing::sharedData("mesh/DamagedHelmet/DamagedHelmet.gltf");
    CHIARO_SKIP_WITHOUT(path);
    const Mesh mesh = importMesh(path, {});
    const Image shipped =
        readImage(chiaro::testing::sharedData("mesh/DamagedHelmet/Default_AO.jpg"));
    EmbreeDevice device;
    EmbreeScene scene(device, mesh);
    AoParams p;
    p.samples = 64;
    const int res = 512;
    const TexelPoints tp = rasteriseUvAtlas(mesh, res);
    for (float distance :
         {localAoDistance(mesh.bounds()), std::numeric_limits<float>::infinity()}) {
        p.maxDistance = distance;
        std::vector<float> ao(tp.points.size());
        AoTracer(scene, p).trace(tp.points, ao, {}, tp.texels);
        double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
        for (std::size_t i = 0; i < ao.size(); ++i) {
            const int x = int(tp.texels[i] % res), y = int(tp.texels[i] / res);
            const float ref = shipped.at(x * shipped.width() / res, y * shipped.height() / res, 0);
            sx += ao[i];
            sy += ref;
            sxx += double(ao[i]) * ao[i];
            syy += double(ref) * ref;
            sxy += double(ao[i]) * ref;
        }
        const double n = double(ao.size());
        const double r = (sxy - sx * sy / n) / std::sqrt((sxx - sx * sx / n) * (syy - sy * sy / n));
        std::cout << "DamagedHelmet: Pearson r = " << r << " vs Default_AO.jpg (max distance "
                  << distance << ", " << p.samples << " spp, " << res << "^2)\n";
        // Measured: 0.50 at the local distance, 0.44 unbounded (the artist's map also holds
        // detail from a high-poly source we do not have). A flipped or shifted atlas
        // gives about 0.
        EXPECT_GT(r, 0.4);
    }
}
