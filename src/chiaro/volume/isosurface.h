#pragma once
// Isosurfaces of a volume by Flying Edges (Schroeder, Maynard & Geveci, "Flying Edges: A
// High-Performance Scalable Isocontouring Algorithm", LDAV 2015): marching cubes' surface,
// computed in passes over the grid's x-rows that each thread can run alone, so no vertex is
// found twice and no hash map merges them:
//   1. each row's samples classified against the value, its x-edge crossings counted and
//      the row *trimmed* to the span [first, last crossing] outside which it is constant;
//   2. the y- and z-edge crossings between neighbouring rows counted (only inside the rows'
//      trims, or all along when two constant ends differ), and the triangles of each row of
//      cubes;
//   3. prefix sums of those counts: every row's first vertex and first triangle;
//   4. the vertices (interpolated on their edges, normals from the interpolated central-
//      difference gradient) and the triangles written straight to their places.
// Rows run in parallel (oneTBB); the output is the same on any number of threads. Unlike
// VTK's implementation (which keeps a byte per x-edge and trims each row to its crossings),
// the classification is kept as bit masks, 64 samples a word, so that counting a row's
// crossings, finding the cubes a row of cubes crosses and a vertex's index on its line are a
// few word operations and popcounts (flying_edges_passes.h).
//
// The surface is in world coordinates (the volume's voxel-to-world map), wound counter-
// clockwise seen from outside: "inside" is value ≥ `value` (bone in a CT), and the normals
// point down the gradient, out of it; with `insideBelow`, inside is value < `value` (a level
// set's negative interior) and winding and normals are turned round. Vertices on shared edges are
// shared: the mesh is closed where the surface does not meet the grid's boundary, and every edge is
// shared by exactly two triangles there (cube_cases.h: with either face rule).
#include "chiaro/core/enum_names.h"
#include "chiaro/scene/mesh.h"
#include "chiaro/volume/volume.h"

#include <cstddef>
#include <string_view>

namespace chiaro {

/// How the faces and cubes that marching cubes finds ambiguous are resolved (cube_cases.h).
enum class IsoTopology {
    Classic,    ///< inside corners always separated: Lorensen & Cline's shapes
    Asymptotic, ///< the asymptotic decider per face (Marching Cubes 33's face test)
    /// Marching Cubes 33 (Chernyaev 1995; Custodio et al. 2013): the face test, and the
    /// interior test's tunnels (cube_cases.h: interiorJoins), so the surface has the
    /// trilinear interpolant's topology inside each cube too
    Mc33
};

inline constexpr EnumName<IsoTopology> kIsoTopologyNames[] = {
    {IsoTopology::Classic, "classic"},
    {IsoTopology::Asymptotic, "asymptotic"},
    {IsoTopology::Mc33, "mc33"}};

struct IsosurfaceParams {
    float value = 0.0f; ///< the iso value, in the volume's units
    IsoTopology topology = IsoTopology::Classic;
    bool normals = true; ///< gradient normals (else the mesh has none)
    /// Inside is below the value (signed distances, negative inside: OpenVDB's level sets),
    /// rather than at or above it (densities, CT bone): the same surface with its winding and
    /// normals turned round. (The classic rule still separates the corners at or above the
    /// value on an ambiguous face, so there it joins the inside ones; the asymptotic and MC33
    /// rules do not depend on the side.)
    bool insideBelow = false;

    /// Throws ParameterError ("value" not finite).
    void validate() const;
};

/// What an extraction found and what it cost.
struct IsosurfaceStats {
    std::size_t vertices = 0, triangles = 0;
    std::size_t ambiguousFaces =
        0;              ///< faces of crossed cubes that were ambiguous (counted twice when inside)
    double area = 0;    ///< world units²
    double seconds = 0; ///< the four passes
    /// The passes' shares of `seconds`: classification (1), counts (2), the prefix sums and
    /// the output's allocation (3), vertices and triangles (4).
    double classifySeconds = 0, countSeconds = 0, allocateSeconds = 0, verticesSeconds = 0,
           trianglesSeconds = 0;
};

/// The isosurface of `volume` at `params.value`. An empty mesh when the value is outside
/// the samples' range.
Mesh extractIsosurface(const Volume& volume, const IsosurfaceParams& params,
                       IsosurfaceStats* stats = nullptr);

/// The summed area of `mesh`'s triangles.
double meshArea(const Mesh& mesh);

std::string_view isoTopologyName(IsoTopology t);

} // namespace chiaro
