#pragma once
// Direct volume rendering in the frame graph: a volume (a scan, a simulation) ray-marched
// per pixel of the padded frame through a 3-D texture and the transfer function's table
// (common/dvr.glsl: the formulas; chiaro/volume/dvr_reference.h: the same march on the CPU),
// stopped at the scene's depth, shaded by the scene's sun and sky in cd/m². Its result,
// (scattered radiance towards the eye, transmittance), is composited by the lighting over
// whatever lies behind: L · T + L_volume, before the fog, the exposure and the tone mapping.
#include "chiaro/core/glsl.h"
#include "chiaro/gpu/program.h"
#include "chiaro/render/graph.h"
#include "chiaro/scene/light.h"
#include "chiaro/volume/volume_scene.h"

#include <span>
#include <vector>

namespace chiaro::glsl {
#include "common/volume_params.glsl"
} // namespace chiaro::glsl

namespace chiaro::render {

struct VolumeBlock {
    alignas(16) glsl::VolumeParams params;
};

class VolumePass final : public RenderPass {
  public:
    /// Uploads the samples (R32F) and the transfer table; `lights`' first directional light
    /// is the sun, `ambient` the sky's radiance (cd/m²).
    VolumePass(const VolumeScene& scene, std::span<const Light> lights, glm::vec3 ambient);

    /// Moves the sun (the viewer's time of day, Renderer::updateSky): its direction and
    /// illuminance from now on, and the light volume's shadows recomputed where the direction
    /// changed (the same as a pass built with this sun). A pass built without a sun gets one.
    void setSun(const Light& sun);

    /// The parameter block for a frame `width` × `height` (padded) seen by `frame`'s camera:
    /// what the GPU marches and what dvrReference() takes.
    glsl::VolumeParams params(const FrameContext& frame, int width, int height) const;
    /// The transfer function's table, as uploaded (TransferFunction::table: rows over |∇v|).
    const std::vector<glm::vec4>& transferTable() const { return m_table; }
    /// Its running integrals (pre-integration), as uploaded.
    const std::vector<glm::vec4>& integralTable() const { return m_integral; }
    /// The block of the last frame executed (its camera included): dvrReference() of it
    /// computes what result() holds.
    const glsl::VolumeParams& lastParams() const { return m_last; }
    /// (scattered cd/m², transmittance) over the padded frame.
    const gpu::Texture2D& result() const { return m_result; }
    const gpu::Program& marchProgram() const { return m_march; }
    /// The light volume (T_sun, local AO), RG32F; 1×1×1 of (1, 1) without shadows and AO.
    const gpu::Texture3D& lightVolume() const { return m_light; }
    /// Samples that were NaN or infinite (drawn as the transfer function's lowest value).
    std::size_t nonFiniteSamples() const { return m_nonFinite; }
    /// The light volume's computation at construction, ms (GPU time, glFinish around it).
    double lightMilliseconds() const { return m_lightMs; }
    /// The share of the bricks empty under the transfer function (0 without skipping).
    float emptyBrickShare() const { return m_emptyShare; }

    std::string name() const override { return "volume"; }
    void declare(PassBuilder& builder) override;
    void execute(const PassContext& context) override;

  private:
    void buildBricks(const Volume& v, const float* samples);
    void computeLight();

    VolumeRenderSettings m_settings;
    glm::ivec3 m_size;
    glm::mat4 m_indexToWorld{1.0f}, m_worldToIndex{1.0f}, m_gradientToWorld{1.0f};
    std::vector<glm::vec4> m_table, m_integral;
    float m_lo = 0, m_scale = 1, m_step = 1, m_surfaceGradient = 1, m_gradientScale = 0;
    int m_entries = 2, m_rows = 1; ///< the transfer table's texels along value, and rows
    glm::vec4 m_toSun{0.0f}, m_sunIlluminance{0.0f}, m_ambient{0.0f};
    gpu::Program m_march;
    gpu::Texture3D m_samples, m_bricks, m_light;
    gpu::Program m_lightProgram;
    glm::ivec3 m_brickCount{0}, m_lightSize{1};
    float m_finest = 1;
    double m_lightMs = 0;
    std::size_t m_nonFinite = 0;
    float m_emptyShare = 0; ///< of the bricks, empty
    gpu::Texture2D m_transfer, m_integralTexture, m_result;
    gpu::Buffer m_block;
    ResourceId m_viewDepth;
    glsl::VolumeParams m_last{};
};

} // namespace chiaro::render
