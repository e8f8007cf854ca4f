#include "chiaro/render/scene_loader.h"

#include "chiaro/ao/raytraced.h"
#include "chiaro/render/gltf_scene.h"
#include "chiaro/scene/mesh_import.h"
#include "chiaro/scene/procedural.h"

#include <algorithm>
#include <cctype>
#include <fmt/format.h>

namespace chiaro::render {

namespace {
std::string lowerExtension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}
} // namespace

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

float defaultAoRadius(const RenderScene& scene, const Bounds& subject) {
    const float local = localAoDistance(subject);
    return scene.unitsAreMetres ? std::min(0.5f, local) : local;
}

} // namespace chiaro::render
