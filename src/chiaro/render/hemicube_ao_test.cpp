// Hemicube AO against closed forms: the delta form factors sum to 1 (0.554 top, 0.111 a
// side); an open plane is open; a point under a sphere sees 1 - (r/h)²; inside a closed box
// it sees only back faces (the validity mask's signal) unless the max distance stops short
// of the walls; and the GPU reduction equals its CPU reference on the same atlas.
#include "chiaro/ao/embree.h"
#include "chiaro/ao/raytraced.h"
#include "chiaro/ao/texel_bake.h"
#include "chiaro/core/error.h"
#include "chiaro/gpu/context.h"
#include "chiaro/render/hemicube_ao.h"
#include "chiaro/scene/procedural.h"

#include <cmath>
#include <gtest/gtest.h>

namespace chiaro::render {

TEST(HemicubeAo, DeltaFormFactorsSumToOne) {
    for (int res : {16, 64, 512}) {
        const double topFace = hemicubeFaceWeight(0, res);
        double sides = 0;
        for (int f = 1; f <= 4; ++f) {
            const double s = hemicubeFaceWeight(f, res);
            EXPECT_NEAR(s, 0.1115, 2e-3) << res;
            sides += s;
        }
        EXPECT_NEAR(topFace, 0.5541, 2e-3) << res;
        EXPECT_NEAR(topFace + sides, 1.0, res >= 512 ? 2e-5 : 3e-3) << res;
    }
    HemicubeParams p;
    p.resolution = 48;
    EXPECT_THROW(p.validate(), ParameterError);
    p.resolution = 1024;
    EXPECT_THROW(p.validate(), ParameterError);
    p.resolution = 64;
    p.maxDistance = 0;
    EXPECT_THROW(p.validate(), ParameterError);
}

TEST(HemicubeAo, ClosedFormsAndTheCpuReference) {
    gpu::EglContext context;
    const float r = 1.0f;
    Mesh scene = makeQuad({-6, 0, -6}, {0, 0, 12}, {12, 0, 0}, 4);
    scene.append(makeSphere({0, 2.5f, 0}, r, 256));
    const glm::vec3 up(0, 1, 0);
    const std::vector<SurfacePoint> points = {
        {{0, 0, 0}, up, up},        // under the sphere, h = 2.5
        {{5, 0, 5}, up, up},        // far from it: open but for the sphere's sliver
        {{0, 2.5f + r, 0}, up, up}, // the sphere's top: open
    };
    HemicubeParams params;
    params.resolution = 64;
    const HemicubeAo pass(scene, params);
    std::vector<float> atlas;
    const std::vector<HemicubeSample> s = pass.run(points, &atlas);
    context.check("hemicube");
    ASSERT_EQ(s.size(), 3u);
    const float h = 2.5f, want = 1.0f - (r / h) * (r / h);
    EXPECT_NEAR(s[0].accessibility, want, 0.01f);
    EXPECT_GT(s[1].accessibility, 0.99f);
    EXPECT_GT(s[2].accessibility, 0.999f);
    for (const auto& x : s) EXPECT_LT(x.backFacing, 0.001f);

    // The CPU reference of the reduction on the GPU's own atlas.
    const int res = params.resolution, width = pass.blocksPerRow() * 3 * res;
    for (int b = 0; b < 3; ++b) {
        std::vector<float> block(hemicubeBlockTexels(res));
        const int bx = (b % pass.blocksPerRow()) * 3 * res, by = (b / pass.blocksPerRow()) * res;
        for (int y = 0; y < res; ++y)
            for (int x = 0; x < 3 * res; ++x)
                block[std::size_t(y * 3 * res + x)] = atlas[std::size_t((by + y) * width + bx + x)];
        const HemicubeSample cpu = hemicubeReduce(block, res, params.maxDistance);
        EXPECT_NEAR(cpu.accessibility, s[std::size_t(b)].accessibility, 1e-5f) << b;
        EXPECT_NEAR(cpu.backFacing, s[std::size_t(b)].backFacing, 1e-5f) << b;
    }
}

TEST(HemicubeAo, InsideABoxOnlyBackFacesUnlessTheMaxDistanceStopsShort) {
    gpu::EglContext context;
    const Mesh box = makeBox({-1, -1, -1}, {1, 1, 1}); // normals outward
    const std::vector<SurfacePoint> points = {{{0, 0, 0}, {0, 1, 0}, {0, 1, 0}},
                                              {{0.2f, -0.3f, 0.1f}, {1, 0, 0}, {1, 0, 0}}};
    HemicubeParams params;
    params.resolution = 32;
    for (const auto& s : HemicubeAo(box, params).run(points)) {
        EXPECT_EQ(s.accessibility, 0.0f);
        EXPECT_NEAR(s.backFacing, 1.0f, 1e-5f);
    }
    params.maxDistance = 0.5f; // every wall is at least 0.6 away
    for (const auto& s : HemicubeAo(box, params).run(points))
        EXPECT_NEAR(s.accessibility, 1.0f, 1e-5f);
}

// Rotation jitter: a floor under a box, per vertex of a fine grid, at a coarse hemicube
// (16²): the error against 4096 rays keeps its size (it even halves), but its pattern, the same at
// neighbouring points without jitter (the texel grid against the box's straight edges),
// becomes uncorrelated between neighbours; the bent normals are turned back into
// frameAround(n)'s frame (the wall's foot: the same as without jitter).
TEST(HemicubeAo, RotationJitterTurnsBandingIntoNoise) {
    gpu::EglContext context;
    const int n = 40;
    const Mesh floor = makeQuad({-1, 0, 1}, {2, 0, 0}, {0, 0, -2}, n - 1); // the receivers
    Mesh scene = makeQuad({-1, 0, 1}, {2, 0, 0}, {0, 0, -2}, 1);           // what is drawn
    scene.append(makeBox({-0.3f, 0.0f, -0.3f}, {0.3f, 0.5f, 0.3f}));
    std::vector<SurfacePoint> points;
    for (std::size_t v = 0; v < floor.vertexCount(); ++v)
        points.push_back({floor.positions[v], {0, 1, 0}, {0, 1, 0}});
    EmbreeDevice device;
    const EmbreeScene rt(device, scene);
    AoParams rays;
    rays.samples = 4096;
    rays.maxDistance = 0.6f;
    const VertexAo truth = bakeVertexAo(rt, floor, rays, false);
    HemicubeParams params;
    params.resolution = 16;
    params.maxDistance = 0.6f;
    auto errors = [&](bool jitter) {
        HemicubeParams p = params;
        p.jitter = jitter;
        const std::vector<HemicubeSample> s = HemicubeAo(scene, p).run(points);
        std::vector<double> e(s.size());
        for (std::size_t i = 0; i < s.size(); ++i) e[i] = s[i].accessibility - truth.ao[i];
        return e;
    };
    // RMSE, and the correlation of the error between horizontal neighbours.
    auto stats = [&](const std::vector<double>& e) {
        double se = 0, cross = 0, sq = 0;
        for (double x : e) se += x * x;
        for (int y = 0; y < n; ++y)
            for (int x = 0; x + 1 < n; ++x) {
                const double a = e[std::size_t(y * n + x)], b = e[std::size_t(y * n + x + 1)];
                cross += a * b;
                sq += 0.5 * (a * a + b * b);
            }
        return std::pair(std::sqrt(se / double(e.size())), cross / sq);
    };
    const auto [plainRmse, plainCorrelation] = stats(errors(false));
    const auto [jitterRmse, jitterCorrelation] = stats(errors(true));
    // Measured: RMSE 0.0053 → 0.0024, correlation 0.34 → −0.06 (the rays' own noise, σ ≈
    // 0.005, dilutes the banding's).
    EXPECT_LT(jitterRmse, 1.3 * plainRmse) << plainRmse;
    EXPECT_GT(plainCorrelation, 0.25); // banding: neighbours err alike
    EXPECT_LT(jitterCorrelation, 0.1) << plainCorrelation;

    const float H = 50;
    Mesh corner = makeQuad({-H, 0, H}, {2 * H, 0, 0}, {0, 0, -2 * H});
    corner.append(makeQuad({0, 0, H}, {0, 0, -2 * H}, {0, H, 0}));
    const glm::vec3 up(0, 1, 0);
    const std::vector<SurfacePoint> foot = {
        {{0.05f, 0, 0.0f}, up, up}, {{0.05f, 0, 1.0f}, up, up}, {{0.05f, 0, 2.0f}, up, up}};
    HemicubeParams j;
    j.resolution = 64;
    j.jitter = true;
    for (const HemicubeSample& x : HemicubeAo(corner, j).run(foot)) {
        const glm::vec3 bent = hemicubeBentNormal(up, x);
        EXPECT_GT(bent.x, 0.0f); // away from the wall
        EXPECT_NEAR(std::acos(glm::dot(bent, up)), std::atan(2.0 / 3.14159265), 0.02);
        EXPECT_NEAR(bent.z, 0.0f, 0.02f);
    }
}

} // namespace chiaro::render

