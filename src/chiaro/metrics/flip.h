#pragma once
// FLIP: Andersson, Nilsson, Akenine-Möller, Oskarsson, Åström & Fairchild, "FLIP: a
// difference evaluator for alternating images" (HPG 2020), and HDR-FLIP (Andersson et al.,
// "Visualizing and communicating errors in rendered images", Ray Tracing Gems II, 2021).
// A per-pixel map in [0, 1] of how different a test image looks from a reference when the
// viewer flips between them, at a viewing distance given as pixels per degree; its mean is
// the one-number summary. As NVIDIA's reference implementation (v1.6) computes it:
//
// LDR-FLIP (sRGB-encoded inputs, decoded and clamped to [0, 1]):
//  1. Colour: both images to YCxCz (XYZ over the D65 white, Y = 116 y - 16, Cx = 500 (x - y),
//     Cz = 200 (y - z)); each channel filtered by the contrast sensitivity of its channel,
//     S(r) = a1 sqrt(pi/b1) exp(-pi^2 r^2/b1) + a2 sqrt(pi/b2) exp(-pi^2 r^2/b2), r in degrees
//     (Y: 1, 0.0047; Cx: 1, 0.0053; Cz: 34.1, 0.04 + 13.5, 0.025), normalised, radius
//     ceil(3 sqrt(0.04 / (2 pi^2)) ppd), edges clamped; back to linear RGB, clamped; CIELAB;
//     the Hunt adjustment (a, b times L / 100); HyAB distance |dL| + |(da, db)|; to the power
//     0.7; mapped so that 0.4 of the largest (Hunt-adjusted green to blue, 41.28) is 0.95:
//       dEc = 0.95 d / (0.4 cmax)              below that,
//       dEc = 0.95 + 0.05 (d - 0.4 cmax) / (0.6 cmax)  above.
//  2. Features: on the unfiltered luminance, Gaussian first and second derivatives (sigma
//     0.041 ppd pixels, positive and negative lobes each normalised to 1) give edge and
//     point strengths; dEf = (max(|d edge|, |d point|) / sqrt 2)^0.5.
//  3. FLIP = dEc^(1 - dEf): features make a colour difference count more.
// HDR-FLIP (linear inputs): the reference's exposure range, start = log2(x85 / Ymax) to stop =
// log2(x85 / Ymedian) with x85 where the ACES curve (Narkowicz's fit with 0.6 pre-exposure)
// reaches 0.85, in max(2, ceil(stop - start)) steps; at each exposure both images through
// the ACES curve, clamped, then LDR-FLIP on the linear results; the per-pixel maximum.
// Default viewing: 0.7 m from a 0.7 m wide 3840-pixel monitor, 67.02 pixels per degree.
#include "chiaro/core/image.h"

#include <optional>

namespace chiaro {

struct FlipParams {
    double pixelsPerDegree = 3840.0 * 3.14159265358979323846 / 180.0; ///< 67.02, (0, 1000]
    void validate() const;                                            ///< ParameterError
};

/// Pixels per degree for a viewer `distance` metres from a monitor `widthMetres` wide with
/// `pixels` columns (the reference implementation's formula).
double flipPixelsPerDegree(double distance, double pixels, double widthMetres);

/// LDR-FLIP of two sRGB-encoded RGB images in [0, 1] of the same size: a one-channel map.
/// Throws UsageError for mismatched sizes.
Image flipLdr(const Image& reference, const Image& test, const FlipParams& params = {});
/// Same for linear RGB (HDR-FLIP's exposures; clamped to [0, 1]).
Image flipLinear(const Image& reference, const Image& test, const FlipParams& params = {});

struct HdrFlipOptions {
    std::optional<double> startExposure, stopExposure; ///< stops; unset: from the reference
    std::optional<int> exposures;                      ///< >= 2; unset: ceil(stop - start)
};
struct HdrFlipResult {
    Image map;           ///< one channel in [0, 1]
    Image exposureIndex; ///< one channel: i / (N - 1) of the exposure that gave the maximum
    double startExposure = 0, stopExposure = 0;
    int exposures = 0;
};
/// HDR-FLIP of two linear (scene-referred) RGB images of the same size.
HdrFlipResult flipHdr(const Image& reference, const Image& test, const FlipParams& params = {},
                      const HdrFlipOptions& options = {});

/// The colour distance of step 1 between two linear RGB colours (HyAB of the
/// Hunt-adjusted CIELAB), before the power 0.7: green to blue is 203.30.
double flipHyab(const float* rgbA, const float* rgbB);

/// The mean of a FLIP map, summed in row order in float as the reference implementation
/// does (its means are quoted to 6 decimals).
double flipMean(const Image& map);

} // namespace chiaro
