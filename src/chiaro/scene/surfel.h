#pragma once
// Surface elements (surfels; Pfister et al. 2000): oriented disks of a position, a normal, a
// radius and an albedo, the point samples a surface splatter draws (render/passes/gbuffer/:
// EWA-style splatting into the G-buffer). Laid out as std430 vec4s, as the GPU reads them.
// They come from a mesh's vertices (an isosurface) or from a PLY point cloud.
#include "chiaro/scene/mesh.h"

#include <cstddef>
#include <filesystem>
#include <glm/vec3.hpp>
#include <vector>

namespace chiaro {

struct Surfel {
    glm::vec3 position{0.0f};
    float radius = 0; ///< world units
    glm::vec3 normal{0, 0, 1};
    float pad0 = 0;
    glm::vec3 albedo{0.8f};
    float pad1 = 0;
};
static_assert(sizeof(Surfel) == 48, "three vec4s, as the shaders read them");

/// One surfel per vertex of `mesh` (which must have normals), of radius `overlap` ×
/// √(A / π), A the vertex's share of its triangles' area (a third of each): disks of the
/// vertex's own area, widened so that neighbours overlap and leave no holes. 2 by default:
/// on an isosurface 1.5 already leaves none, and 2 halves the shading's error against the
/// mesh (the kernels' sum is then nearly flat; render/passes/gbuffer/surfel_test.cpp).
/// Vertices no triangle uses are left out.
std::vector<Surfel> surfelsFromMesh(const Mesh& mesh, glm::vec3 albedo = glm::vec3(0.8f),
                                    float overlap = 2.0f);

/// Gives each surfel the radius overlap × r_k / √k, r_k the distance to its k-th nearest
/// neighbour (`neighbours`; a k-d tree, nanoflann): the disk of radius r_k holds about k
/// points, so each one's share of it has the area π r_k² / k, and `overlap` widens that disk
/// as surfelsFromMesh's does (the point itself is not counted). On a square grid of spacing
/// s, r_8 = s√2: overlap 2 gives disks of radius s. A surfel whose k neighbours all sit on it keeps
/// radius 0.
void estimateSurfelRadii(std::vector<Surfel>& surfels, float overlap = 2.0f, int neighbours = 8);

/// What readSurfelCloud found.
struct SurfelCloudReport {
    std::size_t points = 0;  ///< vertices in the file
    std::size_t dropped = 0; ///< points left out: no normal (zero or not finite), no radius
    bool radii = false;      ///< radii from the file (else estimated)
    bool colours = false;    ///< colours from the file (else the default albedo)
};

/// A PLY point cloud (scene/ply_reader.h; faces, if any, are ignored) as surfels: position
/// x y z; normal nx ny nz (required); radius `radius` (world units, as Pfister et al.'s
/// surfels and point-based renderers store it), else estimateSurfelRadii(overlap); albedo
/// red green blue, sRGB-encoded as scanners and photogrammetry write them (integer
/// properties 0–255, float ones 0–1), decoded to linear, else `albedo`. Throws IoError naming the
/// file: the PLY reader's errors, no normals, no points left.
std::vector<Surfel> readSurfelCloud(const std::filesystem::path& path,
                                    glm::vec3 albedo = glm::vec3(0.8f), float overlap = 2.0f,
                                    SurfelCloudReport* report = nullptr);

} // namespace chiaro
