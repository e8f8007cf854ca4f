#pragma once
// One entry point for the scenes every command takes: 'builtin', a glTF 2.0 file
// (.gltf/.glb: materials, KHR_lights_punctual lights, cameras) or any mesh assimp reads
// (OBJ, PLY, FBX …: geometry only). A scene without a camera is framed from its bounds; an
// optional ground plane goes under the subject (for AO: something to occlude).
#include "chiaro/scene/scene.h"

#include <filesystem>
#include <string>
#include <vector>

namespace chiaro {

struct LoadOptions {
    int width = 1280, height = 720; ///< the image the framing camera is made for
    bool ground = false;            ///< add a plane under the bounds, 3× their extent
    /// glTF buffers and images outside the scene's folder are read (GltfOptions).
    bool allowExternalFiles = false;
};

struct LoadReport {
    std::vector<std::string> warnings; ///< each names the file
    std::string summary;               ///< "N primitive(s), M triangles, …"
    Bounds subject;                    ///< bounds of the scene before the ground plane
    /// Every file the scene was read from (the scene file, a glTF's buffers and images),
    /// canonical: a command's outputs must not replace any of them.
    std::vector<std::filesystem::path> files;
};

/// Throws IoError naming the file (missing, unreadable, no triangles …).
RenderScene loadScene(const std::string& scene, const LoadOptions& options,
                      LoadReport* report = nullptr);

/// True for the scenes loadScene makes rather than reads: 'builtin', 'builtin:spheres',
/// 'builtin:cubemap' and the generated meshes ('builtin:demo', …). They have no file to
/// check or to protect from being overwritten.
bool isGeneratedScene(const std::string& scene);

/// Adds a directional light of `lux` and `colour` (luminance 1) shining along `direction` as the
/// scene's first light (the renderer shadows the first directional light). UsageError: lux not
/// finite and >= 0, a zero direction.
void addSun(RenderScene& scene, float lux, glm::vec3 direction, glm::vec3 colour = glm::vec3(1.0f));

} // namespace chiaro
