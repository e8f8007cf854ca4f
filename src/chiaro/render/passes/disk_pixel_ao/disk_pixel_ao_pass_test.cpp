// Per-pixel disk AO in the renderer (`render --ao disks-pixel`): the GPU's value at every
// pixel is the CPU reference's (diskAoTrianglesAt) at that pixel's position and normal, it is
// closer to the ray-traced truth per pixel than the per-vertex disks, the lighting reads it as
// it reads screen-space AO, and it follows a deforming mesh.
#include "chiaro/ao/screen_ao.h"
#include "chiaro/core/error.h"
#include "chiaro/core/glsl.h"
#include "chiaro/gpu/context.h"
#include "chiaro/gpu/transfer.h"
#include "chiaro/render/ao_frame.h"
#include "chiaro/render/renderer.h"
#include "chiaro/scene/builtin_scene.h"
#include "chiaro/scene/procedural.h"
#include "chiaro/scene/scene_loader.h"

#include <cmath>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>
#include <limits>

namespace chiaro::glsl {
#include "common/lighting.glsl"
} // namespace chiaro::glsl

namespace chiaro::render {

namespace {

// A sphere just over a floor, and a box beside it: contacts, and a coarse mesh (the box's
// faces are two triangles each, where per-vertex AO has nothing to interpolate).
RenderScene contactScene() {
    RenderScene s;
    s.name = "contact scene";
    s.objects.push_back(
        {makeQuad({-3, 0, 3}, {6, 0, 0}, {0, 0, -6}, 24), Material{}, glm::mat4(1.0f)});
    s.objects.push_back({makeSphere({0, 0, 0}, 1.0f, 32), Material{},
                         glm::translate(glm::mat4(1.0f), glm::vec3(-0.6f, 1.02f, 0.0f))});
    s.objects.push_back(
        {makeBox({0.6f, 0.0f, -0.8f}, {1.6f, 1.2f, 0.4f}), Material{}, glm::mat4(1.0f)});
    s.ambient = glm::vec3(1000.0f); // ambient only: AO is all there is to see
    s.unitsAreMetres = true;
    return s;
}

RenderOptions options(VertexAoMethod method, int passes = 1) {
    RenderOptions o;
    o.width = 96;
    o.height = 72;
    o.ev100 = 10.0f;
    o.adaptation = false;
    o.bloom = false;
    VertexAoParams v;
    v.method = method;
    v.disks.passes = passes;
    o.vertexAo = v;
    o.keepAllResources = true; // the G-buffer is read back
    return o;
}

Camera cameraOf(const RenderScene& s) {
    Camera c = frameBounds(s.bounds(), 96, 72, 40.0f);
    c.eye = c.target +
            glm::normalize(glm::vec3(0.3f, 0.8f, 1.0f)) * 0.6f * glm::distance(c.eye, c.target);
    return c;
}

// The covered pixels' positions and normals (as the pass reconstructs them) and the AO the
// pass left, texel by texel.
struct Frame {
    PixelSurface surface;
    std::vector<float> ao;
};

Frame frameOf(const Renderer& r, const Camera& cam) {
    const FrameGraph& g = r.graph();
    GBufferView view;
    view.viewDepth = &g.texture("gbuffer.viewDepth");
    view.normal = &g.texture("gbuffer.normal");
    Frame f;
    f.surface = pixelSurface(view, cam.view(), cam.projection(0.1f, 100.0f));
    f.ao = gpu::readFloats(r.diskPixelAo()->ao(), GL_RED, 1);
    return f;
}

// The CPU reference at the frame's pixels: mean and count of |GPU − CPU| > 2e-3.
std::pair<double, int> againstTheReference(const Renderer& r, const Frame& f) {
    const DiskPixelAoPass& pass = *r.diskPixelAo();
    // The pass's tree (after a pose change: refitted), through the CPU's formulas.
    const std::vector<float> cpu =
        diskAoAtPoints(pass.worldMesh(), pass.pointPasses(), pass.params(), pass.hierarchy(),
                       f.surface.points, f.surface.normals, pass.slack());
    double sum = 0;
    int off = 0;
    for (std::size_t i = 0; i < cpu.size(); ++i) {
        const float e = std::abs(f.ao[f.surface.texels[i]] - cpu[i]);
        sum += e;
        off += e > 2e-3f; // R16F rounds to 5e-4 near 1
    }
    return {sum / double(cpu.size()), off};
}

// The RMSE of `ao` against the ray tracer's AO per pixel (Embree, 512 rays, `maxDistance`)
// over the covered pixels.
double rmseAgainstRays(const RenderScene& scene, const Camera& cam, const Image& ao,
                       float maxDistance = std::numeric_limits<float>::infinity()) {
    const Mesh world = scene.worldMesh();
    EmbreeDevice device;
    const EmbreeScene rt(device, world);
    AoParams ap;
    ap.samples = 512;
    ap.maxDistance = maxDistance;
    const ScreenAo truth = renderScreenAo(rt, world, cam, ap);
    double se = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < ao.pixelCount(); ++i) {
        if (truth.depth.data()[i] <= 0.0f) continue;
        const double e = ao.data()[i] - truth.ao.data()[i];
        se += e * e;
        ++n;
    }
    return std::sqrt(se / double(n));
}

} // namespace

