#pragma once
// Writes baked meshes: PLY with per-vertex AO and bent normals, and glTF 2.0 (.gltf with
// embedded buffers, or binary .glb) with AO as COLOR_0, the bent normal as the custom
// attribute _BENT_NORMAL, and an AO map as the material's occlusionTexture. Atomic like
// the image writers: a temporary file, then rename.
#include "chiaro/core/image.h"

#include <filesystem>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <span>
#include <string>

namespace chiaro {

/// A further per-vertex float attribute of `components` values per vertex (vertex-major).
/// PLY names them `name`0 .. `name`{components-1}; glTF packs them four at a time into VEC4
/// attributes `_NAME_0`, `_NAME_1`, ... (upper case, the last padded with zeros).
struct VertexProperty {
    std::string name;
    int components = 1;
    std::span<const float> values;
};

/// A view of the mesh to write. Optional attributes are empty spans; when present they
/// have one entry per vertex.
struct MeshExport {
    std::span<const glm::vec3> positions;
    std::span<const glm::vec3> normals;
    std::span<const glm::vec2> uvs; ///< (0,0) = bottom-left of the texture (OBJ convention)
    std::span<const glm::uvec3> triangles;
    std::span<const float> ao;           ///< per-vertex accessibility in [0,1]
    std::span<const glm::vec3> bent;     ///< per-vertex bent normals
    const Image* occlusionMap = nullptr; ///< 1-channel AO map for the occlusionTexture (needs uvs)
    std::span<const VertexProperty> extra; ///< further vertex attributes, after the others
    /// PLY header comment lines; empty: one saying what `ao` and the bent normals are.
    std::span<const std::string> comments;
};

enum class PlyFormat { Binary, Ascii };

/// PLY with vertex properties `x y z nx ny nz` and, when given, `ao`, `bnx bny bnz` and the
/// extra properties (all float), and faces as `vertex_indices` (uchar count, uint indices).
void writePly(const std::filesystem::path& path, const MeshExport& mesh,
              PlyFormat format = PlyFormat::Binary);

/// glTF 2.0: .glb (binary, one file) or .gltf (JSON with the buffer as a data URI).
/// Throws UsageError for another extension.
void writeGltf(const std::filesystem::path& path, const MeshExport& mesh);

} // namespace chiaro
