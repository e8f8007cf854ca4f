#pragma once
// What the renderer draws: meshes with materials, photometric lights, a camera, and the
// sky. The built-in scene exists to exercise HDR: a dim room lit by a few lamps, with
// window openings onto a sunlit (100 000 lux) yard under a bright sky.
#include "chiaro/render/passes/lighting/lighting_pass.h"
#include "chiaro/scene/camera.h"

#include <optional>
#include <string>
#include <vector>

namespace chiaro::render {

struct SceneObject {
    Mesh mesh;
    Material material;
    glm::mat4 model{1.0f};
};

/// An 8-bit RGBA image for a material texture; row 0 is the top (as glTF images).
struct TextureImage {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba;
    std::string name;
};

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
    std::optional<Camera> camera;
    /// Camera path for sequences: eye/target key points walked at constant speed.
    std::vector<std::pair<glm::vec3, glm::vec3>> path;
    /// The format defines its unit as the metre (glTF, the built-in scene); false: unknown
    /// (OBJ, PLY, FBX), so defaults that are distances follow the bounds instead.
    bool unitsAreMetres = false;
    Bounds bounds() const;
};

/// The built-in scene (see the file comment). Lights: the sun (directional, 100 000 lux,
/// light 0, shadowed) and three 150 cd lamps under the ceiling. Sky: 8 000 cd/m².
RenderScene builtinScene();

/// Camera at `t` in [0, 1] along the scene's path (its own camera when there is none).
Camera cameraOnPath(const RenderScene& scene, float t, int width, int height);

} // namespace chiaro::render
