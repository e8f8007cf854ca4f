#pragma once
// The lighting pass of deferred shading: physical units (cd/m²) per pixel from the
// G-buffer, with tiled light culling, the shadow mask and the ambient term (occluded by
// screen-space AO).
#include "chiaro/core/glsl.h"
#include "chiaro/gpu/program.h"
#include "chiaro/render/hdr_target.h"
#include "chiaro/render/passes/clouds/cloud_pass.h"
#include "chiaro/render/passes/environment/environment_pass.h"
#include "chiaro/render/passes/fog/fog_pass.h"
#include "chiaro/render/passes/gbuffer/gbuffer_pass.h"
#include "chiaro/render/passes/shadow/shadow_maps_pass.h"
#include "chiaro/render/passes/volume/volume_pass.h"
#include "chiaro/scene/light.h"

#include <array>
#include <glm/mat4x4.hpp>
#include <optional>
#include <span>
#include <vector>

namespace chiaro::glsl {
#include "common/lighting_params.glsl"
} // namespace chiaro::glsl

namespace chiaro::render {

/// The C++ mirror of deferred_lighting.comp's std140 LightingBlock.
struct LightingBlock {
    alignas(16) glsl::LightingParams params;
};

/// In a frame graph it reads gbuffer.*, `ao` and `ao.bentNormals` (when screen-space AO
/// runs) and `shadow.mask`, `shadow.mask1` (when lights are shadowed), and produces `hdr` (the
/// pass's HdrTarget, the output's size, persistent: read back by --hdr-out and tests) and, for a
/// packed or pre-exposed target, publishes `hdr.block` (hdr_target.glsl's HdrTargetBlock: the
/// frame's pre-exposure), which every reader of `hdr` binds.
class DeferredLightingPass final : public RenderPass {
  public:
    struct Params {
        glm::vec3 ambient{0.0f}; ///< sky luminance (cd/m²) reflected by albedo × AO
        /// Luminance from below the horizon (cd/m²); unset: `ambient` (a uniform ambient).
        std::optional<glm::vec3> groundAmbient;
        glm::vec3 up{0.0f, 1.0f, 0.0f}; ///< the world's up, for the sky/ground split
        /// GTAO's bent normals (view space), looked up instead of the normal for the
        /// ambient, at 1/bentScale of the G-buffer's resolution; nullptr: the normal.
        const gpu::Texture2D* bentNormals = nullptr;
        int bentScale = 1;
        /// The ambient's GGX specular for the metallic-roughness model (Karis's fit of the
        /// lobe against the ambient), with specular occlusion from the bent normal (or from
        /// the AO: Lagarde); false: the ambient is diffuse only, base × ambient × AO.
        bool ambientSpecular = false;
        glm::vec3 background{0.0f}; ///< cd/m² where there is no geometry
        bool tiledCulling = true;   ///< false: every light at every pixel (the reference)
        /// The shadow mask (ShadowMaskPass): its textures (the second with more than 4
        /// shadowed lights), and which channel holds which light; nullptr: no shadows.
        const gpu::Texture2D* shadowMask[2] = {nullptr, nullptr};
        const ShadowPlan* shadowPlan = nullptr;
        /// The froxel fog, applied to surfaces and background (L·T + scattered); nullptr: none.
        const FogPass* fog = nullptr;
        /// The clouds, composited over the background, and their shadow on the sun's light;
        /// nullptr: none.
        const CloudPass* clouds = nullptr;
        /// The direct volume rendering, composited over surfaces and background (L·T +
        /// scattered, before the fog); nullptr: none.
        const VolumePass* volume = nullptr;
        /// The G-buffer's border around the output on every side (a guard band for
        /// screen-space AO): the output is the G-buffer's inner part.
        int guardBand = 0;
        bool multiBounce = false; ///< GTAO's multi-bounce fit applied to the AO
        /// Image-based lighting from this pass's SH9 and prefiltered cube; nullptr: none.
        const EnvironmentPass* environment = nullptr;
        float environmentRotationDegrees = 0; ///< about +Y
        /// The sun's disc behind the scene: towards it (world), cd/m² (0: none), radius.
        glm::vec3 sunDirection{0, 1, 0};
        float sunLuminance = 0, sunRadiusDegrees = 0.265f;
        /// With an environment: draw it behind the scene at this roughness (0: sharp);
        /// unset: `background`.
        std::optional<float> backgroundRoughness;
    };
    /// `target`: how `hdr` is stored (RGBA16F by default).
    explicit DeferredLightingPass(const HdrTarget& target = {});
    /// `ao`: a 1-channel AO texture of the G-buffer's size (a 1×1 texture of 1 when there is
    /// none); it multiplies only the ambient term. `out`: a texture of the target's format and
    /// the G-buffer's size less the guard band, written × preExposure() when the target is
    /// pre-exposed. Lights are validated here.
    void run(const GBufferView& gbuffer, const gpu::Texture2D& ao, std::span<const Light> lights,
             const glm::mat4& view, const glm::mat4& projection, const gpu::Texture2D& out,
             const Params& params);

