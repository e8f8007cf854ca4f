#pragma once
// The shadow maps of every shadowed light, in one depth atlas (render/shadows.h: the plan,
// the cascades, the views).
#include "chiaro/core/glsl.h"
#include "chiaro/gpu/program.h"
#include "chiaro/render/draw_item.h"
#include "chiaro/render/graph.h"
#include "chiaro/render/shadows.h"

#include <span>
#include <vector>

namespace chiaro::glsl {
#include "common/shadow_params.glsl"
} // namespace chiaro::glsl

namespace chiaro::render {

/// Renders the atlas: the sun's cascades whenever the camera moves (they follow its
/// frustum), the other lights' maps on the first frame and again when a light or the
/// geometry moves (setLights, invalidate). Depth only, both faces of every triangle, with a
/// slope-scaled raster offset (the receiver-plane bias of the mask pass does the rest:
/// shadow_mask_pass.h). In a frame graph it publishes `shadow.atlas` (its own texture: depth
/// compare sampling), `shadow.views` and `shadow.lights` (glsl::ShadowViewGpu and
/// ShadowLightGpu arrays, std430).
class ShadowMapsPass final : public RenderPass {
  public:
    /// `items` and `lights` must outlive the pass; (sceneCentre, sceneRadius) bounds every
    /// caster. Throws ParameterError for settings out of range.
    ShadowMapsPass(const ShadowSettings& settings, std::span<const DrawItem> items,
                   std::span<const Light> lights, glm::vec3 sceneCentre, float sceneRadius);
    /// Renders what is out of date for this frame's camera (also what execute() does).
    void run(const FrameContext& frame);
    /// The lights moved or changed (same count and types): every map is re-rendered.
    void setLights(std::span<const Light> lights);
    /// The geometry moved (a deforming mesh): every map is re-rendered.
    void invalidate() {
        m_staticReady = false;
        m_cascadeKey = glm::mat4(0.0f);
    }

    const ShadowPlan& plan() const { return m_plan; }
    const gpu::Texture2D& atlas() const { return m_atlas; }
    const gpu::Buffer& viewsBuffer() const { return m_viewsBuffer; }
    const gpu::Buffer& lightsBuffer() const { return m_lightsBuffer; }
    const ShadowSettings& settings() const { return m_settings; }
    /// Views rendered by the last run() (0 when nothing was out of date).
    int lastRenderedViews() const { return m_lastRendered; }

    std::string name() const override { return "shadow"; }
    void declare(PassBuilder& builder) override;
    void execute(const PassContext& context) override;

  private:
    void fitViews(const FrameContext& frame, bool cascades, bool others);
    void renderView(const ShadowView& view);

    ShadowSettings m_settings;
    std::span<const DrawItem> m_items;
    std::span<const Light> m_lights;
    glm::vec3 m_sceneCentre;
    float m_sceneRadius;
    ShadowPlan m_plan;
    gpu::Texture2D m_atlas;
    gpu::Framebuffer m_fbo;
    gpu::Program m_program;
    gpu::Buffer m_viewsBuffer, m_lightsBuffer;
    std::vector<glsl::ShadowViewGpu> m_viewsGpu;
    std::vector<glsl::ShadowLightGpu> m_lightsGpu;
    bool m_staticReady = false;
    glm::mat4 m_cascadeKey{0.0f}; // the camera the cascades were fitted to (projection · view)
    int m_lastRendered = 0;
};

} // namespace chiaro::render
