#pragma once
// Mesh import: OBJ, PLY, FBX and the other formats assimp reads, and glTF 2.0 (.gltf/.glb)
// through the renderer's own glTF importer (gltf_import.h). Every node transform is applied
// and all meshes are merged into one, so the result is what the file shows, in the file's
// units. One normal policy: a file's own normals are kept; where there are none, glTF gets
// flat normals (as its specification asks) and every other format smooth ones with the
// crease angle below.
#include "chiaro/scene/mesh.h"

#include <filesystem>

namespace chiaro {

struct ImportOptions {
    /// Normals are computed (area-weighted, with the crease angle) always when set; when
    /// not, only where the file has none (see the policy above).
    bool recomputeNormals = false;
    float creaseDegrees = 180.0f; ///< see computeNormals; 180 = smooth everywhere
    /// Refuse files with more triangles than this (the file is checked before any large
    /// allocation of ours).
    std::size_t maxTriangles = std::size_t(1) << 27;
    /// A glTF's buffers outside its folder are read (GltfOptions::allowExternalFiles).
    bool allowExternalFiles = false;
    /// Throws ParameterError for a crease angle outside 0..180 degrees.
    void validate() const;
};

/// Reads, merges and cleans a mesh. Throws IoError naming the file: missing, unreadable,
/// not a mesh, no triangles, all triangles degenerate.
Mesh importMesh(const std::filesystem::path& path, const ImportOptions& options,
                MeshReport* report = nullptr);

} // namespace chiaro
