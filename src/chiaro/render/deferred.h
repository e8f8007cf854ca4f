#pragma once
// The deferred passes: a G-buffer of the scene's surfaces, then lighting in physical units
// (cd/m²) computed per pixel from it, with tiled light culling.
#include "chiaro/gpu/program.h"
#include "chiaro/render/gpu_mesh.h"
#include "chiaro/render/lights.h"

#include <glm/mat4x4.hpp>
#include <optional>
#include <span>

namespace chiaro::render {

/// glTF metallic-roughness (shadingModel 0; `specular` is KHR_materials_specular's factor,
/// 0 = a pure Lambertian surface) or the lecture's Phong model (shadingModel 1: ambient +
/// diffuse + specular, with `specular` as ks and the exponent from the roughness).
struct Material {
    glm::vec3 baseColor{0.8f}; ///< linear albedo
    float metallic = 0.0f, roughness = 0.5f, specular = 1.0f;
    int shadingModel = 0;
    glm::vec3 emissive{0.0f}; ///< luminance, cd/m²
    /// glTF textures, as indices into RenderScene::textures (-1: none). Each multiplies its
    /// factor, as in glTF: base colour (sRGB), metallic-roughness (B, G), tangent-space
    /// normal, emissive (sRGB), occlusion (R; applied to the ambient term).
    int baseColorTexture = -1, metallicRoughnessTexture = -1, normalTexture = -1,
        emissiveTexture = -1, occlusionTexture = -1;
    float normalScale = 1.0f, occlusionStrength = 1.0f;
};

/// Texture slots of a draw, in the order of the Material fields.
enum TextureSlot {
    kBaseColorSlot,
    kMetallicRoughnessSlot,
    kNormalSlot,
    kEmissiveSlot,
    kOcclusionSlot,
    kTextureSlots
};

struct DrawItem {
    const GpuMesh* mesh = nullptr;
    Material material;
    glm::mat4 model{1.0f};
    const gpu::Texture2D* textures[kTextureSlots] = {nullptr, nullptr, nullptr, nullptr, nullptr};
};

/// Render targets of the geometry pass. See shaders/render/gbuffer.frag for the layout.
/// Texture row 0 is the bottom of the image (OpenGL); read-backs flip.
class GBuffer {
  public:
    GBuffer(int width, int height);
    int width() const { return m_width; }
    int height() const { return m_height; }
    gpu::Texture2D depth, normal, baseColor, material, emissive;
    /// Linear view depth (−z_view, R32F; 0 where empty), interpolated from the vertices:
    /// exact where the hyperbolic depth buffer loses precision (screen-space AO reads it).
    gpu::Texture2D viewDepth;
    const gpu::Framebuffer& framebuffer() const { return m_fbo; }

  private:
    int m_width, m_height;
    gpu::Framebuffer m_fbo;
};

class GBufferPass {
  public:
    GBufferPass();
    void run(const GBuffer& target, std::span<const DrawItem> items, const glm::mat4& view,
             const glm::mat4& projection) const;

  private:
    gpu::Program m_program;
};

/// A shadow map for one directional light: depth from an orthographic view that covers
/// the scene's bounds, sampled with 3×3 PCF by the lighting pass ("deferred shadowing").
class ShadowPass {
  public:
    explicit ShadowPass(int size = 2048);
    /// Renders the map for `direction` (world, into the scene) over the sphere
    /// (centre, radius) that bounds the scene.
    void run(std::span<const DrawItem> items, glm::vec3 direction, glm::vec3 centre, float radius);
    const gpu::Texture2D& map() const { return m_map; }
    const glm::mat4& lightViewProjection() const { return m_viewProjection; }
    int size() const { return m_size; }
    float texelWorld() const { return m_texelWorld; } ///< world size of one texel

  private:
    int m_size;
    gpu::Texture2D m_map;
    gpu::Framebuffer m_fbo;
    gpu::Program m_program;
    glm::mat4 m_viewProjection{1.0f};
    float m_texelWorld = 0;
};

class DeferredLightingPass {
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
        glm::vec3 background{0.0f};         ///< cd/m² where there is no geometry
        bool tiledCulling = true;           ///< false: every light at every pixel (the reference)
        const ShadowPass* shadow = nullptr; ///< shadow map of light `shadowLight`
        int shadowLight = -1;
        /// The G-buffer's border around the output on every side (a guard band for
        /// screen-space AO): the output is the G-buffer's inner part.
        int guardBand = 0;
        bool multiBounce = false; ///< GTAO's multi-bounce fit applied to the AO
    };
    /// `outFormat`: GL_RGBA16F (default), GL_RGBA32F or GL_R11F_G11F_B10F.
    explicit DeferredLightingPass(GLenum outFormat = GL_RGBA16F);
    /// `ao`: a 1-channel AO texture of the G-buffer's size (a 1×1 texture of 1 when there is
    /// none); it multiplies only the ambient term. `out`: a texture of the pass's format and
    /// the G-buffer's size less the guard band. Lights are validated here.
    void run(const GBuffer& gbuffer, const gpu::Texture2D& ao, std::span<const Light> lights,
             const glm::mat4& view, const glm::mat4& projection, const gpu::Texture2D& out,
             const Params& params);

  private:
    GLenum m_format;
    gpu::Program m_program;
    gpu::Buffer m_lights;
    std::size_t m_capacity = 0;
};

/// A 1×1 R8 texture holding 1: "no ambient occlusion".
gpu::Texture2D whiteAoTexture();

} // namespace chiaro::render
