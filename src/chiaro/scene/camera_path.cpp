#include "chiaro/scene/camera_path.h"

#include "chiaro/core/error.h"
#include "chiaro/core/input_file.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

namespace chiaro {

std::vector<std::pair<glm::vec3, glm::vec3>> loadCameraPath(const std::filesystem::path& path) {
    const std::string name = path.string();
    // A regular file of at most 16 MiB (a FIFO or /dev/zero would block or fill memory).
    const std::vector<unsigned char> bytes = readInputFile(path, std::uint64_t(16) << 20);
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(bytes.begin(), bytes.end());
    } catch (const std::exception& e) {
        throw IoError(name, fmt::format("not JSON: {}", e.what()));
    }
    if (!j.is_array() || j.size() < 2)
        throw IoError(name, "a camera path needs at least two key points");
    std::vector<std::pair<glm::vec3, glm::vec3>> keys;
    for (std::size_t i = 0; i < j.size(); ++i) {
        const auto& k = j[i];
        auto vec = [&](const char* field) {
            if (!k.is_object() || !k.contains(field))
                throw IoError(name, fmt::format("key point {} has no \"{}\"", i, field));
            const auto& v = k[field];
            if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() ||
                !v[2].is_number())
                throw IoError(name,
                              fmt::format("key point {}: \"{}\" must be [x, y, z]", i, field));
            const glm::vec3 p(v[0].get<float>(), v[1].get<float>(), v[2].get<float>());
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
                throw IoError(name, fmt::format("key point {}: \"{}\" is not finite", i, field));
            return p;
        };
        const glm::vec3 eye = vec("eye"), target = vec("target");
        if (glm::length(target - eye) <= 1e-6f * std::max(1.0f, glm::length(eye)))
            throw IoError(name, fmt::format("key point {}: the eye is the target", i));
        keys.emplace_back(eye, target);
    }
    return keys;
}

Camera cameraOnPath(const RenderScene& scene, float t, int width, int height) {
    Camera c = scene.camera.value_or(Camera());
    c.width = width;
    c.height = height;
    if (scene.path.size() < 2) return c;
    t = std::min(std::max(t, 0.0f), 1.0f) * float(scene.path.size() - 1);
    const std::size_t i = std::min(std::size_t(t), scene.path.size() - 2);
    const float u = t - float(i);
    c.eye = glm::mix(scene.path[i].first, scene.path[i + 1].first, u);
    c.target = glm::mix(scene.path[i].second, scene.path[i + 1].second, u);
    return c;
}

} // namespace chiaro
