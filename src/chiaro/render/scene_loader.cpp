#include "chiaro/render/scene_loader.h"

#include "chiaro/ao/raytraced.h"
#include "chiaro/core/error.h"
#include "chiaro/core/file_name.h"
#include "chiaro/render/gltf_scene.h"
#include "chiaro/scene/mesh_import.h"
#include "chiaro/scene/procedural.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

namespace chiaro::render {

RenderScene loadScene(const std::string& arg, const LoadOptions& options, LoadReport* report) {
    LoadReport local;
    LoadReport& r = report ? *report : local;
    RenderScene scene;
    const std::string ext = lowerExtension(arg);
    if (arg == "builtin") {
        scene = builtinScene();
        r.summary =
            fmt::format("{} object(s), {} light(s)", scene.objects.size(), scene.lights.size());
    } else if (ext == ".gltf" || ext == ".glb") {
        GltfReport g;
        scene = loadGltfScene(arg, &g);
        for (const auto& w : g.warnings) r.warnings.push_back(fmt::format("{}: {}", arg, w));
        r.summary = fmt::format("{} primitive(s), {} triangles, {} light(s){}", g.primitives,
                                g.triangles, g.lights, g.camera ? ", camera" : "");
        scene.unitsAreMetres = true; // glTF 2.0: "the units for all linear distances are meters"
    } else { // any other mesh through assimp: no lights, no camera, unknown units
        MeshReport mr;
        Mesh mesh = importMesh(arg, ImportOptions{}, &mr);
        for (const auto& w : mr.warnings()) r.warnings.push_back(fmt::format("{}: {}", arg, w));
        r.summary = fmt::format("{} triangles", mesh.triangleCount());
        scene.name = arg;
        scene.objects.push_back({std::move(mesh), Material{}, glm::mat4(1.0f)});
    }
    const Bounds b = scene.bounds();
    r.subject = b;
    if (!scene.camera) scene.camera = frameBounds(b, options.width, options.height, 45.0f);
    if (options.ground) { // a plane under the bounds, 3x their horizontal extent
        const glm::vec3 c = b.centre(), e = b.hi - b.lo;
        const float s = 1.5f * std::max(e.x, e.z);
        scene.objects.push_back(
            {makeQuad({c.x - s, b.lo.y, c.z + s}, {2 * s, 0, 0}, {0, 0, -2 * s}, 8), Material{},
             glm::mat4(1.0f)});
    }
    return scene;
}

std::vector<std::pair<glm::vec3, glm::vec3>> loadCameraPath(const std::filesystem::path& path) {
    const std::string name = path.string();
    std::ifstream in(path);
    if (!in) throw IoError(name, "cannot open the camera path");
    nlohmann::json j;
    try {
        in >> j;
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

void addSun(RenderScene& scene, float lux, glm::vec3 direction) {
    if (!(std::isfinite(lux) && lux >= 0))
        throw UsageError("the sun's illuminance must be >= 0 lux");
    if (!(glm::length(direction) > 0)) throw UsageError("the sun's direction must not be zero");
    Light sun;
    sun.type = Light::Type::Directional;
    sun.direction = glm::normalize(direction);
    sun.intensity = lux;
    sun.validate("the added sun");
    scene.lights.insert(scene.lights.begin(), sun); // the first directional light is shadowed
}

float defaultAoRadius(const RenderScene& scene, const Bounds& subject) {
    const float local = localAoDistance(subject);
    return scene.unitsAreMetres ? std::min(0.5f, local) : local;
}

} // namespace chiaro::render
