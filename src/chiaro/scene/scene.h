#pragma once
// The scene model every command shares: meshes with materials and model matrices,
// photometric lights, a camera and a camera path, and the sky. The renderer draws it, the
// ray tracer traces its world-space mesh, the AO baker bakes it; loadScene
// (scene_loader.h) makes one from a file.
#include "chiaro/core/image.h"
#include "chiaro/scene/camera.h"
#include "chiaro/scene/light.h"
#include "chiaro/scene/material.h"
#include "chiaro/scene/mesh.h"
#include "chiaro/scene/surfel.h"

#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace chiaro {

struct SceneObject {
    Mesh mesh;
    Material material;
    glm::mat4 model{1.0f};
};

/// A procedural deformation of one object (builtin:deforming): its mesh at time t in [0, 1]
/// of a sequence, with the object's vertex count and triangles.
struct ObjectAnimation {
    std::size_t object = 0; ///< index into RenderScene::objects
    std::function<Mesh(float t)> pose;
};

/// An 8-bit RGBA image for a material texture; row 0 is the top (as glTF images).
struct TextureImage {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba;
    std::string name;
};

/// Light from every direction, image-based: an environment map and, optionally, the disc of
/// the sun it stands around (the sun's light itself is one of the scene's directional
/// lights, which casts the shadows; the disc is only drawn behind the scene).
struct EnvironmentLight {
    /// Equirect radiance (chiaro/env's layout: top row +Y, centre -Z), RGB cd/m², 2:1.
    std::shared_ptr<const Image> radiance;
    float rotationDegrees = 0;       ///< turns the environment about +Y
    glm::vec3 sunDirection{0, 1, 0}; ///< towards the sun's disc, world space
    float sunLuminance = 0;          ///< the disc's luminance, cd/m² (0: no disc)
    float sunRadiusDegrees = 0.265f;
    /// Drawn where there is no geometry: the environment at this roughness of its prefiltered
    /// chain (0: sharp); unset: RenderScene::background's colour.
    std::optional<float> backgroundRoughness = 0.0f;
};

struct VolumeScene; // chiaro/volume/volume_scene.h

struct RenderScene {
    std::string name;
    std::vector<SceneObject> objects;
    std::vector<TextureImage> textures; ///< referenced by Material::*Texture indices
    std::vector<Light> lights;
    glm::vec3 ambient{0.0f}; ///< sky ambient, cd/m² (0: lit only by its lights)
    /// Ambient from below the horizon, cd/m²; unset: `ambient` (uniform). With GTAO the
    /// split makes the bent normal matter (see hemisphereAmbient in lighting.glsl).
    std::optional<glm::vec3> groundAmbient;
    glm::vec3 background{0.0f}; ///< sky luminance seen where there is no geometry, cd/m²
    /// Image-based lighting (diffuse SH9, prefiltered GGX specular) from an environment.
    std::optional<EnvironmentLight> environment;
    std::optional<Camera> camera; ///< the first of `cameras`, or the generated scene's
    std::vector<Camera> cameras;  ///< every perspective camera of a glTF, in node order
    /// Camera path for sequences: eye/target key points walked at constant speed.
    std::vector<std::pair<glm::vec3, glm::vec3>> path;
    /// Objects that deform over a sequence (the others are rigid).
    std::vector<ObjectAnimation> animations;
    /// The format defines its unit as the metre (glTF, the built-in scene); false: unknown
    /// (OBJ, PLY, FBX), so defaults that are distances follow the bounds instead.
    bool unitsAreMetres = false;
    /// Surfels splatted into the G-buffer after the meshes (render/passes/gbuffer/).
    std::vector<Surfel> surfels;
    /// A volume drawn by direct volume rendering (render/passes/volume/); null: none.
    std::shared_ptr<const VolumeScene> volume;
    Bounds bounds() const;
    /// Every object's mesh in world space (its model matrix applied to positions, its
    /// normal matrix to normals), merged into one: what Embree traces and `ao bake` bakes,
    /// so both see the geometry and normals the renderer draws. UVs are kept where every
    /// object has them. Every importer gives normals, so none are computed here.
    Mesh worldMesh() const;
};

/// RenderScene::worldMesh of these objects (`name` for errors).
Mesh worldMesh(std::span<const SceneObject> objects, const std::string& name);

} // namespace chiaro
