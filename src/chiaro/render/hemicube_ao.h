#pragma once
// Hemicube AO on the GPU (chiaro/ao/hemicube.h has the method and its CPU reduction):
// batches of points, five faces each, rasterised into one R32F atlas by one instanced draw
// (hemicube.vert's clip-space tiles), then one compute work group per point sums its
// block. The lecture's "awfully slow" method: every point draws the whole mesh five times.
#include "chiaro/ao/hemicube.h"
#include "chiaro/ao/raytraced.h"
#include "chiaro/ao/texel_bake.h"
#include "chiaro/core/progress.h"
#include "chiaro/gpu/gl.h"
#include "chiaro/gpu/program.h"
#include "chiaro/scene/mesh.h"

#include <span>
#include <vector>

namespace chiaro::render {

class HemicubeAo {
  public:
    /// Uploads `mesh` (positions and triangles). Needs a current GL 4.5 context.
    HemicubeAo(const Mesh& mesh, const HemicubeParams& params);
    /// Accessibility and back-facing share of each point (position, normal). `atlas`, when
    /// given, gets the first batch's distances (width 3 res × blocks per row, row 0 at the
    /// bottom), for the CPU reference. `progress` counts points.
    std::vector<HemicubeSample> run(std::span<const SurfacePoint> points,
                                    std::vector<float>* atlas = nullptr,
                                    ProgressBar* progress = nullptr) const;
    int blocksPerRow() const { return m_blocksPerRow; }
    int blocksPerBatch() const { return m_blocksPerRow * m_rows; }

  private:
    HemicubeParams m_params;
    float m_radius;
    std::size_t m_indexCount;
    int m_blocksPerRow, m_rows;
    gpu::Buffer m_vertices, m_indices;
    gpu::VertexArray m_vao;
    gpu::Program m_draw, m_reduce;
};

/// A sample's bent normal in world space, for a point of unit normal `n`.
glm::vec3 hemicubeBentNormal(glm::vec3 n, const HemicubeSample& sample);

/// Per-vertex hemicube AO and bent normals of a mesh with normals (vertices in no triangle:
/// AO 1 and their normal), as bakeVertexAo gives them (`stats.rays` stays 0).
VertexAo bakeHemicubeAo(const Mesh& mesh, const HemicubeParams& params,
                        ProgressBar* progress = nullptr);

/// Hemicube AO maps in UV space (`ao bake --method hemicube -o MAP.png`): one hemicube per
/// covered texel of the atlas (rasteriseUvAtlas: its point and normal), with the
/// lightmappers' validity mask: a texel whose hemicube sees back faces over more than
/// 1 − `minFrontFacing` of it lies inside geometry and is filled from its valid neighbours
/// by the dilation (AoMaps::invalidTexels counts them). Bent normals in object space when
/// `texel.bentNormals`.
AoMaps bakeHemicubeMaps(const Mesh& mesh, const HemicubeParams& params,
                        const TexelBakeParams& texel, float minFrontFacing = 0.9f,
                        ProgressBar* progress = nullptr);

} // namespace chiaro::render
