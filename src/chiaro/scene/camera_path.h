#pragma once
// Camera paths for frame sequences: eye/target key points walked at constant speed along
// the polyline, in RenderScene::path.
#include "chiaro/scene/scene.h"

#include <filesystem>
#include <utility>
#include <vector>

namespace chiaro {

/// A JSON list of at least two {"eye": [x,y,z], "target": [x,y,z]} key points. Throws
/// IoError naming the file and the key point: unreadable, not JSON, a missing or
/// non-numeric field, a key point whose eye is its target.
std::vector<std::pair<glm::vec3, glm::vec3>> loadCameraPath(const std::filesystem::path& path);

/// Camera at `t` in [0, 1] along the scene's path (its own camera when there is none).
Camera cameraOnPath(const RenderScene& scene, float t, int width, int height);

} // namespace chiaro
