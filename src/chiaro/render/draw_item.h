#pragma once
// What the raster passes draw: an uploaded mesh with its material, model matrix and
// material textures.
#include "chiaro/gpu/gl.h"
#include "chiaro/render/gpu_mesh.h"

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace chiaro::render {

/// How a material is shaded; the values are kShading* of shaders/common/lighting.glsl.
enum class ShadingModel : int { MetallicRoughness = 0, Phong = 1 };

/// glTF metallic-roughness (`specular` is KHR_materials_specular's factor, 0 = a pure
/// Lambertian surface) or the lecture's Phong model (ambient +
/// diffuse + specular, with `specular` as ks and the exponent from the roughness).
struct Material {
    glm::vec3 baseColor{0.8f}; ///< linear albedo
    float metallic = 0.0f, roughness = 0.5f, specular = 1.0f;
    ShadingModel shadingModel = ShadingModel::MetallicRoughness;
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

} // namespace chiaro::render
