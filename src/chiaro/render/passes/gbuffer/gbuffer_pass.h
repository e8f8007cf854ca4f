#pragma once
// The geometry pass of deferred shading: every draw's surface attributes into the G-buffer
// (layout in shaders/passes/gbuffer/gbuffer.frag).
//
// In a frame graph it produces, at the padded extent (output + guard band):
//   gbuffer.depth      DEPTH32F    hyperbolic depth (the depth test)
//   gbuffer.normal     RG16_SNORM  view-space normal, octahedral
//   gbuffer.baseColor  RGBA16F     linear albedo; in alpha the ambient's occlusion: the
//                                  occlusion texture × the per-vertex AO (vertexAo.values)
//   gbuffer.material   RGBA8       metallic, roughness, specular, shading model
//   gbuffer.emissive   RGBA16F     emitted luminance, cd/m²
//   gbuffer.viewDepth  R32F        linear view depth (−z_view; 0 where empty)
// Texture row 0 is the bottom of the image (OpenGL); read-backs flip.
#include "chiaro/core/glsl.h"
#include "chiaro/gpu/program.h"
#include "chiaro/render/draw_item.h"
#include "chiaro/render/graph.h"
#include "chiaro/render/passes/gbuffer/surfel_splatting.h"

#include <array>
#include <glm/mat4x4.hpp>
#include <memory>
#include <span>
#include <vector>

namespace chiaro::glsl {
#include "common/gbuffer_params.glsl"
} // namespace chiaro::glsl

namespace chiaro::render {

/// The per-vertex AO buffer the G-buffer pass reads when asked (one float per vertex of the
/// scene's draws, DrawItem::firstVertex; produced by VertexAoPass).
inline constexpr const char* kVertexAoResource = "vertexAo.values";

/// The G-buffer's targets, in attachment order (depth first); their resource names are
/// kGBufferNames.
enum GBufferTarget {
    kGBufferDepth,
    kGBufferNormal,
    kGBufferBaseColor,
    kGBufferMaterial,
    kGBufferEmissive,
    kGBufferViewDepth,
    kGBufferTargets
};
inline constexpr const char* kGBufferNames[kGBufferTargets] = {
    "gbuffer.depth",    "gbuffer.normal",   "gbuffer.baseColor",
    "gbuffer.material", "gbuffer.emissive", "gbuffer.viewDepth"};

/// The G-buffer's textures, not owned: what the passes that read it take (a pass that reads
/// only some targets leaves the others null).
struct GBufferView {
    const gpu::Texture2D *depth = nullptr, *normal = nullptr, *baseColor = nullptr,
                         *material = nullptr, *emissive = nullptr;
    /// Linear view depth (−z_view, R32F; 0 where empty), interpolated from the vertices:
    /// exact where the hyperbolic depth buffer loses precision (screen-space AO reads it).
    const gpu::Texture2D* viewDepth = nullptr;
    int width() const { return (viewDepth ? viewDepth : depth)->width(); }
    int height() const { return (viewDepth ? viewDepth : depth)->height(); }
};

/// A G-buffer that owns its textures and framebuffer (tests and tools that draw without a
/// graph).
class GBuffer {
  public:
    GBuffer(int width, int height);
    int width() const { return m_width; }
    int height() const { return m_height; }
    gpu::Texture2D depth, normal, baseColor, material, emissive, viewDepth;
    const gpu::Framebuffer& framebuffer() const { return m_fbo; }
    GBufferView view() const {
        return {&depth, &normal, &baseColor, &material, &emissive, &viewDepth};
    }
    operator GBufferView() const { return view(); }

  private:
    int m_width, m_height;
    gpu::Framebuffer m_fbo;
};

/// The C++ mirror of gbuffer.vert/.frag's std140 GBufferDrawBlock: one per draw.
struct GBufferDrawBlock {
    alignas(16) glsl::GBufferDraw draw;
};
static_assert(sizeof(GBufferDrawBlock) == 256, "a whole number of UBO offset alignments");

/// The block of one draw seen by a camera with `view` and `projection`.
GBufferDrawBlock drawBlock(const DrawItem& item, const glm::mat4& view,
                           const glm::mat4& projection);

class GBufferPass final : public RenderPass {
  public:
    /// The pass of a frame graph: draws `items` (which must outlive the pass) with the frame's
    /// view and projection. `vertexAo`: read the per-vertex AO buffer kVertexAoResource
    /// (VertexAoPass) at each item's firstVertex into the occlusion (base colour's alpha).
    explicit GBufferPass(std::span<const DrawItem> items = {}, bool vertexAo = false);
    /// The same, also splatting `surfels` after the meshes (surfel_splatting.h).
    GBufferPass(std::span<const DrawItem> items, bool vertexAo, std::span<const Surfel> surfels);
    ~GBufferPass() override;
    /// Draws `items` into `target` (without a graph).
    void run(const GBuffer& target, std::span<const DrawItem> items, const glm::mat4& view,
             const glm::mat4& projection) const;

    std::string name() const override { return "gbuffer"; }
    void declare(PassBuilder& builder) override;
    void execute(const PassContext& context) override;
    /// The G-buffer of the graph's last frame (its targets kept).
    static GBufferView view(const FrameGraph& graph);
    /// What a reading pass declared (invalid ids: targets it does not read), as a view.
    static GBufferView view(const PassContext& context,
                            const std::array<ResourceId, kGBufferTargets>& reads);

    const gpu::Program& program() const { return m_program; }

  private:
    void draw(const gpu::Framebuffer& fbo, int width, int height, std::span<const DrawItem> items,
              const glm::mat4& view, const glm::mat4& projection,
              const gpu::Buffer* vertexAo = nullptr) const;
    gpu::Program m_program;
    std::span<const DrawItem> m_items;
    std::unique_ptr<SurfelSplatting> m_surfels;
    bool m_readsVertexAo = false;
    ResourceId m_vertexAo;
    // Every draw's block, uploaded once per frame into one buffer that grows only when a
    // frame has more draws than any before; each draw binds its range.
    mutable std::vector<GBufferDrawBlock> m_blocks;
    mutable gpu::Buffer m_drawBuffer;
    std::size_t m_stride = sizeof(GBufferDrawBlock);
    std::array<ResourceId, kGBufferTargets> m_targets;
    gpu::Framebuffer m_fbo;             // made once, when first declared
    std::array<GLuint, 6> m_attached{}; // texture names attached to m_fbo
};

} // namespace chiaro::render