    /// What the graph's pass reads besides the G-buffer.
    struct Inputs {
        bool ao = false;          ///< `ao` (else no occlusion)
        bool bentNormals = false; ///< `ao.bentNormals` for the ambient lookup
        /// The shadow maps (their plan: which lights have a channel in `shadow.mask` and
        /// `shadow.mask1`); nullptr: no shadows.
        const ShadowMapsPass* shadows = nullptr;
        /// The fog (it publishes `fog.params`); nullptr: no fog.
        const FogPass* fog = nullptr;
        /// The clouds (they publish `clouds.params`); nullptr: none.
        const CloudPass* clouds = nullptr;
        /// The volume (it publishes `volume.params`); nullptr: none.
        const VolumePass* volume = nullptr;
        /// The environment pass (it publishes `env.dfg`); nullptr: no image-based lighting.
        const EnvironmentPass* environment = nullptr;
    };
    /// The pass of a frame graph: `lights` must outlive it; `params`' texture pointers are
    /// ignored (the graph's resources are used, as `inputs` says).
    DeferredLightingPass(const HdrTarget& target, std::span<const Light> lights,
                         const Params& params, const Inputs& inputs);
    const HdrTarget& target() const { return m_target; }
    /// The pre-exposure of the next frames: a fixed value (set), or, unset, computed on the
    /// GPU at the start of the pass from the previous frame's results (HdrTarget::
    /// nextPreExposure of the adaptation state and the luminance result buffers; no
    /// read-back). 1 until either is given.
    void setPreExposure(std::optional<float> value);
    void setPreExposureSources(const gpu::Buffer* adaptationState,
                               const gpu::Buffer* luminanceResult);
    /// The pre-exposure the last frame was written with (reads it back: tests, readHdr).
    float preExposure() const;
    /// The HDR frame in cd/m² (HdrTarget::read of `out` with the last pre-exposure).
    Image read(const gpu::Texture2D& out) const { return m_target.read(out, preExposure()); }
    /// The graph pass's sun disc (the sky moved): towards it (world) and its luminance.
    void setSunDisc(glm::vec3 direction, float luminance) {
        m_params.sunDirection = direction;
        m_params.sunLuminance = luminance;
    }
    std::string name() const override { return "lighting"; }
    /// The program (tests check its block's layout against LightingBlock).
    const gpu::Program& program() const { return m_program; }
    void declare(PassBuilder& builder) override;
    void execute(const PassContext& context) override;

  private:
    HdrTarget m_target;
    gpu::Program m_program;
    gpu::Buffer m_hdrBlock; // HdrTargetBlock: the pre-exposure (+ LogLuv24's rows)
    std::optional<float> m_fixedPreExposure = 1.0f;
    const gpu::Buffer* m_adaptationSource = nullptr;
    const gpu::Buffer* m_luminanceSource = nullptr;
    gpu::Program m_preExpose; // pre_expose.comp
    gpu::Buffer m_lights;
    std::size_t m_capacity = 0;
    std::vector<glm::vec4> m_packed; // 4 per light; reused, so a frame allocates nothing
    gpu::Buffer m_block;             // LightingBlock, uploaded per frame
    // Graph mode.
    std::span<const Light> m_sceneLights;
    Params m_params;
    Inputs m_inputs;
    std::array<ResourceId, kGBufferTargets> m_gbuffer;
    ResourceId m_ao, m_bent, m_shadowMask[2], m_fog, m_clouds, m_volume, m_dfg, m_out,
        m_blockResource;
    gpu::Texture2D m_white; // "no occlusion"
};

/// A 1×1 R8 texture holding 1: "no ambient occlusion".
gpu::Texture2D whiteAoTexture();

} // namespace chiaro::render
