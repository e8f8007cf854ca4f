#pragma once
// Deferred shadowing (the lecture's "deferred shadows"): every shadowed light's visibility per
// pixel, resolved once from the shadow atlas into a screen-space mask that the lighting pass
// reads (shaders/passes/shadow/shadow_mask.comp says how: the cascade choice and blend, the
// three bias terms, PCF, PCSS and the contact shadows).
#include "chiaro/gpu/program.h"
#include "chiaro/render/graph.h"
#include "chiaro/render/passes/gbuffer/gbuffer_pass.h"
#include "chiaro/render/passes/shadow/shadow_maps_pass.h"

namespace chiaro::render {

/// The C++ mirror of shadow_mask.comp's std140 block.
struct ShadowMaskBlock {
    alignas(16) glsl::ShadowMaskParams params;
};

/// Reads gbuffer.depth, gbuffer.normal and the maps pass's `shadow.atlas`, `shadow.views` and
/// `shadow.lights`; produces `shadow.mask` (RGBA8, the G-buffer's size: lights 0..3 of the
/// plan, 1 = lit) and, with more than 4 shadowed lights, `shadow.mask1` (lights 4..7).
class ShadowMaskPass final : public RenderPass {
  public:
    explicit ShadowMaskPass(const ShadowMapsPass& maps);
    /// The mask for a G-buffer (its depth and normal) seen with `view` and `projection`:
    /// `mask0` (and `mask1` when the plan has more than 4 lights) RGBA8 of its size;
    /// `guardBand`: the G-buffer's border around the output (the filters' noise follows the
    /// output's pixels).
    void run(const gpu::Texture2D& depth, const gpu::Texture2D& normal, const glm::mat4& view,
             const glm::mat4& projection, const gpu::Texture2D& mask0, const gpu::Texture2D* mask1,
             int guardBand = 0);
    /// The texture (0 or 1) and component of plan light `channel`.
    static std::pair<int, int> slot(int channel) { return {channel / 4, channel % 4}; }

    std::string name() const override { return "shadowMask"; }
    const gpu::Program& program() const { return m_program; }
    void declare(PassBuilder& builder) override;
    void execute(const PassContext& context) override;

  private:
    const ShadowMapsPass& m_maps;
    gpu::Program m_program;
    gpu::Buffer m_block;
    gpu::Sampler m_raw; // the atlas without comparison (PCSS's blocker search)
    ResourceId m_depth, m_normal, m_atlas, m_views, m_lights, m_mask0, m_mask1;
};

} // namespace chiaro::render
