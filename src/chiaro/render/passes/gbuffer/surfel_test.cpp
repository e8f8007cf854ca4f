// Surfel splatting against the mesh it was sampled from: a sphere's isosurface drawn as
// triangles and as one surfel per vertex, lit alike; the splats cover every pixel the mesh
// covers (no holes at the stated density) and shade within a stated error of the mesh.
#include "chiaro/gpu/context.h"
#include "chiaro/render/renderer.h"
#include "chiaro/render/test_scenes.h"
#include "chiaro/scene/procedural.h"
#include "chiaro/scene/surfel.h"
#include "chiaro/volume/isosurface.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>

using namespace chiaro;
using namespace chiaro::render;

namespace {

Mesh sphereIsosurface(int n) {
    Volume v;
    v.size = glm::ivec3(n);
    const double h = 2.0 / (n - 1);
    v.toWorld.axes = glm::dmat3(h);
    v.toWorld.origin = glm::dvec3(-1.0);
    v.values.resize(v.voxelCount());
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
                v.values[v.index(i, j, k)] = float(0.7 - glm::length(v.toWorld.apply({i, j, k})));
    return extractIsosurface(v, {0.0f});
}

RenderScene litScene() {
    RenderScene s;
    s.name = "sphere";
    s.ambient = glm::vec3(200.0f);
    Light sun;
    sun.type = Light::Type::Directional;
    sun.direction = glm::normalize(glm::vec3(-1, -1.5f, -2));
    sun.intensity = 10000;
    s.lights.push_back(sun);
    return s;
}

/// The scene's HDR frame from `cam`: no shadows, a fixed exposure, nothing adapted.
Image hdrFrame(const RenderScene& scene, const Camera& cam) {
    RenderOptions o = test_scenes::measuredFrame(cam.width, cam.height);
    o.shadows.enabled = false;
    o.ev100 = 10.0f;
    Renderer r(scene, o);
    r.render(cam, 0, true);
    return r.readHdr();
}

/// The splats' frame against the mesh's: pixels two or more pixels inside the mesh's
/// silhouette, those of them the splats leave empty, and the luminance error there relative
/// to the mesh's mean.
struct Comparison {
    int inside = 0, holes = 0, coveredMesh = 0, coveredSplats = 0;
    double mean = 0, rms = 0;
};

Comparison compare(const Image& mesh, const Image& splats) {
    const auto covered = [](const Image& im, int x, int y) {
        return x >= 0 && y >= 0 && x < im.width() && y < im.height() && im.at(x, y, 1) > 0.0f;
    };
    Comparison c;
    double sum = 0, sumSq = 0, sumL = 0;
    for (int y = 0; y < mesh.height(); ++y)
        for (int x = 0; x < mesh.width(); ++x) {
            c.coveredMesh += covered(mesh, x, y);
            c.coveredSplats += covered(splats, x, y);
            bool interior = true;
            for (int dy = -2; dy <= 2 && interior; ++dy)
                for (int dx = -2; dx <= 2 && interior; ++dx)
                    interior = covered(mesh, x + dx, y + dy);
            if (!interior) continue;
            ++c.inside;
            if (!covered(splats, x, y)) {
                ++c.holes;
                continue;
            }
            const double la = mesh.at(x, y, 1), lb = splats.at(x, y, 1);
            sum += std::abs(lb - la);
            sumSq += (lb - la) * (lb - la);
            sumL += la;
        }
    const double meanL = sumL / std::max(c.inside, 1);
    c.mean = sum / std::max(c.inside, 1) / meanL;
    c.rms = std::sqrt(sumSq / std::max(c.inside, 1)) / meanL;
    return c;
}

RenderScene meshScene(const Mesh& mesh) {
    RenderScene s = litScene();
    Material m;
    m.baseColor = glm::vec3(0.8f);
    m.roughness = 0.7f;
    m.metallic = 0.0f;
    s.objects.push_back({mesh, m, glm::mat4(1.0f)});
    return s;
}

Camera sphereCamera() {
    Camera cam;
    cam.eye = {0.4f, 0.3f, 2.6f};
    cam.target = {0, 0, 0};
    cam.fovYDegrees = 40;
    cam.width = cam.height = 160;
    return cam;
}

} // namespace

TEST(Surfels, SplattedSphereMatchesItsMeshWithoutHoles) {
    gpu::EglContext context;
    const Mesh mesh = sphereIsosurface(48);
    const auto surfels = surfelsFromMesh(mesh, glm::vec3(0.8f)); // overlap 2
    RenderScene withSurfels = litScene();
    withSurfels.surfels = surfels;
    const Camera cam = sphereCamera();
    const Comparison c = compare(hdrFrame(meshScene(mesh), cam), hdrFrame(withSurfels, cam));
    std::printf("surfels (%zu from %zu triangles): %d interior pixels, %d holes; relative "
                "luminance error vs the mesh (of its mean): mean %.4f, RMS %.4f; coverage %d vs %d "
                "pixels\n",
                surfels.size(), mesh.triangleCount(), c.inside, c.holes, c.mean, c.rms,
                c.coveredSplats, c.coveredMesh);
    EXPECT_GT(c.inside, 5000);
    EXPECT_EQ(c.holes, 0);
    EXPECT_LT(c.mean, 0.02);
    EXPECT_LT(c.rms, 0.03);
    EXPECT_NEAR(double(c.coveredSplats) / c.coveredMesh, 1.0, 0.03);
}

