#pragma once
// Draws a PRT-baked mesh (chiaro/ao/prt.h) lit by an environment's SH coefficients, on the
// GPU: per vertex (or per pixel from transfer maps) L_o = (rho/pi) max(0, Σ L_i T_i)
// (common/sh.glsl's prtIrradiance, the formula prtVertexRadiance evaluates on the CPU),
// interpolated across each triangle. The environment's coefficients are rotated on the CPU
// (env::ShRotation) before each frame, so turning the lighting costs a 16×16 product, not a bake.
#include "chiaro/ao/prt.h"
#include "chiaro/core/image.h"
#include "chiaro/gpu/gl.h"
#include "chiaro/gpu/program.h"
#include "chiaro/scene/camera.h"
#include "chiaro/scene/mesh.h"

#include <glm/vec3.hpp>
#include <span>
#include <vector>

namespace chiaro::render {

/// The outgoing radiance of each vertex (cd/m²) for environment coefficients `light`
/// (order² of them, the bake's order) and albedo `albedo`: the CPU reference of the pass.
std::vector<glm::vec3> prtVertexRadiance(std::span<const float> transfer, int order,
                                         std::span<const glm::vec3> light, glm::vec3 albedo);

class PrtRenderer {
  public:
    /// Uploads `mesh`'s positions and `transfer` (order² floats per vertex). Needs a current
    /// GL 4.5 context. Throws Error for an order other than 3 or 4 or a transfer of the
    /// wrong size.
    PrtRenderer(const Mesh& mesh, std::span<const float> transfer, int order);
    /// Per texel: `mesh`'s positions and UVs, and the transfer maps of bakePrtMaps (order²
    /// maps of one size) in a 2D array texture of RGBA32F layers, sampled bilinearly with
    /// MIP-maps, the shading per pixel. Throws Error for a mesh without UVs or maps that do
    /// not match.
    PrtRenderer(const Mesh& mesh, const PrtMaps& maps);
    int order() const { return m_order; }
    /// The mesh from `camera` at its size, RGBA averaged over `supersample`² sub-pixels: alpha
    /// the covered share of each pixel (0 background, 1 mesh), rgb the radiance in cd/m²
    /// premultiplied by it (composite as rgb + (1 - alpha) background). Row 0 is the top.
    /// `light` holds order² coefficients.
    Image render(const Camera& camera, std::span<const glm::vec3> light, glm::vec3 albedo,
                 int supersample = 2) const;

  private:
    int m_order;
    std::size_t m_indexCount;
    Bounds m_bounds;
    gpu::Buffer m_vertices, m_indices;
    gpu::VertexArray m_vao;
    gpu::Program m_program;
    gpu::Texture2DArray m_maps; // per texel only
};

} // namespace chiaro::render
