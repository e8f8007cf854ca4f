#pragma once
// Segmentation-based local tone mapping: the lecture's "divide the image into regions and
// apply a global operator in each", as Yee & Pattanaik 2003 ("Segmentation and adaptive
// assimilation for detail-preserving display of high-dynamic-range images", The Visual
// Computer 19(7-8)) compute the regions, feeding Reinhard's photographic curve.
//
// Local adaptation luminance, per pixel (all in log10 of the input's luminance Lw):
//  1. Layers i = 0..N-1 with bin widths b_i from 0.5 to 2.0 log10 units (linearly; the
//     range Piccante's implementation of the paper uses). In each, a pixel's category is
//     round((log10 Lw - log10 Lmin) / b_i).
//  2. Groups: 4-connected pixels of one category (union-find).
//  3. Assimilation: a group smaller than `minRegion` of the image joins its most similar
//     neighbour (the adjacent group whose mean log luminance is closest), repeated until
//     no small group is left or 8 rounds have passed. This is what makes it
//     detail-preserving: texture that straddles a bin boundary is not cut into islands
//     adapted on their own, it takes the adaptation of the surface it lies on.
//  4. A layer's adaptation at a pixel is the mean log luminance of the pixel's group; the
//     local adaptation A(x) is the average over the layers (smooth inside a region, a step
//     at its edges: no halo wider than the step's blur, see below).
// Tone curve: Reinhard et al. 2002 eq. 3 with the world adaptation taken locally,
//   La(x) = 10^(c A(x) + (1 - c) log10 Lav),   x = a · 2^EV · Lw / La(x),   Ld = x / (1 + x),
// with Lav the log-average (Reinhard's), a the key (automatic by default, as reinhard) and c
// the local weight: c = 0 is the global photographic operator without a white point, c = 1
// maps every region's mean to a / (1 + a) (its order between regions is lost); the default
// 0.75 keeps a quarter of the global contrast between regions.
//
// Cost: the segmentation runs on a box-downsampled log luminance whose long side is at
// most `analysisSize` pixels (factor f); A is brought back to full resolution by joint
// bilateral upsampling (Kopf et al. 2007): the four nearest analysis samples, weighted
// bilinearly and by exp(-(d^2 - d_min^2) / (2 sigma_r^2)) with d the difference between the
// pixel's log luminance and the sample's, so the step stays at the pixel edge (within a
// pixel or two) rather than being blurred over f pixels.
#include "chiaro/core/image.h"
#include "chiaro/tonemap/apply.h"
#include "chiaro/tonemap/luminance_stats.h"
#include "chiaro/tonemap/reinhard.h"

#include <optional>

namespace chiaro {

struct SegmentedParams {
    std::optional<double> key; ///< a; empty = automatic (JGT 2002), as for reinhard
    int layers = 16;           ///< N, [1, 64]
    double localWeight = 0.75; ///< c, [0, 1]
    double minRegion = 0.001;  ///< smallest group kept, fraction of the image, [0, 0.5]
    int analysisSize = 768;    ///< long side of the segmented image, pixels, [16, 16384]
    double rangeSigma = 0.1;   ///< sigma_r of the upsampling, log10 units, > 0
    /// Throws ParameterError naming the parameter that is outside its domain.
    void validate() const;
};

struct SegmentedReport {
    ReinhardResolved resolved; ///< key and log-average used
    int analysisWidth = 0, analysisHeight = 0;
    int factor = 1;             ///< downsampling factor f
    double groupsPerLayer = 0;  ///< before assimilation, averaged over the layers
    double regionsPerLayer = 0; ///< after it
};

/// The local adaptation A(x) of every pixel, log10 of luminance in the input's units
/// (one channel, the scene's size). Black pixels count as the darkest positive one.
Image segmentedAdaptation(const Image& scene, const SegmentedParams& params,
                          const LuminanceStats& stats, SegmentedReport* report = nullptr);

/// The operator: linear display RGB in [0, 1].
Image segmented(const Image& scene, const SegmentedParams& params, const LuminanceStats& stats,
                float exposure = 1, float saturation = 1, SegmentedReport* report = nullptr);

class ToneMapSequence; // sequence.h

/// Same, writing to `out.display`, or straight to `out.encoded` row by row with an encoder.
/// In a sequence, A(x) follows the previous frames' (ToneMapSequence::adaptMap) and the
/// global term uses the adapted log-average.
void segmented(const Image& scene, const SegmentedParams& params, const LuminanceStats& stats,
               float exposure, float saturation, SegmentedReport* report,
               const DisplayEncoder* encoder, DisplayOutput& out,
               ToneMapSequence* sequence = nullptr);

} // namespace chiaro