TEST(Surfels, PointCloudWithEstimatedRadiiCoversItsSphere) {
    gpu::EglContext context;
    // 4000 points of a Fibonacci lattice on the sphere of radius 0.7, normals outward, no
    // radii: estimateSurfelRadii's disks (overlap 2, 8 neighbours) close the surface.
    const float R = 0.7f;
    const int n = 4000;
    std::vector<Surfel> cloud(n);
    for (int i = 0; i < n; ++i) {
        const float z = 1.0f - (2.0f * float(i) + 1.0f) / float(n);
        const float phi = float(i) * 2.39996323f; // the golden angle
        const float r = std::sqrt(1.0f - z * z);
        cloud[i].normal = {r * std::cos(phi), r * std::sin(phi), z};
        cloud[i].position = R * cloud[i].normal;
        cloud[i].albedo = glm::vec3(0.8f);
    }
    estimateSurfelRadii(cloud);
    RenderScene withSurfels = litScene();
    withSurfels.surfels = cloud;
    const Camera cam = sphereCamera();
    const Comparison c =
        compare(hdrFrame(meshScene(sphereIsosurface(48)), cam), hdrFrame(withSurfels, cam));
    std::printf("point cloud (%d points, estimated radii %.4f): %d interior pixels, %d holes; "
                "luminance error vs the sphere's mesh: mean %.4f, RMS %.4f\n",
                n, cloud[0].radius, c.inside, c.holes, c.mean, c.rms);
    EXPECT_GT(c.inside, 5000);
    EXPECT_EQ(c.holes, 0);
    EXPECT_LT(c.mean, 0.03);
    EXPECT_LT(c.rms, 0.04);
}

TEST(Surfels, SplatsTooSmallForTheDensityLeaveHoles) {
    gpu::EglContext context;
    // The same sphere with disks of 0.6 times the vertices' area radius: the gaps show the
    // hole test can fail.
    RenderScene s = litScene();
    s.surfels = surfelsFromMesh(sphereIsosurface(48), glm::vec3(0.8f), 0.6f);
    Camera cam;
    cam.eye = {0.4f, 0.3f, 2.6f};
    cam.width = cam.height = 160;
    const Image im = hdrFrame(s, cam);
    int empty = 0;
    for (int y = 60; y < 100; ++y)
        for (int x = 60; x < 100; ++x) empty += im.at(x, y, 1) <= 0.0f;
    EXPECT_GT(empty, 50);
}

TEST(Surfels, TheLowPassFilterClosesSubPixelGaps) {
    gpu::EglContext context;
    // The sparse disks of SplatsTooSmallForTheDensityLeaveHoles (0.6 of the vertices' area
    // radius: they cover about a third of the sphere) seen from five times as far: each is
    // a fifth of a pixel across, so pixel centres would mostly fall between them. EWA's
    // screen-space filter (common/surfel.glsl) gives each the footprint of a pixel-radius
    // disk: no holes, and the shading stays that of the mesh.
    const Mesh mesh = sphereIsosurface(48);
    RenderScene s = litScene();
    s.surfels = surfelsFromMesh(mesh, glm::vec3(0.8f), 0.6f);
    Camera cam = sphereCamera();
    cam.eye *= 5.0f; // the sphere about 20 pixels across
    const Comparison c = compare(hdrFrame(meshScene(mesh), cam), hdrFrame(s, cam));
    std::printf("sparse surfels far away: %d interior pixels, %d holes; luminance vs the mesh: "
                "mean %.4f, RMS %.4f\n",
                c.inside, c.holes, c.mean, c.rms);
    EXPECT_GT(c.inside, 200);
    EXPECT_EQ(c.holes, 0);
    EXPECT_LT(c.mean, 0.05);
}

TEST(Surfels, AMeshInFrontHidesTheSplats) {
    gpu::EglContext context;
    // A quad between the camera and the surfel sphere covers the middle of the frame: there,
    // the frame equals the quad alone.
    const auto surfels = surfelsFromMesh(sphereIsosurface(32), glm::vec3(0.8f));
    RenderScene both = litScene(), quadOnly = litScene();
    const Mesh quad = makeQuad({-0.3f, -0.3f, 1.2f}, {0.6f, 0, 0}, {0, 0.6f, 0}, 1);
    Material red;
    red.baseColor = glm::vec3(0.9f, 0.1f, 0.1f);
    both.objects.push_back({quad, red, glm::mat4(1.0f)});
    quadOnly.objects.push_back({quad, red, glm::mat4(1.0f)});
    both.surfels = surfels;
    Camera cam;
    cam.eye = {0, 0, 3};
    cam.width = cam.height = 96;
    const Image ia = hdrFrame(both, cam), ib = hdrFrame(quadOnly, cam);
    // Beside the quad the sphere's splats show (so the test sees them drawn at all).
    EXPECT_GT(ia.at(48, 24, 1), 0.0f);
    EXPECT_EQ(ib.at(48, 24, 1), 0.0f);
    for (int y = 40; y < 56; ++y)
        for (int x = 40; x < 56; ++x)
            for (int c = 0; c < 3; ++c)
                ASSERT_NEAR(ia.at(x, y, c), ib.at(x, y, c), 1e-3 * ib.at(x, y, c) + 1e-3);
}
