#pragma once
// Surface elements (surfels; Pfister et al. 2000): oriented disks of a position, a normal, a
// radius and an albedo, the point samples a surface splatter draws (render/passes/gbuffer/:
// EWA-style splatting into the G-buffer). Laid out as std430 vec4s, as the GPU reads them.
#include "chiaro/scene/mesh.h"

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

} // namespace chiaro
