#pragma once
// Volumetric clouds in physical units (common/clouds.glsl: the formulas; Schneider 2015,
// Hillaire 2016). At start-up, tiling noise textures (Perlin–Worley base, Worley detail) and
// a weather map (coverage, cloud type), generated on the GPU. Every frame, three compute
// steps: the clouds' shadow on the ground (a transmittance map over the scene's footprint,
// which the lighting multiplies the sun by), the cloud layer ray-marched at reduced
// resolution from a jittered start, and the temporal reconstruction that blends it into a
// reprojected history. The lighting composites the result over the background: L·T +
// L_clouds, in cd/m² before exposure, lit by the scene's sun and the sky's ambient.
#include "chiaro/core/glsl.h"
#include "chiaro/gpu/program.h"
#include "chiaro/render/graph.h"
#include "chiaro/scene/light.h"

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <span>

namespace chiaro::glsl {
#include "common/cloud_params.glsl"
} // namespace chiaro::glsl

namespace chiaro::render {

class EnvironmentPass;

/// `chiaro render --clouds COVERAGE [--cloud-*]`.
struct CloudSettings {
    float coverage = 0;    ///< the sky's cover, 0 (clear: no clouds) .. 1 (overcast)
    float density = 0.03f; ///< extinction at full density, 1/m (cumulus: 0.02–0.1)
    float albedo = 1.0f;   ///< single-scattering albedo (water droplets: 0.999+)
    /// The layer, m above the ground (altitude 0 at world y = groundHeight).
    float bottom = 1500, top = 4000, groundHeight = 0;
    /// Schneider's powder term's strength, 0 (physical) .. 1 (clouds.glsl: cloudPowder).
    float powder = 0.5f;
    float detail = 1.0f; ///< the detail noise's erosion, 0..1
    /// The weather's drift, m/s along world x and z (frames move it by their dt), and its
    /// offset at the first frame, m (a different sky).
    glm::vec2 wind{10.0f, 0.0f}, offset{0.0f, 0.0f};
    /// The noise tiles, m: the base shape, the detail, the weather map.
    float baseTile = 4000, detailTile = 600, weatherTile = 30000;
    /// Steps along the view ray through the layer (60 m long, at most `steps` of them) and
    /// towards the sun; multiple-scattering octaves (1: single scattering).
    int steps = 64, lightSteps = 6, octaves = 3;
    /// The march's resolution: frame pixels per cloud texel across (1, 2 or 4).
    int downsample = 2;
    /// The view ray's stretch through the layer is cut at maxDistance; the clouds' extinction
    /// fades with distance as exp(−distance / fadeDistance), m (they thin into the sky).
    float maxDistance = 40000, fadeDistance = 12000;
    bool shadows = true;  ///< the sun's light on the ground through the clouds
    bool temporal = true; ///< blend each frame into the reprojected history
    /// Jittered marches averaged on a frame without history (the first, a cut, and every
    /// frame when `temporal` is off).
    int firstFrameMarches = 4;
    bool enabled() const { return coverage > 0; }
    bool operator==(const CloudSettings&) const = default;
    /// Throws ParameterError: coverage outside 0..1, a negative or non-finite density, albedo
    /// outside 0..1, a layer not 0 <= bottom < top <= 20 km, steps outside 8..512 (light
    /// 0..32, octaves 1..8), a downsample other than 1, 2, 4, non-positive tiles or
    /// distances.
    void validate() const;
};

/// The C++ mirror of the cloud passes' std140 block.
struct CloudBlock {
    alignas(16) glsl::CloudParams params;
};

/// In a frame graph it reads gbuffer.viewDepth (texels hidden by geometry are not marched)
/// and publishes `clouds.params` (its block); the lighting reads result() and shadowMap().
class CloudPass final : public RenderPass {
  public:
    /// `lights` must outlive the pass; its first directional light is the sun. The ambient:
    /// the environment's irradiance from above and below over π (may be null: then
    /// `ambientTop` and `ambientBottom`, cd/m², the sky's and the ground's radiance); the
    /// layer's top scatters the sky's, its bottom their mean. The shadow map covers the square
    /// around `sceneCentre` of side 2.5 × `sceneRadius` (at least 64 m).
    CloudPass(const CloudSettings& settings, std::span<const Light> lights,
              const EnvironmentPass* environment, glm::vec3 ambientTop, glm::vec3 ambientBottom,
              glm::vec3 sceneCentre, float sceneRadius);
    /// The three steps for `frame` on a `width` × `height` (padded) frame, without a graph;
    /// `viewDepth`: the G-buffer's linear depth (0 where no geometry).
    void run(const FrameContext& frame, int width, int height, const gpu::Texture2D& viewDepth);
    /// (the light scattered towards the eye, cd/m²; the transmittance) per texel over the
    /// padded frame, RGBA32F at 1/downsample of its size.
    const gpu::Texture2D& result() const { return m_history[m_latest]; }
    /// The sun's transmittance through the clouds over the scene's footprint (R32F), and
    /// the matrix from world positions to its texture coordinates (x, y): straight down at
    /// the map's height, sheared along the ray towards the sun for receivers above or below.
    const gpu::Texture2D& shadowMap() const { return m_shadow; }
    glm::mat4 worldToShadowMap() const;
    /// Where the map lies: texel (i, j) holds the point (x, z) = corner + (i + 1/2, j + 1/2) ×
    /// side / size at the height y = height (world, m).
    struct ShadowFootprint {
        glm::vec2 corner{0.0f};
        float side = 0, height = 0;
    };
    ShadowFootprint shadowFootprint() const {
        return {m_shadowCorner, m_shadowSide, m_shadowHeight};
    }
    /// The light the clouds' shadow falls on (the sun), -1: none.
    int sunLight() const { return m_sun; }
    bool shadows() const { return m_settings.shadows; }
    /// The noise textures (tests check that they tile): base, detail, weather.
    const gpu::Texture3D& baseNoise() const { return m_base; }
    const gpu::Texture3D& detailNoise() const { return m_detail; }
    const gpu::Texture2D& weatherMap() const { return m_weather; }
    /// The march's program (tests check its block against CloudBlock).
    const gpu::Program& marchProgram() const { return m_march; }

    std::string name() const override { return "clouds"; }
    void declare(PassBuilder& builder) override;
    void execute(const PassContext& context) override;

  private:
    void allocate(int width, int height);

    CloudSettings m_settings;
    std::span<const Light> m_lights;
    const EnvironmentPass* m_environment;
    glm::vec3 m_ambientTop, m_ambientBottom;
    int m_sun = -1;
    gpu::Program m_march, m_resolve, m_shadowProgram;
    gpu::Texture3D m_base, m_detail;
    gpu::Texture2D m_weather, m_shadow, m_current, m_history[2];
    gpu::Buffer m_block;
    glm::vec2 m_shadowCorner{0.0f};
    float m_shadowSide = 64, m_shadowHeight = 0;
    glm::ivec2 m_size{0};
    int m_latest = 0;
    bool m_hasHistory = false;
    glm::vec2 m_drift{0.0f}; // the wind's travel so far, m
    glm::mat4 m_previousViewProjection{1.0f};
    ResourceId m_viewDepth;
};

} // namespace chiaro::render