namespace chiaro::render {

// At the foot of a wall half the cosine lobe is the wall's; the open quarter-sphere's
// cosine-weighted mean direction leans atan(2/pi) = 32.48° away from the wall, as the
// ray-traced baker's bent normal does.
TEST(HemicubeAo, FootOfAWallHalfOpenBentNormalLeansAway) {
    gpu::EglContext context;
    const float H = 50; // "infinite": the wall covers half the hemisphere from any distance
    Mesh scene = makeQuad({-H, 0, H}, {2 * H, 0, 0}, {0, 0, -2 * H}); // floor, facing +Y
    scene.append(makeQuad({0, 0, H}, {0, 0, -2 * H}, {0, H, 0}));     // wall x = 0, facing +X
    const glm::vec3 up(0, 1, 0);
    // Farther from the wall than the near plane (1e-4 of the bounding radius, 7 mm here):
    // nearer, the side face's near plane would cut the wall away (the hemicube's leak).
    const std::vector<SurfacePoint> points = {{{0.05f, 0, 0.0f}, up, up},
                                              {{0.05f, 0, 1.0f}, up, up}};
    HemicubeParams params;
    params.resolution = 128;
    std::vector<float> atlas;
    const HemicubeAo pass(scene, params);
    const std::vector<HemicubeSample> s = pass.run(points, &atlas);
    for (const auto& x : s) {
        EXPECT_NEAR(x.accessibility, 0.5f, 0.01f);
        const glm::vec3 bent = hemicubeBentNormal(up, x);
        EXPECT_GT(bent.x, 0.0f); // away from the wall
        EXPECT_NEAR(std::acos(glm::dot(bent, up)), std::atan(2.0 / 3.14159265), 0.01);
    }
    // The CPU reference gives the same bent normal.
    const int res = params.resolution, width = pass.blocksPerRow() * 3 * res;
    std::vector<float> block(hemicubeBlockTexels(res));
    for (int y = 0; y < res; ++y)
        for (int x = 0; x < 3 * res; ++x)
            block[std::size_t(y * 3 * res + x)] = atlas[std::size_t(y * width + x)];
    const HemicubeSample cpu = hemicubeReduce(block, res, params.maxDistance);
    EXPECT_LT(glm::distance(cpu.bentLocal, s[0].bentLocal), 1e-4f);
}

} // namespace chiaro::render

