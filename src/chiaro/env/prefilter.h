#pragma once
// The specular half of image-based lighting, split sum (Karis 2013, "Real Shading in
// Unreal Engine 4"): the environment prefiltered with the GGX lobe into a MIP chain (one
// roughness per level, common/ibl.glsl's prefilterRoughness), and the DFG table of the
// BRDF's scale and bias. The CPU reference here is what `chiaro env` writes and what the
// GPU pass (render/passes/environment) is tested against.
#include "chiaro/core/image.h"
#include "chiaro/env/cube_map.h"

#include <vector>

namespace chiaro::env {

struct PrefilterParams {
    int size = 128;    ///< level 0's face size
    int levels = 6;    ///< level k has size >> k and roughness k / (levels - 1)
    int samples = 256; ///< GGX samples per texel (Sobol points, filtered importance sampling)
    void validate() const;
};

/// The prefiltered chain from a source cube (of any size; its MIP chain is built here for the
/// filtered importance sampling). Level 0 (roughness 0) is the source resampled to `size`.
std::vector<CubeMap> prefilterGgx(const CubeMap& source, const PrefilterParams& params);

/// The split-sum DFG table: texel (i, j) holds (A, B) at n.v = (i + 0.5) / size and
/// roughness = (j + 0.5) / size, so that the directional albedo of single-scattering GGX is
/// f0 A + f90 B (2 channels, row 0 = roughness near 0). Sobol-sampled, `samples` per texel.
Image dfgTable(int size = 32, int samples = 1024);

} // namespace chiaro::env
