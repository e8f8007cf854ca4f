#pragma once
// Volumetric fog in a froxel grid, in physical units (common/fog.glsl: the formulas). Two
// compute steps per frame: each froxel's medium and in-scattered light (the scene's lights
// through the shadow atlas, the sky's ambient), blended into the reprojected history of the
// previous frames (their sample points shifted through the froxels), then every column
// integrated front to back.
// The lighting pass applies the result to surfaces and the background: L·T + L_scattered,
// in cd/m² before exposure.
#include "chiaro/core/glsl.h"
#include "chiaro/gpu/program.h"
#include "chiaro/render/graph.h"
#include "chiaro/render/passes/shadow/shadow_maps_pass.h"
#include "chiaro/scene/light.h"

#include <optional>
#include <span>
#include <vector>

namespace chiaro::glsl {
#include "common/fog_params.glsl"
} // namespace chiaro::glsl

namespace chiaro::render {

class EnvironmentPass;

/// `chiaro render --fog-*`.
struct FogSettings {
    float density = 0;       ///< extinction σ_t, 1/m (0: no fog); 0.02 is a light haze
    float albedo = 0.9f;     ///< σ_s / σ_t, 0..1 (0: absorbing smoke, 1: pure scattering)
    float anisotropy = 0.3f; ///< Henyey–Greenstein g, −0.95..0.95
    /// Height fog: σ_t below heightY0 (m), σ_t exp(−k (y − y0)) above; k = 0: homogeneous.
    float heightY0 = 0, heightFalloff = 0;
    /// Froxels across and down (0: the frame's padded size / 8, rounded up: 240 × 135 at
    /// 1080p, Frostbite's 8-pixel froxels; 12 shows a light shaft's edge as steps in a still),
    /// and depth slices.
    int gridX = 0, gridY = 0, gridZ = 64;
    /// The slices' first boundary and the last (view depth, m); far 0: the far side of the
    /// scene's bounding sphere (at most the frame's far plane).
    float near = 0.5f, far = 0;
    bool shadows = true; ///< in-scattered light through the shadow maps (light shafts)
    /// Temporal reprojection: each frame's froxel samples shifted through the froxel and
    /// blended (1/8) into the previous frames' at the same world point; a still's first frame
    /// (and a cut) samples the middles alone.
    bool temporal = true;
    bool enabled() const { return density > 0; }
    bool operator==(const FogSettings&) const = default;
    /// Throws ParameterError: a negative or non-finite density, albedo outside 0..1, |g| >= 1,
    /// a negative falloff, a grid past 512 × 512 × 256 or 2^24 froxels, near not below far.
    void validate() const;
};

/// The C++ mirror of the fog passes' std140 block.
struct FogBlock {
    alignas(16) glsl::FogParams params;
};

/// In a frame graph it reads gbuffer.viewDepth, `shadow.atlas`, `shadow.views` and
/// `shadow.lights` (with `maps`) and publishes `fog.params` (its block; the lighting pass reads it
/// and binds the integrated volume, integrated()).
class FogPass final : public RenderPass {
  public:
    /// `lights` must outlive the pass; `maps` (the shadows, may be null) and `environment`
    /// (the ambient's source, may be null: then `ambient`, cd/m², the sky's mean radiance).
    FogPass(const FogSettings& settings, std::span<const Light> lights, const ShadowMapsPass* maps,
            const EnvironmentPass* environment, glm::vec3 ambient, glm::vec3 sceneCentre,
            float sceneRadius);
    /// The two steps for `frame` on a `width` × `height` (padded) frame, without a graph;
    /// `viewDepth`: the G-buffer's linear depth (froxel points behind its surfaces are
    /// left out of their shadowed light).
    void run(const FrameContext& frame, int width, int height, const gpu::Texture2D& viewDepth);
    const gpu::Texture3D& integrated() const { return m_integrated; }
    /// The last frame's slicing (the lighting looks its pixels up with it).
    int slices() const { return m_settings.gridZ; }
    float near() const { return m_near; }
    float far() const { return m_far; }
    glm::ivec3 grid() const { return m_grid; }
    /// The lights moved (the same count: chiaro::Error otherwise).
    void setLights(std::span<const Light> lights);

    /// The inject step's program (tests check its block and buffer against the C++ mirrors).
    const gpu::Program& injectProgram() const { return m_inject; }

    std::string name() const override { return "fog"; }
    void declare(PassBuilder& builder) override;
    void execute(const PassContext& context) override;

  private:
    void allocate(int width, int height);

    FogSettings m_settings;
    std::span<const Light> m_lights;
    const ShadowMapsPass* m_maps;
    const EnvironmentPass* m_environment;
    glm::vec3 m_ambient, m_sceneCentre;
    float m_sceneRadius;
    gpu::Program m_inject, m_temporal, m_integrate;
    gpu::Buffer m_block, m_lightsBuffer, m_dummy;
    std::vector<glsl::FogLightGpu> m_packed;
    gpu::Texture3D m_medium, m_history[2], m_integrated;
    int m_latest = 0;
    bool m_hasHistory = false;
    glm::mat4 m_previousWorldToClip{1.0f};
    float m_previousNear = 0.5f, m_previousFar = 100.0f;
    glm::ivec3 m_grid{0};
    ResourceId m_viewDepth;
    float m_near = 0.5f, m_far = 100.0f;
};

} // namespace chiaro::render
