#pragma once
// A scene's G-buffer and screen-space AO for one camera, without lighting: what the AO
// tests and the evaluation harness (`chiaro ao eval`) need. A frame graph of the renderer's
// own G-buffer pass over the same GpuScene, camera widening and depth range; the SSAO passes
// being compared then run on its G-buffer, one after another.
#include "chiaro/core/image.h"
#include "chiaro/render/gpu_scene.h"
#include "chiaro/render/graph.h"
#include "chiaro/render/passes/ssao/ssao_pass.h"
#include "chiaro/scene/scene.h"

#include <memory>
#include <utility>

namespace chiaro::render {

/// The red channel of a rasterised texture (GL rows), cropped by `border` pixels on every
/// side to width × height, row 0 at the top.
Image readCroppedRed(const gpu::Texture2D& texture, int border, int width, int height);
/// The same for RGB (GTAO's bent normals).
Image readCroppedRgb(const gpu::Texture2D& texture, int border, int width, int height);
/// The same for alpha (the G-buffer's occlusion, in gbuffer.baseColor).
Image readCroppedAlpha(const gpu::Texture2D& texture, int border, int width, int height);
/// The same for channel `channel` (0 red .. 3 alpha): one light of the shadow mask.
Image readCroppedChannel(const gpu::Texture2D& texture, int channel, int border, int width,
                         int height);

class AoFrame {
  public:
    /// Uploads the scene's meshes (materials and textures are not needed: AO is geometry).
    /// Needs a current GL context.
    explicit AoFrame(const RenderScene& scene);
    ~AoFrame();
    /// Renders the G-buffer for `camera` widened by `guardBand` pixels on every side.
    void renderGBuffer(const Camera& camera, int guardBand = 0);
    GBufferView gbuffer() const;
    const glm::mat4& view() const { return m_view; }
    const glm::mat4& projection() const { return m_projection; }
    int guardBand() const { return m_guard; }
    /// Runs `pass` (made for gbuffer()'s size) and returns its AO cropped to the camera's
    /// size, row 0 at the top, as the ray-traced reference.
    Image runAo(ScreenSpaceAoPass& pass, bool cut = true, gpu::GpuTimers* timers = nullptr);
    /// One channel (red) of a G-buffer-sized texture, cropped and flipped likewise.
    Image readCropped(const gpu::Texture2D& texture) const;

  private:
    GpuScene m_scene;
    FrameGraph m_graph;
    bool m_rendered = false;
    glm::mat4 m_view{1.0f}, m_projection{1.0f};
    int m_guard = 0, m_width = 0, m_height = 0;
};

} // namespace chiaro::render
