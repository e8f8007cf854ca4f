#pragma once
// Disk AO per pixel in the frame (Hoberock & Jia 2007, "High-Quality Ambient Occlusion",
// GPU Gems 3 ch. 12; `chiaro render --ao disks-pixel`): the object-space AO of the disks,
// evaluated at every pixel of the G-buffer instead of at the vertices, through the tree over
// the scene's triangles whose leaves are the triangles themselves (diskAoTriangles' tree:
// exact form factors near the receiver, disks far away). So the AO is as sharp as the pixels
// at contacts and on coarse meshes, where per-vertex AO interpolates across a triangle, and
// still sees everything the scene holds, unlike screen-space AO.
//
//   tree     on the first frame built, after a mesh moved (Renderer::updateMesh) refitted,
//            on the CPU: the world-space triangles, their tree, and with passes k ≥ 2 the
//            vertices' passes 1 .. k − 1 (diskAoTriangles, which builds its own tree),
//            whose accessibility weighs the nodes
//   pixels   every frame, on the GPU (shaders/passes/disks/disk_ao_pixel.comp): one
//            invocation per pixel walks the tree (common/disk_tree_walk.glsl) from the
//            pixel's world position and shading normal
//
// In a frame graph it reads gbuffer.viewDepth and gbuffer.normal and publishes `ao` (R16F,
// accessibility 1 open … 0) and `ao.bentNormals` (RGBA16F, view space: the normal bent away
// from what occludes it), the screen-space AO's resources: the lighting pass reads them the
// same way. The CPU reference is diskAoTrianglesAt (test: the same values to 2e-3 at every
// pixel).
//
// Where the GL driver runs on the CPU (llvmpipe), the per-pixel step runs as C++ instead
// (DiskPixelExecution::Auto): the G-buffer read back, diskAoAtPoints, the AO uploaded. The
// same formula, 20× faster there than llvmpipe runs the shader (its divergent loops over
// local arrays are its worst case), and the same values (test).
#include "chiaro/ao/disks.h"
#include "chiaro/gpu/gl.h"
#include "chiaro/gpu/program.h"
#include "chiaro/render/drawn_meshes.h"
#include "chiaro/render/graph.h"
#include "chiaro/render/passes/gbuffer/gbuffer_pass.h"

#include <array>
#include <optional>

namespace chiaro::render {

/// The covered pixels of a G-buffer (viewDepth > 0) as world-space points facing their
/// shading normals, as disk_ao_pixel.comp reconstructs them: `texels` indexes each in the
/// textures (GL rows, bottom first).
struct PixelSurface {
    std::vector<glm::vec3> points, normals;
    std::vector<std::size_t> texels;
};
PixelSurface pixelSurface(const GBufferView& g, const glm::mat4& view, const glm::mat4& projection);

/// Where the per-pixel step runs: the GPU's compute shader, the CPU (read back, computed,
/// uploaded), or Auto: the CPU when the GL driver is a software one (llvmpipe, softpipe).
enum class DiskPixelExecution { Auto, Gpu, Cpu };

class DiskPixelAoPass final : public RenderPass {
  public:
    /// For the drawn objects of `scene` (copied). UsageError from the parameters.
    DiskPixelAoPass(const RenderScene& scene, const DiskAoParams& params,
                    const DiskHierarchyParams& hierarchy,
                    DiskPixelExecution execution = DiskPixelExecution::Auto);
    /// Whether the per-pixel step runs on the CPU (Auto resolved).
    bool onCpu() const { return m_cpu; }
    /// Scene object `object` has new vertices (Renderer::updateMesh): the tree is refitted on
    /// the next frame (and the vertices' passes, with passes >= 2, recomputed). Same vertex and
    /// triangle count (chiaro::Error otherwise).
    void updateMesh(std::size_t object, const Mesh& mesh);
    /// The world-space mesh whose triangles the tree holds (the CPU reference's input).
    Mesh worldMesh() const { return m_meshes.world("per-pixel disk AO"); }
    /// The slack of the own-triangle test (world units) the last frame used: 4e-6 × (the
    /// largest world coordinate of the scene + the camera's distance to its farthest point),
    /// a few float ulps of the reconstructed positions.
    float slack() const { return m_slack; }
    const DiskAoParams& params() const { return m_params; }
    /// The triangle tree and node weights of the last rebuild (refitted after the first).
    const DiskPointPasses& pointPasses() const { return m_passes; }
    const DiskHierarchyParams& hierarchy() const { return m_hierarchy; }
    double lastTreeMs() const { return m_treeMs; } ///< CPU ms of the last tree (and passes)
    int treeUpdates() const { return m_treeUpdates; }
    /// The tree's leaves: the scene's triangles.
    std::size_t leaves() const { return m_leaves; }
    const gpu::Texture2D& ao() const { return m_ao; }
    const gpu::Texture2D& bentNormals() const { return m_bent; }

    /// Outside a frame graph (the AO evaluation harness): the AO of G-buffer `g`'s pixels
    /// (its viewDepth and normal) for the camera's `view` and `projection`, into ao() and
    /// bentNormals(), which take g's size.
    void run(const GBufferView& g, const glm::mat4& view, const glm::mat4& projection);

    std::string name() const override { return "diskPixelAo"; }
    void declare(PassBuilder& builder) override;
    void execute(const PassContext& context) override;

  private:
    void rebuild();
    void runCpu(const GBufferView& g, const glm::mat4& view, const glm::mat4& projection);
    void resize(int width, int height);
    DiskAoParams m_params;
    DiskHierarchyParams m_hierarchy;
    DrawnMeshes m_meshes;
    gpu::Program m_program;
    gpu::Buffer m_nodes, m_links, m_weights, m_corners, m_reach;
    gpu::Texture2D m_ao, m_bent;
    std::array<ResourceId, kGBufferTargets> m_gbuffer{};
    float m_extent = 0; // the largest |world coordinate| of the scene's bounds
    glm::vec3 m_lo{0.0f}, m_hi{0.0f};
    float m_slack = 0;
    std::size_t m_leaves = 0;
    bool m_dirty = true;
    bool m_cpu = false;
    Mesh m_world;             // the world-space mesh of the last rebuild
    DiskPointPasses m_passes; // its tree and node weights
    double m_treeMs = 0;
    int m_treeUpdates = 0;
};

} // namespace chiaro::render
