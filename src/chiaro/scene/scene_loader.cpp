#include "chiaro/scene/scene_loader.h"

#include "chiaro/core/error.h"
#include "chiaro/core/file_name.h"
#include "chiaro/scene/builtin_scene.h"
#include "chiaro/scene/gltf_import.h"
#include "chiaro/scene/mesh_import.h"
#include "chiaro/scene/procedural.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <glm/geometric.hpp>

namespace chiaro {

RenderScene loadScene(const std::string& arg, const LoadOptions& options, LoadReport* report) {
    LoadReport local;
    LoadReport& r = report ? *report : local;
    RenderScene scene;
    const std::string ext = lowerExtension(arg);
    if (arg == "builtin" || arg == "builtin:spheres" || arg == "builtin:cubemap" ||
        arg == "builtin:cornell") {
        scene = arg == "builtin"           ? builtinScene()
                : arg == "builtin:spheres" ? builtinSpheres()
                : arg == "builtin:cubemap" ? builtinCubemap()
                                           : builtinCornell();
        r.summary =
            fmt::format("{} object(s), {} light(s)", scene.objects.size(), scene.lights.size());
    } else if (std::string_view name; isBuiltinMesh(arg, &name)) { // builtin:demo, …
        Mesh mesh = builtinMesh(name);
        r.summary = fmt::format("{} triangles", mesh.triangleCount());
        scene.name = arg;
        scene.unitsAreMetres = true; // the generated meshes are about 1 unit = 1 m
        scene.objects.push_back({std::move(mesh), Material{}, glm::mat4(1.0f)});
        if (name == "deforming") // flat at a sequence's first frame, an arch at its last
            scene.animations.push_back({0, [](float t) { return makeDeformingBar(t); }});
    } else if (ext == ".gltf" || ext == ".glb") {
        GltfReport g;
        GltfOptions go;
        go.allowExternalFiles = options.allowExternalFiles;
        scene = loadGltfScene(arg, go, &g);
        r.files = g.files;
        for (const auto& w : g.warnings) r.warnings.push_back(fmt::format("{}: {}", arg, w));
        for (const auto& w : g.cleaning.warnings())
            r.warnings.push_back(fmt::format("{}: {}", arg, w));
        r.summary = fmt::format("{} primitive(s), {} triangles, {} light(s){}", g.primitives,
                                g.triangles, g.lights, g.camera ? ", camera" : "");
        scene.unitsAreMetres = true; // glTF 2.0: "the units for all linear distances are meters"
    } else { // any other mesh through assimp: no lights, no camera, unknown units
        MeshReport mr;
        Mesh mesh = importMesh(arg, ImportOptions{}, &mr);
        for (const auto& w : mr.warnings()) r.warnings.push_back(fmt::format("{}: {}", arg, w));
        r.summary = fmt::format("{} triangles", mesh.triangleCount());
        scene.name = arg;
        std::error_code ec;
        r.files.push_back(std::filesystem::weakly_canonical(arg, ec));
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

bool isGeneratedScene(const std::string& scene) {
    return scene == "builtin" || isBuiltinMesh(scene); // any builtin:NAME
}

void addSun(RenderScene& scene, float lux, glm::vec3 direction, glm::vec3 colour) {
    if (!(std::isfinite(lux) && lux >= 0))
        throw UsageError("the sun's illuminance must be >= 0 lux");
    if (!(glm::length(direction) > 0)) throw UsageError("the sun's direction must not be zero");
    Light sun;
    sun.type = Light::Type::Directional;
    sun.direction = glm::normalize(direction);
    sun.intensity = lux;
    sun.colour = colour;
    sun.validate("the added sun");
    scene.lights.insert(scene.lights.begin(), sun); // the first directional light is shadowed
}

} // namespace chiaro
