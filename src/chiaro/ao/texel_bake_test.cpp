#include "chiaro/ao/texel_bake.h"
#include "chiaro/core/error.h"
#include "chiaro/scene/procedural.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

using namespace chiaro;

TEST(TexelBake, TexelCentresMapToTheSurfacePointsUnderThem) {
    // The quad (0,0,0) + s·(2,0,0) + t·(0,0,−2) with UV (s, t): texel (x, y) of a 16² map
    // has its centre at s = (x + ½)/16, t = 1 − (y + ½)/16.
    const Mesh quad = makeQuad({0, 0, 0}, {2, 0, 0}, {0, 0, -2}, 3);
    const TexelPoints tp = rasteriseUvAtlas(quad, 16);
    ASSERT_EQ(tp.points.size(), 256u);
    for (std::size_t i = 0; i < tp.points.size(); ++i) {
        const int x = int(tp.texels[i] % 16), y = int(tp.texels[i] / 16);
        const glm::vec3 expected(2.0f * (float(x) + 0.5f) / 16.0f, 0.0f,
                                 -2.0f * (1.0f - (float(y) + 0.5f) / 16.0f));
        EXPECT_NEAR(glm::length(tp.points[i].position - expected), 0.0f, 1e-5f) << x << "," << y;
        EXPECT_NEAR(tp.points[i].normal.y, 1.0f, 1e-6f);
    }
}

TEST(TexelBake, ConservativeRasterisationKeepsThinIslands) {
    // A UV sliver 0.3 texels wide covers no texel centre, but must still be baked.
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 0, -1}};
    m.normals = {{0, 1, 0}, {0, 1, 0}, {0, 1, 0}};
    m.uvs = {{0.1f, 0.1f}, {0.9f, 0.1f}, {0.1f, 0.1f + 0.3f / 64.0f}};
    m.triangles = {{0, 1, 2}};
    const TexelPoints tp = rasteriseUvAtlas(m, 64);
    EXPECT_GE(tp.points.size(), 40u);
    for (const auto& p : tp.points) { // clamped into the triangle
        EXPECT_GE(p.position.x, -1e-6f);
        EXPECT_LE(p.position.z, 1e-6f);
        EXPECT_LE(p.position.x - p.position.z, 1.0f + 1e-5f);
    }
}

TEST(TexelBake, DilationGrowsIslandsByThePadding) {
    Image img(16, 16, 1);
    std::vector<std::uint8_t> covered(256, 0);
    img.at(8, 8) = 0.25f;
    covered[8 * 16 + 8] = 1;
    dilate(img, covered, 3);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            const bool inside = std::abs(x - 8) <= 3 && std::abs(y - 8) <= 3;
            EXPECT_EQ(bool(covered[std::size_t(y * 16 + x)]), inside) << x << "," << y;
            EXPECT_EQ(img.at(x, y), inside ? 0.25f : 0.0f);
        }
}

TEST(TexelBake, ConvexSolidBakesToOneEverywhere) {
    const Mesh sphere = makeSphere({0, 0, 0}, 1.0f, 16);
    EmbreeDevice device;
    EmbreeScene scene(device, sphere);
    AoParams p;
    p.samples = 64;
    TexelBakeParams t;
    t.resolution = 64;
    t.bentNormals = true;
    const AoMaps maps = bakeAoMaps(scene, sphere, p, t);
    EXPECT_GT(maps.coveredTexels, 3000u);
    for (std::size_t i = 0; i < maps.ao.pixelCount(); ++i) ASSERT_EQ(maps.ao.data()[i], 1.0f);
    EXPECT_EQ(maps.bent.channels(), 3);
}

TEST(TexelBake, RefusesMeshesWithoutUvsAndBadResolutions) {
    Mesh m = makeQuad({0, 0, 0}, {1, 0, 0}, {0, 0, -1});
    EXPECT_THROW(rasteriseUvAtlas(m, 0), UsageError);
    EXPECT_THROW(rasteriseUvAtlas(m, kMaxAoMapResolution + 1), UsageError);
    m.uvs.clear();
    try {
        rasteriseUvAtlas(m, 64);
        FAIL();
    } catch (const UsageError& e) {
        EXPECT_NE(std::string(e.what()).find("no texture coordinates"), std::string::npos);
    }
}

TEST(TexelBake, UvsRepeatByWholeTiles) {
    // glTF samplers repeat by default, and real assets use it (DamagedHelmet's v is in
    // [1, 2]): moving the UVs by whole tiles must not change the bake.
    const Mesh quad = makeQuad({0, 0, 0}, {1, 0, 0}, {0, 0, -1}, 4); // UVs k/4: exact
    Mesh shifted = quad;
    for (auto& uv : shifted.uvs) uv += glm::vec2(-2.0f, 1.0f);
    const TexelPoints a = rasteriseUvAtlas(quad, 32), b = rasteriseUvAtlas(shifted, 32);
    ASSERT_EQ(a.texels, b.texels);
    for (std::size_t i = 0; i < a.points.size(); ++i)
        EXPECT_NEAR(glm::length(a.points[i].position - b.points[i].position), 0.0f, 1e-5f);
}
