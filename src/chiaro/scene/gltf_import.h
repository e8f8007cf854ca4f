#pragma once
// glTF 2.0 scenes for the renderer (tinygltf): meshes with their node transforms,
// metallic-roughness material factors, the first camera, and KHR_lights_punctual lights,
// whose units are already photometric (point/spot intensity in candela, directional in
// lux). A scene is lit by exactly the lights it defines; a sky is added only on request.
#include "chiaro/scene/scene.h"

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace chiaro {

/// What a glTF may make chiaro read and allocate. A file beyond a limit is refused with
/// one line that names the limit, before the allocation.
struct GltfOptions {
    /// Buffers and images are read only from the glTF's folder and below (no absolute
    /// paths, no '..' escapes, no links out) unless this is set (--allow-external-files).
    bool allowExternalFiles = false;
    std::size_t maxTriangles = std::size_t(1) << 27;       ///< over every mesh instance
    std::uint64_t maxFileBytes = std::uint64_t(2) << 30;   ///< each file: glTF, .bin, image
    std::uint64_t maxImagePixels = std::uint64_t(1) << 28; ///< each texture, width × height
    int maxJsonDepth = 64;   ///< JSON nesting (glTF itself needs 8; extras may nest more)
    int maxNodeDepth = 1024; ///< node hierarchy depth
};

struct GltfReport {
    std::size_t meshes = 0, primitives = 0, triangles = 0, lights = 0;
    bool camera = false;
    MeshReport cleaning; ///< summed over the primitives (dropped triangles, normals computed)
    std::vector<std::string> warnings; ///< e.g. textures not applied, non-triangle primitives
    /// The files the scene was read from: the glTF and every buffer and image it named
    /// (canonical paths; outputs must not replace any of them).
    std::vector<std::filesystem::path> files;
};

/// Reads `path` (.gltf or .glb, told apart by the GLB magic). The file is validated before
/// use (gltf_validate.h). Throws IoError naming the file and the first problem: missing,
/// not a regular file, unreadable, invalid JSON or GLB, an index or accessor out of range,
/// a cyclic node graph, a URI outside the folder, a limit of `options` exceeded, no
/// meshes, a light with a negative or NaN intensity.
RenderScene loadGltfScene(const std::filesystem::path& path, const GltfOptions& options = {},
                          GltfReport* report = nullptr);

/// The same from bytes in memory (a whole .glb, or a .gltf's JSON) whose external files are
/// looked up in `folder`; `source` names them in errors. For tests and fuzzing.
RenderScene loadGltfScene(std::span<const unsigned char> bytes, const std::filesystem::path& folder,
                          const std::string& source, const GltfOptions& options,
                          GltfReport* report = nullptr);

} // namespace chiaro
