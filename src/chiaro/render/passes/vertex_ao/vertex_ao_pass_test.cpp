// Object-space AO in the renderer (`render --ao disks`): the per-vertex values reach the
// G-buffer at the right vertices of the right draws, multiply the ambient and nothing else,
// follow a deforming mesh, and are recomputed only when it moves.
#include "chiaro/core/error.h"
#include "chiaro/gpu/context.h"
#include "chiaro/render/renderer.h"
#include "chiaro/render/vertex_ao_eval.h"
#include "chiaro/scene/builtin_scene.h"
#include "chiaro/scene/procedural.h"
#include "chiaro/scene/scene_loader.h"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

namespace chiaro::render {

namespace {

/// A sphere resting over a floor, as two objects, the sphere placed by its model matrix: the
/// disks of one occlude the other, and the second draw's values start after the first's.
RenderScene sphereOverFloor() {
    RenderScene s;
    s.name = "sphere over floor";
    s.objects.push_back(
        {makeQuad({-3, 0, 3}, {6, 0, 0}, {0, 0, -6}, 32), Material{}, glm::mat4(1.0f)});
    s.objects.push_back({makeSphere({0, 0, 0}, 1.0f, 40), Material{},
                         glm::translate(glm::mat4(1.0f), glm::vec3(0.3f, 1.05f, -0.2f))});
    s.ambient = glm::vec3(1000.0f); // ambient only: AO is all there is to see
    s.unitsAreMetres = true;
    return s;
}

RenderOptions options(std::optional<VertexAoParams> ao) {
    RenderOptions o;
    o.width = 200;
    o.height = 150;
    o.ev100 = 10.0f; // a fixed exposure: the frames compare
    o.adaptation = false;
    o.bloom = false;
    o.vertexAo = ao;
    return o;
}

Camera cameraOf(const RenderScene& s, int width, int height) {
    return frameBounds(s.bounds(), width, height, 40.0f);
}

float worst(std::span<const float> a, std::span<const float> b) {
    float w = 0;
    for (std::size_t i = 0; i < a.size(); ++i) w = std::max(w, std::abs(a[i] - b[i]));
    return w;
}

} // namespace

TEST(VertexAoPass, EveryDrawGetsItsVerticesValues) {
    gpu::EglContext context;
    const RenderScene scene = sphereOverFloor();
    Renderer r(scene, options(VertexAoParams{}));
    const Camera cam = cameraOf(scene, 200, 150);
    r.render(cam, 0.0f, true);
    context.check("render --ao disks");
    // The buffer holds the tree's values of the merged world-space mesh, draw after draw.
    const Mesh world = scene.worldMesh();
    const DiskElements e = diskElements(world);
    const std::vector<float> cpu = diskAoHierarchy(e, buildDiskTree(e), DiskAoParams{});
    const std::vector<float> gpu = r.vertexAo()->read();
    ASSERT_EQ(gpu.size(), world.vertexCount());
    EXPECT_LT(worst(gpu, cpu), 1e-6f);
    EXPECT_LT(*std::min_element(cpu.begin(), cpu.end()), 0.3f); // the contact is dark

    // Per pixel, the G-buffer's occlusion is those values interpolated over the triangles:
    // against the same values drawn by another pass (the PRT pass, 2×2 supersampled), where
    // that covers the pixel fully. A value read at the wrong vertex or draw differs by far
    // more (the sphere's values would land on the floor).
    const Image ao = r.readAo();
    const Image drawn = drawVertexValues(world, cpu, cam);
    double sum = 0, dark = 0;
    int n = 0;
    int background = 0;
    for (int y = 0; y < ao.height(); ++y)
        for (int x = 0; x < ao.width(); ++x) {
            if (drawn.at(x, y, 3) == 0.0f) { // nothing there: open, as screen-space AO's
                EXPECT_EQ(ao.at(x, y, 0), 1.0f) << x << "," << y;
                ++background;
            }
            if (drawn.at(x, y, 3) < 1.0f) continue;
            sum += std::abs(ao.at(x, y, 0) - drawn.at(x, y, 0));
            dark += ao.at(x, y, 0) < 0.7f;
            ++n;
        }
    ASSERT_GT(n, 5000);
    EXPECT_LT(sum / n, 3e-3) << "mean |G-buffer − drawn| over " << n << " pixels";
    EXPECT_GT(dark, 200); // the comparison has teeth: occluded pixels are there
    EXPECT_GT(background, 1000);
}

TEST(VertexAoPass, MultipliesTheAmbientOnly) {
    gpu::EglContext context;
    RenderScene scene = sphereOverFloor();
    const Camera cam = cameraOf(scene, 200, 150);
    Renderer with(scene, options(VertexAoParams{}));
    Renderer without(scene, options(std::nullopt));
    with.render(cam, 0.0f, true);
    without.render(cam, 0.0f, true);
    const Image ao = with.readAo(), a = with.readHdr(), b = without.readHdr();
    double worstRatio = 0;
    int lit = 0;
    for (int y = 0; y < ao.height(); ++y)
        for (int x = 0; x < ao.width(); ++x) {
            if (b.at(x, y, 1) < 1.0f) continue; // the background
            worstRatio = std::max(worstRatio,
                                  double(std::abs(a.at(x, y, 1) / b.at(x, y, 1) - ao.at(x, y, 0))));
            ++lit;
        }
    ASSERT_GT(lit, 5000);
    EXPECT_LT(worstRatio, 2e-3); // RGBA16F's rounding: the ambient is AO × its value

    // A directional light is not occluded by it: with the ambient off, AO changes nothing.
    scene.ambient = glm::vec3(0.0f);
    addSun(scene, 1000.0f, {-0.3f, -1.0f, -0.2f});
    Renderer sunWith(scene, options(VertexAoParams{}));
    Renderer sunWithout(scene, options(std::nullopt));
    sunWith.render(cam, 0.0f, true);
    sunWithout.render(cam, 0.0f, true);
    const Image c = sunWith.readHdr(), d = sunWithout.readHdr();
    float differ = 0;
    for (std::size_t i = 0; i < c.pixelCount() * 3; ++i)
        differ = std::max(differ, std::abs(c.data()[i] - d.data()[i]));
    EXPECT_EQ(differ, 0.0f);
}

TEST(VertexAoPass, FollowsADeformingMeshAndComputesOnlyWhenItMoves) {
    gpu::EglContext context;
    LoadOptions lo;
    lo.width = 160;
    lo.height = 90;
    RenderScene scene = loadScene("builtin:deforming", lo);
    ASSERT_EQ(scene.animations.size(), 1u);
    scene.ambient = glm::vec3(1000.0f);
    RenderOptions o = options(VertexAoParams{});
    o.width = 160;
    o.height = 90;
    Renderer r(scene, o);
    const Camera cam = *scene.camera;
    r.render(cam, 0.0f, true);
    r.render(cam, 1.0f / 30, false);
    EXPECT_EQ(r.vertexAo()->updates(), 1); // nothing moved: computed once
    const Image flatAo = r.readAo();

    const Mesh arch = scene.animations[0].pose(1.0f);
    r.updateMesh(0, arch);
    r.render(cam, 1.0f / 30, false);
    EXPECT_EQ(r.vertexAo()->updates(), 2);
    // The tree of the first pose refitted to the arch (a rebuilt one is within 0.03).
    const DiskElements e = diskElements(arch);
    DiskTree refit = buildDiskTree(diskElements(scene.objects[0].mesh));
    refitDiskTree(refit, e);
    EXPECT_LT(worst(r.vertexAo()->read(), diskAoHierarchy(e, refit, DiskAoParams{})), 1e-6f);
    EXPECT_LT(worst(r.vertexAo()->read(), diskAoHierarchy(e, buildDiskTree(e), DiskAoParams{})),
              0.03f);
    const Image archAo = r.readAo();
    int changed = 0;
    for (std::size_t i = 0; i < archAo.pixelCount(); ++i)
        changed += std::abs(archAo.data()[i] - flatAo.data()[i]) > 0.05f;
    EXPECT_GT(changed, 100); // the picture follows the mesh

    Mesh wrong = arch;
    wrong.positions.pop_back();
    wrong.normals.pop_back();
    EXPECT_THROW(r.updateMesh(0, wrong), Error);
    Mesh bare = scene.animations[0].pose(0.0f); // no normals: refused before anything changes
    bare.normals.clear();
    EXPECT_THROW(r.updateMesh(0, bare), Error);
    r.render(cam, 1.0f / 30, false);
    EXPECT_EQ(r.vertexAo()->updates(), 2); // still the arch
    EXPECT_THROW(r.updateMesh(7, arch), Error);
}

TEST(VertexAoPass, TheGpuTreeEqualsTheCpus) {
    gpu::EglContext context;
    const RenderScene scene = sphereOverFloor();
    const DiskElements e = diskElements(scene.worldMesh());
    for (int passes : {1, 2}) {
        VertexAoParams p;
        p.method = VertexAoMethod::DiskGpu;
        p.disks.passes = passes;
        Renderer r(scene, options(p));
        r.render(cameraOf(scene, 200, 150), 0.0f, true);
        context.check("render --ao disks-gpu");
        const std::vector<float> cpu = diskAoHierarchy(e, buildDiskTree(e), p.disks);
        EXPECT_LT(worst(r.vertexAo()->read(), cpu), 1e-5f) << passes << " passes";
    }
}

TEST(VertexAoPass, TriangleLeavesAreTheHighQualityPreset) {
    gpu::EglContext context;
    const RenderScene scene = sphereOverFloor();
    VertexAoParams p;
    p.triangleLeaves = true;
    Renderer r(scene, options(p));
    r.render(cameraOf(scene, 200, 150), 0.0f, true);
    const Mesh world = scene.worldMesh();
    const std::vector<float> leaves = diskAoTriangles(world, p.disks);
    EXPECT_LT(worst(r.vertexAo()->read(), leaves), 1e-6f);
    const DiskElements e = diskElements(world);
    // Not the vertex disks: the floor's contact with the sphere is exact now.
    EXPECT_GT(worst(leaves, diskAoHierarchy(e, buildDiskTree(e), p.disks)), 0.05f);
    p.method = VertexAoMethod::DiskGpu;
    EXPECT_THROW(Renderer(scene, options(p)), UsageError); // the leaves are the CPU's
}

TEST(VertexAoPass, RefusesWhatItCannotDo) {
    gpu::EglContext context;
    const RenderScene scene = sphereOverFloor();
    RenderOptions both = options(VertexAoParams{});
    both.ssao = SsaoParams{};
    EXPECT_THROW(Renderer(scene, both), ParameterError); // one AO at a time
    VertexAoParams bad;
    bad.disks.passes = 0;
    EXPECT_THROW(Renderer(scene, options(bad)), UsageError);
}

} // namespace chiaro::render