TEST(DiskPixelAoPass, EveryPixelIsTheCpuReferences) {
    gpu::EglContext context;
    const RenderScene scene = contactScene();
    const Camera cam = cameraOf(scene);
    for (int passes : {1, 2}) {
        RenderOptions o = options(VertexAoMethod::DiskPixel, passes);
        o.vertexAo->pixelExecution = DiskPixelExecution::Gpu;
        Renderer r(scene, o);
        r.render(cam, 0.0f, true);
        context.check("render --ao disks-pixel");
        ASSERT_NE(r.diskPixelAo(), nullptr);
        EXPECT_FALSE(r.diskPixelAo()->onCpu());
        EXPECT_EQ(r.vertexAo(), nullptr); // no per-vertex pass for it
        const Frame f = frameOf(r, cam);
        ASSERT_GT(f.surface.points.size(), 3000u);
        const auto [mean, off] = againstTheReference(r, f);
        EXPECT_LT(mean, 5e-4) << passes << " passes";
        // The first frame's tree is built, not refitted: the library's one-call reference.
        const DiskPixelAoPass& pass = *r.diskPixelAo();
        const std::vector<float> fresh =
            diskAoTrianglesAt(pass.worldMesh(), pass.params(), pass.hierarchy(), f.surface.points,
                              f.surface.normals, pass.slack());
        double freshSum = 0;
        for (std::size_t i = 0; i < fresh.size(); ++i)
            freshSum += std::abs(f.ao[f.surface.texels[i]] - fresh[i]);
        EXPECT_LT(freshSum / double(fresh.size()), 5e-4);
        EXPECT_LT(off, int(f.surface.points.size() / 200)) << passes << " passes"; // float order
        int dark = 0;
        for (std::size_t t : f.surface.texels) dark += f.ao[t] < 0.6f;
        EXPECT_GT(dark, 100); // the contacts are dark: the comparison has teeth
        // Where nothing is drawn the AO is open; readAo() gives the same texture.
        std::vector<bool> covered(f.ao.size(), false);
        for (std::size_t t : f.surface.texels) covered[t] = true;
        int closed = 0; // uncovered texels that are not open
        for (std::size_t i = 0; i < f.ao.size(); ++i) closed += !covered[i] && f.ao[i] != 1.0f;
        EXPECT_EQ(closed, 0);
        const Image ao = r.readAo();
        EXPECT_EQ(ao.at(10, 0, 0), f.ao[std::size_t(71) * 96 + 10]); // row 0 at the top
    }
}

// The CPU execution (what a software GL driver gets) leaves the GPU's values and bent
// normals, and both follow the bent normals' convention (view space, leaning away).
TEST(DiskPixelAoPass, TheCpuExecutionEqualsTheGpus) {
    gpu::EglContext context;
    const RenderScene scene = contactScene();
    const Camera cam = cameraOf(scene);
    RenderOptions o = options(VertexAoMethod::DiskPixel, 2);
    o.vertexAo->pixelExecution = DiskPixelExecution::Gpu;
    Renderer gpuRun(scene, o);
    o.vertexAo->pixelExecution = DiskPixelExecution::Cpu;
    Renderer cpuRun(scene, o);
    gpuRun.render(cam, 0.0f, true);
    cpuRun.render(cam, 0.0f, true);
    EXPECT_TRUE(cpuRun.diskPixelAo()->onCpu());
    const Frame a = frameOf(gpuRun, cam), b = frameOf(cpuRun, cam);
    ASSERT_EQ(a.ao.size(), b.ao.size());
    double sum = 0;
    for (std::size_t i = 0; i < a.ao.size(); ++i) sum += std::abs(a.ao[i] - b.ao[i]);
    EXPECT_LT(sum / double(a.ao.size()), 5e-4);
    const std::vector<float> ba = gpu::readFloats(gpuRun.diskPixelAo()->bentNormals(), GL_RGBA, 4),
                             bb = gpu::readFloats(cpuRun.diskPixelAo()->bentNormals(), GL_RGBA, 4);
    double bentSum = 0;
    for (std::size_t i = 0; i < ba.size(); ++i) bentSum += std::abs(ba[i] - bb[i]);
    EXPECT_LT(bentSum / double(ba.size()), 2e-3);
    // The hdr frames are the same too.
    const Image ha = gpuRun.readHdr(), hb = cpuRun.readHdr();
    double worst = 0;
    for (std::size_t i = 0; i < ha.pixelCount() * 3; ++i)
        worst = std::max(
            worst, double(std::abs(ha.data()[i] - hb.data()[i]) / std::max(1.0f, ha.data()[i])));
    EXPECT_LT(worst, 0.02);
}

