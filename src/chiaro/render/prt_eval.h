#pragma once
// How far PRT's band-limited lighting is from the truth (`chiaro prt eval`): per vertex, the
// shadowed irradiance E = Σ L_i T_i of order-3 and order-4 bakes against a converged
// ray-traced E = ∫ L(ω) V(ω) (n·ω) dω of the same environment. The reference combines
// cosine-weighted rays with rays drawn from the environment (texels ∝ luminance × solid
// angle) by multiple importance sampling (the balance heuristic), so that a sun a few
// texels wide converges as fast as the sky; the equirect is piecewise constant in both, as
// the SH projection takes it. The error is then what the bake loses: the sharp light that
// order² coefficients ring around, plus the bake's own Monte-Carlo noise at its samples.
#include "chiaro/ao/prt.h"
#include "chiaro/core/image.h"
#include "chiaro/core/progress.h"

#include <span>
#include <vector>

namespace chiaro::render {

struct PrtOrderError {
    int order = 3;
    /// Over the baked vertices, on the luminance of E, relative to the reference's mean:
    double rmse = 0, bias = 0, maxError = 0; ///< bias: mean(PRT − reference) (> 0: too bright)
    double bakeSeconds = 0;
};

struct PrtEvaluation {
    std::vector<PrtOrderError> orders;
    std::size_t vertices = 0;
    double meanIrradiance = 0;   ///< the reference's mean luminance of E, lux
    double referenceSeconds = 0; ///< the ray-traced reference
};

/// `params` gives the samples, seed and max distance (its order and bounces are ignored:
/// each of `orders` is baked shadowed, without bounces, which the ray-traced reference has
/// not either). `equirect`: RGB radiance in cd/m².
/// `referenceSamples` rays per vertex for the reference (half of each kind), 2..2^20.
PrtEvaluation evaluatePrt(const EmbreeScene& scene, const Mesh& mesh, const Image& equirect,
                          const PrtParams& params, std::span<const int> orders,
                          int referenceSamples = 4096, ProgressBar* progress = nullptr);

} // namespace chiaro::render
