#pragma once
// Reinhard et al. 2002, section 3.2 — automatic dodging and burning: a local version of
// the photographic operator. For each pixel it finds the largest neighbourhood around it
// with no strong contrast, and divides by that neighbourhood's average instead of by the
// pixel's own luminance.
//
// Centre-surround functions at scale s (pixels), eq. 5-7: V_i = L (*) R_i with Gaussian
// profiles R_i(x, y, s) = exp(-(x^2 + y^2) / (alpha_i s)^2) / (pi (alpha_i s)^2),
// alpha_1 = 1 / (2 sqrt 2), alpha_2 = 1.6 alpha_1 (so sigma_i = alpha_i s / sqrt 2), and
//   V(x, y, s) = (V1 - V2) / (2^phi a / s^2 + V1)                  (eq. 7)
// Scales s_i = 1.6^i, i = 0..scales-1 (the paper's 8 scales span 1 to 43 pixels). The
// chosen scale is the first with |V| > epsilon (the largest one free of contrast
// otherwise), as in Reinhard's own code and pfstmo; then
//   Ld = L / (1 + V1(x, y, s_m))                                   (eq. 9)
// Because alpha_2 / alpha_1 equals the scale ratio, V2 at scale i is V1 at scale i+1:
// scales+1 blurs in all. Borders are mirrored (see gaussian.h).
#include "chiaro/core/image.h"
#include "chiaro/tonemap/apply.h"
#include "chiaro/tonemap/reinhard.h"

namespace chiaro {

struct ReinhardLocalParams {
    std::optional<double> key; ///< a; empty = automatic (JGT 2002), as for the global operator
    double phi = 8.0;          ///< sharpening, [1, 20]
    double epsilon = 0.05;     ///< contrast threshold, (0, 1)
    int scales = 8;            ///< number of scales, [1, 16]
    /// Throws ParameterError naming the parameter that is outside its domain.
    void validate() const;
};

struct ReinhardLocalReport {
    ReinhardResolved resolved;          ///< key and log-average used
    std::vector<double> scaleHistogram; ///< fraction of pixels that chose each scale
};

Image reinhardLocal(const Image& scene, const ReinhardLocalParams& params,
                    const LuminanceStats& stats, float exposure = 1, float saturation = 1,
                    ReinhardLocalReport* report = nullptr);

/// Same, writing to `out.display`, or straight to `out.encoded` row by row with an encoder.
/// `halfLuminance`, when given, is the scene's luminance at half resolution as the
/// statistics pass measured it (computeLuminanceStats with halfLuminance, a scene without
/// bad pixels): it saves a pass over the scene, gives the same bits, and is consumed
/// (scaled in place).
void reinhardLocal(const Image& scene, const ReinhardLocalParams& params,
                   const LuminanceStats& stats, float exposure, float saturation,
                   ReinhardLocalReport* report, const DisplayEncoder* encoder, DisplayOutput& out,
                   Image* halfLuminance = nullptr);

} // namespace chiaro
