#pragma once
// Hemicube AO (the lecture's "GPU gathering"; Cohen & Greenberg 1985's hemicube used as an
// AO gatherer, as the lightmappers do): from each point, offset along its normal, the mesh
// is rasterised into the five faces of a hemicube; a texel that sees no geometry closer
// than the max distance is open, and AO is the open texels' share of the delta form factors
// (common/hemicube.glsl). This header holds the parameters and the CPU reference of the
// reduction; the GPU pass is render/hemicube_ao.h.
#include <cstdint>
#include <glm/vec3.hpp>
#include <limits>
#include <span>

namespace chiaro {

struct HemicubeParams {
    int resolution = 64; ///< the top face's side, texels: a power of two, 16..512
    /// Geometry farther than this does not occlude (scene units; infinite: all does).
    float maxDistance = std::numeric_limits<float>::infinity();
    /// The eye's offset along the normal and the near plane, as a fraction of the mesh's
    /// bounding radius: what keeps a point from seeing its own triangles.
    float offset = 1e-4f;
    /// Rotation jitter: each point's hemicube turned about its normal by its own angle (the
    /// golden-ratio sequence over the points, 2π·frac(0.5 + 0.618034 i)), so that the
    /// aliasing of the texel grid against straight edges, the same at neighbouring points
    /// (banding across a smooth gradient), becomes uncorrelated noise. Bent normals are
    /// turned back: they stay in frameAround(n)'s frame.
    bool jitter = false;
    /// Throws ParameterError for a resolution that is not a power of two in 16..512, a max
    /// distance or an offset that is not positive (or an offset of 1% or more).
    void validate() const;
};

/// Texels of one point's block (3 res × res, common/hemicube.glsl's layout).
constexpr std::size_t hemicubeBlockTexels(int res) {
    return 3 * std::size_t(res) * std::size_t(res);
}

/// The sum of the delta form factors of face 0 (top) or 1..4 (a side) at `res`.
double hemicubeFaceWeight(int face, int res);

struct HemicubeSample {
    float accessibility = 1; ///< open share of the form factors (normalised by their sum)
    float backFacing = 0;    ///< share that sees back faces: near 1 means inside geometry
    /// The form-factor-weighted mean of the open directions, unit length (the cosine-
    /// weighted bent normal, as the ray-traced baker's), in the frame (tangent, bitangent,
    /// normal) of frameAround(n); (0, 0, 1) when nothing is open.
    glm::vec3 bentLocal{0, 0, 1};
};

/// The CPU reference of the GPU reduction: `block` holds the point's texels row by row
/// (width 3 res, height res, row 0 at the bottom), each the signed distance to the nearest
/// surface it saw (negative for a back face; kHemicubeSky, 1e30, where it saw nothing).
HemicubeSample hemicubeReduce(std::span<const float> block, int res, float maxDistance);

} // namespace chiaro
