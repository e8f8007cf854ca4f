#pragma once
// Object-space AO and indirect light in the frame, per vertex (Bunnell 2005, GPU Gems 2
// ch. 14): the disk AO (chiaro/ao/disks.h) and the disks' indirect light (disk_light.h) of
// every vertex of the scene, recomputed when the geometry or a light moves (a deforming mesh,
// Renderer::updateMesh; the sun, updateSky), and read per vertex by the G-buffer pass: the AO
// into the ambient's occlusion, the indirect irradiance into the emitted light (ρ/π E, with
// the pixel's own albedo). So the AO follows an animated mesh with no screen-space artefacts
// (no halos, nothing lost off screen or behind the first surface), and light bounces.
//
// In a frame graph it publishes `vertexAo.values` (kVertexAoResource): one vec4 per vertex of
// the scene's draws (DrawItem::firstVertex): accessibility in [0, 1] (1 without AO), then
// the indirect irradiance, lux RGB (0 without). The disks of all objects occlude and light
// one another: the elements are those of the scene's world-space mesh.
//
// The AO two ways, the same disks, tree and terms (GPU = CPU to 1e-5, DiskAoPass::runTree):
//   disks      the tree built and walked on the CPU, O(n log n) (or with triangle leaves)
//   disks-gpu  the tree built on the CPU (O(n log n)), walked on the GPU, one invocation per
//              vertex
// The indirect light: the direct irradiance of every light at every vertex (shadow rays
// through Embree: every light casts shadows here), then the bounces on the CPU, through the
// disks' tree (diskIndirectLightTree: no visibility) or gathered with rays
// (rayIndirectLight: visibility, noise); each element's albedo is its material's base colour × (1 −
// metallic) × (1 − transmission) (textures are not sampled per vertex; the G-buffer applies the
// pixel's albedo to what arrives). The work runs on the frames after something moved, and on the
// first.
#include "chiaro/ao/disk_light.h"
#include "chiaro/ao/disks.h"
#include "chiaro/ao/embree.h"
#include "chiaro/core/enum_names.h"
#include "chiaro/render/disk_ao_pass.h"
#include "chiaro/render/drawn_meshes.h"
#include "chiaro/render/graph.h"
#include "chiaro/render/passes/disk_pixel_ao/disk_pixel_ao_pass.h"
#include "chiaro/scene/scene.h"

#include <optional>
#include <span>
#include <vector>

namespace chiaro::render {

enum class VertexAoMethod {
    DiskTree, ///< the disks' tree on the CPU
    DiskGpu,  ///< the disks' tree walked on the GPU
    /// Not per vertex: per pixel on the GPU through the triangle tree (the renderer runs
    /// DiskPixelAoPass instead, render/passes/disk_pixel_ao; triangle leaves always).
    DiskPixel
};
inline constexpr EnumName<VertexAoMethod> kVertexAoMethodNames[] = {
    {VertexAoMethod::DiskTree, "disks"},
    {VertexAoMethod::DiskGpu, "disks-gpu"},
    {VertexAoMethod::DiskPixel, "disks-pixel"}};

/// The AO of VertexAoPass (`chiaro render --ao disks|disks-gpu`) and of DiskPixelAoPass
/// (`--ao disks-pixel`).
struct VertexAoParams {
    VertexAoMethod method = VertexAoMethod::DiskTree;
    DiskAoParams disks;            ///< passes, term, combination (disks.h's defaults)
    DiskHierarchyParams hierarchy; ///< the tree's ε and blend zone
    /// The high-quality preset: the tree over the triangles, its leaves exact
    /// (diskAoTriangles; the CPU only).
    bool triangleLeaves = false;
    /// disks-pixel: where the per-pixel step runs (Auto: the CPU under a software GL driver).
    DiskPixelExecution pixelExecution = DiskPixelExecution::Auto;
    bool operator==(const VertexAoParams&) const = default;
    /// UsageError from the disks' and the tree's parameters, and for triangle leaves on the GPU.
    void validate() const;
};

/// The disks' max distance for `auto` (`render --disk-max-distance auto`, the viewer): from
/// outside the scene's bounds (a mesh seen from outside) unlimited, the whole scene occluding;
/// from inside them (an interior such as the builtin room, all occluded at an unlimited
/// distance) the screen-space AO's default radius, defaultAoRadius(subject, units).
float autoDiskMaxDistance(const RenderScene& scene, const Bounds& subject, glm::vec3 eye);

enum class IndirectMethod {
    Disks, ///< Bunnell's disks through the tree: no visibility (light leaks through walls)
    Rays   ///< gathered with Embree rays: with visibility, noisy at few rays
};
inline constexpr EnumName<IndirectMethod> kIndirectMethodNames[] = {
    {IndirectMethod::Disks, "disks"}, {IndirectMethod::Rays, "rays"}};

/// The indirect light of VertexAoPass (`chiaro render --indirect disks|rays`).
struct IndirectParams {
    IndirectMethod method = IndirectMethod::Disks;
    DiskLightParams light; ///< bounces (and the disks' negative back faces)
    int samples = 64;      ///< rays per vertex and bounce (rays)
    bool operator==(const IndirectParams&) const = default;
    void validate() const; ///< UsageError: bounces outside 1..8, samples outside 1..65536
};

class VertexAoPass final : public RenderPass {
  public:
    /// For the drawn objects of `scene` (those with triangles, in the order GpuScene draws
    /// them; their meshes are copied) and its lights. At least one of `ao` and `indirect`.
    VertexAoPass(const RenderScene& scene, const std::optional<VertexAoParams>& ao,
                 const std::optional<IndirectParams>& indirect = std::nullopt);
    /// Scene object `object` (index into RenderScene::objects) has new vertices: recomputed on
    /// the next frame. Same vertex count (chiaro::Error otherwise).
    void updateMesh(std::size_t object, const Mesh& mesh);
    /// Light `index` of the scene changed (the sun moved): recomputed on the next frame.
    void updateLight(std::size_t index, const Light& light);
    /// The accessibility of every vertex as last computed (a read-back of the buffer).
    std::vector<float> read() const;
    /// The indirect irradiance of every vertex, lux RGB, as last computed.
    std::vector<glm::vec3> readIndirect() const;
    /// CPU milliseconds of the last recomputation: elements, tree and passes (the GPU's
    /// included, as it waits for them), the direct light's rays and the bounces, the upload.
    double lastMs() const { return m_lastMs; }
    int updates() const { return m_updates; } ///< recomputations so far
    std::size_t vertexCount() const { return m_vertexCount; }
    const std::optional<VertexAoParams>& params() const { return m_ao; }
    const std::optional<IndirectParams>& indirect() const { return m_indirect; }

    std::string name() const override { return "vertexAo"; }
    void declare(PassBuilder& builder) override;
    void execute(const PassContext& context) override;

  private:
    std::vector<float> computeAo(const Mesh& world);
    std::vector<glm::vec3> computeIndirect(const Mesh& world) const;
    std::optional<VertexAoParams> m_ao;
    std::optional<IndirectParams> m_indirect;
    DrawnMeshes m_meshes;
    DiskTree m_tree;                 // built on the first pose, refitted on the next ones
    std::vector<glm::vec3> m_albedo; // per vertex, of the drawn objects in order
    std::vector<Light> m_lights;
    std::size_t m_vertexCount = 0;
    gpu::Buffer m_values; // vec4 per vertex
    std::optional<DiskAoPass> m_gpu;
    std::optional<EmbreeDevice> m_device;
    bool m_dirty = true;
    double m_lastMs = 0;
    int m_updates = 0;
};

} // namespace chiaro::render
