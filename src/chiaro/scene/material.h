#pragma once
// Surface materials as the renderer shades them: glTF 2.0 metallic-roughness (with
// KHR_materials_specular's factor) or the lecture's Phong model, with glTF's textures.
#include "chiaro/core/enum_names.h"

#include <glm/vec3.hpp>

namespace chiaro {

/// How a material is shaded; the values are kShading* of shaders/common/lighting.glsl.
enum class ShadingModel : int { MetallicRoughness = 0, Phong = 1 };
inline constexpr EnumName<ShadingModel> kShadingModelNames[] = {
    {ShadingModel::MetallicRoughness, "pbr"}, {ShadingModel::Phong, "phong"}};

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
    /// KHR_materials_transmission's factor: the share of light that passes through a
    /// dielectric (0: opaque), tinted by the base colour. The renderer refracts the
    /// environment only (as the DirectX HDRCubeMap sample): what is behind the object in the
    /// scene is not seen through it.
    float transmission = 0.0f;
    /// KHR_materials_ior: the index of refraction; F0 = ((ior − 1)/(ior + 1))² for a
    /// transmissive material (1.5: glass, F0 = 0.04; 1: index-matched, invisible).
    float ior = 1.5f;
    /// KHR_materials_volume with a thickness: refract into a solid body and out again (a
    /// sphere's two refractions); false: a thin wall (no bending).
    bool thick = false;
};

} // namespace chiaro
