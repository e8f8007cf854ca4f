#pragma once
// One entry point for the scenes every command takes: 'builtin', a glTF 2.0 file
// (.gltf/.glb: materials, KHR_lights_punctual lights, cameras) or any mesh assimp reads
// (OBJ, PLY, FBX …: geometry only). A scene without a camera is framed from its bounds; an
// optional ground plane goes under the subject (for AO: something to occlude).
#include "chiaro/render/scene.h"

#include <filesystem>
#include <string>
#include <vector>

namespace chiaro::render {

struct LoadOptions {
    int width = 1280, height = 720; ///< the image the framing camera is made for
    bool ground = false;            ///< add a plane under the bounds, 3× their extent
};

struct LoadReport {
    std::vector<std::string> warnings; ///< each names the file
    std::string summary;               ///< "N primitive(s), M triangles, …"
    Bounds subject;                    ///< bounds of the scene before the ground plane
};

/// Throws IoError naming the file (missing, unreadable, no triangles …).
RenderScene loadScene(const std::string& scene, const LoadOptions& options,
                      LoadReport* report = nullptr);

/// A camera path for sequences: a JSON list of at least two {"eye": [x,y,z], "target":
/// [x,y,z]} key points, walked at constant speed (cameraOnPath). Throws IoError naming the
/// file and the key point: unreadable, not JSON, a missing or non-numeric field, a key
/// point whose eye is its target.
std::vector<std::pair<glm::vec3, glm::vec3>> loadCameraPath(const std::filesystem::path& path);

/// Adds a directional light of `lux` shining along `direction` as the scene's first light
/// (the renderer shadows the first directional light). UsageError: lux not finite and >= 0,
/// a zero direction.
void addSun(RenderScene& scene, float lux, glm::vec3 direction);

/// The default AO radius (the renderer's, `ao eval`'s). Where the format defines its unit
/// as the metre (glTF, the built-in scene) it is 0.5 m (XeGTAO's default effect radius),
/// but no more than 10% of the bounding radius (localAoDistance), so a small model is not
/// all inside one radius; where the unit is unknown (OBJ, PLY, FBX: millimetres as often as
/// metres) it is 10% of the bounding radius of the subject.
float defaultAoRadius(const RenderScene& scene, const Bounds& subject);

} // namespace chiaro::render
