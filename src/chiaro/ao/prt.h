#pragma once
// Precomputed radiance transfer for diffuse surfaces (Sloan, Kautz & Snyder 2002,
// "Precomputed Radiance Transfer for Real-Time Rendering in Dynamic, Low-Frequency Lighting
// Environments"; the DirectX 9 PRT sample): per vertex, the transfer vector
//
//   T_i = ∫ Y_i(ω) V(ω) max(0, n·ω) dω        (i < order², common/sh.glsl's real basis)
//
// so that under a distant environment with radiance coefficients L_i the irradiance is
// E = Σ L_i T_i (lux for cd/m²) and the outgoing radiance ρ/π · E. Three kinds, as the paper:
//   - unshadowed: V = 1 (the clamped cosine alone; equals SH irradiance, Ramamoorthi 2001);
//   - shadowed: V = 0 where the ray hits the mesh (closer than maxDistance);
//   - interreflected: plus `bounces` bounces of diffuse light inside the mesh, each
//     T_b(p) = (ρ/π) ∫_hit T_{b-1}(hit) max(0, n·ω) dω with T_{b-1} interpolated at the hit
//     (barycentric over the triangle's vertices); back faces reflect nothing.
// Estimated with the AO baker's rays (AoRayGenerator: cosine-weighted, Owen-scrambled
// Sobol, seeded by the vertex index), so T_i ≈ (π/N) Σ_k Y_i(ω_k) V_k, and band 0 of a
// shadowed bake is exactly π · AO · Y_0 of `bakeVertexAo` with the same samples and seed:
// under a uniform environment of radiance L, E = π L AO.
#include "chiaro/ao/embree.h"
#include "chiaro/ao/raytraced.h"
#include "chiaro/ao/texel_bake.h"
#include "chiaro/core/image.h"
#include "chiaro/core/progress.h"
#include "chiaro/scene/mesh.h"

#include <cstdint>
#include <limits>
#include <vector>

namespace chiaro {

struct PrtParams {
    int order = 3;        ///< 3 (nine coefficients, bands 0-2) or 4 (sixteen, bands 0-3)
    int samples = 256;    ///< rays per vertex, 1..65536
    bool shadowed = true; ///< false: the unshadowed transfer (no rays traced, no bounces)
    int bounces = 0;      ///< interreflection bounces, 0..16 (each retraces every ray)
    float albedo = 0.8f;  ///< the grey diffuse albedo ρ the bounces reflect with, 0..1
    /// Occluders farther than this do not shadow (scene units; infinite: all do).
    float maxDistance = std::numeric_limits<float>::infinity();
    std::uint32_t seed = 0;
    /// Throws ParameterError for an order other than 3 or 4, samples outside 1..65536,
    /// bounces outside 0..16 or with an unshadowed bake, an albedo outside 0..1, a max
    /// distance that is not positive.
    void validate() const;
    int coefficients() const { return order * order; }
};

struct PrtBake {
    int order = 3;
    /// order² floats per vertex, vertex-major. Vertices with a zero normal or in no
    /// triangle get zeros.
    std::vector<float> transfer;
    /// The direct (shadowed or unshadowed) part alone, when bounces > 0 (else empty).
    std::vector<float> direct;
    AoStats stats; ///< rays traced over all passes, and the time
};

/// The transfer per texel of a UV atlas (texel_bake.h's points: each texel's surface point
/// and normal), for AO-map resolution instead of the vertices'.
struct PrtMaps {
    int order = 3;
    /// order² maps (1 channel each, rasteriseUvAtlas's layout: row 0 at v = 1), coefficient
    /// k in maps[k]; dilated by the padding, 0 beyond.
    std::vector<Image> maps;
    std::size_t coveredTexels = 0;
    AoStats stats;
};

/// Bakes the transfer of every vertex of `mesh` (which `scene` traces; normals needed).
/// Parallel (oneTBB) and deterministic. `progress` gets vertices × (1 + bounces) as total.
PrtBake bakePrt(const EmbreeScene& scene, const Mesh& mesh, const PrtParams& params,
                ProgressBar* progress = nullptr);

/// bakePrt per texel of `mesh`'s UV atlas (UVs needed): each texel's rays as a vertex's
/// (seeded by the texel index). With B bounces the texels gather the vertices' transfer of
/// B − 1 bounces at their rays' hits (the last bounce per texel, the ones before per vertex).
/// Band 0 of a shadowed map is π · AO · Y0 of bakeAoMaps with the same rays and padding.
PrtMaps bakePrtMaps(const EmbreeScene& scene, const Mesh& mesh, const PrtParams& params,
                    const TexelBakeParams& texel, ProgressBar* progress = nullptr);

} // namespace chiaro
