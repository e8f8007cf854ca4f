#pragma once
// A triangle mesh as the AO baker and the renderer see it: one flat list of vertices
// (positions, normals, optional UVs) and indexed triangles, every transform of the source
// file already applied. Cleaning (dropping degenerate and non-finite triangles) and
// normal generation live here so every importer and generator shares them.
#include <cstdint>
#include <filesystem>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <limits>
#include <string>
#include <vector>

namespace chiaro {

struct Bounds {
    glm::vec3 lo{std::numeric_limits<float>::max()}, hi{-std::numeric_limits<float>::max()};
    bool empty() const { return lo.x > hi.x; }
    glm::vec3 centre() const { return 0.5f * (lo + hi); }
    float radius() const; ///< half the diagonal
};

struct Mesh {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals; ///< per vertex, unit length; empty until computed
    std::vector<glm::vec2> uvs; ///< per vertex, (0,0) = bottom-left of the texture; may be empty
    std::vector<glm::uvec3> triangles;

    std::size_t vertexCount() const { return positions.size(); }
    std::size_t triangleCount() const { return triangles.size(); }
    bool hasNormals() const { return !normals.empty(); }
    bool hasUvs() const { return !uvs.empty(); }
    Bounds bounds() const;
    /// Appends `other` (vertices and triangles, indices shifted). Attributes that one side
    /// lacks are dropped from the result (UVs) or must be recomputed (normals).
    void append(const Mesh& other);
};

/// What cleaning and normal generation did, for the user's log.
struct MeshReport {
    std::size_t inputTriangles = 0;
    std::size_t nonFinite = 0;  ///< triangles with a NaN/Inf vertex, dropped
    std::size_t degenerate = 0; ///< zero-area triangles (repeated index or collinear), dropped
    std::size_t badIndex = 0;   ///< indices past the vertex list, dropped
    bool normalsComputed = false;
    std::vector<std::string> notes; ///< the importer's own warnings, e.g. a skipped primitive
    /// The files read: the mesh file and, for glTF, its buffers and images (outputs must not
    /// replace any of them).
    std::vector<std::filesystem::path> files;
    std::vector<std::string> warnings() const;
};

/// Drops triangles that cannot be traced or shaded: an index out of range, a non-finite
/// vertex, or an area that is zero in floating point. Throws IoError naming `source` when
/// nothing is left ("no triangles", "all N triangles are degenerate").
void cleanMesh(Mesh& mesh, MeshReport& report, const std::string& source);

/// Area-weighted vertex normals. Faces meeting at a vertex are averaged only when their
/// normals differ by less than `creaseDegrees` (180 = smooth everywhere); a vertex on a
/// crease is split, one copy per smooth group. Vertices are matched by position, so a UV
/// seam does not become a shading seam.
void computeNormals(Mesh& mesh, float creaseDegrees = 180.0f);

/// Geometric (face) normal of a triangle, unit length; (0,0,0) when degenerate.
glm::vec3 faceNormal(const Mesh& mesh, std::size_t triangle);

} // namespace chiaro
