#pragma once
// glTF 2.0 scenes for the renderer (tinygltf): meshes with their node transforms,
// metallic-roughness material factors, the first camera, and KHR_lights_punctual lights,
// whose units are already photometric (point/spot intensity in candela, directional in
// lux). A scene is lit by exactly the lights it defines; a sky is added only on request.
#include "chiaro/scene/scene.h"

#include <filesystem>
#include <string>
#include <vector>

namespace chiaro {

struct GltfReport {
    std::size_t meshes = 0, primitives = 0, triangles = 0, lights = 0;
    bool camera = false;
    MeshReport cleaning; ///< summed over the primitives (dropped triangles, normals computed)
    std::vector<std::string> warnings; ///< e.g. textures not applied, non-triangle primitives
};

/// Throws IoError naming the file: missing, unreadable, invalid glTF, no meshes, a light
/// with a negative or NaN intensity.
RenderScene loadGltfScene(const std::filesystem::path& path, GltfReport* report = nullptr);

} // namespace chiaro
