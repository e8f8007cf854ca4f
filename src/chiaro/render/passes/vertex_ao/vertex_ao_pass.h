#pragma once
// Object-space AO in the frame: Bunnell's disk AO (chiaro/ao/disks.h) of every vertex of the
// scene, recomputed when the geometry moves (a deforming mesh, Renderer::updateMesh) and
// read per vertex by the G-buffer pass into the ambient's occlusion, so the AO follows an
// animated mesh with no screen-space artefacts (no halos, nothing lost off screen or behind
// the first surface).
//
// In a frame graph it publishes `vertexAo.values` (kVertexAoResource): one float per vertex
// of the scene's draws (DrawItem::firstVertex), accessibility in [0, 1]. The disks of all
// objects occlude one another: the elements are those of the scene's world-space mesh.
//
// Two ways, the same disks, tree and terms (GPU = CPU to 1e-5, DiskAoPass::runTree):
//   disks      the tree built and walked on the CPU, O(n log n)
//   disks-gpu  the tree built on the CPU (O(n log n)), walked on the GPU, one invocation per
//              vertex
// The work runs on the frames whose geometry changed, and on the first.
#include "chiaro/ao/disks.h"
#include "chiaro/core/enum_names.h"
#include "chiaro/render/disk_ao_pass.h"
#include "chiaro/render/graph.h"
#include "chiaro/scene/scene.h"

#include <optional>
#include <span>
#include <vector>

namespace chiaro::render {

enum class VertexAoMethod {
    DiskTree, ///< the disks' tree on the CPU
    DiskGpu   ///< the disks' tree walked on the GPU
};
inline constexpr EnumName<VertexAoMethod> kVertexAoMethodNames[] = {
    {VertexAoMethod::DiskTree, "disks"}, {VertexAoMethod::DiskGpu, "disks-gpu"}};

/// The parameters of VertexAoPass (`chiaro render --ao disks|disks-gpu`).
struct VertexAoParams {
    VertexAoMethod method = VertexAoMethod::DiskTree;
    DiskAoParams disks;            ///< passes, term, combination (disks.h's defaults)
    DiskHierarchyParams hierarchy; ///< the tree's ε and blend zone (the tree only)
    /// The high-quality preset: the tree over the triangles, its leaves exact
    /// (diskAoTriangles; the CPU only).
    bool triangleLeaves = false;
    bool operator==(const VertexAoParams&) const = default;
    /// UsageError from the disks' and the tree's parameters, and for triangle leaves on the GPU.
    void validate() const;
};

class VertexAoPass final : public RenderPass {
  public:
    /// For the drawn objects of `scene` (those with triangles, in the order GpuScene draws
    /// them). Copies their meshes.
    VertexAoPass(const RenderScene& scene, const VertexAoParams& params);
    /// Scene object `object` (index into RenderScene::objects) has new vertices: the AO is
    /// recomputed on the next frame. Same vertex count (chiaro::Error otherwise).
    void updateMesh(std::size_t object, const Mesh& mesh);
    /// The accessibility of every vertex as last computed (a read-back of the buffer).
    std::vector<float> read() const;
    /// CPU milliseconds of the last recomputation: elements, tree and passes (the GPU's
    /// included, as it waits for them), and the upload.
    double lastMs() const { return m_lastMs; }
    int updates() const { return m_updates; } ///< recomputations so far
    std::size_t vertexCount() const { return m_vertexCount; }
    const VertexAoParams& params() const { return m_params; }

    std::string name() const override { return "vertexAo"; }
    void declare(PassBuilder& builder) override;
    void execute(const PassContext& context) override;

  private:
    VertexAoParams m_params;
    std::vector<SceneObject> m_objects; // the drawn objects (mesh and model only)
    std::vector<int> m_drawnIndex;      // scene object → index in m_objects, or -1
    std::size_t m_vertexCount = 0;
    gpu::Buffer m_values;
    std::optional<DiskAoPass> m_gpu;
    bool m_dirty = true;
    double m_lastMs = 0;
    int m_updates = 0;
};

} // namespace chiaro::render