namespace chiaro::render {

// Hemicube AO maps in UV space against the ray tracer's maps of the same atlas: a box resting
// on a floor, each in its own chart. The floor's texels under the box see only the box's
// inside (back faces): the validity mask marks exactly those (the box's bottom, looking
// down past the floor, sees open sky as the rays do), and the dilation fills them
// from the visible floor beside (so a texel straddling the box's edge is not the inside's
// black); everywhere else the hemicube agrees with 256 rays a texel.
TEST(HemicubeAo, TexelMapsAgreeWithTheRayTracerAndMaskTheInsides) {
    gpu::EglContext context;
    Mesh mesh = makeQuad({-2, 0, 2}, {4, 0, 0}, {0, 0, -4}, 8, {0.0f, 0.0f, 0.5f, 1.0f});
    mesh.append(makeBox({-0.5f, 0.0f, -0.5f}, {0.5f, 1.0f, 0.5f}, {0.5f, 0.0f, 1.0f, 1.0f}));
    TexelBakeParams texel;
    texel.resolution = 32;
    texel.padding = 2;
    HemicubeParams hp;
    hp.resolution = 32;
    const AoMaps hemicube = bakeHemicubeMaps(mesh, hp, texel);
    context.check("hemicube maps");
    EmbreeDevice device;
    const EmbreeScene scene(device, mesh);
    AoParams rays;
    rays.samples = 256;
    const AoMaps traced = bakeAoMaps(scene, mesh, rays, texel);
    ASSERT_EQ(hemicube.coveredTexels, traced.coveredTexels);
    const TexelPoints tp = rasteriseUvAtlas(mesh, texel.resolution);
    double se = 0;
    std::size_t inside = 0, outside = 0;
    for (std::size_t i = 0; i < tp.texels.size(); ++i) {
        const glm::vec3 p = tp.points[i].position;
        const std::uint32_t t = tp.texels[i];
        const bool under = p.y < 1e-4f && std::abs(p.x) < 0.5f && std::abs(p.z) < 0.5f;
        if (under && tp.points[i].normal.y > 0.0f) { // the floor under the box
            ++inside;
            EXPECT_GT(hemicube.ao.data()[t], 0.3f) << "filled from the floor beside";
            EXPECT_LT(traced.ao.data()[t], 0.05f); // the rays see the box's inside
            continue;
        }
        const double d = hemicube.ao.data()[t] - traced.ao.data()[t];
        se += d * d;
        ++outside;
    }
    EXPECT_EQ(hemicube.invalidTexels, inside);
    EXPECT_GT(inside, 10u);
    const double rmse = std::sqrt(se / double(outside));
    RecordProperty("rmse", std::to_string(rmse));
    EXPECT_LT(rmse, 0.05);
}

} // namespace chiaro::render