namespace chiaro::render {

// The indirect light of the Cornell box: the tree's bounces of the lamp's shadowed direct
// light, with each wall's albedo, reach the frame as reflected light: it only adds, and the
// red and green walls bleed onto the floor beside them.
TEST(VertexAoPass, IndirectLightBouncesTheShadowedLampOffTheWalls) {
    gpu::EglContext context;
    const RenderScene scene = builtinCornell();
    for (IndirectMethod method : {IndirectMethod::Disks, IndirectMethod::Rays}) {
        SCOPED_TRACE(method == IndirectMethod::Rays ? "rays" : "disks");
        RenderOptions o = options(std::nullopt);
        o.indirect = IndirectParams{};
        o.indirect->method = method;
        Renderer with(scene, o);
        Renderer without(scene, options(std::nullopt));
        const Camera cam = [&] {
            Camera c = *scene.camera;
            c.width = 200;
            c.height = 150;
            return c;
        }();
        with.render(cam, 0.0f, true);
        without.render(cam, 0.0f, true);
        context.check("render --indirect disks");

        // The per-vertex values: the library's bounce of the library's direct light.
        const Mesh world = scene.worldMesh();
        const DiskElements e = diskElements(world);
        std::vector<glm::vec3> albedo;
        for (const SceneObject& obj : scene.objects)
            albedo.resize(albedo.size() + obj.mesh.vertexCount(), obj.material.baseColor);
        EmbreeDevice device;
        const EmbreeScene rays(device, world);
        const std::vector<glm::vec3> direct =
            directIrradiance(rays, e.positions, e.normals, scene.lights);
        const std::vector<glm::vec3> expected =
            method == IndirectMethod::Disks
                ? diskIndirectLightTree(e, buildDiskTree(e), albedo, direct, DiskLightParams{})
                : rayIndirectLight(rays, world, albedo, direct, DiskLightParams{}, 64);
        const std::vector<glm::vec3> got = with.vertexAo()->readIndirect();
        ASSERT_EQ(got.size(), expected.size());
        float scale = 0, worstDiff = 0;
        for (std::size_t i = 0; i < got.size(); ++i) {
            scale = std::max(scale, expected[i].x);
            worstDiff = std::max(worstDiff, glm::length(got[i] - expected[i]));
        }
        EXPECT_GT(scale, 1.0f);
        EXPECT_LT(worstDiff, 1e-5f * scale);
        EXPECT_EQ(with.vertexAo()->read(), std::vector<float>(got.size(), 1.0f)); // no AO asked

        // In the frame: light is only added, and the walls' colours bleed onto the floor.
        const Image a = with.readHdr(), b = without.readHdr();
        glm::dvec3 left(0.0), right(0.0);
        double lowest = 0;
        for (int y = a.height() * 3 / 4; y < a.height(); ++y)
            for (int x = 0; x < a.width(); ++x) {
                const glm::vec3 d = a.rgb(x, y) - b.rgb(x, y);
                lowest = std::min(lowest, double(d.x + d.y + d.z) / (1e-3 + b.rgb(x, y).x));
                if (x < a.width() / 3) left += glm::dvec3(d);
                if (x > 2 * a.width() / 3) right += glm::dvec3(d);
            }
        EXPECT_GT(lowest, -1e-2); // RGBA16F's rounding at most
        EXPECT_GT(left.x, 1.3 * left.y) << "red bleeds onto the floor by the red wall";
        EXPECT_GT(right.y, right.x) << "green by the green wall (which reflects less than the red)";
        EXPECT_GT((right.y / right.x) / (left.y / left.x), 1.5)
            << "the floor's tint turns red to green";
    }
}

} // namespace chiaro::render
