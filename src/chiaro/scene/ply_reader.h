#pragma once
// A strict PLY reader (Turk 1994; the format as Paul Bourke documents it): ASCII and
// binary in either byte order, every scalar type, list properties with any count and index
// types, faces with any number of vertices (fan-triangulated), and the vertex properties a
// mesh needs (x y z; nx ny nz; u v, s t, texture_u texture_v or texture_s texture_t); every
// other element and property is read and skipped.
//
// Strict means a bad file is refused with one line naming the file and where it went
// wrong, never read past its end or into a huge allocation: every element count is checked
// against the bytes the file has left before anything is allocated, and a truncated body,
// a token that is not a number, an index past the vertex list or a missing end_header is
// an IoError. (assimp's PLY importer crashes, aborts or hangs on such files.)
#include "chiaro/scene/mesh.h"

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace chiaro {

struct PlyReport {
    std::size_t faces = 0;      ///< face entries read
    std::size_t smallFaces = 0; ///< faces of fewer than 3 vertices, dropped
    std::size_t polygons = 0;   ///< faces of more than 3 vertices, fan-triangulated
    bool binary = false;
    std::vector<std::string> comments; ///< the header's comment lines, without "comment "
};

/// Further vertex properties to read: `prefix`0, `prefix`1, ... as long as the vertex element
/// has them (e.g. "t" for a PRT bake's t0..t15), then each of `names` (e.g. "radius", "red").
/// Out: `count` values per vertex (the prefixed ones found, then one per name: 0 where the
/// file has not that name, see `present`), vertex-major.
struct PlyVertexProperties {
    std::string prefix;
    std::vector<std::string> names;
    int count = 0;
    std::vector<bool> present; ///< per name: whether the vertex element has it
    std::vector<bool> integer; ///< per name: whether its type is an integer one (uchar colours)
    std::vector<float> values;
};

/// Reads `path`. Positions always; normals and UVs when every vertex has them. Throws
/// IoError naming the file: not PLY, a malformed header, counts the file cannot hold, a
/// truncated body, a bad number, an index out of range, more than `maxTriangles`.
Mesh readPly(const std::filesystem::path& path, std::size_t maxTriangles,
             PlyReport* report = nullptr, PlyVertexProperties* extra = nullptr);

} // namespace chiaro