// Against the ray tracer per pixel (Embree, 512 rays, the whole scene): per pixel the
// triangles near a contact are exact, so the error is well under the per-vertex disks'
// (which spread a vertex's value over its triangles, and have none inside the box's faces).
TEST(DiskPixelAoPass, IsCloserToTheRayTracerThanPerVertexDisks) {
    gpu::EglContext context;
    const RenderScene scene = contactScene();
    const Camera cam = cameraOf(scene);
    Renderer pixel(scene, options(VertexAoMethod::DiskPixel));
    Renderer vertex(scene, options(VertexAoMethod::DiskTree));
    pixel.render(cam, 0.0f, true);
    vertex.render(cam, 0.0f, true);
    const double perPixel = rmseAgainstRays(scene, cam, pixel.readAo()),
                 perVertex = rmseAgainstRays(scene, cam, vertex.readAo());
    EXPECT_LT(perPixel, 0.05) << "per vertex " << perVertex;
    EXPECT_LT(perPixel, 0.6 * perVertex) << "per pixel " << perPixel;
}

// The lighting reads it as it reads screen-space AO: with only an ambient the frame is the
// frame without AO times the AO; and a deforming mesh rebuilds the tree once per pose.
TEST(DiskPixelAoPass, MultipliesTheAmbientAndFollowsAMovingMesh) {
    gpu::EglContext context;
    const RenderScene scene = contactScene();
    const Camera cam = cameraOf(scene);
    RenderOptions gpuOptions = options(VertexAoMethod::DiskPixel);
    gpuOptions.vertexAo->pixelExecution = DiskPixelExecution::Gpu; // the refitted buffers
    Renderer with(scene, gpuOptions);
    RenderOptions none = options(VertexAoMethod::DiskPixel);
    none.vertexAo.reset();
    Renderer without(scene, none);
    with.render(cam, 0.0f, true);
    without.render(cam, 0.0f, true);
    const Image ao = with.readAo(), a = with.readHdr(), b = without.readHdr();
    double worstRatio = 0;
    for (std::size_t i = 0; i < ao.pixelCount(); ++i) {
        if (b.data()[3 * i + 1] < 1.0f) continue; // the background
        worstRatio = std::max(
            worstRatio, double(std::abs(a.data()[3 * i + 1] / b.data()[3 * i + 1] - ao.data()[i])));
    }
    EXPECT_LT(worstRatio, 2e-3);

    with.render(cam, 1.0f / 30, false);
    EXPECT_EQ(with.diskPixelAo()->treeUpdates(), 1); // nothing moved
    Mesh lifted = scene.objects[1].mesh;
    for (glm::vec3& p : lifted.positions) p.y += 1.0f; // the sphere rises off the floor
    with.updateMesh(1, lifted);
    with.render(cam, 1.0f / 30, false);
    EXPECT_EQ(with.diskPixelAo()->treeUpdates(), 2);
    const Image after = with.readAo();
    int changed = 0;
    for (std::size_t i = 0; i < ao.pixelCount(); ++i)
        changed += std::abs(after.data()[i] - ao.data()[i]) > 0.05f;
    EXPECT_GT(changed, 300); // the picture follows the mesh
    // ... to the new pose's values.
    EXPECT_LT(againstTheReference(with, frameOf(with, cam)).first, 5e-4);
    Mesh wrong = lifted;
    wrong.triangles.pop_back();
    EXPECT_THROW(with.updateMesh(1, wrong), Error);
}

// A room is all occluded at an unlimited distance; with the ray tracer's max distance only
// what is near occludes, and the tree skips the rest (same values as the CPU's).
TEST(DiskPixelAoPass, TheMaxDistanceLimitsTheOccluders) {
    gpu::EglContext context;
    const RenderScene scene = contactScene();
    const Camera cam = cameraOf(scene);
    RenderOptions o = options(VertexAoMethod::DiskPixel);
    o.vertexAo->disks.maxDistance = 0.3f;
    o.vertexAo->pixelExecution = DiskPixelExecution::Gpu; // the shader's clip and culling
    Renderer r(scene, o);
    r.render(cam, 0.0f, true);
    const Frame f = frameOf(r, cam);
    EXPECT_LT(againstTheReference(r, f).first, 5e-4);
    double open = 0;
    for (std::size_t t : f.surface.texels) open += f.ao[t] > 0.999f;
    EXPECT_GT(open / double(f.surface.texels.size()), 0.5); // far from any contact: open
    const Image ao = r.readAo();
    // Against the ray tracer at the same max distance.
    EXPECT_LT(rmseAgainstRays(scene, cam, ao, 0.3f), 0.06);
}

} // namespace chiaro::render
